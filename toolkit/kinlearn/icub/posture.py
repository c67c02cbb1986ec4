"""Postures from ground-truth kinematics (Pinocchio): aim the head, reach a point with the arm.

These serve the experimenter, not the learner: the home posture of the scripted reset, the
posture of random test cases, the check that a generated target can be reached and seen.
"""

from __future__ import annotations

import numpy as np

from kinlearn.icub.perception import StereoRig
from kinlearn.kinematics import Kinematics
from kinlearn.learning.types import FloatArray

N_ARM = 4
"""The first four chain joints are the arm's, the last two the neck's."""


def view_frame(rig: StereoRig) -> tuple[FloatArray, FloatArray]:
    """The cyclopean view in the head frame: origin [m] (camera midpoint), rotation (axes)."""
    return 0.5 * (rig.X_HL[:3, 3] + rig.X_HR[:3, 3]), rig.X_HL[:3, :3].copy()


def image_offsets(kin: Kinematics, rig: StereoRig, q: FloatArray
                  ) -> tuple[FloatArray, FloatArray]:
    """The task point's normalized image offsets at q and their derivative by the neck angles.

    The offsets are x / z, y / z in the cyclopean view; returns (e (2,), De (2, n_neck) [1/rad]).
    """
    mid, R = view_frame(rig)
    p, J = kin.position_jacobian(q)
    c = R.T @ (p - mid)
    Jc = R.T @ J[:, N_ARM:]
    e = np.array([c[0] / c[2], c[1] / c[2]])
    De = np.vstack([(Jc[0] * c[2] - c[0] * Jc[2]) / c[2] ** 2,
                    (Jc[1] * c[2] - c[1] * Jc[2]) / c[2] ** 2])
    return e, De


def aim_neck(kin: Kinematics, rig: StereoRig, q: FloatArray, iterations: int = 8) -> FloatArray:
    """The posture q with neck angles [rad] that centre the task point in the view.

    Gauss-Newton on the two image offsets (:func:`image_offsets`), clipped to the neck limits.
    """
    robot = kin.robot
    q = np.array(q, dtype=float)
    for _ in range(iterations):
        e, De = image_offsets(kin, rig, q)
        step = np.linalg.lstsq(De, -e, rcond=None)[0]
        q[N_ARM:] = np.clip(q[N_ARM:] + step, robot.lower[N_ARM:], robot.upper[N_ARM:])
    return q


def reach_arm(kin_world: Kinematics, target_W: FloatArray, q: FloatArray,
              iterations: int = 200, tol: float = 1e-4) -> tuple[FloatArray, float]:
    """Arm angles [rad] that bring the task point to ``target_W`` [m] (world frame).

    Damped least squares on the four arm joints, clipped to their limits.

    Args:
        kin_world: kinematics of the task point in the world frame (no ref_frame).
        target_W: target point [m].
        q: start posture (its neck angles are kept) [rad].
        iterations: at most this many steps.
        tol: stop below this distance [m].

    Returns:
        The posture and the remaining distance [m].
    """
    robot = kin_world.robot
    q = np.array(q, dtype=float)
    err = np.inf
    for _ in range(iterations):
        p, J = kin_world.position_jacobian(q)
        e = np.asarray(target_W, dtype=float) - p
        err = float(np.linalg.norm(e))
        if err < tol:
            break
        Ja = J[:, :N_ARM]
        dq = Ja.T @ np.linalg.solve(Ja @ Ja.T + 1e-4 * np.eye(3), e)
        q[:N_ARM] = np.clip(q[:N_ARM] + 0.5 * dq, robot.lower[:N_ARM], robot.upper[:N_ARM])
    return q, err


def head_pose(kin: Kinematics, q: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Rotation and origin [m] of the head frame in the world at posture q (Pinocchio)."""
    import pinocchio as pin

    qm = kin._set(q)
    pin.forwardKinematics(kin.model, kin.data, qm)
    X = pin.updateFramePlacement(kin.model, kin.data, kin.model.getFrameId("head"))
    return X.rotation.copy(), X.translation.copy()
