"""Ground-truth kinematics on Pinocchio: end-effector position and translational Jacobian."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from kinlearn.errors import ConfigError, NotWithinLimitsError
from kinlearn.learning.types import FloatArray
from kinlearn.robots import Robot
from kinlearn.taskspace import TaskMap, make_task_map


def _skew(v: FloatArray) -> FloatArray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


class Kinematics:
    """Forward kinematics and Jacobian of a robot's end-effector point (Pinocchio).

    The full URDF model is reduced to the chain: every other joint is locked at
    ``robot.locked`` (0 by default, clipped to its limits).

    Attributes:
        robot: the robot.
        model: the reduced ``pin.Model`` (chain joints only).
        data: its ``pin.Data``.
        idx: index in the model's q of each chain joint, in chain order.
    """

    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        full = pin.buildModelFromUrdf(str(robot.urdf))
        q_ref = pin.neutral(full)
        lock = []
        for jid in range(1, full.njoints):
            name = full.names[jid]
            if name in robot.joints:
                if full.joints[jid].nq != 1:
                    raise ConfigError(
                        f"{robot.urdf}: chain joint {name!r} has nq={full.joints[jid].nq}; only "
                        "one-degree-of-freedom joints can be chain joints",
                        source=str(robot.urdf), field="joints", value=name,
                        expected="a revolute or prismatic joint",
                    )
                continue
            lock.append(jid)
            if full.joints[jid].nq == 1:
                i = full.joints[jid].idx_q
                v = robot.locked.get(name, 0.0)
                q_ref[i] = np.clip(v, full.lowerPositionLimit[i], full.upperPositionLimit[i])
        self.q_locked_full = q_ref.copy()
        self.full_model = full
        self.model = pin.buildReducedModel(full, lock, q_ref) if lock else full
        self.data = self.model.createData()
        self.idx = np.array([self.model.joints[self.model.getJointId(n)].idx_q
                             for n in robot.joints], dtype=int)
        if not self.model.existFrame(robot.ee_frame):
            raise ConfigError(f"{robot.urdf}: no frame {robot.ee_frame!r}", source=str(robot.urdf),
                              field="ee_frame", value=robot.ee_frame, expected="a frame name")
        self.ee_id = self.model.getFrameId(robot.ee_frame)
        self.ref_id = self.model.getFrameId(robot.ref_frame) if robot.ref_frame else None
        self._q = pin.neutral(self.model)
        self.n = robot.n_joints
        # The model's q is the chain's q itself (no locked joints in between): pass it through.
        self._identity = (self.model.nq == self.model.nv == self.n
                          and bool(np.all(self.idx == np.arange(self.n))))
        # References into self.data, refreshed in place by every kinematics pass (not copies).
        self._ee_placement = self.data.oMf[self.ee_id]
        self._rows = slice(0, 3)

    def _set(self, q: FloatArray) -> FloatArray:
        q = np.asarray(q, dtype=np.float64)
        if q.ndim != 1:
            q = q.reshape(-1)
        if q.shape[0] != self.n:
            raise ValueError(f"q has {q.shape[0]} entries, {self.robot.name} has {self.n} joints")
        if self._identity:
            return q
        self._q[self.idx] = q
        return self._q

    def check_limits(self, q: FloatArray, tol: float = 1e-9) -> None:
        """Raise :class:`NotWithinLimitsError` for the first joint outside its limits (or NaN).

        Raises:
            ValueError: q has another number of entries than the robot has joints.
        """
        if np.shape(q) != (len(self.robot.joints),):
            raise ValueError(f"q has shape {np.shape(q)}; {self.robot.name} has "
                             f"{len(self.robot.joints)} joints")
        for name, v, lo, hi in zip(self.robot.joints, q, self.robot.lower, self.robot.upper):
            if not lo - tol <= v <= hi + tol:
                raise NotWithinLimitsError(name, float(v), float(lo), float(hi))

    def position(self, q: FloatArray) -> FloatArray:
        """End-effector point [m] (in ``ref_frame`` if the robot has one, else the world)."""
        qm = self._set(q)
        pin.forwardKinematics(self.model, self.data, qm)
        pin.updateFramePlacement(self.model, self.data, self.ee_id)
        p = self._ee_placement.translation.copy()
        if self.ref_id is None:
            return p
        H = pin.updateFramePlacement(self.model, self.data, self.ref_id)
        return H.rotation.T @ (p - H.translation)

    def position_jacobian(self, q: FloatArray) -> tuple[FloatArray, FloatArray]:
        """End-effector point [m] and its translational Jacobian [m/rad], shape (3, n)."""
        qm = self._set(q)
        model, data = self.model, self.data
        if self.ref_id is None:  # one kinematics pass for the frame and its Jacobian
            JE = pin.computeFrameJacobian(model, data, qm, self.ee_id, pin.LOCAL_WORLD_ALIGNED)
            p = self._ee_placement.translation.copy()
            # JE is a fresh C-ordered (6, nv) array: its first rows are a contiguous view
            return p, (JE[self._rows] if self._identity else JE[:3, self.idx])
        pin.computeJointJacobians(model, data, qm)
        p = pin.updateFramePlacement(model, data, self.ee_id).translation.copy()
        H = pin.updateFramePlacement(model, data, self.ref_id)
        JE = pin.getFrameJacobian(model, data, self.ee_id, pin.LOCAL_WORLD_ALIGNED)
        JH = pin.getFrameJacobian(model, data, self.ref_id, pin.LOCAL_WORLD_ALIGNED)
        r = p - H.translation
        R = H.rotation
        J = R.T @ (JE[:3] - JH[:3] + _skew(r) @ JH[3:])
        return R.T @ r, J[:, self.idx].copy()

    def jacobian(self, q: FloatArray) -> FloatArray:
        """Translational Jacobian of the end-effector point [m/rad], shape (3, n)."""
        return self.position_jacobian(q)[1]


class TaskKinematics:
    """Kinematics composed with a task-space map: x = map(p(q)), J = J_map(p) J_pos(q).

    Attributes:
        kin: the positional kinematics.
        task_map: the task-space map.
    """

    def __init__(self, kin: Kinematics, task_map: TaskMap) -> None:
        self.kin = kin
        self.task_map = task_map
        self.robot = kin.robot
        self.dim = task_map.dim
        tm = task_map
        self._compose = getattr(tm, "compose", None) or (lambda p, J: tm.jacobian(p) @ J)

    @classmethod
    def of(cls, robot: Robot, kind: str = "cartesian",
           viewpoint: tuple[float, float, float] | None = None,
           distance_unit: float | None = None) -> TaskKinematics:
        """Build from a robot and a task-space kind (egocentric: viewpoint and distance unit)."""
        return cls(Kinematics(robot), make_task_map(kind, viewpoint, distance_unit))

    def position(self, q: FloatArray) -> FloatArray:
        """Cartesian end-effector point [m]."""
        return self.kin.position(q)

    def task(self, q: FloatArray) -> FloatArray:
        """Task-space position."""
        return self.task_map.map(self.kin.position(q))

    def task_jacobian(self, q: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Cartesian point p, task position x and task Jacobian J_map(p) J_pos(q)."""
        p, J = self.kin.position_jacobian(q)
        return p, self.task_map.map(p), self._compose(p, J)

    def jacobian(self, q: FloatArray) -> FloatArray:
        """The analytic task Jacobian, shape (dim, n)."""
        return self.task_jacobian(q)[2]
