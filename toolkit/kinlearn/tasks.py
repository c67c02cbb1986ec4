"""Reaching tasks of the thesis protocol (8.3): one generator for test sets and training streams.

Generation (thesis 8.3, Fig. 8.4; ALGORITHMS section 8):

1. The joint box is shrunk by ``border`` (10%) of each joint's range on each side; the first
   posture is drawn uniformly in it.
2. A random joint-space direction (uniform on the sphere) is scaled to ``step_fraction`` (1%)
   of the smallest joint range [rad].
3. The posture is advanced along the direction until the Cartesian displacement of the
   end-effector from the task's start exceeds ``delta_min`` (0.10 m): that posture is the
   task's goal, its point the target, and the next task starts there.
4. When the next increment would leave the shrunk box, a new direction is drawn and the walk
   continues from the current posture (**choice**: the task under way keeps its start, so
   tasks always chain: a task starts where the previous one ended, as continuous goal
   babbling needs).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator
from dataclasses import dataclass

import numba
import numpy as np

from kinlearn.errors import ConfigError, KinlearnError
from kinlearn.kinematics import TaskKinematics
from kinlearn.learning.types import FloatArray

__all__ = ["Task", "TaskStream", "test_set"]


@numba.njit(cache=True)
def _advance(q: FloatArray, d: FloatArray, lo: FloatArray,
             hi: FloatArray) -> tuple[FloatArray, bool]:  # pragma: no cover - compiled
    """Return q + d and whether it leaves the box [lo, hi] (the same IEEE sums as NumPy's q + d)."""
    qn = np.empty_like(q)
    outside = False
    for i in range(q.shape[0]):
        v = q[i] + d[i]
        qn[i] = v
        if v < lo[i] or v > hi[i]:
            outside = True
    return qn, outside


@dataclass(frozen=True)
class Task:
    """One reaching task.

    Attributes:
        q_start: start posture [rad], shape (n,).
        q_goal: a posture that reaches the target (the generator's), shape (n,) [rad].
        p_target: Cartesian target point [m], shape (3,) (the goal test uses it).
        x_target: the target in the task space the tasks were generated for, shape (m,).

    """

    q_start: FloatArray
    q_goal: FloatArray
    p_target: FloatArray
    x_target: FloatArray


class TaskStream:
    """Endless, seeded iterator of chained tasks (see the module docstring).

    Args:
        task_kin: kinematics and task space of the robot.
        seed: seed or ``numpy.random.Generator``.
        delta_min: minimal Cartesian displacement of a task [m].
        border: fraction of each joint range left out on each side.
        step_fraction: increment length as a fraction of the smallest joint range.
        q_start: first posture [rad] (clipped into the shrunk box); default: uniform in it.
        max_increments: increments allowed for one task before giving up (a robot too small
            for delta_min).

    """

    def __init__(self, task_kin: TaskKinematics, *, seed: int | np.random.Generator = 0,
                 delta_min: float = 0.10, border: float = 0.10, step_fraction: float = 0.01,
                 q_start: FloatArray | None = None, max_increments: int = 100_000) -> None:
        if not (math.isfinite(delta_min) and delta_min > 0):
            raise ConfigError(f"task delta_min must be > 0 m, got {delta_min}",
                              field="protocol.task_distance", value=delta_min, expected="> 0 [m]")
        if not 0.0 <= border < 0.5:
            raise ConfigError(f"task border must lie in [0, 0.5), got {border}",
                              field="protocol.task_border", value=border, expected="[0, 0.5)")
        if not 0.0 < step_fraction <= 1.0:
            raise ConfigError(f"task step_fraction must lie in (0, 1], got {step_fraction}",
                              field="protocol.task_step", value=step_fraction,
                              expected="(0, 1]")
        robot = task_kin.robot
        span = robot.upper - robot.lower
        self.task_kin = task_kin
        self.delta_min = float(delta_min)
        self.lower = robot.lower + border * span
        self.upper = robot.upper - border * span
        self.step = step_fraction * float(np.min(span))
        self.max_increments = int(max_increments)
        self.rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
        if q_start is None:
            q = self.rng.uniform(self.lower, self.upper)
        else:
            q = np.clip(np.asarray(q_start, dtype=np.float64), self.lower, self.upper)
        self._q = q
        self._p = task_kin.position(q)
        self._dir = self._direction()

    def _direction(self) -> FloatArray:
        d = np.asarray(self.rng.standard_normal(self._q.shape[0]), dtype=np.float64)
        return d * (self.step / math.sqrt(d.dot(d)))   # np.linalg.norm's own formula

    def __iter__(self) -> Iterator[Task]:
        return self

    def __next__(self) -> Task:
        q0, p0 = self._q, self._p
        q, p = q0, p0
        lo, hi, d2 = self.lower, self.upper, self.delta_min ** 2
        position = self.task_kin.position
        for _ in range(self.max_increments):
            qn, outside = _advance(q, self._dir, lo, hi)   # one compiled call, not three
            if outside:
                self._dir = self._direction()
                continue
            q = qn
            p = position(q)
            e = p - p0
            if e @ e > d2:
                break
        else:
            raise KinlearnError(
                f"{self.task_kin.robot.name}: no task of {self.delta_min} m within "
                f"{self.max_increments} increments; is delta_min larger than the workspace?")
        self._q, self._p = q, p
        return Task(q_start=q0.copy(), q_goal=q.copy(), p_target=p.copy(),
                    x_target=self.task_kin.task_map.map(p))


def test_set(task_kin: TaskKinematics, n: int = 100, seed: int | np.random.Generator = 0,
             **params: object) -> list[Task]:
    """The fixed test set: the first n tasks of ``TaskStream(task_kin, seed=seed, **params)``.

    Args:
        task_kin: kinematics and task space.
        n: number of tasks (thesis 100).
        seed: seed; use one independent of the training stream's.
        **params: further :class:`TaskStream` arguments (delta_min, border, ...).

    """
    return list(itertools.islice(TaskStream(task_kin, seed=seed, **params), n))  # type: ignore[arg-type]


test_set.__test__ = False  # type: ignore[attr-defined]  # not a pytest test when imported
