"""The iCub description of the servoing scene: upstream URDF + our ball and cameras, one chain.

``robots/icub/additions.yaml`` places a green ball on the left hand and two cameras in the head.
:func:`scene_urdf` writes (once, cached) a URDF in which

* every joint outside the servoing chain is welded (turned ``fixed``) at its locked posture —
  legs, torso, the other arm, wrist and neck roll hold their posture exactly;
* a ``ball`` link (a sphere visual) is fixed to the hand and two camera links to the head;
* the COLLADA visuals are converted for Drake (:mod:`kinlearn.icub.meshes`) and collisions
  dropped.

Drake's scene and the Pinocchio ground truth (:func:`servo_robot`) load this same file, so the
ball centre is at the same offset from the hand in both by construction.
"""

from __future__ import annotations

import hashlib
import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from kinlearn.errors import ConfigError
from kinlearn.icub.meshes import cache_root, convert_meshes, rewrite_visuals, write_atomic
from kinlearn.learning.types import FloatArray
from kinlearn.resources import robots_dir
from kinlearn.robots import Robot, from_urdf, load_robot
from kinlearn.urdf_edit import fmt, locked_posture, rpy_to_matrix, weld_joints

CATALOG_ROBOT = "icub-left-arm-neck"
"""The catalog robot whose six joints the servoing scene drives."""

SERVO_ROBOT = "icub-visual-servoing"
"""Name of :func:`servo_robot`; a saved iCub model's header names it, and ``kinlearn validate``
rebuilds the chain from it."""

BALL_FRAME = "ball"
"""Name of the ball link (its origin is the ball centre)."""

CAMERA_FRAMES = ("l_eye_camera", "r_eye_camera")
"""Names of the left and right camera links (Drake camera convention: +z forward)."""

HEAD_FRAME = "head"
"""The task frame: the URDF's ``head`` link."""

ARM_JOINTS = ("l_shoulder_pitch", "l_shoulder_roll", "l_shoulder_yaw", "l_elbow")
NECK_JOINTS = ("neck_pitch", "neck_yaw")

_DESCRIPTION_VERSION = 1


def additions_path() -> Path:
    """The shipped ``robots/icub/additions.yaml``."""
    return robots_dir() / "icub" / "additions.yaml"


@dataclass(frozen=True)
class BallSpec:
    """The green ball fixed to the hand.

    Attributes:
        parent: frame it is fixed to.
        xyz: its centre in the parent frame [m].
        radius: [m].
        rgba: colour, channels in [0, 1].
        mass: [kg].

    """

    parent: str
    xyz: tuple[float, float, float]
    radius: float
    rgba: tuple[float, float, float, float]
    mass: float


@dataclass(frozen=True)
class CameraSpec:
    """The two head cameras: a pinhole model each, parallel axes (rectified stereo pair).

    Attributes:
        parent: frame the cameras are fixed to (the head).
        rpy: orientation of both camera frames in the parent [rad] (URDF roll-pitch-yaw).
        left: left camera origin in the parent [m].
        right: right camera origin in the parent [m].
        width: image width [px].
        height: image height [px].
        fx: focal length along image x [px].
        fy: focal length along image y [px].
        cx: principal point x [px].
        cy: principal point y [px].
        near: near clipping / minimal depth [m].
        far: far clipping / maximal depth [m].

    """

    parent: str
    rpy: tuple[float, float, float]
    left: tuple[float, float, float]
    right: tuple[float, float, float]
    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    near: float
    far: float

    @property
    def baseline(self) -> float:
        """Distance between the two camera origins [m]."""
        return float(np.linalg.norm(np.subtract(self.right, self.left)))

    def X_PC(self, side: str) -> FloatArray:
        """Pose of camera ``side`` (``left`` | ``right``) in the parent frame, a 4x4 matrix."""
        if side not in ("left", "right"):
            raise ConfigError(f"camera side {side!r}; expected 'left' or 'right'",
                              field="camera", value=side, expected="left | right")
        X = np.eye(4)
        X[:3, :3] = rpy_to_matrix(self.rpy)
        X[:3, 3] = self.left if side == "left" else self.right
        return X


