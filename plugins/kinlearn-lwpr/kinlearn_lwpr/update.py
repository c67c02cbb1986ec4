"""One learning step of LWPR for every output dimension (LWPR library ``lwpr_update``).

For each output d independently: every RF activated above 0.001 updates its
means, its PLS regression, its distance metric (``update_D``) and possibly its
number of projections, then its data count and forgetting factor; afterwards
one RF is created (max activation <= w_gen) or pruned (two activations >
w_prune). An output that is an angle (a period in ``cfg``) is learned by each RF on its own
branch (:mod:`kinlearn_lwpr.periodic`).
"""

from __future__ import annotations

import numpy as np

from kinlearn_lwpr.compiled import entry, helper
from kinlearn_lwpr.distance_metric import update_distance_metric
from kinlearn_lwpr.kernel import activation, active_set, distance_limit, offset
from kinlearn_lwpr.layout import (
    BETA0,
    C_CENTERED,
    C_DIAG_ONLY,
    C_FINAL_LAMBDA,
    C_KERNEL,
    C_META,
    C_META_RATE,
    C_PENALTY,
    C_PERIOD,
    C_TAU_LAMBDA,
    C_UPDATE_D,
    C_W_GEN,
    C_W_PRUNE,
    INIT_MIN_D,
    K_DDIAG,
    LAMBDA,
    N_DATA,
    N_REG,
    TRUST,
    W_LAST,
    W_UPDATE,
    WT_DDJ2DMDM,
    WT_DDWDMDM,
    WT_DJ2DM,
    WT_DWDM,
    WV_DERIV_OK,
    WV_DX,
    WV_E_CV,
    WV_PS,
    WV_S,
    WV_TMP,
    WV_XMZ,
    WV_YTARGET,
)
from kinlearn_lwpr.periodic import canonical, on_branch
from kinlearn_lwpr.prefetch import prefetch_rf
from kinlearn_lwpr.projection import ensure_slope
from kinlearn_lwpr.statistics import update_means, update_regression
from kinlearn_lwpr.structure import check_add_projection, init_rf, remove_rf

#: input dimensions for which :func:`update_sample` compiles a specialized copy (arm7).
SPECIALIZED_N = 7


@entry
def update_sample(kern: np.ndarray, metric: np.ndarray, proj: np.ndarray, rfvec: np.ndarray,
                  scal: np.ndarray, count: np.ndarray, n_pruned: np.ndarray,
                  stats: np.ndarray, init: np.ndarray, cfg: np.ndarray,
                  z: np.ndarray, u: np.ndarray, y: np.ndarray, out: np.ndarray,
                  wv: np.ndarray, wm: np.ndarray, wt: np.ndarray, idx: np.ndarray,
                  dist: np.ndarray, cand: np.ndarray, n_cand: np.ndarray,
                  cand_z: np.ndarray) -> int:
    """Learn one normalized sample (see :func:`learn_sample`).

    For n = ``SPECIALIZED_N`` the projections are compiled with n a constant (their
    loops unrolled); the arithmetic, and so every result bit, is the same.
    """
    if z.shape[0] == SPECIALIZED_N:
        return learn_sample(kern, metric, proj, rfvec, scal, count, n_pruned, stats, init, cfg,
                            z, u, y, out, wv, wm, wt, idx, dist, cand, n_cand, cand_z,
                            SPECIALIZED_N)
    return learn_sample(kern, metric, proj, rfvec, scal, count, n_pruned, stats, init, cfg,
                        z, u, y, out, wv, wm, wt, idx, dist, cand, n_cand, cand_z,
                        z.shape[0])


