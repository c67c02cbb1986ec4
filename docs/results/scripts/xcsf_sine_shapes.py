"""Sine 6-D: whether the RFs align a short axis with the gradient direction (1,...,1)/sqrt(n).

usage: python docs/results/scripts/xcsf_sine_shapes.py GUIDED_PROB SEED [key=value ...]
prints every 10 k iterations:
train error (last 1000), macro RFs, numerosity-weighted medians of
  ext_diag / gm_radius  (extent along the diagonal relative to the geometric-mean radius;
                         1 = no preference,
                         << 1 = thin along the gradient: the shape that a linear model needs here)
  |cos| between the shortest axis and the diagonal
"""
import sys

import numpy as np
from kinlearn.cli_util import parse_overrides
from kinlearn.functions import sine
from kinlearn.learning import RegressionSpec, create_regressor
from kinlearn_xcsf.fields import rotation_from_angles


def wmed(v, w):
    """The ``w``-weighted median of ``v``."""
    o = np.argsort(v)
    c = np.cumsum(w[o])
    return v[o][np.searchsorted(c, c[-1] / 2)]


gp = float(sys.argv[1])
seed = int(sys.argv[2])
extra = parse_overrides(sys.argv[3:])
n = 6
spec = RegressionSpec(n_in=n, n_out=1, lower=(-1.0,) * n, upper=(1.0,) * n, seed=seed)
R = create_regressor("xcsf", spec, n_max=6400, guided_prob=gp, **extra)
rng = np.random.default_rng(seed + 1000)
u = np.ones(n) / np.sqrt(n)
errs = []
V = np.empty((n, n))
for it in range(1, 100001):
    x = rng.uniform(-1, 1, n)
    y = sine(x[None, :])
    p = R.learn_predict_one(x, y)
    errs.append(abs(p[0] - y[0]))
    if it % 10000 == 0:
        st = R.get_state()
        num = st["num"]
        keep = num > 0
        rad = st["radii"][keep]
        ang = st["angles"][keep]
        w = num[keep].astype(float)
        ratio = []
        cos = []
        for r, a in zip(rad, ang):
            rotation_from_angles(np.ascontiguousarray(a, dtype=np.float64), n, V)
            # shape V diag(r^2) V^T: columns of V are the axes
            ext = np.sqrt(((V.T @ u) ** 2 * r ** 2).sum())
            gm = np.exp(np.log(r).mean())
            ratio.append(ext / gm)
            k = np.argmin(r)
            cos.append(abs(V[:, k] @ u))
        ratio = np.array(ratio)
        cos = np.array(cos)
        print(f"{it:6d} err {np.mean(errs[-1000:]):.4f} RFs {keep.sum():5d} "
              f"ext/gm {wmed(ratio, w):.3f} cos_short {wmed(cos, w):.3f} "
              f"gm_r {wmed(np.exp(np.log(rad).mean(1)), w):.3f}", flush=True)
