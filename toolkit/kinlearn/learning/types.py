"""Data types and protocols of the learner plugin contract (see docs/writing-a-plugin.md)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numba
import numpy as np
from numpy.typing import NDArray

from kinlearn.errors import NotWithinLimitsError, SampleError, ShapeError

FloatArray = NDArray[np.float64]


@numba.njit(cache=True)
def _finite(v: FloatArray) -> bool:  # pragma: no cover - compiled
    for i in range(v.shape[0]):
        if not math.isfinite(v[i]):
            return False
    return True


@numba.njit(cache=True)
def _all_finite(q: FloatArray, dq: FloatArray, x: FloatArray,
                dx: FloatArray) -> bool:  # pragma: no cover - compiled
    """True if every entry of the four vectors is finite (~1 us; four NumPy sums cost ~10)."""
    return _finite(q) and _finite(dq) and _finite(x) and _finite(dx)


MAX_MAGNITUDE = 1e100
"""Largest |entry| a sample may hold. No physical velocity or position comes near it; beyond
it the squares and products of a learner's statistics overflow (``1e100 ** 2`` times a
covariance still fits a float64, ``1e200 ** 2`` does not)."""


@numba.njit(cache=True)
def _bounded(v: FloatArray) -> bool:  # pragma: no cover - compiled
    for i in range(v.shape[0]):
        if not abs(v[i]) <= MAX_MAGNITUDE:   # also False for NaN
            return False
    return True


@numba.njit(cache=True)
def _far_joint(q: FloatArray, lower: FloatArray,
               upper: FloatArray) -> int:  # pragma: no cover - compiled
    """The first joint not within one joint range of the joint box (NaN too), else -1.

    The box widened by its range on each side, (lower - range, upper + range): no model was
    learned beyond it (a sample or query from another robot, or a unit error).
    """
    for i in range(q.shape[0]):
        r = upper[i] - lower[i]
        if not (lower[i] - r <= q[i] <= upper[i] + r):   # also True for NaN
            return i
    return -1


@numba.njit(cache=True)
def _sample_fault(q: FloatArray, dq: FloatArray, x: FloatArray, dx: FloatArray,
                  lower: FloatArray, upper: FloatArray) -> int:  # pragma: no cover - compiled
    """What is wrong with a sample, as a code.

    0: fine; 1: a non-finite entry; 2: an entry above MAX_MAGNITUDE; 3 + i: q[i] further than
    one joint range outside the joint box (lower - range, upper + range).
    """
    if not _all_finite(q, dq, x, dx):
        return 1
    if not (_bounded(q) and _bounded(dq) and _bounded(x) and _bounded(dx)):
        return 2
    i = _far_joint(q, lower, upper)
    return 0 if i < 0 else 3 + i


def check_sample(sample: Sample, spec: LearnerSpec, owner: str = "learner") -> None:
    """Refuse a sample no model should learn, before anything changes (about 1 us, compiled).

    Refused: a non-finite entry; an entry whose magnitude exceeds :data:`MAX_MAGNITUDE`; a
    joint angle further than one joint range outside the spec's limits (a sample from some
    other robot or a unit error: normalized it lies outside [-1, 2]). Sizes are the caller's
    check. Plugins may call it in their own ``learn`` (the toolkit's wrapper always does).

    Raises:
        kinlearn.errors.SampleError: naming ``owner``, what is wrong and the sample.
    """
    code = _sample_fault(sample.q, sample.dq, sample.x, sample.dx, spec.lower_array,
                         spec.upper_array)
    if code == 0:
        return
    if code == 1:
        why = "a non-finite entry"
    elif code == 2:
        why = f"an entry of magnitude above {MAX_MAGNITUDE:g}"
    else:
        i = code - 3
        lo, hi = spec.joint_lower[i], spec.joint_upper[i]
        why = (f"joint {i} at {sample.q[i]:.6g} rad, more than one range outside its limits "
               f"[{lo:.6g}, {hi:.6g}]")
    raise SampleError(f"{owner}: sample refused ({why}), the model is unchanged: {sample}")


def check_query(q: FloatArray, spec: LearnerSpec, owner: str = "learner") -> None:
    """Refuse a Jacobian query at a non-finite q, or one far outside the spec's limits.

    Far: further than one joint range outside them; no model was learned there (a query from
    another robot, or a unit error). ``q`` is a float64 vector of ``spec.n_joints`` entries
    (the caller's check).

    Raises:
        kinlearn.errors.NotWithinLimitsError: naming the joint (``q[i]``), its value and limits.
    """
    i = _far_joint(q, spec.lower_array, spec.upper_array)
    if i < 0:
        return
    raise NotWithinLimitsError(f"q[{i}]", float(q[i]), spec.joint_lower[i], spec.joint_upper[i],
                               f"{owner}: a Jacobian query must be finite and at most one joint "
                               "range outside the limits")


def _vector(name: str, value: object, size: int | None = None) -> FloatArray:
    arr = np.asarray(value, dtype=np.float64).reshape(-1)
    if size is not None and arr.shape[0] != size:
        raise ShapeError(f"{name} must have {size} entries, got {arr.shape[0]}")
    return arr


@dataclass(frozen=True)
class Sample:
    """One observation of the velocity kinematics.

    At configuration ``q`` [rad] the joint velocity ``dq`` [rad/s] moved the
    task position ``x`` (task units, e.g. m) with velocity ``dx`` [task units/s].
    For the first-order (Jacobian) problem ``dx ~= J(q) dq``.

    Raises:
        kinlearn.errors.SampleError: q and dq (or x and dx) of different lengths (a
            ``ValueError``).
    """

    q: FloatArray
    dq: FloatArray
    x: FloatArray
    dx: FloatArray

    def __post_init__(self) -> None:
        for name in ("q", "dq", "x", "dx"):
            object.__setattr__(self, name, _vector(name, getattr(self, name)))
        if self.q.shape != self.dq.shape:
            raise SampleError(f"Sample: q and dq differ in length: {self.q.shape[0]} vs "
                              f"{self.dq.shape[0]}")
        if self.x.shape != self.dx.shape:
            raise SampleError(f"Sample: x and dx differ in length: {self.x.shape[0]} vs "
                              f"{self.dx.shape[0]}")

    def is_finite(self) -> bool:
        """True if every entry of q, dq, x and dx is finite."""
        return bool(_all_finite(self.q, self.dq, self.x, self.dx))


@dataclass(frozen=True)
class LearnerSpec:
    """What a Jacobian learner is asked to learn.

    Attributes:
        n_joints: number of joints n (columns of J).
        n_task: task-space dimension m (rows of J).
        joint_lower: lower joint limits [rad], shape (n,).
        joint_upper: upper joint limits [rad], shape (n,).
        seed: seed of every random choice the learner makes.
        periodic: per task coordinate, whether it is an angle modulo 2 pi (the task map's
            ``periodic``, e.g. the egocentric horizontal angle); empty: none is. A sample's
            ``dx`` is already the short way round; its ``x`` holds such a coordinate in
            [-pi, pi), so it jumps by 2 pi across the branch cut, and a learner that regresses
            x itself (zeroth order) has to take that into account.
    """

    n_joints: int
    n_task: int
    joint_lower: tuple[float, ...]
    joint_upper: tuple[float, ...]
    seed: int = 0
    periodic: tuple[bool, ...] = ()

    def __post_init__(self) -> None:
        lo = tuple(float(v) for v in np.asarray(self.joint_lower, dtype=float).reshape(-1))
        hi = tuple(float(v) for v in np.asarray(self.joint_upper, dtype=float).reshape(-1))
        object.__setattr__(self, "joint_lower", lo)
        object.__setattr__(self, "joint_upper", hi)
        if len(lo) != self.n_joints or len(hi) != self.n_joints:
            raise ValueError(
                f"joint_lower/joint_upper need {self.n_joints} entries, got {len(lo)}/{len(hi)}"
            )
        if not all(h > low for low, h in zip(lo, hi)):
            raise ValueError(f"every joint_upper must exceed joint_lower: {lo} vs {hi}")
        flags = tuple(bool(b) for b in np.asarray(self.periodic, dtype=bool).reshape(-1))
        if flags and len(flags) != self.n_task:
            raise ValueError(f"periodic needs n_task = {self.n_task} entries (or none), "
                             f"got {len(flags)}: {self.periodic!r}")
        object.__setattr__(self, "periodic", flags if any(flags) else ())
        object.__setattr__(self, "_lower", np.array(lo))
        object.__setattr__(self, "_upper", np.array(hi))

    @property
    def lower_array(self) -> FloatArray:
        """joint_lower as an array [rad] (read-only use)."""
        return self._lower  # type: ignore[attr-defined, no-any-return]

    @property
    def upper_array(self) -> FloatArray:
        """joint_upper as an array [rad] (read-only use)."""
        return self._upper  # type: ignore[attr-defined, no-any-return]

    def is_periodic(self, i: int) -> bool:
        """Whether task coordinate ``i`` is an angle modulo 2 pi."""
        return bool(self.periodic) and self.periodic[i]

    @property
    def lower(self) -> FloatArray:
        """Lower joint limits as an array [rad]."""
        return np.array(self.joint_lower)

    @property
    def upper(self) -> FloatArray:
        """Upper joint limits as an array [rad]."""
        return np.array(self.joint_upper)

    def normalize(self, q: FloatArray) -> FloatArray:
        """Map joint angles to the unit box: (q - lower) / (upper - lower)."""
        lo = self.lower
        return (np.asarray(q, dtype=float) - lo) / (self.upper - lo)


@dataclass(frozen=True)
class RegressionSpec:
    """What a regressor is asked to learn: f: [lower, upper] in R^n_in -> R^n_out."""

    n_in: int
    n_out: int
    lower: tuple[float, ...] = field(default=())
    upper: tuple[float, ...] = field(default=())
    seed: int = 0

    def __post_init__(self) -> None:
        lo = tuple(float(v) for v in np.asarray(self.lower or [0.0] * self.n_in, float).ravel())
        hi = tuple(float(v) for v in np.asarray(self.upper or [1.0] * self.n_in, float).ravel())
        if len(lo) != self.n_in or len(hi) != self.n_in:
            raise ValueError(f"lower/upper need {self.n_in} entries, got {len(lo)}/{len(hi)}")
        object.__setattr__(self, "lower", lo)
        object.__setattr__(self, "upper", hi)

    def check_input(self, x: FloatArray, owner: str = "regressor") -> FloatArray:
        """``x`` as a float64 vector of n_in entries (a query; NaN is passed on).

        Raises:
            kinlearn.errors.ShapeError: another number of entries (a ``ValueError``).
        """
        v = np.asarray(x, dtype=np.float64).reshape(-1)
        if v.shape[0] != self.n_in:
            raise ShapeError(f"{owner}: x has {v.shape[0]} entries, expected n_in = {self.n_in}")
        return v

    def check_sample(self, x: FloatArray, y: FloatArray,
                     owner: str = "regressor") -> tuple[FloatArray, FloatArray]:
        """``(x, y)`` as float64 vectors of n_in and n_out entries, both finite.

        A regressor calls it before it changes anything, so that a rejected sample leaves
        the model as it was.

        Raises:
            kinlearn.errors.ShapeError: another number of entries (a ``ValueError``).
            kinlearn.errors.SampleError: a non-finite value (a ``ValueError``).
        """
        v = self.check_input(x, owner)
        w = np.asarray(y, dtype=np.float64).reshape(-1)
        if w.shape[0] != self.n_out:
            raise ShapeError(f"{owner}: y has {w.shape[0]} entries, expected n_out = {self.n_out}")
        if not (np.isfinite(v).all() and np.isfinite(w).all()):
            raise SampleError(f"{owner}: non-finite sample rejected (x = {v}, y = {w})")
        return v, w

    def check_batch(self, X: FloatArray, Y: FloatArray,
                    owner: str = "regressor") -> tuple[FloatArray, FloatArray]:
        """``(X, Y)`` as C-ordered float64 arrays (N, n_in) and (N, n_out), all finite.

        Every row is checked before the first is learned.

        Raises:
            kinlearn.errors.ShapeError: other shapes (a ``ValueError``).
            kinlearn.errors.SampleError: a non-finite value, its row named (a ``ValueError``).
        """
        A = np.ascontiguousarray(X, dtype=np.float64)
        B = np.ascontiguousarray(Y, dtype=np.float64)
        if A.ndim == 1 and self.n_in == 1:
            A = A.reshape(-1, 1)
        if B.ndim == 1 and self.n_out == 1:
            B = B.reshape(-1, 1)
        if A.ndim != 2 or A.shape[1] != self.n_in or B.shape != (A.shape[0], self.n_out):
            raise ShapeError(f"{owner}: X has shape {A.shape} and Y {B.shape}, expected "
                             f"(N, {self.n_in}) and (N, {self.n_out})")
        bad = ~(np.isfinite(A).all(axis=1) & np.isfinite(B).all(axis=1))
        if bad.any():
            raise SampleError(f"{owner}: non-finite sample in row {int(np.argmax(bad))} "
                              "rejected; nothing was learned")
        return A, B


@runtime_checkable
class JacobianLearner(Protocol):
    """An online learner of J(q). Built by a plugin's ``create(spec, params)``."""

    def learn(self, sample: Sample) -> None:
        """Update the model with one sample (raise ValueError and change nothing if invalid)."""

    def jacobian(self, q: FloatArray) -> FloatArray:
        """Predicted Jacobian at q, shape (n_task, n_joints)."""

    @property
    def n_rfs(self) -> int:
        """Number of receptive fields (local models) in use; 1 for a global model."""

    def get_state(self) -> dict[str, FloatArray]:
        """All learned state as a flat dict of NumPy arrays (no objects)."""

    def set_state(self, state: dict[str, FloatArray]) -> None:
        """Restore the state returned by :meth:`get_state`."""


@runtime_checkable
class Regressor(Protocol):
    """An online function approximator y = f(x) (thesis Parts I-II)."""

    def learn_one(self, x: FloatArray, y: FloatArray) -> None:
        """Update with one input/output pair."""

    def predict_one(self, x: FloatArray) -> FloatArray:
        """Prediction at x, shape (n_out,)."""

    @property
    def n_rfs(self) -> int:
        """Number of receptive fields in use."""