@helper
def learn_sample(kern: np.ndarray, metric: np.ndarray, proj: np.ndarray, rfvec: np.ndarray,
                 scal: np.ndarray, count: np.ndarray, n_pruned: np.ndarray,
                 stats: np.ndarray, init: np.ndarray, cfg: np.ndarray,
                 z: np.ndarray, u: np.ndarray, y: np.ndarray, out: np.ndarray,
                 wv: np.ndarray, wm: np.ndarray, wt: np.ndarray, idx: np.ndarray,
                 dist: np.ndarray, cand: np.ndarray, n_cand: np.ndarray,
                 cand_z: np.ndarray, n_c: int) -> int:
    """Learn one normalized sample.

    Args:
        kern: the storage (capacity for one more RF per output must be available).
        metric: the storage (capacity for one more RF per output must be available).
        proj: the storage (capacity for one more RF per output must be available).
        rfvec: the storage (capacity for one more RF per output must be available).
        scal: the storage (capacity for one more RF per output must be available).
        count: the storage (capacity for one more RF per output must be available).
        n_pruned: the storage (capacity for one more RF per output must be available).
        stats: (3, n) sample count, mean and variance of the kernel inputs (information only).
        init: (N_INIT, T) packed metric of new RFs and the bounds of D_ii.
        cfg: configuration vector.
        z: kernel input (normalized), (n,).
        u: regression input (normalized; equal to z in zeroth-order mode), (n,).
        y: normalized outputs, (n_out,).
        out: (n_out, 2) receives the prediction before pruning/creation and the
            maximum activation of each output.
        wv: the :class:`kinlearn_lwpr.workspace.Workspace` arrays; the scanned RFs are recorded as
            candidates of a query at z.
        wm: the :class:`kinlearn_lwpr.workspace.Workspace` arrays; the scanned RFs are recorded as
            candidates of a query at z.
        wt: the :class:`kinlearn_lwpr.workspace.Workspace` arrays; the scanned RFs are recorded as
            candidates of a query at z.
        idx: the :class:`kinlearn_lwpr.workspace.Workspace` arrays; the scanned RFs are recorded as
            candidates of a query at z.
        dist: the :class:`kinlearn_lwpr.workspace.Workspace` arrays; the scanned RFs are recorded
            as candidates of a query at z.
        cand: the :class:`kinlearn_lwpr.workspace.Workspace` arrays; the scanned RFs are recorded
            as candidates of a query at z.
        n_cand: the :class:`kinlearn_lwpr.workspace.Workspace` arrays; the scanned RFs are recorded
            as candidates of a query at z.
        cand_z: the :class:`kinlearn_lwpr.workspace.Workspace` arrays; the scanned RFs are recorded
            as candidates of a query at z.
        n_c: n, a compile-time constant in the specialized copy (used by the projections).

    Returns:
        The largest RF count over the outputs afterwards.
    """
    n = z.shape[0]
    n_out = y.shape[0]
    kind = int(cfg[C_KERNEL])
    diag_only = cfg[C_DIAG_ONLY] != 0.0
    centered = cfg[C_CENTERED] != 0.0
    update_d = cfg[C_UPDATE_D] != 0.0
    meta = cfg[C_META] != 0.0
    w_gen = cfg[C_W_GEN]
    tau = cfg[C_TAU_LAMBDA]
    final = cfg[C_FINAL_LAMBDA]
    w_floor = min(W_UPDATE, 0.1 * w_gen) * 0.5
    limit = distance_limit(kind, w_floor)
    update_limit = distance_limit(kind, W_UPDATE)

    nd = stats[0, 0]
    for i in range(n):
        m = (stats[1, i] * nd + z[i]) / (nd + 1.0)
        stats[1, i] = m
        stats[2, i] = (stats[2, i] * nd + (z[i] - m) ** 2) / (nd + 1.0)
    stats[0, 0] = nd + 1.0

    dx = wv[WV_DX]
    xmz = wv[WV_XMZ]
    s = wv[WV_S]
    e_cv = wv[WV_E_CV]
    ytarget = wv[WV_YTARGET]
    tmp = wv[WV_TMP]
    ps = wv[WV_PS]
    deriv_ok = wv[WV_DERIV_OK]
    xres = wm
    dwdM = wt[WT_DWDM]
    dJ2dM = wt[WT_DJ2DM]
    ddwdMdM = wt[WT_DDWDMDM]
    ddJ2dMdM = wt[WT_DDJ2DMDM]

    for i in range(n):
        cand_z[i] = z[i]
    cand_z[n] = limit
    biggest = 0
    for d in range(n_out):
        yd = y[d]
        period = cfg[C_PERIOD + d] if centered else 0.0
        w_max = 0.0
        w_sec = 0.0
        i_max = -1
        i_sec = -1
        yp = 0.0
        sum_w = 0.0
        n_act = active_set(kern, metric, d, count[d], diag_only, z, limit, idx, dist)
        for a in range(n_act):
            cand[d, a] = idx[a]
        n_cand[d] = n_act
        for a in range(n_act):
            if dist[a] < update_limit:
                prefetch_rf(metric, proj, rfvec, scal, d, idx[a], 2, diag_only)
        for a in range(n_act):
            k = idx[a]
            w, dwdq, ddwdqdq = activation(kind, dist[a])
            if w > w_sec:
                if w > w_max:
                    w_sec, i_sec = w_max, i_max
                    w_max, i_max = w, k
                else:
                    w_sec, i_sec = w, k
            if w <= W_UPDATE:
                continue
            offset(kern, d, k, z, dx)
            scal[d, k, W_LAST] = w
            yd_k = on_branch(yd, scal[d, k, BETA0], period)
            ymz = update_means(rfvec, proj, scal, d, k, u, yd_k, w, centered, xmz)
            yp_k, e_cv_k, e_k = update_regression(proj, scal, d, k, xmz, ymz, w, s, xres, e_cv,
                                                  ytarget, tmp, n_c)
            if scal[d, k, TRUST] != 0.0:
                pk = yp_k + scal[d, k, BETA0]
                if yd_k != yd:
                    pk -= yd_k - yd   # the RF's prediction on the sample's branch
                yp += w * pk
                sum_w += w
            if update_d:
                update_distance_metric(kern, metric, proj, scal, d, k, w, dwdq, ddwdqdq,
                                       e_cv_k, e_k, dx, cfg[C_PENALTY], meta, cfg[C_META_RATE],
                                       diag_only, dwdM, dJ2dM, ddwdMdM, ddJ2dMdM, ps, deriv_ok,
                                       init[INIT_MIN_D], n_c)
            check_add_projection(proj, scal, d, k, n, cfg)
            for j in range(int(scal[d, k, N_REG])):
                lam = proj[d, k, j, LAMBDA]
                proj[d, k, j, N_DATA] = proj[d, k, j, N_DATA] * lam + 1.0
                proj[d, k, j, LAMBDA] = tau * lam + final * (1.0 - tau)
            # the slope queries need, computed while the RF is in cache
            ensure_slope(proj, rfvec, scal, d, k, n_c)

        out[d, 0] = canonical(yp / sum_w, period) if sum_w > 0.0 else 0.0
        out[d, 1] = w_max
        if w_max <= w_gen:
            template = -1
            if w_max > 0.1 * w_gen and scal[d, i_max, TRUST] != 0.0:
                template = i_max
            init_rf(kern, metric, proj, rfvec, scal, d, count[d], template, z, yd, init, cfg)
            cand[d, n_cand[d]] = count[d]
            n_cand[d] += 1
            count[d] += 1
        elif w_sec > cfg[C_W_PRUNE]:
            tr_max = 0.0
            tr_sec = 0.0
            for i in range(n):
                tr_max += kern[d, K_DDIAG, i, i_max]
                tr_sec += kern[d, K_DDIAG, i, i_sec]
            victim = i_max if tr_max < tr_sec else i_sec
            remove_rf(kern, metric, proj, rfvec, scal, count, d, victim)
            n_pruned[d] += 1
            n_cand[d] = -1
        if count[d] > biggest:
            biggest = count[d]
    return biggest


@entry
def update_batch(kern: np.ndarray, metric: np.ndarray, proj: np.ndarray, rfvec: np.ndarray,
                 scal: np.ndarray, count: np.ndarray, n_pruned: np.ndarray,
                 stats: np.ndarray, init: np.ndarray, cfg: np.ndarray,
                 Z: np.ndarray, U: np.ndarray, Y: np.ndarray, out: np.ndarray,
                 wv: np.ndarray, wm: np.ndarray, wt: np.ndarray, idx: np.ndarray,
                 dist: np.ndarray, cand: np.ndarray, n_cand: np.ndarray,
                 cand_z: np.ndarray) -> int:
    """:func:`update_sample` for the rows of Z, U, Y in order (capacity for len(Z) more RFs)."""
    biggest = 0
    for t in range(Z.shape[0]):
        biggest = update_sample(kern, metric, proj, rfvec, scal, count, n_pruned, stats, init,
                                cfg, Z[t], U[t], Y[t], out, wv, wm, wt, idx, dist, cand,
                                n_cand, cand_z)
    return biggest
