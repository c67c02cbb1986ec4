"""Incremental sufficient statistics of a receptive field: weighted means and the PLS regression.

Every statistic is discounted by the RF's forgetting factor lambda (one per
projection), which is annealed from init_lambda towards final_lambda
(Vijayakumar et al. 2005, Table 2; LWPR library ``lwpr_aux_update_means`` and
``lwpr_aux_update_regression``).
"""

from __future__ import annotations

import math

import numpy as np

from kinlearn_lwpr.compiled import helper
from kinlearn_lwpr.layout import (
    BETA,
    BETA0,
    LAMBDA,
    MEAN_X,
    N_DATA,
    N_REG,
    P_BLK,
    S_PROJ,
    SLOPE_OK,
    SSP,
    SSS2,
    SSX_BLK,
    SSYRES,
    SUM_E2,
    SUM_E_CV2,
    SUM_W,
    SXY_BLK,
    TRUST,
    U0,
    U_BLK,
    VAR_X,
)
from kinlearn_lwpr.projection import project, project_residuals


@helper
def update_means(rfvec: np.ndarray, proj: np.ndarray, scal: np.ndarray, d: int, k: int,
                 x: np.ndarray, y: float, w: float, centered: bool, xmz: np.ndarray) -> float:
    """Update the weighted input mean/variance and the intercept; return the mean-zero output.

    Args:
        rfvec: per-input storage array.
        proj: projection storage array (SUM_W and LAMBDA of projection 0 weigh the past).
        scal: scalar storage array.
        d: output dimension of the RF.
        k: slot of the RF.
        x: regression input, (n,).
        y: output (one output dimension).
        w: activation of the RF.
        centered: False for local models without intercept (first-order mode):
            inputs and output are used as they are.
        xmz: output, x minus the updated mean.
    """
    n = x.shape[0]
    if not centered:
        for i in range(n):
            xmz[i] = x[i]
        return y
    swl = proj[d, k, 0, SUM_W] * proj[d, k, 0, LAMBDA]
    inv = 1.0 / (swl + w)
    for i in range(n):
        mx = (swl * rfvec[d, k, MEAN_X, i] + w * x[i]) * inv
        rfvec[d, k, MEAN_X, i] = mx
        dd = x[i] - mx
        xmz[i] = dd
        rfvec[d, k, VAR_X, i] = (swl * rfvec[d, k, VAR_X, i] + w * dd * dd) * inv
    b0 = (swl * scal[d, k, BETA0] + w * y) * inv
    scal[d, k, BETA0] = b0
    return y - b0


