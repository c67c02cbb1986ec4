"""XCSF as a function approximator (thesis ch. 4-6): local models linear with intercept."""

from __future__ import annotations

import numpy as np
from kinlearn.learning import FloatArray, RegressionSpec

from kinlearn_xcsf.core import XcsfCore
from kinlearn_xcsf.params import XcsfParams


class XcsfRegressor:
    """y = f(x) on the box [lower, upper]: RFs on normalized x, each with y ~= beta^T [x; 1].

    The prediction is the fitness-weighted mean over all matching RFs (thesis eq. 4.1);
    an empty match set falls back to the closest RF.
    """

    def __init__(self, spec: RegressionSpec, params: XcsfParams) -> None:
        self.spec = spec
        self.params = params
        n = spec.n_in
        self.core = XcsfCore(n, n + 1, spec.n_out, params, spec.seed, intercept=n)
        lo = np.array(spec.lower)
        self._lo = lo
        self._scale = 1.0 / (np.array(spec.upper) - lo)
        self._u = np.ones(n + 1)

    def _xu(self, x: FloatArray) -> tuple[FloatArray, FloatArray]:
        xn = (self.spec.check_input(x, "the XCSF regressor") - self._lo) * self._scale
        u = self._u.copy()
        u[:-1] = xn
        return xn, u

    def learn_one(self, x: FloatArray, y: FloatArray) -> None:
        """One XCSF iteration on (x, y).

        Raises:
            ValueError: x or y of another size, or non-finite (the model is unchanged).
        """
        x, y = self.spec.check_sample(x, y, "the XCSF regressor")
        xn, u = self._xu(x)
        self.core.learn(xn, u, np.ascontiguousarray(y))

    def learn_predict_one(self, x: FloatArray, y: FloatArray) -> FloatArray:
        """Learn (x, y); return the prediction for x made before the update (n_out,).

        The prediction comes from the match set of this very iteration (after covering),
        which is how the thesis measures XCSF's training error.
        """
        self.learn_one(x, y)
        return self.core.last_prediction.copy()

    def predict_one(self, x: FloatArray) -> FloatArray:
        """Prediction at x, shape (n_out,)."""
        xn, u = self._xu(x)
        return self.core.predict(xn, u)

    def predict_many(self, X: FloatArray) -> FloatArray:
        """Predictions at the rows of X, shape (N, n_out)."""
        X = np.asarray(X, dtype=np.float64)
        if X.ndim == 1 and self.spec.n_in == 1:
            X = X.reshape(-1, 1)
        if X.ndim != 2 or X.shape[1] != self.spec.n_in:
            raise ValueError(f"the XCSF regressor: X has shape {X.shape}, expected "
                             f"(N, {self.spec.n_in})")
        xn = (X - self._lo) * self._scale
        U = np.hstack([xn, np.ones((X.shape[0], 1))])
        return self.core.predict_many(xn, U)

    @property
    def n_rfs(self) -> int:
        """Distinct receptive fields (macro-classifiers)."""
        return self.core.n_rfs

    def get_state(self) -> dict[str, FloatArray]:
        """The population and the RNG as arrays."""
        return self.core.get_state()

    def set_state(self, state: dict[str, FloatArray]) -> None:
        """Restore :meth:`get_state`."""
        self.core.set_state(state)
