"""The visual-servoing control law of thesis section 9.2 (pure NumPy, no Drake).

One Jacobian J (3 x 6) maps the six joint velocities (four arm joints, then neck pitch and yaw)
to the velocity of the ball in the head frame. It is split into its arm columns J_a (3 x 4) and
its neck columns J_h (3 x 2), and each part is inverted for its own job:

* **Head** (eq. 9.5): keep the *target* centred in the view. With the target's offset
  e = R^T (x* - o) in the cyclopean view (origin o midway between the cameras, axes R of the
  cameras: e_1 right, e_2 down, e_3 depth), the desired lateral velocity of the target is
  v = -min(gain |e_12|, v_head) e_12 / |e_12| (the depth component is not used). A point fixed
  in the world moves in the head frame by ~ J_h dq_h when the neck turns (J_h is learned at
  the ball, next to the target), so dq_h = (R^T J_h)_{12}^+ v (two joints, two directions).
* **Arm**: reach. Both ball and target move alike in the head frame when the neck turns, so
  the error x* - x changes by -J_a dq_a only: dq_a = J_a^+ dx* with the thesis velocity
  profile dx* (section 7.4) and, in the one redundant arm direction, a pull towards the centre
  of the arm's joint ranges (eq. 8.7).

Both inversions use the SVD controller with smooth damping (thesis eq. 7.11-7.17,
:class:`kinlearn.control.SvdController`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from kinlearn.control import JointCenter, NoSecondary, SvdController, VelocityProfile, desired_velocity
from kinlearn.errors import ConfigError
from kinlearn.learning.types import FloatArray

N_ARM = 4
"""Arm joints first (shoulder pitch, roll, yaw, elbow), then neck pitch and yaw."""


@dataclass(frozen=True)
class ServoConfig:
    """Parameters of the servo law: the scenario's ``controller`` section.

    Attributes:
        kind: ``svd``, the only law here (both inversions use the SVD controller).
        damping: lambda of the smooth damping h(w) of both inversions (thesis 0.005).
        secondary: arm: nullspace constraint, ``center`` (the joint-range centre, eq. 8.7) or
            ``none`` (the same as ``secondary_gain: 0``); the neck has none.
        secondary_gain: arm: gain of the joint-centre constraint in the nullspace [1/s].
        v_max: arm: maximal desired ball speed [m/s] (thesis 7.4: 0.30).
        accel: arm: desired acceleration [m/s^2] (thesis: v_max / 0.5 s).
        head_gain: head: centring gain, desired target speed per metre of offset [1/s].
        head_speed: head: maximal desired lateral target speed [m/s].
        dq_max: bound on every joint speed [rad/s] (a larger command is scaled down whole).
    """

    kind: str = "svd"
    damping: float = 0.005
    secondary: str = "center"
    secondary_gain: float = 0.5
    v_max: float = 0.30
    accel: float = 0.60
    head_gain: float = 3.0
    head_speed: float = 0.30
    dq_max: float = 2.0

    def __post_init__(self) -> None:
        if self.kind != "svd":
            raise ConfigError(f"controller.kind = {self.kind!r}: the iCub servo law is svd only "
                              "(its arm and neck inversions both use the SVD controller; qp is "
                              "for the arm scenarios); expected svd", field="controller.kind",
                              value=self.kind, expected="svd")
        if self.secondary not in ("center", "none"):
            raise ConfigError(f"controller.secondary = {self.secondary!r}: the iCub servo law's "
                              "arm has the joint-centre constraint or none; expected center | "
                              "none", field="controller.secondary", value=self.secondary,
                              expected="center | none")
        for name in ("v_max", "accel", "head_gain", "head_speed", "dq_max"):
            v = getattr(self, name)
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
                raise ConfigError(f"controller.{name} must be a finite number > 0, got {v!r}",
                                  field=f"controller.{name}", value=v, expected="> 0")
        for name in ("damping", "secondary_gain"):
            v = getattr(self, name)
            if not (isinstance(v, int | float) and math.isfinite(v) and v >= 0):
                raise ConfigError(f"controller.{name} must be a finite number >= 0, got {v!r}",
                                  field=f"controller.{name}", value=v, expected=">= 0")


class ServoLaw:
    """The split control law: neck columns track the target, arm columns reach it.

    Args:
        view_origin: cyclopean view origin in the head frame [m], shape (3,).
        view_rotation: camera axes in the head frame (columns: right, down, forward), (3, 3).
        lower: lower limits of the six joints [rad].
        upper: upper limits of the six joints [rad].
        config: the parameters.

    Attributes:
        arm: the arm's SVD controller (its ``stats`` count damped steps).
        head: the head's SVD controller.
    """

    def __init__(self, *, view_origin: FloatArray, view_rotation: FloatArray,
                 lower: FloatArray, upper: FloatArray, config: ServoConfig = ServoConfig()
                 ) -> None:
        self.o = np.asarray(view_origin, dtype=float).reshape(3)
        self.R = np.asarray(view_rotation, dtype=float).reshape(3, 3)
        lower = np.asarray(lower, dtype=float)
        upper = np.asarray(upper, dtype=float)
        if lower.shape != (N_ARM + 2,) or upper.shape != (N_ARM + 2,):
            raise ConfigError(f"ServoLaw needs limits of {N_ARM + 2} joints, got {lower.shape}",
                              field="lower", value=lower.shape, expected="(6,)")
        self.config = config
        self.profile = VelocityProfile(v_max=config.v_max, accel=config.accel)
        center = config.secondary == "center" and config.secondary_gain > 0
        secondary = (JointCenter(lower[:N_ARM], upper[:N_ARM], config.secondary_gain)
                     if center else NoSecondary())
        self.arm = SvdController(damping=config.damping, secondary=secondary)
        self.head = SvdController(damping=config.damping, secondary=NoSecondary())

    def view_offset(self, p_H: FloatArray) -> FloatArray:
        """A head-frame point in the cyclopean view's axes [m] (right, down, depth)."""
        return self.R.T @ (np.asarray(p_H, dtype=float) - self.o)

    def head_velocity(self, J_h: FloatArray, target: FloatArray, dt: float) -> FloatArray:
        """Neck joint velocities [rad/s] that move the target towards the view centre (eq. 9.5).

        Args:
            J_h: neck columns of the Jacobian, shape (3, 2) [m/rad].
            target: target in the head frame [m].
            dt: control period [s].
        """
        e = self.view_offset(target)[:2]
        d = float(np.hypot(e[0], e[1]))
        if d == 0.0:
            return np.zeros(2)
        speed = min(self.config.head_gain * d, self.config.head_speed, d / dt)
        v = -e * (speed / d)
        return self.head.step((self.R.T @ J_h)[:2], v, np.zeros(2), dt)

    def arm_velocity(self, J_a: FloatArray, x: FloatArray, target: FloatArray, q_arm: FloatArray,
                     t: float, dt: float) -> FloatArray:
        """Arm joint velocities [rad/s] towards the target.

        Args:
            J_a: arm columns of the Jacobian, shape (3, 4) [m/rad].
            x: ball in the head frame [m].
            target: target in the head frame [m].
            q_arm: arm joint angles [rad] (for the joint-centre constraint).
            t: time since the task started [s] (velocity profile).
            dt: control period [s].
        """
        dx = desired_velocity(np.asarray(x, float), np.asarray(target, float), t, self.profile,
                              dt)
        return self.arm.step(J_a, dx, q_arm, dt)

    def step(self, J: FloatArray, x: FloatArray, target: FloatArray, q: FloatArray, t: float,
             dt: float) -> FloatArray:
        """All six joint velocities [rad/s] for one control step.

        Args:
            J: Jacobian of the ball in the head frame over the six joints, (3, 6) [m/rad].
            x: perceived ball in the head frame [m].
            target: perceived target in the head frame [m].
            q: joint angles [rad], shape (6,).
            t: time since the task started [s].
            dt: control period [s].

        Returns:
            dq, shape (6,), finite, each |dq_i| <= dq_max.
        """
        J = np.asarray(J, dtype=float)
        if J.shape != (3, N_ARM + 2):
            raise ValueError(f"J must have shape (3, {N_ARM + 2}), got {J.shape}")
        q = np.asarray(q, dtype=float)
        dq = np.concatenate([self.arm_velocity(J[:, :N_ARM], x, target, q[:N_ARM], t, dt),
                             self.head_velocity(J[:, N_ARM:], target, dt)])
        dq = np.nan_to_num(dq, nan=0.0, posinf=0.0, neginf=0.0)
        peak = float(np.max(np.abs(dq)))
        if peak > self.config.dq_max:
            dq *= self.config.dq_max / peak
        return dq
