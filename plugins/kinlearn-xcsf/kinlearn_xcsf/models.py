"""Local models: one recursive-least-squares linear model per RF (spec ALGORITHMS.md 1).

y ~= beta^T u. Jacobian mode: u = dq, y = dx, no intercept, so J = beta^T.
Regression mode: u = [x; 1] (normalized input and an intercept). The coefficients are
stored for this u; with centered models (the thesis implementation) each RF's RLS runs in
coordinates centered on the RF, u_c = M u = [x - c; 1]. RLS is covariant under such a
change of basis (beta = M^T beta_c, P = M^T P_c M), so centering only changes the initial
gain, P0 = delta M^T M instead of delta I, and how a child whose center moves inherits
its parent's model (relative to its own center).

    g = P u / (lambda + u^T P u);  beta += g (y - beta^T u)^T;  P = (P - g u^T P) / lambda
"""

from __future__ import annotations

import numpy as np
from numba import njit

from kinlearn_xcsf.population import Population


@njit(cache=True)
def predict_slot(pop: Population, j: int, u: np.ndarray, out: np.ndarray) -> None:
    """Out = beta_j^T u, shape (k,)."""
    B = pop.beta[j]
    d, k = B.shape
    for o in range(k):
        s = 0.0
        for i in range(d):
            s += B[i, o] * u[i]
        out[o] = s


@njit(cache=True)
def mean_abs_error(pop: Population, j: int, u: np.ndarray, y: np.ndarray) -> float:
    """Mean over outputs of |y - beta_j^T u|."""
    return abs_error(pop.beta[j], u, y)


@njit(cache=True)
def abs_error(B: np.ndarray, u: np.ndarray, y: np.ndarray) -> float:
    """Mean over outputs of |y - B^T u| for one RF's coefficients B (d, k)."""
    d, k = B.shape
    e = 0.0
    for o in range(k):
        s = 0.0
        for i in range(d):
            s += B[i, o] * u[i]
        e += abs(y[o] - s)
    return e / k


@njit(cache=True)
def rls_update(pop: Population, j: int, u: np.ndarray, y: np.ndarray, lam: float,
               pu: np.ndarray) -> None:
    """One RLS step of slot j on (u, y) in place; ``pu`` is a (d,) scratch buffer."""
    rls_step(pop.gain[j], pop.beta[j], u, y, lam, pu)


@njit(cache=True)
def rls_step(P: np.ndarray, B: np.ndarray, u: np.ndarray, y: np.ndarray, lam: float,
             pu: np.ndarray) -> None:
    """:func:`rls_update` on one RF's gain P (d, d) and coefficients B (d, k).

    Hot loops call this array form: passing the population tuple to a separately
    compiled function costs about half a microsecond per call.
    """
    d, k = B.shape
    denom = lam
    for a in range(d):
        s = 0.0
        for b in range(d):
            s += P[a, b] * u[b]
        pu[a] = s
        denom += u[a] * s
    if not denom > 0.0:
        return  # P lost positive definiteness numerically: skip rather than corrupt beta
    inv = 1.0 / denom
    for o in range(k):
        s = 0.0
        for i in range(d):
            s += B[i, o] * u[i]
        r = (y[o] - s) * inv
        for i in range(d):
            B[i, o] += pu[i] * r
    # P is symmetric, so u^T P = (P u)^T: P -= pu pu^T / denom, kept exactly symmetric.
    # Without forgetting (lam 1, the usual case) the division is skipped: v / 1 is v, the same
    # bits. Two loops, because a test inside one loop measured as slow as dividing
    # (/work/diag/s9/rls_ab2.py: 0.46 against 0.43 us per RF update, d = 11).
    if lam == 1.0:
        for a in range(d):
            ga = pu[a] * inv
            for b in range(a, d):
                v = P[a, b] - ga * pu[b]
                P[a, b] = v
                P[b, a] = v
        return
    for a in range(d):
        ga = pu[a] * inv
        for b in range(a, d):
            v = (P[a, b] - ga * pu[b]) / lam
            P[a, b] = v
            P[b, a] = v


@njit(cache=True)
def reset_model(pop: Population, j: int, delta: float) -> None:
    """Beta = 0, P = delta * I."""
    d, k = pop.beta.shape[1], pop.beta.shape[2]
    for a in range(d):
        for o in range(k):
            pop.beta[j, a, o] = 0.0
    reset_gain(pop, j, delta)


@njit(cache=True)
def reset_gain(pop: Population, j: int, delta: float) -> None:
    """P = delta * I."""
    d = pop.gain.shape[1]
    for a in range(d):
        for b in range(d):
            pop.gain[j, a, b] = delta if a == b else 0.0


@njit(cache=True)
def reset_gain_at(pop: Population, j: int, delta: float, intercept: int) -> None:
    """P = delta M^T M, the gain P0 = delta I of the RF-centered coordinates u_c = M u.

    u_c = [x - c_j; 1]; ``intercept`` is the index of the 1 in u (the first n entries of
    u are the normalized input); intercept < 0 gives P = delta I.
    M^T M = [[I, -c], [-c^T, 1 + c^T c]].
    """
    reset_gain(pop, j, delta)
    if intercept < 0:
        return
    n = pop.center.shape[1]
    s = 1.0
    for a in range(n):
        v = pop.center[j, a]
        pop.gain[j, a, intercept] = -delta * v
        pop.gain[j, intercept, a] = -delta * v
        s += v * v
    pop.gain[j, intercept, intercept] = delta * s


@njit(cache=True)
def shift_intercept(pop: Population, j: int, intercept: int, sign: float) -> None:
    """Intercept += sign * a^T c_j.

    Sign +1 turns the stored coefficients into the centered model (slopes a, value b_c
    at the center), -1 turns them back.
    """
    n = pop.center.shape[1]
    k = pop.beta.shape[2]
    for o in range(k):
        s = 0.0
        for a in range(n):
            s += pop.beta[j, a, o] * pop.center[j, a]
        pop.beta[j, intercept, o] += sign * s
