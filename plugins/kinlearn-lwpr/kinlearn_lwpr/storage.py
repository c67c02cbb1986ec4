"""Preallocated storage of the receptive fields of every output dimension.

Five float64 arrays hold the RFs, indexed ``[output d, rf k, ...]`` (layout
and field names in :mod:`kinlearn_lwpr.layout`); slot k < count[d] is in use.
Capacity doubles when needed, so the compiled kernels never allocate RFs.
"""

from __future__ import annotations

import numpy as np
from kinlearn.learning import FloatArray

from kinlearn_lwpr.layout import (
    N_KERN,
    N_METRIC,
    N_RFVEC,
    N_SCAL,
    SLOPE,
    SLOPE_OK,
    proj_width,
)

ARRAYS = ("kern", "metric", "proj", "rfvec", "scal")


def _slots(arr: np.ndarray, name: str) -> np.ndarray:
    """A view of a storage array with the RF slot as axis 1 (``kern`` keeps it last)."""
    return np.moveaxis(arr, 3, 1) if name == "kern" else arr


class RFStore:
    """The RFs of an LWPR model.

    Attributes:
        n_in: input dimension n.
        n_out: number of output dimensions (independent sub-models).
        kern: (n_out, N_KERN, n, cap) centers and diag(D) (slot axis last).
        metric: (n_out, cap, N_METRIC, T) packed M, D, alpha, b, h.
        proj: (n_out, cap, n, N_PSCAL + 4 n) PLS projections (row j: projection j).
        rfvec: (n_out, cap, N_RFVEC, n) input mean, variance and cached slope.
        scal: (n_out, cap, N_SCAL) per-RF scalars.
        count: (n_out,) RFs in use per output.
        n_pruned: (n_out,) RFs pruned so far per output.
        stats: (3, n) number, mean and variance of the kernel inputs seen.
    """

    kern: np.ndarray
    metric: np.ndarray
    proj: np.ndarray
    rfvec: np.ndarray
    scal: np.ndarray

    def __init__(self, n_in: int, n_out: int, capacity: int = 64) -> None:
        self.n_in = n_in
        self.n_out = n_out
        self.count = np.zeros(n_out, dtype=np.int64)
        self.n_pruned = np.zeros(n_out, dtype=np.int64)
        self.stats = np.zeros((3, n_in))
        self.max_count = 0
        self._allocate(max(int(capacity), 1))

    def shapes(self, cap: int) -> dict[str, tuple[int, ...]]:
        """Shape of every RF array for ``cap`` slots."""
        n, m = self.n_in, self.n_out
        t = n * (n + 1) // 2
        return {"kern": (m, N_KERN, n, cap), "metric": (m, cap, N_METRIC, t),
                "proj": (m, cap, n, proj_width(n)), "rfvec": (m, cap, N_RFVEC, n),
                "scal": (m, cap, N_SCAL)}

    def _allocate(self, cap: int) -> None:
        for name, shape in self.shapes(cap).items():
            setattr(self, name, np.zeros(shape))
        self.capacity = cap

    def reserve(self, extra: int) -> None:
        """Make room for ``extra`` more RFs in every output (doubling the capacity)."""
        need = self.max_count + int(extra)
        if need <= self.capacity:
            return
        cap = self.capacity
        while cap < need:
            cap *= 2
        old = {name: getattr(self, name) for name in ARRAYS}
        used = self.capacity
        self._allocate(cap)
        for name, arr in old.items():
            _slots(getattr(self, name), name)[:, :used] = _slots(arr, name)

    def kernel_args(self) -> tuple[np.ndarray, ...]:
        """(kern, metric, proj, rfvec, scal, count) for the compiled kernels."""
        return self.kern, self.metric, self.proj, self.rfvec, self.scal, self.count

    def get_state(self) -> dict[str, FloatArray]:
        """The RFs in use (slots beyond the largest count dropped, slope cache cleared)."""
        used = int(self.count.max(initial=0))
        state = {name: _slots(getattr(self, name), name)[:, :used].copy() for name in ARRAYS}
        state["rfvec"][:, :, SLOPE, :] = 0.0
        state["scal"][:, :, SLOPE_OK] = 0.0
        state["count"] = self.count.copy()
        state["n_pruned"] = self.n_pruned.copy()
        state["stats"] = self.stats.copy()
        return state

    def set_state(self, state: dict[str, FloatArray]) -> None:
        """Restore :meth:`get_state` output (shapes are checked against n_in and n_out)."""
        missing = [k for k in (*ARRAYS, "count", "n_pruned", "stats") if k not in state]
        if missing:
            raise ValueError(f"LWPR state lacks the entries {missing}")
        scal = np.asarray(state["scal"])
        used = int(scal.shape[1]) if scal.ndim == 3 else -1
        for name, shape in self.shapes(used).items():
            if name == "kern":
                shape = (shape[0], shape[3], shape[1], shape[2])
            got = np.shape(state[name])
            if got != shape:
                raise ValueError(f"LWPR state entry {name!r} has shape {got}, expected {shape}")
        bad = [k for k in (*ARRAYS, "stats")
               if not np.isfinite(np.asarray(state[k], dtype=np.float64)).all()]
        if bad:
            raise ValueError(f"LWPR state entries {bad} hold non-finite values")
        count = np.asarray(state["count"], dtype=np.int64).reshape(-1)
        if count.shape != (self.n_out,) or (count < 0).any() or (count > used).any():
            raise ValueError(f"LWPR state entry 'count' = {count} does not fit {used} slots "
                             f"of {self.n_out} outputs")
        n_pruned = np.asarray(state["n_pruned"], dtype=np.int64).reshape(-1)
        if n_pruned.shape != (self.n_out,) or (n_pruned < 0).any():
            raise ValueError(f"LWPR state entry 'n_pruned' = {n_pruned}, expected "
                             f"{self.n_out} counts >= 0")
        stats = np.asarray(state["stats"], dtype=np.float64)
        if stats.size != 3 * self.n_in:
            raise ValueError(f"LWPR state entry 'stats' has {stats.size} values, expected "
                             f"3 x {self.n_in}")
        # everything is checked: from here on nothing can fail halfway
        self._allocate(max(used, 1))
        for name in ARRAYS:
            _slots(getattr(self, name), name)[:, :used] = np.asarray(state[name], dtype=np.float64)
        self.rfvec[:, :, SLOPE, :] = 0.0
        self.scal[:, :, SLOPE_OK] = 0.0
        self.count = count.copy()
        self.max_count = int(count.max(initial=0))
        self.n_pruned = n_pruned.copy()
        self.stats = stats.reshape(3, self.n_in).copy()
