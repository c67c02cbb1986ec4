"""The LWPR model: storage, configuration and the compiled kernels behind a small API.

All methods take and return *normalized* quantities (see
:mod:`kinlearn_lwpr.normalization`); the learners in :mod:`kinlearn_lwpr.jacobian`
and :mod:`kinlearn_lwpr.regressor` do the mapping.
"""

from __future__ import annotations

import numpy as np
from kinlearn.learning import FloatArray

from kinlearn_lwpr import layout as L
from kinlearn_lwpr.compiled import entry
from kinlearn_lwpr.params import LwprParams
from kinlearn_lwpr.prediction import jacobian, local_slopes, predict
from kinlearn_lwpr.storage import RFStore
from kinlearn_lwpr.update import update_batch, update_sample
from kinlearn_lwpr.workspace import Workspace

_CHUNK = 512

_MODERATE = 1e30
"""Normalized values up to this size cannot overflow an update: its products hold at most a few
factors (1e30^8 < 1.8e308). Larger ones, which no arm produces, take a guarded path: the model
is copied first and restored if the update left a non-finite number behind."""


@entry
def _moderate_all(a: FloatArray, bound: float) -> bool:
    """Every |a_i| <= bound (NaN fails), over a C-ordered array of any shape."""
    flat = a.reshape(-1)
    for i in range(flat.shape[0]):
        if not abs(flat[i]) <= bound:
            return False
    return True


def _moderate(*arrays: FloatArray) -> bool:
    return all(_moderate_all(np.ascontiguousarray(a), _MODERATE) for a in arrays)


def initial_projections(params: LwprParams, n: int) -> int:
    """Projections of a new RF: ``init_projections`` clamped to [2, n] (1 for n = 1)."""
    return 1 if n == 1 else min(max(params.init_projections, 2), n)


def config_vector(params: LwprParams, centered: bool, n: int,
                  periods: FloatArray | None = None) -> FloatArray:
    """The parameters as the compiled kernels read them (indices in :mod:`layout`).

    ``periods``: per output, the period of a periodic output in normalized units (0: not
    periodic; None: no output is). Only centered (zeroth-order) models use them.
    """
    per = np.zeros(0) if periods is None else np.asarray(periods, dtype=np.float64).reshape(-1)
    if np.any(per < 0) or not np.all(np.isfinite(per)):
        raise ValueError(f"LWPR output periods must be finite and >= 0, got {per.tolist()}")
    cfg = np.zeros(L.N_CFG + per.shape[0])
    cfg[L.C_PERIOD:] = per
    cfg[L.C_INIT_NREG] = initial_projections(params, n)
    cfg[L.C_W_GEN] = params.w_gen
    cfg[L.C_W_PRUNE] = params.w_prune
    cfg[L.C_PENALTY] = params.penalty
    cfg[L.C_UPDATE_D] = float(params.update_D)
    cfg[L.C_META] = float(params.meta)
    cfg[L.C_META_RATE] = params.meta_rate
    cfg[L.C_DIAG_ONLY] = float(params.diag_only)
    cfg[L.C_ADD_THRESHOLD] = params.add_threshold
    cfg[L.C_INIT_LAMBDA] = params.init_lambda
    cfg[L.C_FINAL_LAMBDA] = params.final_lambda
    cfg[L.C_TAU_LAMBDA] = params.tau_lambda
    cfg[L.C_INIT_S2] = params.init_S2
    cfg[L.C_KERNEL] = L.GAUSSIAN if params.kernel == "gaussian" else L.BISQUARE
    cfg[L.C_CENTERED] = float(centered)
    cfg[L.C_W_UPDATE] = L.W_UPDATE
    cfg[L.C_CUTOFF] = params.cutoff
    cfg[L.C_RELATIVE] = float(params.cutoff_mode == "relative")
    return cfg


