"""Parameters of the RBFN learner (thesis sections 2.4 and 8.5.2; spec ALGORITHMS.md section 3)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from kinlearn.errors import ConfigError

Placement = Literal["cell", "edge"]
Weighting = Literal["activity", "normalized"]
LocalModel = Literal["constant", "linear"]
Trainer = Literal["rls", "gradient"]
ErrorKind = Literal["local", "global"]
Backend = Literal["numba", "numpy"]


def _bad(field: str, value: object, expected: str) -> ConfigError:
    return ConfigError(f"rbfn parameter {field!r} = {value!r} is invalid: expected {expected}",
                       field=field, value=value, expected=expected)


@dataclass(frozen=True)
class RbfnParams:
    """Parameters of the radial basis function network.

    Kernels act on normalized inputs (joint angles mapped to [0, 1] by their limits, or a
    regressor's input box mapped to [0, 1]): activity phi_r(q) = exp(-|q~ - c_r|^2 / sigma^2).

    Attributes:
        grid: grid points per input dimension k [count]; the network has k^n neurons.
            Thesis 8.5.2: 3 (3^7 = 2187 neurons on the 7-joint arm); Fig. 2.8: 6 (1-D).
        sigma: kernel radius sigma [normalized input units, i.e. fraction of the joint range].
            Thesis 8.5.2: 0.25; Fig. 2.8: 0.2.
        placement: where the k points lie on [0, 1]: ``"cell"`` at cell centres (i + 1/2)/k
            (spec choice), ``"edge"`` at i/(k - 1), the first and last on the range's edges.
            The thesis says only "uniformly distributed".
        delta: RLS initial gain P0 = delta * I [dimensionless]. Thesis: 1000.
        forgetting: RLS forgetting factor lambda in (0, 1] [dimensionless]. Thesis: 1 (none).
            With lambda < 1 each neuron's P is scaled so that trace(P) never exceeds its initial
            trace delta * d (anti wind-up, as in the linear baseline).
        threshold: activity below which a neuron is neither updated nor used in predictions
            [dimensionless, in [0, 1); 0 uses every neuron]. Spec: 1e-3 (the thesis leaves it
            open).
        weighting: sample weight of a neuron's update: ``"activity"`` phi_r (spec) or
            ``"normalized"`` phi_r / sum_s phi_s over the active neurons (the normalized activity
            of thesis eq. 2.27 and Fig. 2.8b).
        normalized: output weighting. True: h = sum phi_r h_r / sum phi_r (thesis eq. 2.23, 8.3).
            False: h = sum phi_r h_r (the unnormalized RBFN; needs ``error="global"``).
        error: what a neuron's update corrects. ``"local"``: its own error y - h_r (each neuron
            fits the samples it sees, weighted; thesis 2.4 on eq. 2.28, and 8.5.2). ``"global"``:
            the network's error y - h, scaled by the neuron's share dh/dh_r (phi_r / sum phi_s,
            or phi_r if unnormalized): the true gradient of the squared output error
            (``trainer="gradient"`` only; ``weighting`` is then unused).
        model: local model. The Jacobian learner needs ``"linear"`` (dq -> dx without intercept,
            thesis 8.1). The regressor takes ``"constant"`` (thesis eq. 2.25, Fig. 2.8) or
            ``"linear"`` (y ~ beta^T [x~ - c_r; 1], centred on the neuron).
        trainer: ``"rls"`` (weighted recursive least squares, thesis 8.5.2) or ``"gradient"``
            (the local delta rule of thesis eq. 2.28, normalized by |u|^2: with a constant model
            theta_r += eta w_r (y - theta_r)).
        learning_rate: eta of the gradient rule, in (0, 1] [dimensionless]. Thesis Fig. 2.8: 0.5.
        backend: ``"numba"`` (compiled per-sample kernels, default) or ``"numpy"`` (vectorized
            NumPy over the active neurons; same results to rounding, slower). The regressor
            always uses NumPy.
        min_experience: neurons updated fewer times than this are left out of the Jacobian's
            weighted mean [samples]; if no active neuron has that experience, every active
            neuron answers (as with 0). 0: every active neuron (thesis 8.5.2 says nothing of
            it). Thesis 8.5.3 excludes XCSF's RFs with fewer than 2n samples from control; -1
            means that, 2n. The Jacobian learner only.

    """

    grid: int = 3
    sigma: float = 0.25
    placement: Placement = "cell"
    delta: float = 1000.0
    forgetting: float = 1.0
    threshold: float = 1e-3
    weighting: Weighting = "activity"
    normalized: bool = True
    error: ErrorKind = "local"
    model: LocalModel = "linear"
    trainer: Trainer = "rls"
    learning_rate: float = 0.5
    backend: Backend = "numba"
    min_experience: int = 0

    def __post_init__(self) -> None:
        if isinstance(self.grid, bool) or not isinstance(self.grid, int) or self.grid < 1:
            raise _bad("grid", self.grid, "an int >= 1 (points per input dimension)")
        if self.placement == "edge" and self.grid < 2:
            raise _bad("grid", self.grid, "an int >= 2 with placement 'edge'")
        if not self.sigma > 0:
            raise _bad("sigma", self.sigma, "a positive radius in normalized input units")
        if self.placement not in ("cell", "edge"):
            raise _bad("placement", self.placement, "'cell' or 'edge'")
        if not self.delta > 0:
            raise _bad("delta", self.delta, "a positive initial RLS gain")
        if not 0.0 < self.forgetting <= 1.0:
            raise _bad("forgetting", self.forgetting, "a value in (0, 1]")
        if not 0.0 <= self.threshold < 1.0:
            raise _bad("threshold", self.threshold, "an activity in [0, 1)")
        if self.weighting not in ("activity", "normalized"):
            raise _bad("weighting", self.weighting, "'activity' or 'normalized'")
        if self.model not in ("constant", "linear"):
            raise _bad("model", self.model, "'constant' or 'linear'")
        if self.trainer not in ("rls", "gradient"):
            raise _bad("trainer", self.trainer, "'rls' or 'gradient'")
        if not 0.0 < self.learning_rate <= 1.0:
            raise _bad("learning_rate", self.learning_rate, "a value in (0, 1]")
        if self.backend not in ("numba", "numpy"):
            raise _bad("backend", self.backend, "'numba' or 'numpy'")
        if (isinstance(self.min_experience, bool) or not isinstance(self.min_experience, int)
                or self.min_experience < -1):
            raise _bad("min_experience", self.min_experience,
                       "an int >= 0 (samples), or -1 for 2n")
        if self.error not in ("local", "global"):
            raise _bad("error", self.error, "'local' or 'global'")
        if self.error == "global" and self.trainer != "gradient":
            raise _bad("error", self.error,
                       "'local' with trainer 'rls' (only the gradient trainer follows the "
                       "network's global error)")
        if not self.normalized and self.error != "global":
            raise _bad("normalized", self.normalized,
                       "True with error 'local' (local models fit the target themselves, so "
                       "their unnormalized sum would be off by sum phi_r)")

    def experience_for(self, n_joints: int) -> int:
        """The experience a neuron needs to enter predictions (``min_experience``; -1: 2n)."""
        return 2 * n_joints if self.min_experience == -1 else self.min_experience

    @property
    def trace_max(self) -> float:
        """Per-dimension bound of trace(P) under forgetting: delta (times d at use); 0 if off."""
        return self.delta if self.forgetting < 1.0 else 0.0
