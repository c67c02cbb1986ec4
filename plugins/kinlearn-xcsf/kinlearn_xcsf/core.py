"""The XCSF engine the two learner modes share: population, RNG, schedule, state."""

from __future__ import annotations

import numpy as np
from kinlearn.learning import FloatArray

from kinlearn_xcsf import params as prm_idx
from kinlearn_xcsf.params import XcsfParams, pack
from kinlearn_xcsf.population import SIZE, Population, T, allocate, load_state, to_state
from kinlearn_xcsf.rng import seed_state
from kinlearn_xcsf.system import (
    compact_packed,
    condense_packed,
    jacobian_joints_packed,
    learn_joints_packed,
    learn_packed,
    mixed_model_packed,
    predict_many_packed,
    predict_packed,
    refresh_all_packed,
)


class XcsfCore:
    """An XCSF population for inputs in [0, 1]^n, regressors u in R^d, targets in R^k.

    Args:
        n: input (matching) dimension.
        d: regressor dimension of the local models.
        k: output dimension.
        params: the validated parameters.
        seed: seed of every random choice.
        intercept: index of the constant regressor in u (regression mode), -1 if none.
    """

    def __init__(self, n: int, d: int, k: int, params: XcsfParams, seed: int,
                 intercept: int = -1) -> None:
        self.n, self.d, self.k = n, d, k
        self.params = params
        self.prm = pack(params, n, intercept)
        self.rng = seed_state(seed)
        self.pop: Population
        self.pop, self.bufs, self.layout = allocate(params.n_max + 2, n, d, k,
                                                    params.history_size())
        self._work = np.zeros((d, k))
        self.last_prediction = np.zeros(k)

    # ------------------------------------------------------------------ learning
    @property
    def iterations(self) -> int:
        """Learning iterations so far."""
        return int(self.pop.meta[T])

    @property
    def n_rfs(self) -> int:
        """Distinct RFs (macro-classifiers) in the population."""
        return int(self.pop.meta[SIZE])

    @property
    def condensing(self) -> bool:
        """Whether condensation is running."""
        return bool(self.prm[prm_idx.CONDENSING] > 0)

    @property
    def query_ccm(self) -> int:
        """Micro-classifiers of a query's closest-classifier match set; 0: threshold matching.

        ``closest_k`` once condensation runs (the Java XCSF's compaction type 1); else minus
        ``hole_k`` (closest-classifier matching in the holes only, :func:`system.query_model`),
        or 0.
        """
        if self.params.closest_k and self.condensing:
            return int(self.params.closest_k)
        return -int(self.params.hole_k)

    @property
    def query_sigma(self) -> float:
        """Kernel radius of a query's model in the holes (``hole_sigma``); 0: not that rule."""
        return float(self.params.hole_sigma)

    def learn(self, x: FloatArray, u: FloatArray, y: FloatArray) -> int:
        """One learning iteration (x normalized); returns the match-set size.

        ``last_prediction`` then holds the system prediction for this sample made from
        this iteration's match set before the update.
        """
        self._schedule_before()
        nm = int(learn_packed(*self.bufs, self.layout, x, u, y, self.prm, self.rng,
                              self.last_prediction))
        self._schedule_after()
        return nm

    def learn_joints(self, q: FloatArray, lo: FloatArray, scale: FloatArray, u: FloatArray,
                     y: FloatArray) -> int:
        """:meth:`learn` at x = (q - lo) * scale, normalized inside the compiled call."""
        self._schedule_before()
        nm = learn_joints_packed(*self.bufs, self.layout, q, lo, scale, u, y, self.prm,
                                 self.rng, self.last_prediction)
        self._schedule_after()
        return nm

    def _schedule_before(self) -> None:
        p = self.params
        if p.condense_after and not self.condensing and self.pop.meta[T] + 1 >= p.condense_after:
            self.condense()

    def _schedule_after(self) -> None:
        p = self.params
        if p.compact_at and self.pop.meta[T] == p.compact_at:
            self.compact()

    def condense(self) -> None:
        """Start condensation now (crossover and mutation off from here on)."""
        condense_packed(*self.bufs, self.layout, self.prm, self.params.reset_gain_at_condensation)

    def compact(self) -> int:
        """Greedy compaction now; returns the number of RFs merged away."""
        return int(compact_packed(*self.bufs, self.layout, self.prm))

    # ---------------------------------------------------------------- prediction
    def mixed_model(self, x: FloatArray, min_exp: int) -> FloatArray:
        """Fitness-weighted mean coefficients (d, k) at normalized x (a new array)."""
        out = np.empty((self.d, self.k))
        mixed_model_packed(*self.bufs, self.layout, x, min_exp, self.params.closest_match, out,
                           self.query_ccm, self.query_sigma)
        return out

    def jacobian_joints(self, q: FloatArray, lo: FloatArray, scale: FloatArray,
                        min_exp: int) -> FloatArray:
        """The transposed mixed model (k, d) at x = (q - lo) * scale (a new array)."""
        out = np.empty((self.k, self.d))
        jacobian_joints_packed(*self.bufs, self.layout, q, lo, scale, min_exp,
                               self.params.closest_match, self._work, out, self.query_ccm,
                               self.query_sigma)
        return out

    def predict(self, x: FloatArray, u: FloatArray, min_exp: int = 0) -> FloatArray:
        """System prediction (k,) at normalized x with regressor u (a new array)."""
        out = np.empty(self.k)
        predict_packed(*self.bufs, self.layout, x, u, min_exp, self.params.closest_match,
                       self._work, out, self.query_ccm, self.query_sigma)
        return out

    def predict_many(self, X: FloatArray, U: FloatArray, min_exp: int = 0) -> FloatArray:
        """Predictions (N, k) for rows of normalized inputs X and regressors U."""
        out = np.empty((X.shape[0], self.k))
        predict_many_packed(*self.bufs, self.layout, np.ascontiguousarray(X),
                            np.ascontiguousarray(U), min_exp, self.params.closest_match, out,
                            self.query_ccm, self.query_sigma)
        return out

    # --------------------------------------------------------------------- state
    def get_state(self) -> dict[str, FloatArray]:
        """Learned state of the live RFs, the counters, the RNG state and the GA mode."""
        state = to_state(self.pop)
        state["rng"] = self.rng.copy()
        state["condensing"] = np.array(self.prm[prm_idx.CONDENSING])
        return state

    def set_state(self, state: dict[str, FloatArray]) -> None:
        """Restore :meth:`get_state` (derived shapes are recomputed identically).

        Raises:
            ValueError: a missing or ill-formed entry; checked before anything is restored,
                so the learner is unchanged then.
        """
        for key in ("rng", "condensing"):
            if key not in state:
                raise ValueError(f"state lacks the entry {key!r}")
        rng = np.asarray(state["rng"], dtype=np.uint64)
        if rng.shape != (4,):
            raise ValueError(f"state entry 'rng' has shape {rng.shape}, expected (4,)")
        condensing = np.asarray(state["condensing"], dtype=float)
        if condensing.shape != () or float(condensing) not in (0.0, 1.0):
            raise ValueError(f"state entry 'condensing' is {state['condensing']!r}, expected "
                             "0 or 1")
        before = self.get_state()
        load_state(self.pop, state)   # checks every entry before it copies any
        try:
            refresh_all_packed(*self.bufs, self.layout)
        except Exception as exc:  # noqa: BLE001 - e.g. a shape that under- or overflows
            load_state(self.pop, before)   # the learner as it was
            refresh_all_packed(*self.bufs, self.layout)
            raise ValueError(f"state does not make a valid population ({exc!r}); the learner "
                             "is unchanged") from exc
        self.rng[:] = rng
        self.prm[prm_idx.CONDENSING] = float(condensing)

    def summary(self) -> dict[str, float]:
        """Population figures: RFs, micro-classifiers, mean error, volume, experience."""
        size = self.n_rfs
        pop = self.pop
        if size == 0:
            return {"n_rfs": 0, "numerosity": 0}
        num = pop.num[:size]
        return {
            "n_rfs": size,
            "numerosity": int(num.sum()),
            "mean_error": float(np.average(pop.err[:size], weights=num)),
            "mean_log_volume": float(np.average(np.log(pop.radii[:size]).sum(1), weights=num)),
            "mean_experience": float(np.average(pop.exp[:size], weights=num)),
        }
