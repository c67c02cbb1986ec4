"""Shortcuts the speed work relies on give exactly the decisions of the long way."""

import numpy as np
from kinlearn_xcsf.fields import _well_conditioned


def test_condition_bound_decides_like_the_svd():
    rng = np.random.default_rng(3)
    agree = short = 0
    for i in range(3000):
        Q, _ = np.linalg.qr(rng.normal(size=(4, 4)))
        # condition numbers from 1 to 1e10, many near the 1e7 threshold
        logc = rng.uniform(0, 10) if i % 2 else rng.uniform(6, 8)
        s = np.exp(np.linspace(0, -logc * np.log(10), 4)) * rng.uniform(1e-3, 10)
        S = (Q * s) @ Q.T
        S = 0.5 * (S + S.T)
        Si = np.linalg.inv(S)
        if not np.isfinite(Si).all():
            continue
        fast = _well_conditioned(S, Si)
        assert fast == (np.linalg.cond(S) < 1e7), (S, np.linalg.cond(S))
        agree += 1
        short += float((S * S).sum() * (Si * Si).sum()) < 1e12
    assert agree > 2900 and 0 < short < agree  # both branches ran
