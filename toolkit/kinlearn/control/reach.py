"""The Drake-free reaching loop: start posture, target, Jacobian, controller -> trajectory.

Per step k = 0, 1, ... (plant: the kinematic integrator of DESIGN.md):

1. stop if the Cartesian distance |p - p*| < goal_threshold (reached) or k = step_limit;
2. J = jacobian(q); dx* = desired_velocity(x, x*, t = (k + 1) dt) (the speed of the profile at
   the end of the step, so the first step already moves); a periodic task coordinate (the
   egocentric horizontal angle) goes the short way round: x* is moved by whole turns to within
   pi of x (:func:`kinlearn.taskspace.nearest_target`);
3. dq = controller.step(J, dx*, q, dt); q <- clip(q + dq dt, lower, upper);
4. p, x of the new posture; ``on_step(q_prev, q, x_prev, x, p)``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from kinlearn.control._numba import njit
from kinlearn.control.factory import Controller
from kinlearn.control.profile import VelocityProfile
from kinlearn.kinematics import TaskKinematics
from kinlearn.learning.types import FloatArray
from kinlearn.metrics import task_metrics
from kinlearn.tasks import Task
from kinlearn.taskspace import nearest_target, periodic_flags

__all__ = ["DEFAULT_PROFILE", "OnStep", "ReachResult", "reach"]

DEFAULT_PROFILE = VelocityProfile()
"""The thesis profile: 0.30 m/s, 0.60 m/s^2."""

OnStep = Callable[[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray], None]
"""on_step(q_prev, q, x_prev, x, p): called after every step (e.g. to learn)."""


@njit
def _command(x: FloatArray, x_t: FloatArray, t: float, v_max: float, accel: float, dt: float,
             dx: FloatArray) -> None:
    """Dx <- the desired velocity of :func:`~kinlearn.control.desired_velocity` (with dt)."""
    d2 = 0.0
    for i in range(x.shape[0]):
        d2 += (x_t[i] - x[i]) ** 2
    d = math.sqrt(d2)
    if d == 0.0:
        for i in range(x.shape[0]):
            dx[i] = 0.0
        return
    s = min(v_max, accel * max(t, 0.0), math.sqrt(2.0 * accel * d), d / dt)
    for i in range(x.shape[0]):
        dx[i] = (x_t[i] - x[i]) * (s / d)


@njit
def _integrate(q: FloatArray, dq: FloatArray, dt: float, lower: FloatArray, upper: FloatArray,
               q_new: FloatArray) -> None:
    """q_new <- clip(q + dq dt, lower, upper)."""
    for i in range(q.shape[0]):
        q_new[i] = min(max(q[i] + dq[i] * dt, lower[i]), upper[i])


@njit
def _dist2(p: FloatArray, p_t: FloatArray) -> float:
    """|p - p_t|^2."""
    s = 0.0
    for i in range(p.shape[0]):
        s += (p[i] - p_t[i]) ** 2
    return s


@dataclass
class ReachResult:
    """Outcome of one reaching task.

    Attributes:
        q: joint trajectory [rad], shape (steps + 1, n).
        x: task-space trajectory, shape (steps + 1, m).
        p: Cartesian trajectory [m], shape (steps + 1, 3).
        reached: whether |p - p*| fell below the goal threshold.
        steps: control steps taken.
        distance: final Cartesian distance to the target [m].
        metrics: ``gr``, ``pe``, ``ae_deg``, ``steps`` of :func:`kinlearn.metrics.task_metrics`.

    """

    q: FloatArray
    x: FloatArray
    p: FloatArray
    reached: bool
    steps: int
    distance: float
    metrics: dict[str, float] = field(default_factory=dict)


def reach(task_kin: TaskKinematics, jacobian: Callable[[FloatArray], FloatArray] | None,
          controller: Controller, q0: FloatArray, target: Task, *, dt: float = 0.05,
          step_limit: int = 100, goal_threshold: float = 0.03,
          profile: VelocityProfile = DEFAULT_PROFILE, on_step: OnStep | None = None,
          ) -> ReachResult:
    """Run one task from q0 to target with the kinematic plant.

    Args:
        task_kin: kinematics and the controller's task space (p, x and the joint limits).
        jacobian: q -> J, shape (m, n), in task_kin's task space (a learned model's
            ``jacobian``); ``None`` for the analytic one, computed with p and x in one call.
        controller: an :class:`~kinlearn.control.SvdController`, a
            :class:`~kinlearn.control.QpController` or anything with their ``step``.
        q0: start posture [rad], within the joint limits.
        target: the task (its ``p_target`` for the goal test, ``x_target`` for control).
        dt: control period [s].
        step_limit: steps before the task counts as failed.
        goal_threshold: Cartesian goal distance [m].
        profile: desired-speed profile.
        on_step: callback after every step, ``on_step(q_prev, q, x_prev, x, p)``.

    Returns:
        The trajectory and metrics.

    Raises:
        NotWithinLimitsError: q0 outside the joint limits.
        ValueError: target dimensions that do not fit task_kin.

    """
    robot = task_kin.robot
    lower, upper = robot.lower, robot.upper
    q = np.array(q0, dtype=np.float64).reshape(-1)
    if q.shape[0] != lower.shape[0] or not np.all((q >= lower - 1e-9) & (q <= upper + 1e-9)):
        task_kin.kin.check_limits(q)  # raises with the joint's name (NaN too), or a shape error
    q = np.minimum(np.maximum(q, lower), upper)
    p_t = np.asarray(target.p_target, dtype=np.float64)
    x_t = np.asarray(target.x_target, dtype=np.float64)
    if x_t.shape != (task_kin.dim,) or p_t.shape != (3,):
        raise ValueError(f"target has x_target {x_t.shape} / p_target {p_t.shape}; task space of "
                         f"{robot.name} needs ({task_kin.dim},) / (3,)")
    if not (dt > 0 and goal_threshold > 0 and step_limit >= 0):
        raise ValueError(f"reach needs dt > 0, goal_threshold > 0, step_limit >= 0; got {dt}, "
                         f"{goal_threshold}, {step_limit}")
    limit = int(step_limit)
    n, m = q.shape[0], task_kin.dim
    Q = np.empty((limit + 1, n))
    X = np.empty((limit + 1, m))
    P = np.empty((limit + 1, 3))

    analytic = jacobian is None
    periodic = periodic_flags(task_kin.task_map.periodic)
    task_jacobian = task_kin.task_jacobian
    position, to_task = task_kin.position, task_kin.task_map.map
    if analytic:
        p, x, J = task_jacobian(q)
    else:
        p = position(q)
        x = to_task(p)
    v_max, accel = float(profile.v_max), float(profile.accel)
    thr2 = float(goal_threshold) ** 2
    dt = float(dt)
    step = controller.step
    dx = np.empty(m)
    Q[0], X[0], P[0] = q, x, p
    k = 0
    reached = _dist2(p, p_t) < thr2
    while not reached and k < limit:
        if not analytic:
            J = jacobian(q)  # type: ignore[misc]
        _command(x, x_t if periodic is None else nearest_target(x, x_t, periodic),
                 (k + 1) * dt, v_max, accel, dt, dx)
        dq = step(J, dx, q, dt)
        q_new = np.empty(n)
        _integrate(q, dq, dt, lower, upper, q_new)
        if analytic:
            p, x_new, J = task_jacobian(q_new)
        else:
            p = position(q_new)
            x_new = to_task(p)
        if on_step is not None:
            on_step(q, q_new, x, x_new, p)
        q, x = q_new, x_new
        k += 1
        Q[k], X[k], P[k] = q, x, p
        reached = _dist2(p, p_t) < thr2
    X = X[: k + 1]
    return ReachResult(q=Q[: k + 1], x=X, p=P[: k + 1], reached=bool(reached), steps=k,
                       distance=math.sqrt(_dist2(p, p_t)),
                       metrics=task_metrics(X, bool(reached), k, x_t, periodic))
