"""Predictions, confidence bounds and Jacobians of an LWPR model (per output dimension).

Prediction: yhat = sum_k w_k yhat_k / sum_k w_k over the trustworthy RFs with
w_k > cutoff, yhat_k = beta0_k + sum_j beta_kj s_kj(x - mean_k).

Confidence bound (Vijayakumar et al. 2005, eq. 12; LWPR library): with
sigma_k^2 = sum_e_cv2_k / (sum_w_k - SSp_k) * (1 + w_k sum_j s_kj^2 / SSs2_kj),
conf = sqrt(|sum_k w_k sigma_k^2 + sum_k w_k yhat_k^2 - sum_k w_k yhat^2|) / sum_k w_k.

Jacobian of the prediction with respect to the kernel input, the weights'
derivative included: dyhat/dx = (sum_k w_k b_k + sum_k yhat_k dw_k/dx - yhat sum_k dw_k/dx)
/ sum_k w_k, with b_k the slope of the local model and dw_k/dx = 2 w'(q) D_k (x - c_k).
"""

from __future__ import annotations

import numpy as np

from kinlearn_lwpr.compiled import entry, helper
from kinlearn_lwpr.kernel import activation, distance_limit, offset, query_set, sym
from kinlearn_lwpr.layout import (
    BETA,
    BETA0,
    C_CENTERED,
    C_CUTOFF,
    C_DIAG_ONLY,
    C_KERNEL,
    D_METRIC,
    K_DDIAG,
    MEAN_X,
    SLOPE,
    SSP,
    SSS2,
    SUM_E_CV2,
    SUM_W,
    TRUST,
    WV_ACC,
    WV_DDX,
    WV_DX,
    WV_S,
    WV_SUM_DW,
    WV_TMP,
    WV_XMZ,
)
from kinlearn_lwpr.prefetch import prefetch_query
from kinlearn_lwpr.projection import ensure_slope, project, projections_in_use


@helper
def cutoff_limit(cfg: np.ndarray) -> float:
    """Squared distance beyond which an RF is below the prediction cutoff."""
    cut = cfg[C_CUTOFF]
    if cut <= 0.0:
        return np.inf
    return distance_limit(int(cfg[C_KERNEL]), cut)


@helper
def jacobian_term(kern: np.ndarray, metric: np.ndarray, proj: np.ndarray, rfvec: np.ndarray,
                  scal: np.ndarray, d: int, k: int, z: np.ndarray, dist: float, kind: int,
                  cut: float, diag_only: bool, dx: np.ndarray, ddx: np.ndarray,
                  sum_dw: np.ndarray, acc: np.ndarray) -> tuple[float, float]:
    """Add RF (d, k)'s terms of the Jacobian at z to sum_dw and acc.

    Args:
        kern: the storage.
        metric: the storage.
        proj: the storage.
        rfvec: the storage.
        scal: the storage.
        d: the RF.
        k: the RF.
        z: the query input, (n,).
        dist: its squared distance to the RF.
        kind: kernel (``C_KERNEL``).
        cut: prediction cutoff (``C_CUTOFF``).
        diag_only: D is diagonal.
        dx: scratch (n,).
        ddx: scratch (n,).
        sum_dw: accumulated sum of dw/dz, (n,).
        acc: accumulated sum of yhat_k dw/dz + w b_k, (n,).

    Returns:
        (w, yhat_k), or (0, 0) if the RF does not take part (below the cutoff or not trustworthy).
    """
    n = z.shape[0]
    w, dwdq, _ = activation(kind, dist)
    if w <= cut or scal[d, k, TRUST] == 0.0:
        return 0.0, 0.0
    offset(kern, d, k, z, dx)
    ensure_slope(proj, rfvec, scal, d, k, n)
    yk = scal[d, k, BETA0]
    for i in range(n):
        yk += rfvec[d, k, SLOPE, i] * (z[i] - rfvec[d, k, MEAN_X, i])
    if diag_only:
        for i in range(n):
            ddx[i] = kern[d, K_DDIAG, i, k] * dx[i]
    else:
        for i in range(n):
            a = 0.0
            for j in range(n):
                a += metric[d, k, D_METRIC, sym(n, i, j)] * dx[j]
            ddx[i] = a
    g = 2.0 * dwdq
    for i in range(n):
        dw = g * ddx[i]
        sum_dw[i] += dw
        acc[i] += yk * dw + w * rfvec[d, k, SLOPE, i]
    return w, yk


@helper
def jacobian_finish(d: int, sum_w: float, sum_wy: float, sum_dw: np.ndarray, acc: np.ndarray,
                    y_out: np.ndarray, J_out: np.ndarray) -> None:
    """Output d's prediction and Jacobian from the sums of :func:`jacobian_term`."""
    n = acc.shape[0]
    if sum_w > 0.0:
        yp = sum_wy / sum_w
        y_out[d] = yp
        for i in range(n):
            J_out[d, i] = (acc[i] - yp * sum_dw[i]) / sum_w
    else:
        y_out[d] = 0.0
        for i in range(n):
            J_out[d, i] = 0.0


