"""Distance metric adaptation: penalized leave-one-out cost gradient on M (D = M^T M).

Cost of an RF (Vijayakumar, D'Souza & Schaal 2005, eq. 4 and Table 3):

    J = 1/W sum_i w_i |y_i - yhat_{i,-i}|^2  +  gamma/n sum_ij D_ij^2,

the first term the weighted leave-one-out (PRESS) error of the local PLS
model, approximated incrementally through the memory traces H and r, the
second a smoothness penalty. M follows the stochastic gradient
M <- M - alpha * dJ/dM (only the diagonal when ``diag_only``); with ``meta``
the rates alpha = exp(b) adapt by incremental delta-bar-delta with the second
derivatives (Sutton 1992). The safety heuristics are those of the LWPR
library: the transient multiplier (sum_e2 / E)^4 <= 1 damps the update while
the leave-one-out error is not yet meaningful, a step larger than 0.1 max|M|
is skipped and halves that rate, and the meta step is clipped. Beyond the library, a meta
trace h that would overflow restarts at 0 (:func:`_meta_step`), so that no RF's metric
becomes NaN.

Beyond the library (param ``min_D``, off by default): nothing in the library
stops D_ii -> 0 (the step limit only slows a shrinking M); where the output is
about linear along an input the penalty term pulls D_ii to 0 and the RF becomes
unbounded along it. :func:`bound_metric` projects M back onto D_ii >= bound_i
after each step.
"""

from __future__ import annotations

import math

import numpy as np

from kinlearn_lwpr.compiled import helper
from kinlearn_lwpr.kernel import sym, tri
from kinlearn_lwpr.layout import (
    ALPHA,
    B_LOG,
    D_METRIC,
    H_META,
    H_TRACE,
    K_DDIAG,
    LAMBDA,
    M_CHOL,
    N_DATA,
    N_REG,
    R_TRACE,
    S_PROJ,
    SSS2,
    SUM_E2,
    SUM_E_CV2,
    SUM_W,
)


@helper
def metric_derivatives(metric: np.ndarray, d: int, k: int, dx: np.ndarray, dwdq: float,
                       ddwdqdq: float, diag_only: bool, penalty: float, meta: bool,
                       dwdM: np.ndarray, dJ2dM: np.ndarray,
                       ddwdMdM: np.ndarray, ddJ2dMdM: np.ndarray, n: int) -> None:
    """Derivatives of the activation w and of the penalty J2 with respect to M (RF d, k).

    With q = dx^T D dx = |M dx|^2: dq/dM_nm = 2 dx_m (M dx)_n, dJ2/dM = 4 gamma' (M D),
    and (meta only) the diagonal second derivatives
    d2w/dM_nm^2 = w'' (dq/dM_nm)^2 + 2 w' dx_m^2 and
    d2J2/dM_nm^2 = 4 gamma' (D_mm + |M_n.|^2 + M_nm^2), where gamma' = gamma / n.
    Outputs are packed upper triangles (only the diagonal with ``diag_only``); n is the
    size of dx (a compile-time constant where the caller specializes it).
    """
    p4 = 4.0 * penalty
    if diag_only:
        for i in range(n):
            m = metric[d, k, M_CHOL, i]
            dd = metric[d, k, D_METRIC, i]
            x2 = dx[i] * dx[i]
            dqdm = 2.0 * m * x2
            dwdM[i] = dqdm * dwdq
            dJ2dM[i] = p4 * dd * m
            if meta:
                ddwdMdM[i] = ddwdqdq * dqdm * dqdm + 2.0 * dwdq * x2
                ddJ2dMdM[i] = p4 * (dd + 2.0 * m * m)
        return
    for i in range(n):
        mdx = 0.0
        row2 = 0.0
        for c in range(i, n):
            mic = metric[d, k, M_CHOL, tri(n, i, c)]
            mdx += mic * dx[c]
            row2 += mic * mic
        for j in range(i, n):
            t = tri(n, i, j)
            dqdm = 2.0 * dx[j] * mdx
            md = 0.0
            for c in range(i, n):
                md += metric[d, k, M_CHOL, tri(n, i, c)] * metric[d, k, D_METRIC, sym(n, c, j)]
            dwdM[t] = dqdm * dwdq
            dJ2dM[t] = p4 * md
            if meta:
                mt = metric[d, k, M_CHOL, t]
                ddwdMdM[t] = ddwdqdq * dqdm * dqdm + 2.0 * dwdq * dx[j] * dx[j]
                ddJ2dMdM[t] = p4 * (metric[d, k, D_METRIC, j] + row2 + mt * mt)


