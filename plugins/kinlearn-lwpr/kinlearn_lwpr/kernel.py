"""Receptive-field activation: the kernel w(d) of the squared distance d = (x - c)^T D (x - c)."""

from __future__ import annotations

import math

import numba
import numpy as np

from kinlearn_lwpr.compiled import entry, helper, outlined
from kinlearn_lwpr.layout import BISQUARE, GAUSSIAN, K_CENTER, K_DDIAG, M_CHOL, TRUST


@numba.njit(cache=True, inline="always")
def tri(n: int, i: int, j: int) -> int:
    """Index of element (i, j), i <= j, of a packed upper triangle with the diagonal first."""
    if i == j:
        return i
    return n + (i * (2 * n - i - 1)) // 2 + (j - i - 1)


@numba.njit(cache=True, inline="always")
def sym(n: int, i: int, j: int) -> int:
    """Packed index of element (i, j) of a symmetric matrix (either order)."""
    if i <= j:
        return tri(n, i, j)
    return tri(n, j, i)


@numba.njit(cache=True, inline="always")
def activation(kind: int, dist: float) -> tuple[float, float, float]:
    """Kernel value and its first two derivatives with respect to d.

    Args:
        kind: ``GAUSSIAN`` (w = exp(-d/2)) or ``BISQUARE`` (w = (1 - d/4)^2 for d < 4).
        dist: squared Mahalanobis distance d >= 0.

    Returns:
        (w, dw/dd, d^2w/dd^2).
    """
    if kind == GAUSSIAN:
        w = math.exp(-0.5 * dist)
        return w, -0.5 * w, 0.25 * w
    a = 1.0 - 0.25 * dist
    if a <= 0.0:
        return 0.0, 0.0, 0.0
    return a * a, -0.5 * a, 0.125


@entry
def distance_limit(kind: int, w_floor: float) -> float:
    """The squared distance beyond which the activation is below ``w_floor``."""
    if kind == BISQUARE:
        return 4.0 * (1.0 - math.sqrt(w_floor))
    return -2.0 * math.log(w_floor)


@helper
def diag_distances(kern: np.ndarray, d: int, count: int, z: np.ndarray, dist: np.ndarray) -> None:
    """dist[k] = (z - c_k)^T D_k (z - c_k) of every RF k < count of output d, D_k diagonal.

    Vectorized over the RFs: the centers and diag(D) of one input are contiguous.
    """
    for k in range(count):
        dist[k] = 0.0
    for i in range(z.shape[0]):
        zi = z[i]
        for k in range(count):
            a = zi - kern[d, K_CENTER, i, k]
            dist[k] += kern[d, K_DDIAG, i, k] * a * a


@helper
def full_distance(kern: np.ndarray, metric: np.ndarray, d: int, k: int, z: np.ndarray,
                  limit: float) -> float:
    """|M (z - c)|^2 of RF (d, k), D = M^T M with M upper triangular.

    Stops as soon as the partial sum exceeds ``limit`` (the result is then only known to
    be above it).
    """
    n = z.shape[0]
    q = 0.0
    for i in range(n):
        a = 0.0
        for j in range(i, n):
            a += metric[d, k, M_CHOL, tri(n, i, j)] * (z[j] - kern[d, K_CENTER, j, k])
        q += a * a
        if q > limit:
            break
    return q


@helper
def within(count: int, limit: float, idx: np.ndarray, dist: np.ndarray) -> int:
    """Keep the RFs k < count with dist[k] <= limit; return how many.

    Their slots k are written to the front of ``idx`` and their distances moved to the front of
    ``dist`` (in place, in order).
    """
    na = 0
    for k in range(count):
        q = dist[k]
        if q <= limit:
            idx[na] = k
            dist[na] = q
            na += 1
    return na


@helper
def active_set(kern: np.ndarray, metric: np.ndarray, d: int, count: int, diag_only: bool,
               z: np.ndarray, limit: float, idx: np.ndarray, dist: np.ndarray) -> int:
    """The RFs of output d whose squared distance d = (z - c)^T D (z - c) is <= limit.

    One tight pass over all RFs (the scan reads only the small ``kern`` block
    for a diagonal metric); the callers then work on the returned set. The
    split matters for speed: a distance loop and the per-RF work in one loop
    body defeat the compiler's optimizations.

    Args:
        kern: (n_out, N_KERN, n, cap) centers and diag(D).
        metric: (n_out, cap, N_METRIC, T) packed metrics (M is read for a full metric).
        d: output dimension.
        count: RFs in use in output d.
        diag_only: D is diagonal.
        z: kernel input, (n,).
        limit: largest squared distance of interest.
        idx: output, slots of the RFs in the set (>= count,).
        dist: output, their squared distances (>= count,).

    Returns:
        The size of the set.
    """
    if diag_only:
        diag_distances(kern, d, count, z, dist)
        return within(count, limit, idx, dist)
    na = 0
    for k in range(count):
        q = full_distance(kern, metric, d, k, z, limit)
        if q <= limit:
            idx[na] = k
            dist[na] = q
            na += 1
    return na


