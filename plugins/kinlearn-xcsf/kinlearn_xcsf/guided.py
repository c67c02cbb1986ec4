"""Guided mutation (thesis 6.2, Algorithm 6.1): reshape an offspring from its parent's samples.

The parent's stored samples x_k are weighted by w_k = (eps0 / e_k)^2 (capped), where
e_k is the current local model's error on sample k (thesis eq. 6.6). The weighted
covariance Q = sum w_k (x_k - c)(x_k - c)^T / sum w_k around the child's center has
the eigen-decomposition V diag(s) V^T; the child takes V as its rotation and radii
proportional to sqrt(s), scaled so that its volume (prod sigma_i) is unchanged.
The shape thus stretches where the model is accurate and shrinks where it is not.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from kinlearn_xcsf import params as P
from kinlearn_xcsf.fields import angles_from_rotation
from kinlearn_xcsf.models import abs_error
from kinlearn_xcsf.population import Population


@njit(cache=True)
def guided_mutate(pop: Population, child: int, parent: int, prm: np.ndarray) -> bool:
    """Give ``child`` the guided shape from ``parent``'s samples; False if not applicable.

    Not applicable (regular mutation is used instead): fewer than n + 1 samples, or a
    weighted covariance whose eigenvalue ratio is below ``guided_min_ratio``.
    """
    n = pop.center.shape[1]
    cnt = pop.hcount[parent]
    if cnt < n + 1:
        return False
    eps0 = prm[P.EPS0]
    cap = prm[P.GUIDED_CAP]
    c = pop.center[child]
    Q = np.zeros((n, n))
    wsum = 0.0
    dx = np.empty(n)
    d = pop.beta.shape[1]
    Bp = pop.beta[parent]
    for s in range(cnt):
        row = pop.hist[parent, s]
        e = abs_error(Bp, row[n:n + d], row[n + d:])
        w = cap if e * e * cap <= eps0 * eps0 else (eps0 / e) ** 2
        wsum += w
        for i in range(n):
            dx[i] = row[i] - c[i]
        for a in range(n):
            wa = w * dx[a]
            for b in range(a, n):
                Q[a, b] += wa * dx[b]
    if not wsum > 0.0:
        return False
    for a in range(n):
        for b in range(a, n):
            Q[a, b] /= wsum
            Q[b, a] = Q[a, b]
    if prm[P.ROTATE] > 0:
        s_val, V = np.linalg.eigh(Q)
    else:
        s_val = np.empty(n)
        for i in range(n):
            s_val[i] = Q[i, i]
        V = np.eye(n)
    smax = np.max(s_val)
    if not smax > 0.0 or np.min(s_val) <= prm[P.GUIDED_COND] * smax:
        return False
    # radii proportional to sqrt(s), same volume as the child's current ellipsoid
    log_old = 0.0
    log_new = 0.0
    for i in range(n):
        log_old += np.log(pop.radii[child, i])
        log_new += 0.5 * np.log(s_val[i])
    scale = np.exp((log_old - log_new) / n)
    for i in range(n):
        r = np.sqrt(s_val[i]) * scale
        pop.radii[child, i] = min(prm[P.R_MAX], max(prm[P.R_MIN], r))
    if prm[P.ROTATE] > 0:
        if np.linalg.det(V) < 0.0:
            for r in range(n):
                V[r, 0] = -V[r, 0]
        angles_from_rotation(np.ascontiguousarray(V), pop.angles[child])
    return True
