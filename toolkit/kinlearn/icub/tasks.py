"""Targets of the iCub experiment: goal-babbling training targets and the asterisk (pure).

Training (after thesis 8.3, adapted to a target that must be seen): a random walk in the four
arm joints, inside home +- ``walk_box`` of each joint's range and the joint box shrunk by 10 %;
increments of ``step_fraction`` of the smallest arm range along a random direction. When the
ball has moved more than ``delta_min`` in the world since the last target, the ball's world
position is the next target -- if the head can track it: it lies at least ``min_distance``
from the eyes, it is seen whole (``view_margin`` px inside both images) from the head aimed
at the previous target (the head at the task's start when that target was reached; after a
failed task or a reset the real head may differ), and so is a ball there when the neck
is aimed at it, with the neck ``neck_margin`` inside its limits (centred, not saturated).
(A target 10 cm from the ball at 0.2 m from the eyes is 27 deg off, outside the 25 deg half
field of view: the head would turn the ball out of sight.) Otherwise the walk draws a new
direction and goes on; after ``patience`` increments without a target it restarts from the
last target's posture. A direction is also redrawn when the next increment would
leave the box. Targets are world points: the neck does not move the ball in the world.

Test: the asterisk of thesis Fig. 9.5-9.6, out and back along ``rays`` rays of ``radius``
from the centre, in the world's frontal plane (y horizontal, z vertical).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from kinlearn.errors import KinlearnError
from kinlearn.icub.perception import StereoRig
from kinlearn.icub.posture import N_ARM, aim_neck
from kinlearn.kinematics import Kinematics
from kinlearn.learning.types import FloatArray


@dataclass(frozen=True)
class Target:
    """A training target: a world point and an arm posture that puts the ball there.

    Attributes:
        p_W: the target [m] in the world.
        q: a posture (arm from the walk, neck aimed) with the ball at the target [rad].
    """

    p_W: FloatArray
    q: FloatArray


class TrainingTargets:
    """Endless seeded stream of training targets (see the module docstring).

    Args:
        kin_world: ball kinematics in the world frame.
        kin_head: ball kinematics in the head frame (to aim the neck).
        rig: the stereo rig.
        radius: ball radius [m].
        q_home: home posture [rad] (the walk starts there; the box is centred on it).
        walk_box: half width of the box around home [fraction of each arm joint's range].
        delta_min: minimal ball displacement between targets [m].
        step_fraction: increment, fraction of the smallest arm joint range.
        view_margin: the target must be seen this far inside both images [px].
        min_distance: minimal distance of a target from the eyes' midpoint [m].
        neck_margin: the neck aimed at a target stays this far inside its limits [rad].
        patience: walk increments without a target before the walk restarts at the last one.
        seed: seed of the walk.
        border: fraction of each joint range left out on each side (thesis 8.3: 10 %).
    """

    def __init__(self, *, kin_world: Kinematics, kin_head: Kinematics, rig: StereoRig,
                 radius: float, q_home: FloatArray, walk_box: float, delta_min: float,
                 step_fraction: float = 0.01, view_margin: float = 5.0,
                 min_distance: float = 0.25, neck_margin: float = 0.05,
                 patience: int = 300, seed: int = 0, border: float = 0.10) -> None:
        robot = kin_world.robot
        self.kw, self.kh, self.rig, self.radius = kin_world, kin_head, rig, radius
        lo, hi = robot.lower[:N_ARM], robot.upper[:N_ARM]
        span = hi - lo
        home = np.asarray(q_home, dtype=float)
        self.lo = np.maximum(lo + border * span, home[:N_ARM] - walk_box * span)
        self.hi = np.minimum(hi - border * span, home[:N_ARM] + walk_box * span)
        if np.any(self.lo >= self.hi):
            self.lo = np.minimum(self.lo, home[:N_ARM])
            self.hi = np.maximum(self.hi, home[:N_ARM])
        self.step = step_fraction * float(span.min())
        self.delta_min, self.view_margin = delta_min, view_margin
        self.min_distance, self.neck_margin = min_distance, neck_margin
        self.patience = patience
        self.eyes = 0.5 * (rig.X_HL[:3, 3] + rig.X_HR[:3, 3])
        self.rng = np.random.default_rng(seed)
        self.q = home.copy()
        self.q[:N_ARM] = np.clip(self.q[:N_ARM], self.lo, self.hi)
        self.anchor = self.kw.position(self.q)
        self.q_anchor = self.q.copy()
        self._new_direction()
        self.walked = 0

    def _new_direction(self) -> None:
        d = self.rng.normal(size=N_ARM)
        self.direction = d / np.linalg.norm(d) * self.step

    def trackable(self, q: FloatArray, q_prev: FloatArray) -> FloatArray | None:
        """The posture q with the neck aimed at the ball, if the target can be tracked.

        None unless the ball at q is ``min_distance`` from the eyes, seen whole both with the
        neck of ``q_prev`` (the task's start) and with the neck aimed at it, and the aimed neck
        stays ``neck_margin`` inside its limits.
        """
        start = np.asarray(q, dtype=float).copy()
        start[N_ARM:] = q_prev[N_ARM:]
        p0 = self.kh.position(start)
        if np.linalg.norm(p0 - self.eyes) < self.min_distance or \
                not self.rig.in_view(p0, self.radius, self.view_margin):
            return None
        qa = aim_neck(self.kh, self.rig, q)
        lo, hi = self.kh.robot.lower[N_ARM:], self.kh.robot.upper[N_ARM:]
        if np.any(qa[N_ARM:] < lo + self.neck_margin) or np.any(qa[N_ARM:] > hi - self.neck_margin):
            return None  # the neck could not centre it
        return qa if self.rig.in_view(self.kh.position(qa), self.radius,
                                      self.view_margin) else None

    def __iter__(self) -> TrainingTargets:
        return self

    def __next__(self) -> Target:
        since = 0
        for _ in range(100_000):
            since += 1
            if since > self.patience:
                self.q = self.q_anchor.copy()
                self._new_direction()
                since = 0
            nxt = self.q[:N_ARM] + self.direction
            if np.any(nxt < self.lo) or np.any(nxt > self.hi):
                self._new_direction()
                continue
            self.q[:N_ARM] = nxt
            self.walked += 1
            p = self.kw.position(self.q)
            if np.linalg.norm(p - self.anchor) < self.delta_min:
                continue
            seen = self.trackable(self.q, self.q_anchor)
            if seen is None:
                self._new_direction()
                continue
            self.q = seen
            self.anchor = p
            self.q_anchor = seen.copy()
            return Target(p_W=p.copy(), q=seen.copy())
        raise KinlearnError("no trackable training target found in 100000 walk steps; widen "
                            "protocol.walk_box or lower protocol.task_distance / "
                            "protocol.min_distance")


def asterisk_targets(center: FloatArray, radius: float, rays: int) -> list[FloatArray]:
    """Out-and-back targets: [end_0, centre, end_1, centre, ...] in the world [m].

    Ray k points along (0, cos a_k, sin a_k), a_k = 2 pi k / rays: in the frontal plane,
    horizontal = world y (the robot's right), vertical = world z (up).
    """
    c = np.asarray(center, dtype=float)
    out = []
    for k in range(rays):
        a = 2.0 * math.pi * k / rays
        out += [c + radius * np.array([0.0, math.cos(a), math.sin(a)]), c.copy()]
    return out
