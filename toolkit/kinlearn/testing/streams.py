"""Seeded sample streams the conformance kit (and benchmarks) learn from."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from kinlearn.jacobian_metrics import relative_error  # noqa: F401 - kinlearn.testing's name
from kinlearn.learning.types import FloatArray, LearnerSpec, Sample


def constant_problem(seed: int = 0, n_joints: int = 3, n_task: int = 2
                     ) -> tuple[LearnerSpec, FloatArray]:
    """A small problem whose Jacobian is the same everywhere: x = J q."""
    rng = np.random.default_rng(seed)
    J = rng.normal(size=(n_task, n_joints))
    spec = LearnerSpec(n_joints, n_task, (-1.0,) * n_joints, (1.0,) * n_joints, seed)
    return spec, J


def constant_stream(spec: LearnerSpec, J: FloatArray, n: int, seed: int = 1,
                    speed: float = 1.0) -> Iterator[Sample]:
    """Samples of x = J q at uniform random q with random joint velocities [rad/s]."""
    rng = np.random.default_rng(seed)
    lo, hi = spec.lower, spec.upper
    for _ in range(n):
        q = rng.uniform(lo, hi)
        dq = rng.normal(scale=speed, size=spec.n_joints)
        yield Sample(q=q, dq=dq, x=J @ q, dx=J @ dq)


class TaskPositions:
    """A task space as :func:`kinematic_stream` reads it: ``position_jacobian(q) -> (x, J)``.

    Args:
        task_kin: a :class:`kinlearn.kinematics.TaskKinematics` (x and J of its task space).
    """

    def __init__(self, task_kin: object) -> None:
        self.task_kin = task_kin

    def position_jacobian(self, q: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Task position x and task Jacobian J at q."""
        _, x, J = self.task_kin.task_jacobian(q)  # type: ignore[attr-defined]
        return x, J


def kinematic_stream(kin: object, spec: LearnerSpec, n: int, seed: int = 1,
                     speed: float = 0.5, box: tuple[FloatArray, FloatArray] | None = None,
                     ) -> Iterator[Sample]:
    """Samples of a robot's true kinematics: uniform random q, dx = J(q) dq exactly.

    Args:
        kin: an object with ``position_jacobian(q) -> (x, J)`` (kinlearn.kinematics.Kinematics,
            or :class:`TaskPositions` of a task space).
        spec: the learning problem (joint limits).
        n: number of samples.
        seed: seed of the stream.
        speed: standard deviation of the joint velocities [rad/s].
        box: (lower, upper) sub-box of the joint limits to draw q from [rad]; default: the limits.
    """
    rng = np.random.default_rng(seed)
    lo, hi = box if box is not None else (spec.lower, spec.upper)
    for _ in range(n):
        q = rng.uniform(lo, hi)
        dq = rng.normal(scale=speed, size=spec.n_joints)
        x, J = kin.position_jacobian(q)  # type: ignore[attr-defined]
        yield Sample(q=q, dq=dq, x=x, dx=J @ dq)

