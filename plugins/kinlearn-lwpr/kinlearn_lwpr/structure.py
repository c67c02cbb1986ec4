"""Growing and shrinking: RF creation and pruning, and adding PLS projections.

* A new RF is created at the input when no RF is activated above w_gen; it
  copies the distance metric (and the projection count) of the most active RF
  when that one is trustworthy and activated above w_gen / 10, and starts from
  init_D otherwise (LWPR library ``lwpr_aux_update_one_add_prune``). A copied
  metric below the ``min_D`` bound (a model trained without it, or restored) is
  clamped to it first, so a collapsed metric does not spread.
* When two RFs are both activated above w_prune, one of them is pruned. The C
  library removes the one with the smaller trace of D (the wider one; its
  source marks this choice as reversed from the original MATLAB code, which
  removes the narrower one); we follow the C library, whose figures we compare to.
* A projection is added when the leave-one-out error of the last projection is
  below add_threshold times that of the one before, and both have seen enough
  data (``lwpr_aux_check_add_projection``).
"""

from __future__ import annotations

import math

import numpy as np

from kinlearn_lwpr.compiled import entry, helper
from kinlearn_lwpr.distance_metric import bound_metric, metric_from_cholesky
from kinlearn_lwpr.layout import (
    ALPHA,
    B_LOG,
    BETA0,
    C_ADD_THRESHOLD,
    C_CENTERED,
    C_DIAG_ONLY,
    C_INIT_LAMBDA,
    C_INIT_NREG,
    C_INIT_S2,
    D_METRIC,
    INIT_ALPHA,
    INIT_D,
    INIT_M,
    INIT_MIN_D,
    K_CENTER,
    K_DDIAG,
    LAMBDA,
    M_CHOL,
    N_DATA,
    N_REG,
    P_BLK,
    SSP,
    SSS2,
    SUM_E_CV2,
    SUM_W,
    U0,
    U_BLK,
)


@helper
def _start_projection(proj: np.ndarray, d: int, k: int, j: int, n: int, cfg: np.ndarray) -> None:
    """Reset projection j of RF (d, k): u_j = p_j = e_j, SSs2 = init_S2, no data yet."""
    for c in range(proj.shape[3]):
        proj[d, k, j, c] = 0.0
    proj[d, k, j, SSS2] = cfg[C_INIT_S2]
    proj[d, k, j, U0 + U_BLK * n + j] = 1.0
    proj[d, k, j, U0 + P_BLK * n + j] = 1.0
    proj[d, k, j, SUM_W] = 1e-10
    proj[d, k, j, LAMBDA] = cfg[C_INIT_LAMBDA]


@entry
def init_rf(kern: np.ndarray, metric: np.ndarray, proj: np.ndarray, rfvec: np.ndarray,
            scal: np.ndarray, d: int, k: int, template: int, z: np.ndarray, y: float,
            init: np.ndarray, cfg: np.ndarray) -> None:
    """Initialize slot k of output d as a new RF centered at z.

    Args:
        kern: the storage arrays.
        metric: the storage arrays.
        proj: the storage arrays.
        rfvec: the storage arrays.
        scal: the storage arrays.
        d: output dimension.
        k: slot of the new RF.
        template: slot of the RF whose metric is copied, or -1 for init_D.
        z: center (kernel input), (n,).
        y: output at z (the initial intercept of a centered model).
        init: (N_INIT, T) packed initial D, M and alpha, and the bounds of D_ii.
        cfg: configuration vector.
    """
    n = z.shape[0]
    n_tri = metric.shape[3]
    for f in range(metric.shape[2]):
        for t in range(n_tri):
            metric[d, k, f, t] = 0.0
    for f in range(rfvec.shape[2]):
        for i in range(n):
            rfvec[d, k, f, i] = 0.0
    for c in range(scal.shape[2]):
        scal[d, k, c] = 0.0
    if template >= 0:
        for t in range(n_tri):
            metric[d, k, M_CHOL, t] = metric[d, template, M_CHOL, t]
            metric[d, k, D_METRIC, t] = metric[d, template, D_METRIC, t]
            metric[d, k, ALPHA, t] = metric[d, template, ALPHA, t]
        diag_only = cfg[C_DIAG_ONLY] != 0.0
        if bound_metric(metric, d, k, init[INIT_MIN_D], diag_only, n):
            metric_from_cholesky(metric, d, k, diag_only, n)
        scal[d, k, BETA0] = scal[d, template, BETA0]
        n_reg = int(scal[d, template, N_REG])
    else:
        for t in range(n_tri):
            metric[d, k, M_CHOL, t] = init[INIT_M, t]
            metric[d, k, D_METRIC, t] = init[INIT_D, t]
            metric[d, k, ALPHA, t] = init[INIT_ALPHA, t]
        scal[d, k, BETA0] = y if cfg[C_CENTERED] != 0.0 else 0.0
        n_reg = int(cfg[C_INIT_NREG])
    scal[d, k, N_REG] = n_reg
    for t in range(n_tri):
        metric[d, k, B_LOG, t] = math.log(metric[d, k, ALPHA, t] + 1e-10)
    for i in range(n):
        kern[d, K_CENTER, i, k] = z[i]
        kern[d, K_DDIAG, i, k] = metric[d, k, D_METRIC, i]
    for j in range(n):
        if j < n_reg:
            _start_projection(proj, d, k, j, n, cfg)
            proj[d, k, j, N_DATA] = 1e-10
        else:
            for c in range(proj.shape[3]):
                proj[d, k, j, c] = 0.0


@helper
def check_add_projection(proj: np.ndarray, scal: np.ndarray, d: int, k: int, n: int,
                         cfg: np.ndarray) -> bool:
    """Add a PLS projection to RF (d, k) if the add_threshold rule says so; True if added."""
    n_reg = int(scal[d, k, N_REG])
    if n_reg >= n:
        return False
    last = n_reg - 1
    mse_last = proj[d, k, last, SUM_E_CV2] / proj[d, k, last, SUM_W] + 1e-10
    mse_prev = proj[d, k, last - 1, SUM_E_CV2] / proj[d, k, last - 1, SUM_W] + 1e-10
    if (mse_last < cfg[C_ADD_THRESHOLD] * mse_prev
            and proj[d, k, last, N_DATA] > 0.99 * proj[d, k, 0, N_DATA]
            and proj[d, k, last, N_DATA] * (1.0 - proj[d, k, last, LAMBDA]) > 0.5):
        _start_projection(proj, d, k, n_reg, n, cfg)
        scal[d, k, N_REG] = n_reg + 1
        scal[d, k, SSP] = 0.0
        return True
    return False


@entry
def remove_rf(kern: np.ndarray, metric: np.ndarray, proj: np.ndarray, rfvec: np.ndarray,
              scal: np.ndarray, count: np.ndarray, d: int, k: int) -> None:
    """Remove RF k of output d; the last RF moves into its slot."""
    last = count[d] - 1
    if k < last:
        for i in range(kern.shape[2]):
            for f in range(kern.shape[1]):
                kern[d, f, i, k] = kern[d, f, i, last]
        for f in range(metric.shape[2]):
            for t in range(metric.shape[3]):
                metric[d, k, f, t] = metric[d, last, f, t]
        for j in range(proj.shape[2]):
            for c in range(proj.shape[3]):
                proj[d, k, j, c] = proj[d, last, j, c]
        for f in range(rfvec.shape[2]):
            for i in range(rfvec.shape[3]):
                rfvec[d, k, f, i] = rfvec[d, last, f, i]
        for c in range(scal.shape[2]):
            scal[d, k, c] = scal[d, last, c]
    count[d] = last