def initial_metric(params: LwprParams, n: int, input_range: FloatArray | None = None
                   ) -> FloatArray:
    """(N_INIT, T): packed D, its Cholesky factor M and the learning rates of a new RF.

    Row ``INIT_MIN_D`` holds the lower bounds of every RF's D_ii, min_D / r_i^2 with r_i
    = ``input_range[i]`` (the range of input i in kernel units; None: 1), 0 for no bound.

    Raises:
        ConfigError: wrong-length init_D_diagonal, or an initial D_ii below its bound.
    """
    from kinlearn.errors import ConfigError

    if params.init_D_diagonal:
        diag = np.asarray(params.init_D_diagonal, dtype=np.float64)
        if diag.shape != (n,):
            raise ConfigError(f"LWPR parameter init_D_diagonal has {diag.shape[0]} entries, "
                              f"expected {n}", field="init_D_diagonal",
                              value=list(params.init_D_diagonal), expected=f"{n} numbers")
    else:
        diag = np.full(n, params.init_D)
    init = np.zeros((L.N_INIT, n * (n + 1) // 2))
    init[L.INIT_D, :n] = diag
    init[L.INIT_M, :n] = np.sqrt(diag)
    init[L.INIT_ALPHA] = params.init_alpha
    if params.min_D > 0:
        r = np.ones(n) if input_range is None else np.asarray(input_range, dtype=np.float64)
        if r.shape != (n,) or not np.all(r > 0):
            raise ConfigError(f"LWPR min_D needs {n} positive input ranges, got {r.tolist()}",
                              field="min_D", value=params.min_D,
                              expected="inputs with a positive range")
        bound = params.min_D / r**2
        if np.any(diag < bound):
            raise ConfigError(f"LWPR initial D diagonal {diag.tolist()} is below the min_D "
                              f"bound {bound.tolist()} (min_D = {params.min_D} / range^2)",
                              field="min_D", value=params.min_D,
                              expected="a bound no larger than the initial D")
        init[L.INIT_MIN_D, :n] = bound
    return init


class LwprModel:
    """n_out independent LWPR sub-models over an n-dimensional normalized input.

    Args:
        n_in: input dimension n (kernel and regression inputs share it).
        n_out: output dimension.
        params: the parameters.
        centered: True for local models with intercept on mean-zero inputs
            (zeroth order, regression); False for models through the origin (first order).
        input_range: range of each input in kernel units, (n_in,), to which ``min_D``
            is relative (None: 1, min_D in kernel units).
        periods: per output, the period of an output that is an angle (normalized units; 0:
            not periodic; None: none is). A centered model learns such an output on each RF's
            own branch: a target is moved by whole periods to within half a period of the RF's
            intercept, and predictions blend the RFs on one branch (see
            :mod:`kinlearn_lwpr.update`, :mod:`kinlearn_lwpr.prediction`).
    """

    def __init__(self, n_in: int, n_out: int, params: LwprParams, *, centered: bool = True,
                 input_range: FloatArray | None = None,
                 periods: FloatArray | None = None) -> None:
        self.n_in = n_in
        self.n_out = n_out
        self.params = params
        if periods is None:
            periods = np.zeros(n_out)
        if np.asarray(periods).shape != (n_out,):
            raise ValueError(f"LWPR: periods need {n_out} entries, got {np.shape(periods)}")
        self.cfg = config_vector(params, centered, n_in, periods)
        self.init = initial_metric(params, n_in, input_range)
        self.store = RFStore(n_in, n_out)
        self.work = Workspace(n_in, n_out, self.store.capacity)
        self._out = np.zeros((n_out, 2))
        self._pred = np.zeros((n_out, 3))
        self._y = np.zeros(n_out)
        self._J = np.zeros((n_out, n_in))
        self._refresh()

    def _refresh(self) -> None:
        """Rebuild the argument tuples of the kernels (after the arrays were reallocated)."""
        st, w = self.store, self.work
        self._update_pre = (st.kern, st.metric, st.proj, st.rfvec, st.scal, st.count,
                            st.n_pruned, st.stats, self.init, self.cfg)
        self._update_post = w.update_args()
        self._query_pre = (*st.kernel_args(), self.cfg)
        self._query_post = w.query_args()

    @property
    def rfs_per_output(self) -> list[int]:
        """Number of RFs of each output's sub-model."""
        return [int(c) for c in self.store.count]

    @property
    def n_data(self) -> int:
        """Samples learned."""
        return int(self.store.stats[0, 0])

    def update(self, z: FloatArray, u: FloatArray, y: FloatArray) -> FloatArray:
        """Learn one sample.

        Returns:
            (n_out, 2): the prediction before the update's structural changes and the
            maximum activation, per output (a view, reused).
        """
        if not _moderate(z, u, y):
            return self._guarded(lambda: self._update(z, u, y), "the sample")
        return self._update(z, u, y)

    def _update(self, z: FloatArray, u: FloatArray, y: FloatArray) -> FloatArray:
        st = self.store
        if st.max_count >= st.capacity:
            self._reserve(1)
        st.max_count = update_sample(*self._update_pre, z, u, y, self._out, *self._update_post)
        return self._out

    def _guarded(self, update, what: str):  # noqa: ANN001, ANN202 - a closure and its result
        """Run ``update``; if it leaves a non-finite number, restore the model and refuse.

        Raises:
            ValueError: the update overflowed; the model is as it was before.
        """
        before = self.get_state()
        out = update()
        after = self.store.get_state()
        if all(np.isfinite(np.asarray(v, dtype=np.float64)).all() for v in after.values()):
            return out
        self.set_state(before)
        raise ValueError(f"LWPR: {what} (normalized values up to {_MODERATE:g} are safe) "
                         "overflows the model's statistics; rejected, the model is unchanged")

    def _reserve(self, extra: int) -> None:
        cap = self.store.capacity
        self.store.reserve(extra)
        if self.store.capacity != cap:
            self.work.ensure(self.store.capacity)
            self._refresh()

    def update_many(self, Z: FloatArray, U: FloatArray, Y: FloatArray) -> None:
        """Learn the rows of Z, U, Y in order.

        Raises:
            ValueError: a row overflowed the statistics; no row of the batch is learned then.
        """
        if not _moderate(Z, U, Y):
            self._guarded(lambda: self._update_many(Z, U, Y), "a sample of the batch")
            return
        self._update_many(Z, U, Y)

    def _update_many(self, Z: FloatArray, U: FloatArray, Y: FloatArray) -> None:
        for start in range(0, Z.shape[0], _CHUNK):
            stop = min(start + _CHUNK, Z.shape[0])
            self._reserve(stop - start)
            self.store.max_count = update_batch(*self._update_pre, Z[start:stop], U[start:stop],
                                                Y[start:stop], self._out, *self._update_post)

    def predict(self, z: FloatArray, u: FloatArray, *, with_conf: bool = False) -> FloatArray:
        """Predict at a normalized input.

        Returns:
            (n_out, 3): prediction, confidence bound (NaN unless with_conf; inf without
            support) and maximum activation (a view, reused).
        """
        predict(*self._query_pre, z, u, with_conf, self._pred, *self._query_post)
        return self._pred

    def jacobian(self, z: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Zeroth order: (prediction (n_out,), d prediction / dz (n_out, n)) (views, reused)."""
        jacobian(*self._query_pre, z, self._y, self._J, *self._query_post)
        return self._y, self._J

    def slopes(self, z: FloatArray, dscale: float = 1.0) -> FloatArray:
        """The weighted mean local slope at the (context) input z, (n_out, n) (a view).

        ``dscale`` multiplies the RFs' D in the weights (``LwprParams.slopes_D_scale``).
        """
        local_slopes(*self._query_pre, z, self._J, *self._query_post, float(dscale))
        return self._J

    def get_state(self) -> dict[str, FloatArray]:
        """The RFs and statistics as arrays (see :meth:`RFStore.get_state`)."""
        return self.store.get_state()

    def set_state(self, state: dict[str, FloatArray]) -> None:
        """Restore :meth:`get_state` output."""
        self.store.set_state(state)
        self.work.ensure(self.store.capacity)
        self.work.invalidate()
        self._refresh()
