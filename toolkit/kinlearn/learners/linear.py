"""Global linear baseline (thesis 8.5.1): one RLS model dq -> dx, J is its coefficient matrix."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinlearn.learning import FloatArray, LearnerPlugin, LearnerSpec, RegressionSpec, Sample
from kinlearn.rls import bound_eigenvalues, rls_update


@dataclass(frozen=True)
class LinearParams:
    """Parameters of the global linear RLS model.

    Attributes:
        delta: initial gain P0 = delta * I [dimensionless]; thesis 1000.
        forgetting: RLS forgetting factor lambda in (0, 1]; thesis 1 (none) or 0.6.
        trace_max: upper bound of trace(P) against wind-up under forgetting; 0 disables it,
            -1 (the default) means delta * n, the trace of P0.
        eig_max: upper bound of every eigenvalue of P under forgetting (lambda < 1); 0 disables
            it. The trace bound alone lets P grow in single directions (docs/results/linear.md
            found 100 to track best at lambda 0.6).
        min_excitation: samples with |dq| below this [rad/s] are skipped (they carry no
            information on J and only wind P up under forgetting).
    """

    delta: float = 1000.0
    forgetting: float = 1.0
    trace_max: float = -1.0
    eig_max: float = 0.0
    min_excitation: float = 1e-9

    def __post_init__(self) -> None:
        if not 0.0 < self.forgetting <= 1.0:
            raise ValueError(f"forgetting must lie in (0, 1], got {self.forgetting}")
        if self.delta <= 0:
            raise ValueError(f"delta must be positive, got {self.delta}")
        if not (self.trace_max >= 0 or self.trace_max == -1):
            raise ValueError(f"trace_max must be >= 0 (0: off) or -1 (delta * n), got "
                             f"{self.trace_max}")
        if self.eig_max < 0:
            raise ValueError(f"eig_max must be >= 0 (0: off), got {self.eig_max}")
        if self.min_excitation < 0:
            raise ValueError(f"min_excitation must be >= 0 [rad/s], got {self.min_excitation}")


def _step_or_keep(beta: FloatArray, P: FloatArray, u: FloatArray, y: FloatArray, *,
                  forgetting: float, trace_max: float | None = None,
                  eig_max: float = 0.0) -> bool:
    """One RLS step on ``beta``, ``P`` in place.

    False, with both as they were, if the step left an inf or NaN (a finite sample so large
    that it overflows).
    """
    beta0, P0 = beta.copy(), P.copy()
    with np.errstate(over="ignore", invalid="ignore"):   # an overflow is undone below
        rls_update(beta, P, u, y, forgetting=forgetting, trace_max=trace_max)
    if eig_max > 0 and forgetting < 1.0:
        bound_eigenvalues(P, eig_max)
    total = float(beta.sum()) + float(P.sum())
    if total - total == 0.0:
        return True
    beta[...], P[...] = beta0, P0
    return False


class LinearJacobian:
    """One global RLS model: dx ~= beta^T dq, so J = beta^T (no intercept)."""

    def __init__(self, spec: LearnerSpec, params: LinearParams) -> None:
        self.spec = spec
        self.params = params
        n = spec.n_joints
        self.trace_max = (params.delta * n if params.trace_max < 0
                          else (params.trace_max or None))
        self.beta = np.zeros((n, spec.n_task))
        self.P = np.eye(n) * params.delta
        self.n_samples = 0

    def learn(self, sample: Sample) -> None:
        """One RLS step on (dq, dx)."""
        with np.errstate(over="ignore"):
            excitation = np.linalg.norm(sample.dq)
        if excitation < self.params.min_excitation:
            return
        if not _step_or_keep(self.beta, self.P, sample.dq, sample.dx,
                             forgetting=self.params.forgetting, trace_max=self.trace_max,
                             eig_max=self.params.eig_max):
            with np.errstate(over="ignore"):
                size = np.linalg.norm(sample.dx)
            raise ValueError(f"linear: the sample (|dq| {excitation:.3g}, |dx| {size:.3g}) "
                             "overflows the RLS update; rejected, the model is unchanged")
        self.n_samples += 1

    def jacobian(self, q: FloatArray) -> FloatArray:
        """The same J everywhere: beta^T."""
        return self.beta.T.copy()

    @property
    def n_rfs(self) -> int:
        """A single global model."""
        return 1

    def get_state(self) -> dict[str, FloatArray]:
        """beta, P and the sample count."""
        return {"beta": self.beta.copy(), "P": self.P.copy(),
                "n_samples": np.array(self.n_samples)}

    def set_state(self, state: dict[str, FloatArray]) -> None:
        """Restore from :meth:`get_state`."""
        beta, P = np.asarray(state["beta"], float), np.asarray(state["P"], float)
        if beta.shape != self.beta.shape or P.shape != self.P.shape:
            raise ValueError(f"state shapes {beta.shape}, {P.shape} do not fit "
                             f"{self.beta.shape}, {self.P.shape}")
        if not (np.isfinite(beta).all() and np.isfinite(P).all()):
            raise ValueError("linear state holds non-finite beta or P")
        count = np.asarray(state["n_samples"])
        if count.shape != () or count.dtype.kind not in "iu" or count < 0:
            raise ValueError(f"linear state: n_samples must be one non-negative integer, got "
                             f"{count!r}")
        self.beta, self.P = beta.copy(), P.copy()
        self.n_samples = int(count)


class LinearRegressor:
    """Global linear RLS regressor y ~= beta^T [x; 1]."""

    def __init__(self, spec: RegressionSpec, params: LinearParams) -> None:
        self.spec = spec
        self.params = params
        self.beta = np.zeros((spec.n_in + 1, spec.n_out))
        self.P = np.eye(spec.n_in + 1) * params.delta

    def learn_one(self, x: FloatArray, y: FloatArray) -> None:
        """One RLS step.

        Raises:
            ValueError: x or y of another size, non-finite, or so large that the update
                overflows; the model is unchanged.
        """
        x, y = self.spec.check_sample(x, y, "the linear regressor")
        if not _step_or_keep(self.beta, self.P, np.append(x, 1.0), y,
                             forgetting=self.params.forgetting):
            raise ValueError("the linear regressor: the sample overflows the RLS update; "
                             "rejected, the model is unchanged")

    def predict_one(self, x: FloatArray) -> FloatArray:
        """beta^T [x; 1]."""
        return np.append(self.spec.check_input(x, "the linear regressor"), 1.0) @ self.beta

    @property
    def n_rfs(self) -> int:
        """A single global model."""
        return 1


plugin = LearnerPlugin(
    name="linear",
    summary="global linear RLS baseline with forgetting (thesis 8.5.1)",
    params=LinearParams,
    create=LinearJacobian,
    create_regressor=LinearRegressor,
    local=False,
)