@helper
def update_regression(proj: np.ndarray, scal: np.ndarray, d: int, k: int, x: np.ndarray,
                      y: float, w: float, s: np.ndarray, xres: np.ndarray, e_cv: np.ndarray,
                      ytarget: np.ndarray, tmp: np.ndarray, n_c: int
                      ) -> tuple[float, float, float]:
    """One incremental PLS step on a mean-zero sample (x, y) with weight w.

    Updates the projection directions u_j (normalized sum of w ytarget_j xres_j,
    with the slower forgetting 0.9 + 0.1 lambda), the sufficient statistics
    SSs2, SSYres, SSXres, the regression coefficients beta_j = SSYres_j / SSs2_j,
    the reductions p_j = SSXres_j / SSs2_j, the confidence statistic SSp and the
    error sums. The last projection is left out of the prediction until it has
    seen more than 2 n samples.

    Args:
        proj: projection storage array.
        scal: scalar storage array.
        d: output dimension of the RF.
        k: slot of the RF.
        x: mean-zero regression input, (n,).
        y: mean-zero output.
        w: activation.
        s: output, the projections of x after the update, (n,) (also stored in S_PROJ).
        xres: scratch ((n, n), (n,), (n,), (n,)).
        e_cv: scratch ((n, n), (n,), (n,), (n,)).
        ytarget: scratch ((n, n), (n,), (n,), (n,)).
        tmp: scratch ((n, n), (n,), (n,), (n,)).
        n_c: n, passed on to the projections (a compile-time constant where
            :func:`kinlearn_lwpr.update.update_sample` specializes it; this function's own
            loops keep the run-time n: unrolling them would let the compiler fuse other
            multiply-adds, which changes the last bits).

    Returns:
        (yp, e_cv, e): prediction of the mean-zero output after the update,
        the leave-one-out (before update) residual of the projections in use,
        and the residual after the update.
    """
    n = x.shape[0]
    n_reg = int(scal[d, k, N_REG])
    u0 = U0 + U_BLK * n
    p0 = U0 + P_BLK * n
    sxy0 = U0 + SXY_BLK * n
    ssx0 = U0 + SSX_BLK * n
    project_residuals(proj, d, k, n_reg, x, s, xres, n_c)

    yres = 0.0
    for j in range(n_reg):
        yres += proj[d, k, j, BETA] * s[j]
        proj[d, k, j, SUM_W] = proj[d, k, j, SUM_W] * proj[d, k, j, LAMBDA] + w
        e_cv[j] = y - yres
    ytarget[0] = y
    for j in range(n_reg - 1):
        ytarget[j + 1] = e_cv[j]

    ws2_sss2 = 0.0
    for j in range(n_reg):
        lam = proj[d, k, j, LAMBDA]
        lam_slow = 0.9 + 0.1 * lam
        wyt = w * ytarget[j]
        unorm = 0.0
        for i in range(n):
            v = proj[d, k, j, sxy0 + i] * lam_slow + wyt * xres[j, i]
            proj[d, k, j, sxy0 + i] = v
            unorm += v * v
        if unorm > 1e-24:
            inv_norm = 1.0 / math.sqrt(unorm)
            for i in range(n):
                proj[d, k, j, u0 + i] = proj[d, k, j, sxy0 + i] * inv_norm
        wsj = w * s[j]
        sss2 = lam * proj[d, k, j, SSS2] + s[j] * wsj
        proj[d, k, j, SSS2] = sss2
        ssy = lam * proj[d, k, j, SSYRES] + ytarget[j] * wsj
        proj[d, k, j, SSYRES] = ssy
        inv_sss2 = 1.0 / sss2
        for i in range(n):
            v = lam * proj[d, k, j, ssx0 + i] + wsj * xres[j, i]
            proj[d, k, j, ssx0 + i] = v
            proj[d, k, j, p0 + i] = v * inv_sss2
        proj[d, k, j, BETA] = ssy * inv_sss2
        ws2_sss2 += wsj * wsj * inv_sss2
    scal[d, k, SSP] = proj[d, k, n_reg - 1, LAMBDA] * scal[d, k, SSP] + ws2_sss2

    project(proj, d, k, n_reg, x, s, tmp, n_c)
    n_use = n_reg
    if proj[d, k, n_reg - 1, N_DATA] <= 2.0 * n:
        n_use = n_reg - 1
    yp = 0.0
    for j in range(n_reg):
        proj[d, k, j, S_PROJ] = s[j]
        if j < n_use:
            yp += proj[d, k, j, BETA] * s[j]
    e_cv_use = e_cv[n_use - 1] if n_use > 0 else y
    e = y - yp

    if proj[d, k, 0, N_DATA] * (1.0 - proj[d, k, 0, LAMBDA]) > 0.1:
        scal[d, k, SUM_E2] = scal[d, k, SUM_E2] * proj[d, k, n_reg - 1, LAMBDA] + w * e * e
        for j in range(n_reg):
            proj[d, k, j, SUM_E_CV2] = (proj[d, k, j, SUM_E_CV2] * proj[d, k, j, LAMBDA]
                                        + w * e_cv[j] * e_cv[j])

    if proj[d, k, 0, N_DATA] > 2.0 * n:
        scal[d, k, TRUST] = 1.0
    scal[d, k, SLOPE_OK] = 0.0
    return yp, e_cv_use, e
