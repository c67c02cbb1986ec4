"""Scratch arrays of the compiled kernels (they run without allocating, see :mod:`compiled`)."""

from __future__ import annotations

import numpy as np

from kinlearn_lwpr.layout import N_WT, N_WV


class Workspace:
    """Scratch space for n inputs and up to ``capacity`` RFs per output.

    Attributes:
        vec: (N_WV, n) scratch vectors (rows named WV_* in :mod:`layout`).
        mat: (n, n) residual inputs of the PLS stages.
        tri: (N_WT, T) packed-triangle scratch of the metric gradient.
        idx: (capacity,) slots of an active set.
        dist: (capacity,) squared distances of an active set.
        cand: (n_out, capacity) the last update's scanned RFs per output (candidates of
            a query at the same input, see :func:`kinlearn_lwpr.kernel.query_set`).
        n_cand: (n_out,) number of candidates, -1 when invalid.
        cand_z: (n + 1,) the last update's kernel input and its scan limit.
    """

    def __init__(self, n_in: int, n_out: int, capacity: int) -> None:
        self.n_out = n_out
        n_tri = n_in * (n_in + 1) // 2
        self.vec = np.zeros((N_WV, n_in))
        self.mat = np.zeros((n_in, n_in))
        self.tri = np.zeros((N_WT, n_tri))
        self.idx = np.zeros(capacity, dtype=np.int64)
        self.dist = np.zeros(capacity)
        self.cand = np.zeros((n_out, capacity), dtype=np.int64)
        self.n_cand = np.full(n_out, -1, dtype=np.int64)
        self.cand_z = np.zeros(n_in + 1)

    def invalidate(self) -> None:
        """Forget the last update's candidates (after the RFs changed outside an update)."""
        self.n_cand[:] = -1

    def ensure(self, capacity: int) -> None:
        """Grow the active-set arrays to ``capacity`` slots."""
        if self.idx.shape[0] < capacity:
            self.idx = np.zeros(capacity, dtype=np.int64)
            self.dist = np.zeros(capacity)
            self.cand = np.zeros((self.n_out, capacity), dtype=np.int64)
            self.invalidate()

    def update_args(self) -> tuple[np.ndarray, ...]:
        """(vec, mat, tri, idx, dist, cand, n_cand, cand_z) for the update kernels."""
        return (self.vec, self.mat, self.tri, self.idx, self.dist, self.cand, self.n_cand,
                self.cand_z)

    def query_args(self) -> tuple[np.ndarray, ...]:
        """(vec, idx, dist, cand, n_cand, cand_z) for the query kernels."""
        return self.vec, self.idx, self.dist, self.cand, self.n_cand, self.cand_z