@outlined
def relative_set(kern: np.ndarray, metric: np.ndarray, scal: np.ndarray, d: int, count: int,
                 diag_only: bool, kind: int, z: np.ndarray, cut: float, idx: np.ndarray,
                 dist: np.ndarray) -> tuple[int, float]:
    """The RFs of output d activated above ``cut`` times the largest trustworthy activation.

    One pass computes every RF's squared distance (no early exit, the minimum must be
    exact); d_t is the smallest among the trustworthy RFs, w_t = w(d_t), and the set is
    every RF with w > cut * w_t, i.e. d below the distance where w falls to cut * w_t
    (Gaussian: d < d_t - 2 ln cut). Near a trained RF (w_t about 1) this is the absolute
    rule w > cut; away from the trained region it keeps the same relative truncation of
    the weighted mean instead of dropping every RF.

    Args:
        kern: as in :func:`active_set`.
        metric: as in :func:`active_set`.
        scal: (n_out, cap, N_SCAL) per-RF scalars (its TRUST flag is read).
        d: output dimension.
        count: RFs in use in output d.
        diag_only: D is diagonal.
        kind: kernel (``GAUSSIAN`` or ``BISQUARE``).
        z: kernel input, (n,).
        cut: relative cutoff in [0, 1).
        idx: output, slots of the RFs in the set (>= count,).
        dist: output, their squared distances (>= count,).

    Returns:
        (size of the set, the absolute activation threshold cut * w_t); (0, 0) when no
        trustworthy RF has a non-zero activation.
    """
    if diag_only:
        diag_distances(kern, d, count, z, dist)
    else:
        for k in range(count):
            dist[k] = full_distance(kern, metric, d, k, z, np.inf)
    d_t = np.inf
    for k in range(count):
        if scal[d, k, TRUST] != 0.0 and dist[k] < d_t:
            d_t = dist[k]
    if d_t == np.inf:
        return 0, 0.0
    w_t = activation(kind, d_t)[0]
    if w_t <= 0.0:
        return 0, 0.0
    w_floor = cut * w_t
    limit = distance_limit(kind, w_floor) if w_floor > 0.0 else np.inf
    return within(count, limit, idx, dist), w_floor


@helper
def offset(kern: np.ndarray, d: int, k: int, z: np.ndarray, dx: np.ndarray) -> None:
    """Dx = z - c of RF (d, k)."""
    for i in range(z.shape[0]):
        dx[i] = z[i] - kern[d, K_CENTER, i, k]


@helper
def cached_set(kern: np.ndarray, metric: np.ndarray, d: int, diag_only: bool, z: np.ndarray,
               limit: float, cand: np.ndarray, n_cand: int, idx: np.ndarray,
               dist: np.ndarray) -> int:
    """:func:`active_set` restricted to the candidate slots ``cand[d, :n_cand]`` (ascending).

    The distances are computed exactly as in :func:`active_set`, so both give
    the same set, in the same order, with the same values.
    """
    n = z.shape[0]
    if diag_only:
        for c in range(n_cand):
            dist[c] = 0.0
        for i in range(n):
            zi = z[i]
            for c in range(n_cand):
                k = cand[d, c]
                a = zi - kern[d, K_CENTER, i, k]
                dist[c] += kern[d, K_DDIAG, i, k] * a * a
        na = 0
        for c in range(n_cand):
            q = dist[c]
            if q <= limit:
                idx[na] = cand[d, c]
                dist[na] = q
                na += 1
        return na
    na = 0
    for c in range(n_cand):
        k = cand[d, c]
        q = full_distance(kern, metric, d, k, z, limit)
        if q <= limit:
            idx[na] = k
            dist[na] = q
            na += 1
    return na


@helper
def query_set(kern: np.ndarray, metric: np.ndarray, d: int, count: int, diag_only: bool,
              z: np.ndarray, limit: float, cand: np.ndarray, n_cand: np.ndarray,
              cand_z: np.ndarray, idx: np.ndarray, dist: np.ndarray) -> int:
    """The active set of a query, from the last update's candidates when possible.

    The candidates serve when z is that update's input (and its scan reached at
    least ``limit``); a full scan otherwise.

    Exact: an update changes only the RFs it updates -- all among its scanned
    set -- and creates at most one RF (appended to the candidates); a pruning
    invalidates the candidates (``n_cand[d] = -1``).

    Args:
        kern: as in :func:`active_set`.
        metric: as in :func:`active_set`.
        d: as in :func:`active_set`.
        count: as in :func:`active_set`.
        diag_only: as in :func:`active_set`.
        z: as in :func:`active_set`.
        limit: as in :func:`active_set`.
        idx: as in :func:`active_set`.
        dist: as in :func:`active_set`.
        cand: (n_out, cap) candidate slots recorded by the last update.
        n_cand: (n_out,) number of candidates, -1 when invalid.
        cand_z: (n + 1,) the last update's kernel input and its scan limit.
    """
    n = z.shape[0]
    if n_cand[d] >= 0 and limit <= cand_z[n]:
        same = True
        for i in range(n):
            if z[i] != cand_z[i]:
                same = False
                break
        if same:
            return cached_set(kern, metric, d, diag_only, z, limit, cand, n_cand[d], idx, dist)
    return active_set(kern, metric, d, count, diag_only, z, limit, idx, dist)
