"""CPU time per sample of learn() and jacobian() at the learned q, absolute vs relative cutoff (same stream).

usage: python docs/results/scripts/lwpr_cutoff_split.py   (arm7 Cartesian, init_D 27, 40 k warm-up, 4 x 5,000 timed)
"""
import time, numpy as np
from kinlearn.learning import create
from kinlearn.robots import load_robot
from kinlearn.kinematics import TaskKinematics
from kinlearn.testing.streams import TaskPositions, kinematic_stream
from kinlearn.bench.common import pin_one_core
pin_one_core()
robot = load_robot("arm7"); tk = TaskKinematics.of(robot, "cartesian")
spec = robot.spec(n_task=tk.dim, seed=0)
S = list(kinematic_stream(TaskPositions(tk), spec, 60000, seed=1))
Ls = {m: create("lwpr", spec, init_D=27, cutoff_mode=m) for m in ("absolute", "relative")}
for m, L in Ls.items():
    for s in S[:40000]:
        L.learn(s); L.jacobian(s.q)
res = {m: {"learn": [], "jac": []} for m in Ls}
for r in range(4):
    chunk = S[40000 + r * 5000: 40000 + (r + 1) * 5000]
    for m, L in Ls.items():
        tl = tj = 0.0
        for s in chunk:
            c0 = time.process_time(); L.learn(s); c1 = time.process_time(); L.jacobian(s.q); c2 = time.process_time()
            tl += c1 - c0; tj += c2 - c1
        res[m]["learn"].append(tl / len(chunk) * 1e6); res[m]["jac"].append(tj / len(chunk) * 1e6)
for m in res:
    print(m, "learn us/sample", [round(x, 1) for x in res[m]["learn"]], "jacobian", [round(x, 1) for x in res[m]["jac"]])
