"""The robot catalog: descriptions, chain joints, limits, end-effector frame, default posture."""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from kinlearn.errors import ConfigError, UnknownNameError
from kinlearn.learning.types import FloatArray, LearnerSpec
from kinlearn.resources import erd_robots_dir, robots_dir


@dataclass(frozen=True)
class Robot:
    """A kinematic chain inside a URDF.

    Attributes:
        name: catalog name or the URDF file's stem.
        urdf: path of the URDF file.
        root: link fixed to the world.
        joints: names of the chain joints, in order (the learned ones).
        ee_frame: the end-effector frame whose origin is the task point.
        ref_frame: frame in which positions and Jacobians are expressed (``None``: world).
        lower: lower joint limits [rad].
        upper: upper joint limits [rad].
        default: default posture of the chain [rad].
        locked: posture of every joint outside the chain [rad], by name.
        package_dirs: folders where ``package://`` URIs resolve.
        summary: one line for listings.
    """

    name: str
    urdf: Path
    root: str
    joints: tuple[str, ...]
    ee_frame: str
    lower: FloatArray
    upper: FloatArray
    default: FloatArray
    ref_frame: str | None = None
    locked: dict[str, float] = field(default_factory=dict)
    package_dirs: tuple[Path, ...] = ()
    summary: str = ""

    @property
    def n_joints(self) -> int:
        """Number of chain joints."""
        return len(self.joints)

    @property
    def center(self) -> FloatArray:
        """Centre of the joint ranges [rad]."""
        return 0.5 * (self.lower + self.upper)

    def spec(self, n_task: int = 3, seed: int = 0,
             periodic: tuple[bool, ...] | None = None) -> LearnerSpec:
        """The learning problem for this chain (``periodic``: the task map's periodic flags)."""
        return LearnerSpec(self.n_joints, n_task, tuple(self.lower), tuple(self.upper), seed,
                           () if periodic is None else periodic)

    def clip(self, q: FloatArray) -> FloatArray:
        """Q clipped to the joint limits."""
        return np.clip(q, self.lower, self.upper)


def _catalog() -> dict[str, dict[str, Any]]:
    path = robots_dir() / "catalog.yaml"
    with open(path, encoding="utf-8") as fh:
        data = yaml.safe_load(fh)
    return data


def catalog_names() -> list[str]:
    """Names of the catalog robots."""
    return list(_catalog())


def _resolve_urdf(text: str) -> Path:
    if text.startswith("erd:"):
        return erd_robots_dir() / text[4:]
    return robots_dir() / text


def _package_dirs(urdf: Path) -> tuple[Path, ...]:
    dirs = [robots_dir()]
    try:
        erd = erd_robots_dir()
        # "package://example-robot-data/robots/..." resolves against share/
        dirs += [erd.parent.parent, erd]
    except Exception:  # noqa: BLE001 - only needed for example-robot-data files
        pass
    return tuple(dirs)


def _urdf_joint_limits(urdf: Path, joints: tuple[str, ...]) -> tuple[FloatArray, FloatArray]:
    import xml.etree.ElementTree as ET

    root = ET.parse(urdf).getroot()
    lims: dict[str, tuple[float, float]] = {}
    for j in root.iter("joint"):
        lim = j.find("limit")
        if lim is not None and j.get("type") in ("revolute", "prismatic"):
            lims[j.get("name", "")] = (float(lim.get("lower", "nan")), float(lim.get("upper", "nan")))
        elif j.get("type") == "continuous":
            lims[j.get("name", "")] = (-np.pi, np.pi)
    missing = [n for n in joints if n not in lims]
    if missing:
        valid = ", ".join(sorted(lims))
        raise ConfigError(
            f"{urdf}: joint(s) {', '.join(missing)} not found among movable joints ({valid})",
            source=str(urdf), field="joints", value=missing, expected=valid,
        )
    lo = np.array([lims[n][0] for n in joints])
    hi = np.array([lims[n][1] for n in joints])
    return lo, hi


