"""XCSF parameters (thesis ch. 4-6 and 8.5.3; spec ALGORITHMS.md section 4) and their packed form.

Every field of :class:`XcsfParams` has the thesis default. Inputs (joint angles or
function inputs) are matched in normalized coordinates, the unit box [0, 1]^n, so
every radius below is in normalized units (a fraction of the input range).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from kinlearn.learning import FloatArray

# Indices into the packed float64 parameter vector the compiled kernels read.
EPS0 = 0
ALPHA = 1
NU = 2
BETA = 3
DELTA_DEL = 4
THETA_GA = 5
THETA_DEL = 6
THETA_SUB = 7
TAU = 8
CHI = 9
MU = 10
CENTER_STEP = 11
RADIUS_FACTOR = 12
ANGLE_STEP = 13
ROTATE = 14
R_COVER_MIN = 15
R_COVER_MAX = 16
COVER_SPHERE = 17
R_MIN = 18
R_MAX = 19
RLS_DELTA = 20
RLS_LAMBDA = 21
P_GUIDED = 22
GUIDED_CAP = 23
GUIDED_COND = 24
GA_SUBSUME = 25
SUBSUME_IN_M = 26
N_MAX = 27
F_INIT = 28
E_INIT = 29
F_REDUCTION = 30
E_REDUCTION = 31
CONDENSING = 32
COVER_ROTATE = 33
CHILD_GAIN_RESET = 34
INTERCEPT = 35
SUBSUME_AXES = 36
POSTERIOR = 37
CENTERED = 38
N_PACKED = 39


@dataclass(frozen=True)
class XcsfParams:
    """Parameters of XCSF. Defaults: thesis 6.2 (function approximation) unless noted.

    Attributes:
        n_max: maximal population size N, the sum of numerosities [micro-classifiers];
            thesis 6.2: 6400, thesis 8.5.3 (arm7): 5500.
        eps0: target error epsilon_0 below which an RF is accurate [output units; Jacobian
            mode: task units per second, the mean absolute error of dx]; thesis 6.2: 0.01.
        alpha: accuracy scale alpha for inaccurate RFs [-]; 1.
        nu: accuracy exponent nu [-]; 5.
        beta: learning rate beta of error, match-set size and fitness [-]; 0.1.
        error_estimate: which error of the local model on the current sample feeds the
            error estimate epsilon: "a-priori" (spec: before the RLS update) or
            "a-posteriori" (the thesis' Java implementation: after the update, which
            is smaller, so RFs look more accurate than they are).
        delta_del: fraction delta of the mean fitness below which an experienced RF's
            deletion vote is raised [-]; 0.1.
        theta_ga: GA threshold theta_GA: mean time since the last GA in the match set
            [learning iterations]; 50 (200 on trajectories, thesis 8.5.3).
        theta_del: experience above which fitness enters the deletion vote [samples]; 20.
        theta_sub: experience needed to subsume [samples]; 20.
        tournament: relative tournament size tau in (0, 1] [-]; 0.4.
        crossover: probability chi of uniform crossover [-]; 1.
        mutation: per-allele mutation probability mu [-]; -1 means 1/l with
            l = n(n+3)/2 alleles (2n without rotation), e.g. 1/35 for n = 7.
        center_step: a mutated center moves by U(-a, a) * sigma_i along the RF's i-th
            principal axis, a = center_step [-]; 1 (thesis implementation; spec: 0.5).
        radius_factor: a mutated radius is, with equal chance, enlarged by a factor
            U[1, f) or shrunk by a factor U(1/f, 1], f = radius_factor [-]; 2 (thesis
            implementation: between half and twice the radius).
        angle_step: a mutated rotation angle moves by U(-a, a) [rad]; pi/4 (thesis
            implementation: at most 45 degrees; spec: pi/8).
        rotate: rotating hyperellipsoids (True) or axis-parallel ones (False).
        cover_radius_min: lower bound of covering radii [normalized units]; 0.1
            (thesis 6.2: U[0.1, 1); thesis 8.5.3: 0.3 fixed, i.e. min = max = 0.3).
        cover_radius_max: upper bound of covering radii [normalized units]; 1.0.
        cover_sphere: covering RFs are spheres (one radius drawn for all axes) rather
            than ellipsoids with one draw per axis (thesis implementation). With
            cover_radius_min = cover_radius_max (thesis 8.5.3: 0.3) both are spheres.
        cover_rotate: covering RFs get uniformly random rotation angles (the thesis'
            Java implementation) instead of V = I (spec). Random initial orientations let
            plain XCSF find oblique structure by chance (see docs/results/xcsf.md).
        radius_min: smallest radius mutation may produce [normalized units]; 0.001.
        radius_max: largest radius [normalized units]; -1 means sqrt(n), the diagonal of
            the unit box (beyond it an axis is effectively unbounded).
        rls_delta: initial RLS gain P0 = delta * I [-]; 1000.
        rls_forgetting: RLS forgetting factor lambda in (0, 1] [-]; 1 (none).
        centered_models: regression mode: each RF's linear model is taken relative to
            its center, y = a^T (x - c) + b (the thesis' Java implementation). The RLS gain
            then starts as P0 = delta I in these coordinates, and a child whose center
            moves (mutation, crossover) keeps its parent's slopes and value at the center;
            crossover averages the centered models. False (default, the spec):
            y = beta^T [x; 1] with P0 = delta I. No effect in Jacobian mode (no
            intercept).
        offspring_gain_reset: offspring copy the parent's coefficients but start with the
            gain P0 (thesis implementation); False copies the parent's gain too.
        guided_prob: probability of guided mutation instead of regular mutation (thesis
            6.2) [-]; 0 (plain XCSF), 0.5 in the thesis' guided runs.
        guided_history: K, the number of recent samples each RF stores for guided mutation
            [samples]; 100. Storage is allocated only if guided_prob > 0, and then it must be
            > 0 (with fewer than n + 1 stored samples an RF's child is mutated regularly).
        guided_weight_cap: upper bound of the sample weight w_k = (eps0 / e_k)^2 [-]; 1
            (**choice**: every sample within the target error weighs the same, as XCSF's
            accuracy is flat below eps0; the reshaping then stops at the accuracy the
            system asks for instead of over-specializing).
        guided_min_ratio: guided mutation falls back to regular mutation when the smallest
            eigenvalue of the weighted covariance is below this fraction of the largest [-].
        ga_subsumption: offspring may be subsumed by an accurate, experienced RF that
            contains them (thesis 4.5.1).
        subsume_in_match_set: besides the parents, any RF of the match set may subsume.
        subsumption_test: how "B contains the offspring A" is decided. "sufficient"
            (spec): |d| + sigma_max(T) <= 1, which proves containment. "axes" (the
            thesis' Java implementation): the 2n endpoints c_A +- sigma_i v_i of A's
            principal axes lie in B; looser, since an ellipsoid can bulge out between
            its axis endpoints.
        fitness_init: fitness of a covering RF [-]; 0.01.
        error_init: prediction error of a covering RF [output units]; 0.
        fitness_reduction: an offspring's fitness is this fraction of its parent's
            micro-classifier fitness [-]; 0.1.
        error_reduction: an offspring's error is this fraction of its parent's [-]; 1.
        condense_after: from this many learning iterations on, condensation runs:
            crossover and mutation are off, the GA only reproduces (thesis 4.5.2);
            thesis 8.5.3: 95% of training. 0 disables it [learning iterations].
        reset_gain_at_condensation: reset every RF's RLS gain to P0 when condensation
            starts (as the thesis' Java implementation does by default).
        compact_at: run greedy compaction (thesis 4.5.2) once when this many learning
            iterations are reached; 0 disables it [learning iterations].
        closest_match: at query time an empty match set falls back to the nearest RF by
            its ellipsoidal distance (closest-classifier matching).
        closest_k: once condensation runs, a query's match set is the nearest RFs by
            ellipsoidal distance (those with the query's experience), taken until their
            numerosities reach this many micro-classifiers, whether or not they contain the
            input [micro-classifiers]. The thesis' Java XCSF does this from the start of
            condensation by default (compaction type 1, numClosestMatch 20), for matching in
            general; here only for queries (predictions and Jacobians), learning keeps the
            threshold matching. 0 (default, the spec): threshold matching at query time too.
        hole_k: where threshold matching finds no RF with the query's experience (a hole),
            the query's model is the fitness-weighted mean of the nearest such RFs by
            ellipsoidal distance, taken until their numerosities reach this many, instead of
            the single nearest RF: the Java XCSF's closest-classifier matching
            (numClosestMatch 20), used only in the holes; threshold matching elsewhere, for
            predictions and Jacobians, from the start (``closest_k``, once condensation runs,
            takes precedence). 0 (default, the spec): the nearest RF [micro-classifiers].
        hole_sigma: in a hole (as for ``hole_k``), the query's model is the mean of every RF
            with the query's experience, each weighted by its fitness times
            exp(-|x - c|^2 / hole_sigma^2), c its centre: the RBFN's Gaussian kernel (thesis
            2.4; the RBFN's radius in thesis 8.5.2 is 0.25), so that a query between RFs mixes its
            neighbours by distance. Threshold matching elsewhere, from the start (``closest_k``
            takes precedence once condensation runs). 0 (default, the spec): the nearest RF
            [normalized input units, i.e. fractions of the input range].
        control_min_experience: RFs with fewer samples are left out of the Jacobian
            prediction (thesis 8.5.3: 2n = 14 for n = 7) [samples]; -1 means 2n.
    """

    n_max: int = 6400
    eps0: float = 0.01
    alpha: float = 1.0
    nu: float = 5.0
    beta: float = 0.1
    error_estimate: Literal["a-priori", "a-posteriori"] = "a-priori"
    delta_del: float = 0.1
    theta_ga: int = 50
    theta_del: int = 20
    theta_sub: int = 20
    tournament: float = 0.4
    crossover: float = 1.0
    mutation: float = -1.0
    center_step: float = 1.0
    radius_factor: float = 2.0
    angle_step: float = math.pi / 4
    rotate: bool = True
    cover_radius_min: float = 0.1
    cover_radius_max: float = 1.0
    cover_sphere: bool = False
    cover_rotate: bool = True
    radius_min: float = 0.001
    radius_max: float = -1.0
    rls_delta: float = 1000.0
    rls_forgetting: float = 1.0
    centered_models: bool = False
    offspring_gain_reset: bool = True
    guided_prob: float = 0.0
    guided_history: int = 100
    guided_weight_cap: float = 1.0
    guided_min_ratio: float = 1e-8
    ga_subsumption: bool = True
    subsume_in_match_set: bool = True
    subsumption_test: Literal["sufficient", "axes"] = "sufficient"
    fitness_init: float = 0.01
    error_init: float = 0.0
    fitness_reduction: float = 0.1
    error_reduction: float = 1.0
    condense_after: int = 0
    reset_gain_at_condensation: bool = False
    compact_at: int = 0
    closest_match: bool = True
    closest_k: int = 0
    hole_k: int = 0
    hole_sigma: float = 0.0
    control_min_experience: int = -1

    def __post_init__(self) -> None:
        def need(ok: bool, name: str, expected: str) -> None:
            if not ok:
                raise ValueError(f"{name} = {getattr(self, name)!r}: expected {expected}")

        need(self.n_max >= 1, "n_max", "an integer >= 1")
        need(self.eps0 > 0, "eps0", "> 0")
        need(self.alpha > 0, "alpha", "> 0")
        need(self.nu >= 0, "nu", ">= 0")
        need(0 < self.beta <= 1, "beta", "a value in (0, 1]")
        need(self.error_estimate in ("a-priori", "a-posteriori"), "error_estimate",
             "'a-priori' or 'a-posteriori'")
        need(self.delta_del >= 0, "delta_del", ">= 0")
        need(self.theta_ga >= 0, "theta_ga", ">= 0")
        need(self.theta_del >= 0, "theta_del", ">= 0")
        need(self.theta_sub >= 0, "theta_sub", ">= 0")
        need(0 < self.tournament <= 1, "tournament", "a value in (0, 1]")
        need(0 <= self.crossover <= 1, "crossover", "a probability in [0, 1]")
        need(self.mutation == -1.0 or 0 <= self.mutation <= 1, "mutation",
             "a probability in [0, 1] or -1 (1/l)")
        need(self.center_step >= 0, "center_step", ">= 0")
        need(self.radius_factor >= 1, "radius_factor", ">= 1")
        need(self.angle_step >= 0, "angle_step", ">= 0")
        need(0 < self.cover_radius_min <= self.cover_radius_max, "cover_radius_min",
             "0 < cover_radius_min <= cover_radius_max")
        need(self.radius_min > 0, "radius_min", "> 0")
        need(self.radius_max == -1.0 or self.radius_max >= self.radius_min, "radius_max",
             "-1 (sqrt(n)) or >= radius_min")
        need(self.rls_delta > 0, "rls_delta", "> 0")
        need(0 < self.rls_forgetting <= 1, "rls_forgetting", "a value in (0, 1]")
        need(0 <= self.guided_prob <= 1, "guided_prob", "a probability in [0, 1]")
        need(self.guided_history >= 0, "guided_history", ">= 0")
        need(self.guided_prob == 0 or self.guided_history > 0, "guided_history",
             "> 0 when guided_prob > 0 (guided mutation needs stored samples)")
        need(self.guided_weight_cap > 0, "guided_weight_cap", "> 0")
        need(0 <= self.guided_min_ratio < 1, "guided_min_ratio", "a value in [0, 1)")
        need(self.subsumption_test in ("sufficient", "axes"), "subsumption_test",
             "'sufficient' or 'axes'")
        need(self.fitness_init > 0, "fitness_init", "> 0")
        need(self.error_init >= 0, "error_init", ">= 0")
        need(0 < self.fitness_reduction <= 1, "fitness_reduction", "a value in (0, 1]")
        need(self.error_reduction >= 0, "error_reduction", ">= 0")
        need(self.condense_after >= 0, "condense_after", ">= 0 (0 disables it)")
        need(self.compact_at >= 0, "compact_at", ">= 0 (0 disables it)")
        need(self.control_min_experience >= -1, "control_min_experience", ">= 0 or -1 (2n)")
        need(self.closest_k >= 0, "closest_k", "an integer >= 0 (micro-classifiers; 0: off)")
        need(self.hole_k >= 0, "hole_k", "an integer >= 0 (micro-classifiers; 0: the nearest RF)")
        need(self.hole_k == 0 or self.closest_match, "hole_k",
             "0 when closest_match is false (hole_k replaces its nearest-RF fallback)")
        need(self.hole_sigma >= 0 and math.isfinite(self.hole_sigma), "hole_sigma",
             "a finite radius >= 0 (normalized input units; 0: the nearest RF)")
        need(self.hole_sigma == 0 or self.closest_match, "hole_sigma",
             "0 when closest_match is false (hole_sigma replaces its nearest-RF fallback)")
        need(self.hole_sigma == 0 or self.hole_k == 0, "hole_sigma",
             "0 when hole_k > 0 (one rule for the holes)")

    def n_alleles(self, n: int) -> int:
        """Number of mutable alleles l of an RF in n input dimensions."""
        return n * (n + 3) // 2 if self.rotate else 2 * n

    def history_size(self) -> int:
        """K actually allocated: guided_history if guided mutation is on, else 0."""
        return self.guided_history if self.guided_prob > 0 else 0

    def min_control_experience(self, n: int) -> int:
        """Experience an RF needs to enter the Jacobian prediction."""
        return 2 * n if self.control_min_experience < 0 else self.control_min_experience


def pack(params: XcsfParams, n: int, intercept: int = -1) -> FloatArray:
    """The float64 vector of runtime constants the compiled kernels read (see the indices).

    Args:
        params: the parameters.
        n: input dimension.
        intercept: index of the constant regressor in u (regression mode), -1 if none.
    """
    p = np.zeros(N_PACKED)
    p[EPS0] = params.eps0
    p[ALPHA] = params.alpha
    p[NU] = params.nu
    p[BETA] = params.beta
    p[DELTA_DEL] = params.delta_del
    p[THETA_GA] = params.theta_ga
    p[THETA_DEL] = params.theta_del
    p[THETA_SUB] = params.theta_sub
    p[TAU] = params.tournament
    p[CHI] = params.crossover
    p[MU] = 1.0 / params.n_alleles(n) if params.mutation < 0 else params.mutation
    p[CENTER_STEP] = params.center_step
    p[RADIUS_FACTOR] = params.radius_factor
    p[ANGLE_STEP] = params.angle_step
    p[ROTATE] = 1.0 if params.rotate else 0.0
    p[R_COVER_MIN] = params.cover_radius_min
    p[R_COVER_MAX] = params.cover_radius_max
    p[COVER_SPHERE] = 1.0 if params.cover_sphere else 0.0
    p[R_MIN] = params.radius_min
    p[R_MAX] = math.sqrt(n) if params.radius_max < 0 else params.radius_max
    p[RLS_DELTA] = params.rls_delta
    p[RLS_LAMBDA] = params.rls_forgetting
    p[P_GUIDED] = params.guided_prob if params.history_size() > 0 else 0.0
    p[GUIDED_CAP] = params.guided_weight_cap
    p[GUIDED_COND] = params.guided_min_ratio
    p[GA_SUBSUME] = 1.0 if params.ga_subsumption else 0.0
    p[SUBSUME_IN_M] = 1.0 if params.subsume_in_match_set else 0.0
    p[N_MAX] = params.n_max
    p[F_INIT] = params.fitness_init
    p[E_INIT] = params.error_init
    p[F_REDUCTION] = params.fitness_reduction
    p[E_REDUCTION] = params.error_reduction
    p[CONDENSING] = 0.0
    p[COVER_ROTATE] = 1.0 if params.cover_rotate and params.rotate else 0.0
    p[CHILD_GAIN_RESET] = 1.0 if params.offspring_gain_reset else 0.0
    p[INTERCEPT] = intercept
    p[SUBSUME_AXES] = 1.0 if params.subsumption_test == "axes" else 0.0
    p[POSTERIOR] = 1.0 if params.error_estimate == "a-posteriori" else 0.0
    p[CENTERED] = 1.0 if params.centered_models and intercept >= 0 else 0.0
    return p