@dataclass(frozen=True)
class Additions:
    """Everything ``additions.yaml`` adds to the upstream iCub."""

    ball: BallSpec
    cameras: CameraSpec
    source: str = ""


def _floats(data: dict, key: str, n: int, source: str, section: str) -> tuple[float, ...]:
    value = data.get(key)
    try:
        out = tuple(float(v) for v in value)  # type: ignore[union-attr]
    except (TypeError, ValueError):
        out = ()
    if len(out) != n or not all(math.isfinite(v) for v in out):
        raise ConfigError(f"{source}: {section}.{key} must be {n} finite numbers, got {value!r}",
                          source=source, field=f"{section}.{key}", value=value,
                          expected=f"{n} numbers")
    return out


def _number(data: dict, key: str, source: str, section: str, positive: bool = True) -> float:
    value = data.get(key)
    try:
        v = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        v = float("nan")
    if not math.isfinite(v) or (positive and v <= 0):
        raise ConfigError(f"{source}: {section}.{key} must be a positive number, got {value!r}",
                          source=source, field=f"{section}.{key}", value=value, expected="> 0")
    return v


def load_additions(path: str | Path | None = None) -> Additions:
    """Read the ball and camera additions (default: the shipped file).

    Raises:
        ConfigError: a missing section or a malformed value (the message names the key).

    """
    p = Path(path) if path is not None else additions_path()
    src = str(p)
    data = yaml.safe_load(p.read_text(encoding="utf-8")) or {}
    for sec in ("ball", "cameras"):
        if not isinstance(data.get(sec), dict):
            raise ConfigError(f"{src}: section {sec!r} missing or not a mapping", source=src,
                              field=sec, value=data.get(sec), expected="a mapping")
    b, c = data["ball"], data["cameras"]
    ball = BallSpec(parent=str(b.get("parent", "l_hand_dh_frame")),
                    xyz=_floats(b, "xyz", 3, src, "ball"),  # type: ignore[arg-type]
                    radius=_number(b, "radius", src, "ball"),
                    rgba=_floats(b, "rgba", 4, src, "ball"),  # type: ignore[arg-type]
                    mass=_number(b, "mass", src, "ball"))
    cams = CameraSpec(parent=str(c.get("parent", HEAD_FRAME)),
                      rpy=_floats(c, "rpy", 3, src, "cameras"),  # type: ignore[arg-type]
                      left=_floats(c, "left", 3, src, "cameras"),  # type: ignore[arg-type]
                      right=_floats(c, "right", 3, src, "cameras"),  # type: ignore[arg-type]
                      width=int(_number(c, "width", src, "cameras")),
                      height=int(_number(c, "height", src, "cameras")),
                      fx=_number(c, "fx", src, "cameras"), fy=_number(c, "fy", src, "cameras"),
                      cx=_number(c, "cx", src, "cameras"), cy=_number(c, "cy", src, "cameras"),
                      near=_number(c, "near", src, "cameras"),
                      far=_number(c, "far", src, "cameras"))
    return Additions(ball=ball, cameras=cams, source=src)


def _fixed_link(root: ET.Element, name: str, parent: str, xyz: tuple[float, ...],
                rpy: tuple[float, ...] = (0.0, 0.0, 0.0), mass: float = 0.0) -> ET.Element:
    link = ET.SubElement(root, "link", name=name)
    if mass > 0:
        inertial = ET.SubElement(link, "inertial")
        ET.SubElement(inertial, "mass", value=f"{mass:.12g}")
        ET.SubElement(inertial, "origin", xyz="0 0 0", rpy="0 0 0")
        ET.SubElement(inertial, "inertia", ixx="1e-6", ixy="0", ixz="0", iyy="1e-6", iyz="0",
                      izz="1e-6")
    joint = ET.SubElement(root, "joint", name=f"{name}_fixed_joint", type="fixed")
    ET.SubElement(joint, "origin", xyz=fmt(xyz), rpy=fmt(rpy))
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=name)
    return link


