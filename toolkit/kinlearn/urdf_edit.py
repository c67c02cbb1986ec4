"""Editing URDF text for Drake and Pinocchio: URDF rotations, and welding joints at a posture.

:func:`weld_joints` turns the joints outside a chain into ``fixed`` joints at their locked
angles, so a MultibodyPlant (which has no locked joints by default) holds them exactly where
:class:`kinlearn.kinematics.Kinematics` holds them. The iCub scene and the physics arm use it.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np

from kinlearn.learning.types import FloatArray

# --- rotations (URDF convention R = Rz(yaw) Ry(pitch) Rx(roll)) ---------------------------------

def rpy_to_matrix(rpy: tuple[float, float, float] | FloatArray) -> FloatArray:
    """Rotation matrix of URDF roll-pitch-yaw angles [rad]."""
    r, p, y = (float(v) for v in rpy)
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), \
        math.sin(y)
    return np.array([
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ])


def matrix_to_rpy(R: FloatArray) -> tuple[float, float, float]:
    """URDF roll-pitch-yaw [rad] of a rotation matrix (roll 0 at gimbal lock)."""
    sp = -float(R[2, 0])
    if abs(sp) >= 1.0 - 1e-12:
        p = math.copysign(math.pi / 2, sp)
        return 0.0, p, math.atan2(-float(R[0, 1]), float(R[1, 1]))
    return (math.atan2(float(R[2, 1]), float(R[2, 2])), math.asin(sp),
            math.atan2(float(R[1, 0]), float(R[0, 0])))


def _axis_rotation(axis: FloatArray, angle: float) -> FloatArray:
    a = axis / np.linalg.norm(axis)
    K = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return np.eye(3) + math.sin(angle) * K + (1.0 - math.cos(angle)) * (K @ K)


def fmt(v: tuple[float, ...] | FloatArray) -> str:
    """Numbers as URDF attribute text (12 significant digits)."""
    return " ".join(f"{float(x):.12g}" for x in v)


# --- URDF rewriting ----------------------------------------------------------------------------

def locked_posture(urdf_root: ET.Element, chain: tuple[str, ...],
                   locked: dict[str, float]) -> dict[str, float]:
    """The angle [rad] (or offset [m]) at which each non-chain movable joint is held.

    As :class:`kinlearn.kinematics.Kinematics`: ``locked[name]`` or 0, clipped to the limits.
    """
    out = {}
    for j in urdf_root.iter("joint"):
        name, kind = j.get("name", ""), j.get("type", "")
        if name in chain or kind not in ("revolute", "continuous", "prismatic"):
            continue
        v = float(locked.get(name, 0.0))
        lim = j.find("limit")
        if kind != "continuous" and lim is not None:
            v = min(max(v, float(lim.get("lower", v))), float(lim.get("upper", v)))
        out[name] = v
    return out


def weld_joints(urdf_root: ET.Element, posture: dict[str, float]) -> None:
    """Turn each joint named in ``posture`` into a ``fixed`` joint at that angle, in place."""
    for j in urdf_root.iter("joint"):
        name = j.get("name", "")
        if name not in posture:
            continue
        origin = j.find("origin")
        xyz = np.array([float(v) for v in (origin.get("xyz", "0 0 0") if origin is not None
                                           else "0 0 0").split()])
        rpy = [float(v) for v in (origin.get("rpy", "0 0 0") if origin is not None
                                  else "0 0 0").split()]
        axis_el = j.find("axis")
        axis = np.array([float(v) for v in (axis_el.get("xyz", "1 0 0") if axis_el is not None
                                            else "1 0 0").split()])
        R = rpy_to_matrix(rpy)
        if j.get("type") == "prismatic":
            xyz = xyz + R @ (axis / np.linalg.norm(axis)) * posture[name]
        else:
            R = R @ _axis_rotation(axis, posture[name])
        for child in list(j):
            if child.tag in ("axis", "limit", "dynamics", "safety_controller", "calibration",
                             "mimic", "origin"):
                j.remove(child)
        j.set("type", "fixed")
        j.insert(0, ET.Element("origin", xyz=fmt(xyz), rpy=fmt(matrix_to_rpy(R))))