@helper
def at_update_input(z: np.ndarray, limit: float, cand_z: np.ndarray) -> bool:
    """Whether z is the last update's input and that update scanned at least to ``limit``."""
    n = z.shape[0]
    if limit > cand_z[n]:
        return False
    for i in range(n):
        if z[i] != cand_z[i]:
            return False
    return True


@helper
def stored_jacobian(z: np.ndarray, limit: float, d: int, n_cand: np.ndarray,
                    cand_z: np.ndarray, jac_y: np.ndarray, jac_J: np.ndarray,
                    jac_ok: np.ndarray, y_out: np.ndarray, J_out: np.ndarray) -> bool:
    """Copy output d's Jacobian stored by the last update if z is that update's input.

    The update computes it with :func:`jacobian_term` for each RF right after the
    RF's update, over the same RFs in the same order as the query would (the
    update's scanned set, see :func:`kinlearn_lwpr.kernel.query_set`), so the copy
    is bit for bit the query's result. Returns False (nothing copied) otherwise.
    """
    n = z.shape[0]
    if jac_ok[d] == 0 or n_cand[d] < 0 or not at_update_input(z, limit, cand_z):
        return False
    y_out[d] = jac_y[d]
    for i in range(n):
        J_out[d, i] = jac_J[d, i]
    return True


@entry
def predict(kern: np.ndarray, metric: np.ndarray, proj: np.ndarray, rfvec: np.ndarray,
            scal: np.ndarray, count: np.ndarray, cfg: np.ndarray, z: np.ndarray,
            u: np.ndarray, with_conf: bool, out: np.ndarray, wv: np.ndarray,
            idx: np.ndarray, dist: np.ndarray, cand: np.ndarray, n_cand: np.ndarray,
            cand_z: np.ndarray) -> None:
    """Prediction (and confidence bound) of every output at a normalized input.

    Args:
        kern: the storage.
        metric: the storage.
        proj: the storage.
        rfvec: the storage.
        scal: the storage.
        count: the storage.
        cfg: configuration vector.
        z: kernel input, (n,).
        u: regression input, (n,).
        with_conf: also compute the confidence bounds.
        out: (n_out, 3) receives prediction, confidence bound (NaN unless with_conf,
            inf without support) and maximum activation.
        wv: workspace arrays (see :func:`kinlearn_lwpr.kernel.query_set`).
        idx: workspace arrays (see :func:`kinlearn_lwpr.kernel.query_set`).
        dist: workspace arrays (see :func:`kinlearn_lwpr.kernel.query_set`).
        cand: workspace arrays (see :func:`kinlearn_lwpr.kernel.query_set`).
        n_cand: workspace arrays (see :func:`kinlearn_lwpr.kernel.query_set`).
        cand_z: workspace arrays (see :func:`kinlearn_lwpr.kernel.query_set`).
    """
    n = z.shape[0]
    kind = int(cfg[C_KERNEL])
    diag_only = cfg[C_DIAG_ONLY] != 0.0
    centered = cfg[C_CENTERED] != 0.0
    cut = cfg[C_CUTOFF]
    limit = cutoff_limit(cfg)
    xmz = wv[WV_XMZ]
    s = wv[WV_S]
    tmp = wv[WV_TMP]
    for d in range(out.shape[0]):
        sum_w = 0.0
        sum_wy = 0.0
        sum_wyy = 0.0
        sum_conf = 0.0
        w_max = 0.0
        n_act = query_set(kern, metric, d, count[d], diag_only, z, limit, cand, n_cand, cand_z,
                          idx, dist)
        for a in range(n_act):
            k = idx[a]
            w = activation(kind, dist[a])[0]
            if w > w_max:
                w_max = w
            if w <= cut or scal[d, k, TRUST] == 0.0:
                continue
            for i in range(n):
                xmz[i] = u[i] - rfvec[d, k, MEAN_X, i] if centered else u[i]
            yk = scal[d, k, BETA0]
            if with_conf:
                n_use = projections_in_use(proj, scal, d, k, n)
                project(proj, d, k, n_use, xmz, s, tmp)
                ss = 0.0
                for j in range(n_use):
                    yk += proj[d, k, j, BETA] * s[j]
                    ss += s[j] * s[j] / proj[d, k, j, SSS2]
                jl = max(n_use - 1, 0)
                sigma2 = (proj[d, k, jl, SUM_E_CV2] / (proj[d, k, jl, SUM_W] - scal[d, k, SSP])
                          * (1.0 + w * ss))
                sum_conf += w * sigma2
                sum_wyy += w * yk * yk
            else:
                ensure_slope(proj, rfvec, scal, d, k, n)
                for i in range(n):
                    yk += rfvec[d, k, SLOPE, i] * xmz[i]
            sum_wy += w * yk
            sum_w += w
        if sum_w > 0.0:
            yp = sum_wy / sum_w
            out[d, 0] = yp
            if with_conf:
                out[d, 1] = np.sqrt(abs(sum_conf + sum_wyy - sum_wy * yp)) / sum_w
            else:
                out[d, 1] = np.nan
        else:
            out[d, 0] = 0.0
            out[d, 1] = np.inf
        out[d, 2] = w_max


