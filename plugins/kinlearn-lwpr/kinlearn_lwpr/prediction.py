"""Predictions, confidence bounds and Jacobians of an LWPR model (per output dimension).

Prediction: yhat = sum_k w_k yhat_k / sum_k w_k over the trustworthy RFs with
w_k > cutoff, yhat_k = beta0_k + sum_j beta_kj s_kj(x - mean_k). An output without
such an RF (a query off the trained region) predicts 0, as the library does; with
``cutoff_mode: relative`` the threshold is cutoff * w_t instead, w_t the query's largest
activation of a trustworthy RF (:func:`kinlearn_lwpr.kernel.relative_set`).

Confidence bound (Vijayakumar et al. 2005, eq. 12; LWPR library): with
sigma_k^2 = sum_e_cv2_k / (sum_w_k - SSp_k) * (1 + w_k sum_j s_kj^2 / SSs2_kj),
conf = sqrt(|sum_k w_k sigma_k^2 + sum_k w_k yhat_k^2 - sum_k w_k yhat^2|) / sum_k w_k.

Jacobian of the prediction with respect to the kernel input, the weights'
derivative included: dyhat/dx = (sum_k w_k b_k + sum_k yhat_k dw_k/dx - yhat sum_k dw_k/dx)
/ sum_k w_k, with b_k the slope of the local model and dw_k/dx = 2 w'(q) D_k (x - c_k).

An output that is an angle (a period in ``cfg``) blends the RFs' yhat_k on the branch of the
first trustworthy RF and reports the prediction in [-period / 2, period / 2)
(:mod:`kinlearn_lwpr.periodic`).
"""

from __future__ import annotations

import numpy as np

from kinlearn_lwpr.compiled import entry, helper
from kinlearn_lwpr.kernel import activation, distance_limit, offset, query_set, relative_set, sym
from kinlearn_lwpr.layout import (
    BETA,
    BETA0,
    C_CENTERED,
    C_CUTOFF,
    C_DIAG_ONLY,
    C_KERNEL,
    C_PERIOD,
    C_RELATIVE,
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
from kinlearn_lwpr.periodic import canonical, on_branch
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
def _support(kern: np.ndarray, metric: np.ndarray, scal: np.ndarray, count: np.ndarray,
             kind: int, diag_only: bool, d: int, z: np.ndarray, limit: float, cut: float,
             relative: bool, idx: np.ndarray, dist: np.ndarray, cand: np.ndarray,
             n_cand: np.ndarray, cand_z: np.ndarray) -> tuple[int, float]:
    """The query's RFs of output d and the activation they must exceed.

    ``relative``: :func:`kinlearn_lwpr.kernel.relative_set`; else the RFs within ``limit``
    (:func:`kinlearn_lwpr.kernel.query_set`) and the threshold ``cut`` itself.
    """
    if relative:
        return relative_set(kern, metric, scal, d, count[d], diag_only, kind, z, cut, idx, dist)
    n_act = query_set(kern, metric, d, count[d], diag_only, z, limit, cand, n_cand, cand_z,
                      idx, dist)
    return n_act, cut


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
    relative = cfg[C_RELATIVE] != 0.0
    cut = cfg[C_CUTOFF]
    limit = cutoff_limit(cfg)
    xmz = wv[WV_XMZ]
    s = wv[WV_S]
    tmp = wv[WV_TMP]
    for d in range(out.shape[0]):
        period = cfg[C_PERIOD + d] if centered else 0.0
        ref = np.nan
        sum_w = 0.0
        sum_wy = 0.0
        sum_wyy = 0.0
        sum_conf = 0.0
        w_max = 0.0
        n_act, w_floor = _support(kern, metric, scal, count, kind, diag_only, d, z, limit, cut,
                                  relative, idx, dist, cand, n_cand, cand_z)
        for a in range(n_act):
            k = idx[a]
            w = activation(kind, dist[a])[0]
            if w > w_max:
                w_max = w
            if w <= w_floor or scal[d, k, TRUST] == 0.0:
                continue
            for i in range(n):
                xmz[i] = u[i] - rfvec[d, k, MEAN_X, i] if centered else u[i]
            yk = scal[d, k, BETA0]
            if with_conf:
                n_use = projections_in_use(proj, scal, d, k, n)
                project(proj, d, k, n_use, xmz, s, tmp, n)
                ss = 0.0
                for j in range(n_use):
                    yk += proj[d, k, j, BETA] * s[j]
                    ss += s[j] * s[j] / proj[d, k, j, SSS2]
                jl = max(n_use - 1, 0)
                sigma2 = (proj[d, k, jl, SUM_E_CV2] / (proj[d, k, jl, SUM_W] - scal[d, k, SSP])
                          * (1.0 + w * ss))
                sum_conf += w * sigma2
                if period == 0.0:
                    sum_wyy += w * yk * yk
            else:
                ensure_slope(proj, rfvec, scal, d, k, n)
                for i in range(n):
                    yk += rfvec[d, k, SLOPE, i] * xmz[i]
            if period > 0.0:
                if sum_w == 0.0:
                    ref = yk
                yk = on_branch(yk, ref, period)
                if with_conf:
                    sum_wyy += w * yk * yk
            sum_wy += w * yk
            sum_w += w
        if sum_w > 0.0:
            yp = sum_wy / sum_w
            out[d, 0] = canonical(yp, period)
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
             cand_z: np.ndarray) -> None:
    """Zeroth order: prediction y(z) and its full derivative dy/dz, weights included.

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
    """
    n = z.shape[0]
    kind = int(cfg[C_KERNEL])
    diag_only = cfg[C_DIAG_ONLY] != 0.0
    relative = cfg[C_RELATIVE] != 0.0
    cut = cfg[C_CUTOFF]
    limit = cutoff_limit(cfg)
    dx = wv[WV_DX]
    ddx = wv[WV_DDX]
    sum_dw = wv[WV_SUM_DW]
    acc = wv[WV_ACC]
    centered = cfg[C_CENTERED] != 0.0
    for d in range(y_out.shape[0]):
        period = cfg[C_PERIOD + d] if centered else 0.0
        ref = np.nan
        sum_w = 0.0
        sum_wy = 0.0
        for i in range(n):
            sum_dw[i] = 0.0
            acc[i] = 0.0
        n_act, w_floor = _support(kern, metric, scal, count, kind, diag_only, d, z, limit, cut,
                                  relative, idx, dist, cand, n_cand, cand_z)
        for c in range(n_act):
            prefetch_query(rfvec, scal, d, idx[c])
        for c in range(n_act):
            k = idx[c]
            w, dwdq, _ = activation(kind, dist[c])
            if w <= w_floor or scal[d, k, TRUST] == 0.0:
                continue
            offset(kern, d, k, z, dx)
            ensure_slope(proj, rfvec, scal, d, k, n)
            yk = scal[d, k, BETA0]
            for i in range(n):
                yk += rfvec[d, k, SLOPE, i] * (z[i] - rfvec[d, k, MEAN_X, i])
            if period > 0.0:
                if sum_w == 0.0:
                    ref = yk
                yk = on_branch(yk, ref, period)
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
            sum_wy += w * yk
            sum_w += w
        if sum_w > 0.0:
            yp = sum_wy / sum_w
            y_out[d] = canonical(yp, period)
            for i in range(n):
                J_out[d, i] = (acc[i] - yp * sum_dw[i]) / sum_w
        else:
            y_out[d] = 0.0
            for i in range(n):
                J_out[d, i] = 0.0