def from_urdf(urdf: str | Path, *, joints: list[str] | tuple[str, ...], ee_frame: str,
              root: str | None = None, ref_frame: str | None = None,
              default: list[float] | None = None, locked: dict[str, float] | None = None,
              name: str | None = None, summary: str = "") -> Robot:
    """A robot from any URDF file: its chain joints and end-effector frame.

    Args:
        urdf: path of the URDF file.
        joints: names of the chain joints, in order.
        ee_frame: end-effector frame name.
        root: the link welded to the world; default: the URDF's root link.
        ref_frame: express positions in this frame instead of the world.
        default: default posture [rad]; default: the centre of the joint ranges.
        locked: posture of the other joints [rad]; default 0 (clipped to their limits).
        name: name to show; default: the file's stem.
        summary: one line for listings.
    """
    import xml.etree.ElementTree as ET

    path = Path(urdf)
    if not path.is_file():
        raise ConfigError(f"{path}: URDF file not found", source=str(path), field="urdf",
                          value=str(path), expected="an existing URDF file")
    tree = ET.parse(path).getroot()
    if root is None:
        children = {j.find("child").get("link") for j in tree.iter("joint")}  # type: ignore[union-attr]
        roots = [lk.get("name") for lk in tree.iter("link") if lk.get("name") not in children]
        root = roots[0] if roots else ""
    joints = tuple(joints)
    lo, hi = _urdf_joint_limits(path, joints)
    frames = {lk.get("name") for lk in tree.iter("link")}
    for key, frame in (("ee_frame", ee_frame), ("ref_frame", ref_frame)):
        if frame is not None and frame not in frames:
            close = difflib.get_close_matches(frame, [f for f in frames if f], n=3)
            raise ConfigError(
                f"{path}: {key} {frame!r} is not a link of the URDF"
                + (f"; did you mean {', '.join(close)}?" if close else ""),
                source=str(path), field=key, value=frame, expected="a link name",
            )
    q0 = np.asarray(default, dtype=float) if default is not None else 0.5 * (lo + hi)
    if q0.shape != (len(joints),):
        raise ConfigError(f"{path}: default posture needs {len(joints)} values, got {q0.size}",
                          source=str(path), field="default", value=list(q0),
                          expected=f"{len(joints)} joint angles")
    for nm, v, a, b in zip(joints, q0, lo, hi):
        if not a <= v <= b:
            raise ConfigError(f"{path}: default posture of {nm!r} = {v} outside [{a}, {b}]",
                              source=str(path), field="default", value=float(v),
                              expected=f"within [{a}, {b}]")
    return Robot(
        name=name or path.stem, urdf=path, root=root, joints=joints, ee_frame=ee_frame,
        ref_frame=ref_frame, lower=lo, upper=hi, default=q0, locked=dict(locked or {}),
        package_dirs=_package_dirs(path), summary=summary,
    )


def load_robot(name: str) -> Robot:
    """A catalog robot by name, or a URDF path with ``joints`` given separately.

    Raises:
        UnknownNameError: the name is not in the catalog (the message suggests the closest).
    """
    cat = _catalog()
    if name not in cat:
        close = difflib.get_close_matches(name, list(cat), n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise UnknownNameError(
            f"unknown robot {name!r}{hint} (catalog: {', '.join(cat)}); "
            "for a URDF of your own use kinlearn.robots.from_urdf(path, joints=..., ee_frame=...)"
        )
    e = cat[name]
    return from_urdf(
        _resolve_urdf(e["urdf"]), joints=e["joints"], ee_frame=e["ee_frame"], root=e.get("root"),
        ref_frame=e.get("ref_frame"), default=e.get("default"), locked=e.get("locked"),
        name=name, summary=e.get("summary", ""),
    )


def catalog_chain(name: str, joints: list[str] | tuple[str, ...] | None = None,
                  ee_frame: str | None = None) -> Robot:
    """A catalog robot with another chain of its URDF: other joints, another end effector.

    Root, reference frame and the locked posture of the other joints stay the catalog's; a
    catalog chain joint left out is held at its catalog default; the default posture stays the
    catalog's when the joints do (else the centre of their ranges).

    Raises:
        UnknownNameError: not a catalog robot. ConfigError: a joint or frame the URDF lacks.
    """
    base = load_robot(name)
    if not joints and not ee_frame:
        return base
    chain = tuple(joints or base.joints)
    same = chain == base.joints
    locked = {**{j: float(v) for j, v in zip(base.joints, base.default) if j not in chain},
              **base.locked}
    return from_urdf(base.urdf, joints=chain, ee_frame=ee_frame or base.ee_frame,
                     root=base.root, ref_frame=base.ref_frame,
                     default=list(base.default) if same else None, locked=locked,
                     name=base.name, summary=base.summary)
