"""The parameters of LWPR, with the LWPR library's defaults (Klanke, Vijayakumar & Schaal 2008)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from kinlearn.errors import ConfigError


@dataclass(frozen=True)
class LwprParams:
    """Parameters of the LWPR learner.

    Defaults are those of the LWPR library (``lwpr_init_model`` in lwpr.c).
    Distances are measured in normalized input units: for the Jacobian
    learners the normalized joints q~ = (q - lower) / (upper - lower) divided by
    ``norm_in``, for the regressor the raw inputs divided by ``norm_in``.

    Attributes:
        mode: ``"zeroth"`` learns x = f(q) from (q, x) and differentiates the
            prediction (thesis 8.5.4); ``"first"`` activates the RFs with q and
            learns local linear models dq -> dx without intercept (beyond the thesis).
        zeroth_jacobian: zeroth order only: ``"full"`` (default) J is the derivative of
            the weighted prediction, the weights' derivative included; ``"slopes"``: the
            activation-weighted mean of the local models' slopes, the weights' derivative
            left out (beyond the thesis; the first order's rule). Read at every query, so it
            steers the training controller too, and ``--learner-set`` can change it on a
            saved model. Better on the arm7 protocol with narrow RFs (init_D 20-25 in
            radians), worse with wide ones (docs/results/lwpr.md, session 22).
        slopes_D_scale: the kernel that weights the local slopes, as a factor on every RF's
            D: w_k = w((z - c_k)^T (slopes_D_scale D_k) (z - c_k)). 1 (default) is the RF's own
            kernel; 0.5 widens it by sqrt(2), so that J averages the slopes of more RFs. It
            applies where J is the mean of the slopes (``zeroth_jacobian: slopes`` or
            ``mode: first``), only to the Jacobian (RF creation, pruning, the updates and
            the prediction keep D), and needs the Gaussian kernel when it is not 1. Read at
            every query, so it steers the training controller too, and ``--learner-set`` can
            change it on a saved model (beyond the library; docs/results/lwpr.md, session 23).
        init_D: initial distance metric D = init_D * I of a new RF
            [1/normalized input unit^2]; the Gaussian's radius is 1/sqrt(init_D). Library
            default 25; thesis 8.5.4: 27 (on joints normalized to [0, 1], ~2159 RFs); the
            shipped arm7 scenarios: 30 (Cartesian) and 34 (egocentric) on radians, with
            ``slopes_D_scale`` 0.5 (docs/results/lwpr.md).
        init_D_diagonal: optional per-input diagonal of the initial D (same unit);
            overrides ``init_D`` when given (``lwpr_set_init_D_diagonal``).
        init_alpha: initial learning rate of every element of M (D = M^T M)
            [normalized input unit^-1 per unit cost gradient]; library 50, its cross example 250.
        w_gen: a new RF is created when no RF is activated more than this [0..1].
        w_prune: when two RFs are both activated more than this, one is pruned [0..1].
        min_D: lower bound on the diagonal of every RF's distance metric, relative to
            each input's range [1 / input range^2]: D_ii >= min_D / r_i^2, r_i the range of
            input i in the kernel's units (Jacobian learners: the joint's upper - lower
            limit, after ``joint_units`` and ``norm_in``; regressor: the RegressionSpec's
            upper - lower, divided by ``norm_in``). min_D = 1 says an RF's 1-sigma half-width
            1/sqrt(D_ii) along a joint never exceeds that joint's range. Enforced after
            every distance-metric step (a projected gradient step: column i of M is
            scaled so that D_ii reaches the bound, D -> S D S with S diagonal, which keeps
            D = M^T M and, with ``diag_only``, sets M_ii = sqrt(bound)) and on a metric a
            new RF copies from a neighbour. With a full metric the bound is on D_ii, the
            slice of the Gaussian along axis i through its center. 0 (default): no bound,
            the LWPR library's behaviour, in which the penalty term can drive D_ii to 0.
        penalty: weight gamma of the smoothness penalty gamma/n * sum(D_ij^2) in the
            distance-metric cost [output unit^2 * input unit^4].
        update_D: adapt the distance metric by the penalized leave-one-out gradient.
        meta: adapt the learning rates alpha by incremental delta-bar-delta (Sutton 1992).
        meta_rate: step size of the meta learning [dimensionless].
        diag_only: keep M and D diagonal (otherwise full upper-triangular M).
        add_threshold: a PLS projection is added when the residual error ratio of the
            last two projections falls below this [dimensionless].
        init_lambda: initial forgetting factor of the sufficient statistics (0..1].
        final_lambda: forgetting factor reached by annealing (0..1].
        tau_lambda: annealing rate: lambda <- tau lambda + (1 - tau) final_lambda.
        init_S2: initial value of the projected input variances SSs2 (regularizer).
        kernel: ``"gaussian"`` w = exp(-d/2) or ``"bisquare"`` w = (1 - d/4)^2 on d = dx^T D dx.
        cutoff: RFs activated below this are ignored in predictions [0..1]
            (the library's ``lwpr_predict`` cutoff, 0.001 in its examples).
        cutoff_mode: ``"absolute"``: the RFs with w > cutoff, the library's rule (an output
            with none, at a query off the trained region, predicts 0 with a zero Jacobian
            row). ``"relative"``: the RFs with w > cutoff * w_t, w_t the query's largest
            activation of a trustworthy RF of that output (beyond the library): near a
            trained RF (w_t about 1) the same set, elsewhere the same relative truncation
            of the weighted mean instead of none, so the nearest RFs answer.
        norm_in: input normalization: inputs are divided by these (one per input,
            or empty for 1). Units of the (normalized joint or raw) input.
        joint_units: Jacobian learners only: the joint coordinates before ``norm_in``.
            ``"range"``: q~ = (q - lower) / (upper - lower) in [0, 1] (init_D in
            1 / joint range^2); ``"rad"``: q - lower in radians, the LWPR library's
            default (norm_in 1; init_D in 1 / rad^2). See docs/results/lwpr.md for what
            each gives on the protocol's trajectories.
        norm_out: output normalization: outputs are divided by these (one per output,
            or empty for 1) [output unit].
        min_excitation: first-order mode only: samples with |dq| below this [rad/s]
            are skipped (they carry no information on J).
        init_projections: PLS projections of an RF created from init_D; more are added
            by the add_threshold rule. Library: 2 (clamped to [2, n]; 1 for one input,
            the add rule compares the last two projections).
    """

    mode: Literal["zeroth", "first"] = "zeroth"
    zeroth_jacobian: Literal["full", "slopes"] = "full"
    slopes_D_scale: float = 1.0
    init_D: float = 25.0
    init_D_diagonal: tuple[float, ...] = ()
    init_alpha: float = 50.0
    w_gen: float = 0.1
    w_prune: float = 1.0
    min_D: float = 0.0
    penalty: float = 1e-6
    update_D: bool = True
    meta: bool = False
    meta_rate: float = 250.0
    diag_only: bool = True
    add_threshold: float = 0.5
    init_lambda: float = 0.999
    final_lambda: float = 0.99999
    tau_lambda: float = 0.9999
    init_S2: float = 1e-10
    kernel: Literal["gaussian", "bisquare"] = "gaussian"
    cutoff: float = 0.001
    cutoff_mode: Literal["absolute", "relative"] = "absolute"
    norm_in: tuple[float, ...] = ()
    joint_units: Literal["range", "rad"] = "range"
    norm_out: tuple[float, ...] = ()
    min_excitation: float = 1e-9
    init_projections: int = 2

    def __post_init__(self) -> None:
        def bad(name: str, expected: str) -> ConfigError:
            value = getattr(self, name)
            return ConfigError(f"LWPR parameter {name} = {value!r}: expected {expected}",
                               field=name, value=value, expected=expected)

        if self.mode not in ("zeroth", "first"):
            raise bad("mode", "'zeroth' or 'first'")
        if self.zeroth_jacobian not in ("full", "slopes"):
            raise bad("zeroth_jacobian", "'full' or 'slopes'")
        if self.joint_units not in ("range", "rad"):
            raise bad("joint_units", "'range' or 'rad'")
        if self.kernel not in ("gaussian", "bisquare"):
            raise bad("kernel", "'gaussian' or 'bisquare'")
        if not (isinstance(self.slopes_D_scale, (int, float))
                and not isinstance(self.slopes_D_scale, bool)
                and math.isfinite(self.slopes_D_scale) and self.slopes_D_scale > 0):
            raise bad("slopes_D_scale", "a finite number > 0")
        if self.slopes_D_scale != 1.0:
            if self.mode == "zeroth" and self.zeroth_jacobian != "slopes":
                raise bad("slopes_D_scale", "1 unless J is the mean of the slopes "
                                            "(zeroth_jacobian: slopes, or mode: first)")
            if self.kernel != "gaussian":
                raise bad("slopes_D_scale", "1 with the bisquare kernel (other values need "
                                            "the Gaussian)")
        if self.cutoff_mode not in ("absolute", "relative"):
            raise bad("cutoff_mode", "'absolute' or 'relative'")
        for name in ("init_D", "init_alpha", "meta_rate", "init_S2"):
            if not getattr(self, name) > 0:
                raise bad(name, "a positive number")
        if any(not d > 0 for d in self.init_D_diagonal):
            raise bad("init_D_diagonal", "positive numbers")
        for name in ("w_gen", "w_prune", "add_threshold"):
            if not 0 < getattr(self, name) <= 1:
                raise bad(name, "a number in (0, 1]")
        for name in ("init_lambda", "final_lambda", "tau_lambda"):
            if not 0 < getattr(self, name) <= 1:
                raise bad(name, "a number in (0, 1]")
        if self.penalty < 0:
            raise bad("penalty", "a number >= 0")
        if not self.min_D >= 0:
            raise bad("min_D", "a number >= 0")
        if not 0 <= self.cutoff < 1:
            raise bad("cutoff", "a number in [0, 1)")
        if self.init_projections < 1:
            raise bad("init_projections", "a positive integer")
        if self.min_excitation < 0:
            raise bad("min_excitation", "a number >= 0")
        for name in ("norm_in", "norm_out"):
            if any(not v > 0 for v in getattr(self, name)):
                raise bad(name, "positive numbers (or an empty list for 1)")