@entry
def local_slopes(kern: np.ndarray, metric: np.ndarray, proj: np.ndarray, rfvec: np.ndarray,
                 scal: np.ndarray, count: np.ndarray, cfg: np.ndarray, z: np.ndarray,
                 J_out: np.ndarray, wv: np.ndarray, idx: np.ndarray, dist: np.ndarray,
                 cand: np.ndarray, n_cand: np.ndarray, cand_z: np.ndarray,
                 dscale: float) -> None:
    """The activation-weighted mean of the local slopes at the (context) input z.

    First order: the local models map the regression input u (joint velocity) to the
    output linearly and without intercept, so at a fixed context their slope is the
    Jacobian; the weights depend on z only, not on u. Zeroth order
    (``zeroth_jacobian: slopes``): the slopes of the local models of x(z).

    ``dscale`` multiplies every RF's D in the weights (``slopes_D_scale``): the weights are
    w(dscale * d_k) and the cutoff applies to them, for the relative rule against
    w(dscale * d_t) of the query's nearest trustworthy RF. With the Gaussian kernel
    (required unless dscale is 1) w(a d) = w(d)^a, so w(a d) > c w(a d_t) and w(a d) > c are
    the unscaled rules with the cutoff c^(1/a): the set is found and filtered on the RFs' own
    weights, and only the weights of the mean are scaled.
    """
    n = z.shape[0]
    kind = int(cfg[C_KERNEL])
    diag_only = cfg[C_DIAG_ONLY] != 0.0
    relative = cfg[C_RELATIVE] != 0.0
    cut = cfg[C_CUTOFF]
    limit = cutoff_limit(cfg)
    scaled = dscale != 1.0
    if scaled and cut > 0.0:
        cut = cut ** (1.0 / dscale)
        limit = distance_limit(kind, cut)
    for d in range(J_out.shape[0]):
        sum_w = 0.0
        for i in range(n):
            J_out[d, i] = 0.0
        n_act, w_floor = _support(kern, metric, scal, count, kind, diag_only, d, z, limit, cut,
                                  relative, idx, dist, cand, n_cand, cand_z)
        for a in range(n_act):
            k = idx[a]
            w = activation(kind, dist[a])[0]
            if w <= w_floor or scal[d, k, TRUST] == 0.0:
                continue
            if scaled:
                w = activation(kind, dscale * dist[a])[0]
            ensure_slope(proj, rfvec, scal, d, k, n)
            for i in range(n):
                J_out[d, i] += w * rfvec[d, k, SLOPE, i]
            sum_w += w
        if sum_w > 0.0:
            for i in range(n):
                J_out[d, i] /= sum_w
