"""CPU time per sample of learn() and of jacobian() at the learned q, absolute vs relative cutoff.

usage: python docs/results/scripts/lwpr_cutoff_split.py [absolute|relative]
(arm7 Cartesian, init_D 27, 40 k warm-up, 4 rounds of 5,000 timed samples.) Without an
argument both rules run in one process, alternating sample by sample on the same stream
(process time, session 10); with one, only that rule runs, so no second learner shares the
process and its cache (wall time, session 11).
"""
import sys
import time

from kinlearn.bench.common import pin_one_core
from kinlearn.kinematics import TaskKinematics
from kinlearn.learning import create
from kinlearn.robots import load_robot
from kinlearn.testing.streams import TaskPositions, kinematic_stream

pin_one_core()
robot = load_robot("arm7")
tk = TaskKinematics.of(robot, "cartesian")
spec = robot.spec(n_task=tk.dim, seed=0)
S = list(kinematic_stream(TaskPositions(tk), spec, 60000, seed=1))
modes = sys.argv[1:] or ["absolute", "relative"]
clock = time.process_time if len(modes) > 1 else time.perf_counter
Ls = {m: create("lwpr", spec, init_D=27, cutoff_mode=m) for m in modes}
for _m, L in Ls.items():
    for s in S[:40000]:
        L.learn(s)
        L.jacobian(s.q)
res = {m: {"learn": [], "jac": []} for m in Ls}
for r in range(4):
    chunk = S[40000 + r * 5000: 40000 + (r + 1) * 5000]
    for m, L in Ls.items():
        tl = tj = 0.0
        for s in chunk:
            c0 = clock()
            L.learn(s)
            c1 = clock()
            L.jacobian(s.q)
            c2 = clock()
            tl += c1 - c0
            tj += c2 - c1
        res[m]["learn"].append(tl / len(chunk) * 1e6)
        res[m]["jac"].append(tj / len(chunk) * 1e6)
for m in res:
    print(m, "learn us/sample", [round(x, 1) for x in res[m]["learn"]],
          "jacobian", [round(x, 1) for x in res[m]["jac"]])