def add_additions(urdf_root: ET.Element, add: Additions) -> None:
    """Add the ball link (sphere visual) and the two camera links, in place."""
    links = {lk.get("name") for lk in urdf_root.iter("link")}
    for what, parent in (("ball.parent", add.ball.parent), ("cameras.parent", add.cameras.parent)):
        if parent not in links:
            raise ConfigError(f"{add.source}: {what} {parent!r} is not a link of the URDF",
                              source=add.source, field=what, value=parent, expected="a link name")
    b = add.ball
    ball = _fixed_link(urdf_root, BALL_FRAME, b.parent, b.xyz, mass=b.mass)
    vis = ET.SubElement(ball, "visual", name="ball_visual")
    ET.SubElement(vis, "origin", xyz="0 0 0", rpy="0 0 0")
    ET.SubElement(ET.SubElement(vis, "geometry"), "sphere", radius=f"{b.radius:.12g}")
    ET.SubElement(ET.SubElement(vis, "material", name="ball_green"), "color", rgba=fmt(b.rgba))
    c = add.cameras
    _fixed_link(urdf_root, CAMERA_FRAMES[0], c.parent, c.left, c.rpy)
    _fixed_link(urdf_root, CAMERA_FRAMES[1], c.parent, c.right, c.rpy)


def scene_urdf(robot: Robot | None = None, additions: Additions | None = None, *,
               meshes: bool = True) -> Path:
    """Write (or reuse) the servoing scene's URDF in the cache and return its path.

    Args:
        robot: the chain to keep movable (default: catalog ``icub-left-arm-neck``); every other
            joint is welded at ``robot.locked`` (0 by default, clipped to its limits).
        additions: ball and cameras (default: the shipped ``additions.yaml``).
        meshes: convert the COLLADA visuals for Drake (needs trimesh + pycollada); without it
            the visuals keep their ``.dae`` files (enough for Pinocchio).

    """
    robot = robot or load_robot(CATALOG_ROBOT)
    add = additions or load_additions()
    text = robot.urdf.read_text(encoding="utf-8")
    root = ET.fromstring(text)
    weld_joints(root, locked_posture(root, robot.joints, robot.locked))
    add_additions(root, add)
    mesh_dir = None
    if meshes:
        mesh_dir, table = convert_meshes(robot.urdf, robot.package_dirs)
        rewrite_visuals(root, table, mesh_dir)
    out_text = ET.tostring(root, encoding="unicode")
    key = hashlib.sha256(f"{_DESCRIPTION_VERSION}\n{out_text}".encode()).hexdigest()[:16]
    folder = mesh_dir if mesh_dir is not None else cache_root() / "icub-urdf"
    path = folder / f"icub_servo_{'vis' if meshes else 'kin'}_{key}.urdf"
    if not path.is_file():
        write_atomic(path, out_text)
    return path


def servo_robot(*, meshes: bool = False, additions: Additions | None = None) -> Robot:
    """The servoing chain with the ball centre as end effector, in the head frame (Pinocchio).

    Its joints, limits and default posture are those of catalog ``icub-left-arm-neck``; its task
    point is the ball centre instead of ``l_hand_dh_frame``.
    """
    base = load_robot(CATALOG_ROBOT)
    path = scene_urdf(base, additions, meshes=meshes)
    return from_urdf(path, joints=base.joints, ee_frame=BALL_FRAME, root=base.root,
                     ref_frame=HEAD_FRAME, default=list(base.default),
                     name=SERVO_ROBOT,
                     summary="iCub left arm + neck, ball centre in the head frame (thesis ch. 9)")