@helper
def _meta_step(metric: np.ndarray, d: int, k: int, t: int, dJdM: float, ddJdMdM: float,
               meta_rate: float, trans: float) -> None:
    """Incremental delta-bar-delta on the rate of packed element t (library safety limits)."""
    aux = meta_rate * trans * dJdM * metric[d, k, H_META, t]
    if aux > 0.1:
        aux = 0.1
    elif aux < -0.1:
        aux = -0.1
    b = metric[d, k, B_LOG, t] - aux
    if b > 10.0:
        b = 10.0
    elif b < -10.0:
        b = -10.0
    metric[d, k, B_LOG, t] = b
    alpha = math.exp(b)
    metric[d, k, ALPHA, t] = alpha
    aux = 1.0 - alpha * ddJdMdM * trans
    if aux < 0.0:
        aux = 0.0
    h = metric[d, k, H_META, t] * aux - alpha * trans * dJdM
    if not math.isfinite(h):
        # Beyond the library: where the cost's second derivative is negative the factor aux
        # exceeds 1 and the trace grows geometrically; the library lets it overflow, and the
        # next step's inf * 0 makes b, alpha and M NaN. The trace restarts instead.
        h = 0.0
    metric[d, k, H_META, t] = h


@helper
def bound_metric(metric: np.ndarray, d: int, k: int, min_d: np.ndarray, diag_only: bool,
                 n: int) -> bool:
    """Enforce D_ii >= min_d[i] on the M of RF (d, k) by scaling columns of M.

    D_ii = sum_{c <= i} M_ci^2 is the squared norm of column i of the upper-triangular
    M; scaling that column by s_i = sqrt(min_d[i] / D_ii) where D_ii is below the bound
    gives M S, D -> S D S (S = diag(s)): D_ii = min_d[i], the other diagonal elements
    unchanged, D = M^T M still positive semi-definite, the correlations kept. With
    ``diag_only`` this is M_ii = sqrt(min_d[i]) (sign kept). A zero column gets
    M_ii = sqrt(min_d[i]). D itself is not recomputed here.

    Returns:
        True if M was changed.
    """
    changed = False
    for i in range(n):
        lo = min_d[i]
        if lo <= 0.0:
            continue
        if diag_only:
            m = metric[d, k, M_CHOL, i]
            if m * m < lo:
                r = math.sqrt(lo)
                metric[d, k, M_CHOL, i] = -r if m < 0.0 else r
                changed = True
            continue
        col = 0.0
        for c in range(i + 1):
            mci = metric[d, k, M_CHOL, tri(n, c, i)]
            col += mci * mci
        if col < lo:
            if col > 0.0:
                f = math.sqrt(lo / col)
                for c in range(i + 1):
                    metric[d, k, M_CHOL, tri(n, c, i)] *= f
            else:
                metric[d, k, M_CHOL, i] = math.sqrt(lo)
            changed = True
    return changed


@helper
def metric_from_cholesky(metric: np.ndarray, d: int, k: int, diag_only: bool, n: int) -> None:
    """D = M^T M for RF (d, k) (only the diagonal with ``diag_only``)."""
    if diag_only:
        for i in range(n):
            m = metric[d, k, M_CHOL, i]
            metric[d, k, D_METRIC, i] = m * m
        return
    for i in range(n):
        for j in range(i, n):
            acc = 0.0
            for c in range(i + 1):
                acc += metric[d, k, M_CHOL, tri(n, c, i)] * metric[d, k, M_CHOL, tri(n, c, j)]
            metric[d, k, D_METRIC, tri(n, i, j)] = acc


