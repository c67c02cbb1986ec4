"""Partial least squares projections of a receptive field (Vijayakumar et al. 2005, Table 2).

Projection j maps the residual input xres_j to s_j = u_j . xres_j and deflates
it, xres_{j+1} = xres_j - p_j s_j. Row j of the RF's projection block holds u_j
at ``U0 + U_BLK n`` and p_j at ``U0 + P_BLK n``. Functions take the storage
array and the RF's indices (d, k) (no per-RF views: see :mod:`kinlearn_lwpr.kernel`).
"""

from __future__ import annotations

import numpy as np

from kinlearn_lwpr.compiled import helper
from kinlearn_lwpr.layout import BETA, N_DATA, N_REG, P_BLK, SLOPE, SLOPE_OK, U0, U_BLK


@helper
def project_residuals(proj: np.ndarray, d: int, k: int, n_reg: int, x: np.ndarray,
                      s: np.ndarray, xres: np.ndarray, n: int) -> None:
    """Projections s_j and the residual inputs xres_j of every stage j < n_reg.

    Args:
        proj: (n_out, cap, n, N_PSCAL + 4 n) projections.
        d: output dimension of the RF.
        k: slot of the RF.
        n_reg: projections in use.
        x: mean-zero input, (n,).
        s: output, projected inputs (>= n_reg,).
        xres: output, residual inputs (>= n_reg, n); row j is the input of stage j.
        n: the input dimension (a compile-time constant where the caller specializes it,
            see :func:`kinlearn_lwpr.update.update_sample`).
    """
    u0 = U0 + U_BLK * n
    p0 = U0 + P_BLK * n
    for i in range(n):
        xres[0, i] = x[i]
    for j in range(n_reg):
        sj = 0.0
        for i in range(n):
            sj += proj[d, k, j, u0 + i] * xres[j, i]
        s[j] = sj
        if j + 1 < n_reg:
            for i in range(n):
                xres[j + 1, i] = xres[j, i] - proj[d, k, j, p0 + i] * sj


@helper
def project(proj: np.ndarray, d: int, k: int, n_reg: int, x: np.ndarray, s: np.ndarray,
            tmp: np.ndarray, n: int) -> None:
    """Projections s_j, j < n_reg, of the mean-zero input x of size n (``tmp``: scratch)."""
    u0 = U0 + U_BLK * n
    p0 = U0 + P_BLK * n
    for i in range(n):
        tmp[i] = x[i]
    for j in range(n_reg):
        sj = 0.0
        for i in range(n):
            sj += proj[d, k, j, u0 + i] * tmp[i]
        s[j] = sj
        for i in range(n):
            tmp[i] -= proj[d, k, j, p0 + i] * sj


@helper
def slope(proj: np.ndarray, rfvec: np.ndarray, d: int, k: int, n_reg: int, n: int) -> None:
    """Gradient of the local model sum_j beta_j s_j(x) (n inputs) with respect to x, into SLOPE.

    Reverse accumulation through the deflation: g_{n_reg} = 0,
    g_j = g_{j+1} + (beta_j - p_j . g_{j+1}) u_j, and the slope is g_0.
    """
    u0 = U0 + U_BLK * n
    p0 = U0 + P_BLK * n
    for i in range(n):
        rfvec[d, k, SLOPE, i] = 0.0
    for j in range(n_reg - 1, -1, -1):
        pg = 0.0
        for i in range(n):
            pg += proj[d, k, j, p0 + i] * rfvec[d, k, SLOPE, i]
        coef = proj[d, k, j, BETA] - pg
        for i in range(n):
            rfvec[d, k, SLOPE, i] += coef * proj[d, k, j, u0 + i]


@helper
def projections_in_use(proj: np.ndarray, scal: np.ndarray, d: int, k: int, n: int) -> int:
    """The projections a prediction uses: the last one only once it has > 2 n samples."""
    n_reg = int(scal[d, k, N_REG])
    if proj[d, k, n_reg - 1, N_DATA] <= 2.0 * n:
        return n_reg - 1
    return n_reg


@helper
def ensure_slope(proj: np.ndarray, rfvec: np.ndarray, scal: np.ndarray, d: int, k: int,
                 n: int) -> None:
    """Compute the cached slope of RF (d, k) if an update invalidated it."""
    if scal[d, k, SLOPE_OK] == 0.0:
        slope(proj, rfvec, d, k, projections_in_use(proj, scal, d, k, n), n)
        scal[d, k, SLOPE_OK] = 1.0
