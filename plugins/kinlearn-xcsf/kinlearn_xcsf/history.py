"""Per-RF sample history for guided mutation (thesis 6.2): a ring buffer of the last K samples.

Each RF stores the normalized input x, the regressor u and the target y of the
samples it matched, as one row [x | u | y] of pop.hist; guided mutation later weighs
them by the RF's current error on them. Offspring inherit the parent's samples that
lie inside their own ellipsoid.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from kinlearn_xcsf.fields import sqdist_rows
from kinlearn_xcsf.population import Population


@njit(cache=True)
def store(pop: Population, j: int, x: np.ndarray, u: np.ndarray, y: np.ndarray) -> None:
    """Append (x, u, y) to RF j's ring buffer (no-op when K = 0)."""
    store_row(pop.hist, pop.hcount, pop.hhead, j, x, u, y)


@njit(cache=True)
def store_row(hist: np.ndarray, hcount: np.ndarray, hhead: np.ndarray, j: int, x: np.ndarray,
              u: np.ndarray, y: np.ndarray) -> None:
    """:func:`store` on the arrays pop.hist, pop.hcount, pop.hhead.

    Hot loops call this array form: passing the population tuple (thirty-odd arrays) to a
    separately compiled function costs about half a microsecond per call.
    """
    K = hist.shape[1]
    if K == 0:
        return
    h = hhead[j]
    n, d = x.shape[0], u.shape[0]
    row = hist[j, h]
    for i in range(n):
        row[i] = x[i]
    for i in range(d):
        row[n + i] = u[i]
    for i in range(y.shape[0]):
        row[n + d + i] = y[i]
    hhead[j] = (h + 1) % K
    if hcount[j] < K:
        hcount[j] += 1


@njit(cache=True)
def keep_inside(pop: Population, j: int) -> None:
    """Drop the stored samples that fall outside RF j's (new) ellipsoid, oldest first kept."""
    K = pop.hist.shape[1]
    n = pop.center.shape[1]
    c = pop.hcount[j]
    if K == 0 or c == 0:
        return
    # oldest sample sits at (head - count) mod K; rewrite the buffer compactly from slot 0
    start = (pop.hhead[j] - c) % K
    kept = 0
    if c == K and start != 0:
        # unroll the ring so that in-place compaction never overwrites unread samples
        _unroll(pop.hist, j, start)
        start = 0
    for s in range(c):
        src = (start + s) % K
        if sqdist_rows(pop.tri[j], pop.center[j], pop.hist[j, src, :n]) <= 1.0:
            if kept != src:
                _move(pop.hist, j, src, kept)
            kept += 1
    pop.hcount[j] = kept
    pop.hhead[j] = kept % K


@njit(cache=True)
def _move(buf: np.ndarray, j: int, src: int, dst: int) -> None:
    for i in range(buf.shape[2]):
        buf[j, dst, i] = buf[j, src, i]


@njit(cache=True)
def _unroll(buf: np.ndarray, j: int, start: int) -> None:
    """Rotate RF j's full ring buffer so that its oldest sample sits at index 0."""
    K = buf.shape[1]
    tmp = buf[j].copy()
    for s in range(K):
        src = (start + s) % K
        for i in range(buf.shape[2]):
            buf[j, s, i] = tmp[src, i]