@helper
def update_distance_metric(kern: np.ndarray, metric: np.ndarray, proj: np.ndarray,
                           scal: np.ndarray, d: int, k: int, w: float, dwdq: float,
                           ddwdqdq: float, e_cv: float, e: float, dx: np.ndarray,
                           penalty: float, meta: bool, meta_rate: float, diag_only: bool,
                           dwdM: np.ndarray, dJ2dM: np.ndarray, ddwdMdM: np.ndarray,
                           ddJ2dMdM: np.ndarray, ps: np.ndarray, deriv_ok: np.ndarray,
                           min_d: np.ndarray, n: int) -> float:
    """One gradient step on the M of RF k of output d, after its regression update.

    Args:
        kern: storage arrays (kern's copy of diag(D) is refreshed).
        metric: storage arrays (kern's copy of diag(D) is refreshed).
        proj: storage arrays (kern's copy of diag(D) is refreshed).
        scal: storage arrays (kern's copy of diag(D) is refreshed).
        d: the RF.
        k: the RF.
        w: activation and its derivatives with respect to q = dx^T D dx.
        dwdq: activation and its derivatives with respect to q = dx^T D dx.
        ddwdqdq: activation and its derivatives with respect to q = dx^T D dx.
        e_cv: leave-one-out residual of the projections in use.
        e: residual after the regression update.
        dx: kernel input minus the RF center, (n,).
        penalty: gamma (divided by n here, as in the library).
        meta: see :class:`kinlearn_lwpr.params.LwprParams`.
        meta_rate: see :class:`kinlearn_lwpr.params.LwprParams`.
        diag_only: see :class:`kinlearn_lwpr.params.LwprParams`.
        dwdM: scratch (T,).
        dJ2dM: scratch (T,).
        ddwdMdM: scratch (T,).
        ddJ2dMdM: scratch (T,).
        ps: scratch (n,).
        deriv_ok: scratch (n,).
        min_d: lower bounds of D_ii, (>= n,) (0: none; see :func:`bound_metric`).
        n: the input dimension (a compile-time constant where
            :func:`kinlearn_lwpr.update.update_sample` specializes it).

    Returns:
        The transient multiplier used (0 when the RF has too little data yet).
    """
    n_reg = int(scal[d, k, N_REG])
    lam0 = proj[d, k, 0, LAMBDA]
    for j in range(n_reg):
        deriv_ok[j] = 1.0 if proj[d, k, j, N_DATA] * (1.0 - lam0) > 0.1 else 0.0
    if deriv_ok[0] == 0.0:
        return 0.0
    penalty = penalty / n
    e2 = e * e
    e_cv2 = e_cv * e_cv

    h = 0.0
    for j in range(n_reg):
        if deriv_ok[j] != 0.0:
            sj = proj[d, k, j, S_PROJ]
            h += sj * sj / proj[d, k, j, SSS2]
    h *= w
    W = proj[d, k, 0, SUM_W]
    if n_reg == 1 or proj[d, k, n_reg - 1, N_DATA] > 2.0 * n:
        E = proj[d, k, n_reg - 1, SUM_E_CV2]
    else:
        E = proj[d, k, n_reg - 2, SUM_E_CV2]
    trans = scal[d, k, SUM_E2] / (E + 1e-10)
    trans = trans * trans
    trans = trans * trans
    if trans > 1.0:
        trans = 1.0

    # dJ1/dw: derivative of the leave-one-out cost with respect to this sample's weight
    dJ1dw = -E / W + e_cv2
    s_pse = 0.0
    for j in range(n_reg):
        if deriv_ok[j] != 0.0:
            sj = proj[d, k, j, S_PROJ]
            p = sj / proj[d, k, j, SSS2]
            ps[j] = p
            dJ1dw -= 2.0 * e * p * proj[d, k, j, H_TRACE] + 2.0 * p * p * proj[d, k, j, R_TRACE]
            s_pse += sj * e * p
        else:
            ps[j] = 0.0
    dJ1dw /= W
    wW = w / W

    metric_derivatives(metric, d, k, dx, dwdq, ddwdqdq, diag_only, penalty, meta,
                       dwdM, dJ2dM, ddwdMdM, ddJ2dMdM, n)

    ddJ1dwdw = 0.0
    if meta:
        ddJ1dwdw = 2.0 * (e2 * h / w - e_cv2 / W) + E / (W * W)
        for j in range(n_reg):
            ddJ1dwdw += 4.0 * (e * ps[j] / W + ps[j] * s_pse) * proj[d, k, j, H_TRACE]
        ddJ1dwdw /= W

    n_el = n if diag_only else (n * (n + 1)) // 2
    max_m = 0.0
    for t in range(n_el):
        a = abs(metric[d, k, M_CHOL, t])
        if a > max_m:
            max_m = a
    for t in range(n_el):
        dJdM = wW * dJ2dM[t] + dwdM[t] * dJ1dw
        if meta:
            ddJdMdM = wW * ddJ2dMdM[t] + ddwdMdM[t] * dJ1dw + dwdM[t] * dwdM[t] * ddJ1dwdw
            _meta_step(metric, d, k, t, dJdM, ddJdMdM, meta_rate, trans)
        step = metric[d, k, ALPHA, t] * trans * dJdM
        if step > 0.1 * max_m:
            metric[d, k, ALPHA, t] *= 0.5
        else:
            metric[d, k, M_CHOL, t] -= step

    bound_metric(metric, d, k, min_d, diag_only, n)
    metric_from_cholesky(metric, d, k, diag_only, n)
    for i in range(n):
        kern[d, K_DDIAG, i, k] = metric[d, k, D_METRIC, i]

    for j in range(n_reg):
        if deriv_ok[j] != 0.0:
            sj = proj[d, k, j, S_PROJ]
            lam = proj[d, k, j, LAMBDA]
            proj[d, k, j, H_TRACE] = (lam * proj[d, k, j, H_TRACE]
                                      + (w / (1.0 - h)) * sj * e_cv * trans)
            proj[d, k, j, R_TRACE] = (lam * proj[d, k, j, R_TRACE]
                                      + (w * w * e_cv2 / (1.0 - h)) * sj * sj * trans)
    return trans
