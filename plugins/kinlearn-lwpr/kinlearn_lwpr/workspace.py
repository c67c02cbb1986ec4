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
        jac_y: (n_out,) the prediction at the last update's input after that update.
        jac_J: (n_out, n) its derivative (see :func:`kinlearn_lwpr.prediction.jacobian`).
        jac_ok: (n_out + 1,) entry d: 1 where jac_y[d], jac_J[d] are valid for the current
            model, else 0; entry n_out: 1 while the Jacobian queries come at the updates'
            inputs (then the updates compute it, see :func:`kinlearn_lwpr.update.update_sample`).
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
        self.jac_y = np.zeros(n_out)
        self.jac_J = np.zeros((n_out, n_in))
        self.jac_ok = np.zeros(n_out + 1, dtype=np.int64)

    def invalidate(self) -> None:
        """Forget the last update's candidates (after the RFs changed outside an update)."""
        self.n_cand[:] = -1
        self.jac_ok[: self.n_out] = 0

    def ensure(self, capacity: int) -> None:
        """Grow the active-set arrays to ``capacity`` slots."""
        if self.idx.shape[0] < capacity:
            self.idx = np.zeros(capacity, dtype=np.int64)
            self.dist = np.zeros(capacity)
            self.cand = np.zeros((self.n_out, capacity), dtype=np.int64)
            self.invalidate()

    def update_args(self) -> tuple[np.ndarray, ...]:
        """(vec, mat, tri, idx, dist, cand, n_cand, cand_z, jac_y, jac_J, jac_ok) for updates."""
        return (self.vec, self.mat, self.tri, self.idx, self.dist, self.cand, self.n_cand,
                self.cand_z, self.jac_y, self.jac_J, self.jac_ok)

    def query_args(self) -> tuple[np.ndarray, ...]:
        """(vec, idx, dist, cand, n_cand, cand_z) for the query kernels."""
        return self.vec, self.idx, self.dist, self.cand, self.n_cand, self.cand_z

    def jacobian_args(self) -> tuple[np.ndarray, ...]:
        """:meth:`query_args` and (jac_y, jac_J, jac_ok) for the Jacobian query."""
        return (*self.query_args(), self.jac_y, self.jac_J, self.jac_ok)