@entry
def jacobian(kern: np.ndarray, metric: np.ndarray, proj: np.ndarray, rfvec: np.ndarray,
             scal: np.ndarray, count: np.ndarray, cfg: np.ndarray, z: np.ndarray,
             y_out: np.ndarray, J_out: np.ndarray, wv: np.ndarray, idx: np.ndarray,
             dist: np.ndarray, cand: np.ndarray, n_cand: np.ndarray,
             cand_z: np.ndarray, jac_y: np.ndarray, jac_J: np.ndarray,
             jac_ok: np.ndarray) -> None:
    """Zeroth order: prediction y(z) and its full derivative dy/dz, weights included.

    At the input of the last update the result that update stored (computed
    with the same arithmetic, RF by RF, right after each RF's update) is
    copied instead (see :func:`stored_jacobian`).

    Args:
        kern: the storage.
        metric: the storage.
        proj: the storage.
        rfvec: the storage.
        scal: the storage.
        count: the storage.
        cfg: configuration vector.
        z: normalized input, (n,).
        y_out: (n_out,) receives the prediction.
        J_out: (n_out, n) receives dy/dz (zero without support).
        wv: workspace arrays (see :func:`kinlearn_lwpr.kernel.query_set`).
        idx: workspace arrays (see :func:`kinlearn_lwpr.kernel.query_set`).
        dist: workspace arrays (see :func:`kinlearn_lwpr.kernel.query_set`).
        cand: workspace arrays (see :func:`kinlearn_lwpr.kernel.query_set`).
        n_cand: workspace arrays (see :func:`kinlearn_lwpr.kernel.query_set`).
        cand_z: workspace arrays (see :func:`kinlearn_lwpr.kernel.query_set`).
        jac_y: the last update's stored result (see :func:`stored_jacobian`).
        jac_J: the last update's stored result (see :func:`stored_jacobian`).
        jac_ok: the last update's stored result (see :func:`stored_jacobian`); entry n_out
            is set to whether z is the last update's input (:func:`at_update_input`).
    """
    n = z.shape[0]
    kind = int(cfg[C_KERNEL])
    diag_only = cfg[C_DIAG_ONLY] != 0.0
    cut = cfg[C_CUTOFF]
    limit = cutoff_limit(cfg)
    dx = wv[WV_DX]
    ddx = wv[WV_DDX]
    sum_dw = wv[WV_SUM_DW]
    acc = wv[WV_ACC]
    n_out = y_out.shape[0]
    jac_ok[n_out] = 1 if at_update_input(z, limit, cand_z) else 0
    for d in range(n_out):
        if stored_jacobian(z, limit, d, n_cand, cand_z, jac_y, jac_J, jac_ok, y_out, J_out):
            continue
        sum_w = 0.0
        sum_wy = 0.0
        for i in range(n):
            sum_dw[i] = 0.0
            acc[i] = 0.0
        n_act = query_set(kern, metric, d, count[d], diag_only, z, limit, cand, n_cand, cand_z,
                          idx, dist)
        for c in range(n_act):
            prefetch_query(rfvec, scal, d, idx[c])
        for c in range(n_act):
            k = idx[c]
            w, yk = jacobian_term(kern, metric, proj, rfvec, scal, d, k, z, dist[c], kind, cut,
                                  diag_only, dx, ddx, sum_dw, acc)
            if w > 0.0:
                sum_wy += w * yk
                sum_w += w
        jacobian_finish(d, sum_w, sum_wy, sum_dw, acc, y_out, J_out)


@entry
def local_slopes(kern: np.ndarray, metric: np.ndarray, proj: np.ndarray, rfvec: np.ndarray,
                 scal: np.ndarray, count: np.ndarray, cfg: np.ndarray, z: np.ndarray,
                 J_out: np.ndarray, wv: np.ndarray, idx: np.ndarray, dist: np.ndarray,
                 cand: np.ndarray, n_cand: np.ndarray, cand_z: np.ndarray) -> None:
    """First order: the activation-weighted mean of the local slopes at the context z.

    The local models map the regression input u (joint velocity) to the output
    linearly and without intercept, so at a fixed context their slope is the
    Jacobian; the weights depend on z only, not on u.
    """
    n = z.shape[0]
    kind = int(cfg[C_KERNEL])
    diag_only = cfg[C_DIAG_ONLY] != 0.0
    cut = cfg[C_CUTOFF]
    limit = cutoff_limit(cfg)
    for d in range(J_out.shape[0]):
        sum_w = 0.0
        for i in range(n):
            J_out[d, i] = 0.0
        n_act = query_set(kern, metric, d, count[d], diag_only, z, limit, cand, n_cand, cand_z,
                          idx, dist)
        for a in range(n_act):
            k = idx[a]
            w = activation(kind, dist[a])[0]
            if w <= cut or scal[d, k, TRUST] == 0.0:
                continue
            ensure_slope(proj, rfvec, scal, d, k, n)
            for i in range(n):
                J_out[d, i] += w * rfvec[d, k, SLOPE, i]
            sum_w += w
        if sum_w > 0.0:
            for i in range(n):
                J_out[d, i] /= sum_w
