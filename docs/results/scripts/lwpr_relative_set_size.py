"""How many RFs the absolute and the relative cutoff rule keep at the learned q.

(arm7 Cartesian, init_D 27.)

usage: python docs/results/scripts/lwpr_relative_set_size.py
After 40 k samples, at each of the next 1,000 learned inputs: per output, the RFs with
d <= -2 ln(0.001) (absolute rule) and with d <= d_t - 2 ln(0.001) (relative rule; d_t the
smallest squared distance of a trustworthy RF), computed in NumPy from the stored centres and
diagonal metrics.
"""
import numpy as np
from kinlearn.kinematics import TaskKinematics
from kinlearn.learning import create
from kinlearn.robots import load_robot
from kinlearn.testing.streams import TaskPositions, kinematic_stream
from kinlearn_lwpr.layout import K_CENTER, K_DDIAG, TRUST

robot = load_robot("arm7")
tk = TaskKinematics.of(robot, "cartesian")
spec = robot.spec(n_task=tk.dim, seed=0)
S = list(kinematic_stream(TaskPositions(tk), spec, 42000, seed=1))
L = create("lwpr", spec, init_D=27, cutoff_mode="relative")
for s in S[:40000]:
    L.learn(s)
imp = L.impl
m = imp.model
st = m.store
lim = -2*np.log(0.001)
ab, re, tot, dts = [], [], [], []
for s in S[40000:41000]:
    L.learn(s)
    z = imp.norm.inputs(s.q)
    for d in range(3):
        c = int(st.count[d])
        C = st.kern[d, K_CENTER, :, :c]
        D = st.kern[d, K_DDIAG, :, :c]
        dist = (D * (z[:, None] - C) ** 2).sum(0)
        tr = st.scal[d, :c, TRUST] != 0
        dt = dist[tr].min()
        ab.append(((dist <= lim)).sum())
        re.append((dist <= dt + lim).sum())
        tot.append(c)
        dts.append(dt)
print("RFs per output", np.median(tot), "absolute set", np.mean(ab), "relative set", np.mean(re),
      "d_t median", np.median(dts), "mean", np.mean(dts))
