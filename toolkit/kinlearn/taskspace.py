"""Task-space maps from the Cartesian end-effector point p [m] to the controlled coordinates."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from kinlearn.errors import ConfigError
from kinlearn.learning.types import FloatArray

TASK_SPACES = ("cartesian", "egocentric")
"""The task-space kinds :func:`make_task_map` builds."""

DEFAULT_VIEWPOINT = (-0.15, 0.10, 0.0)
"""Egocentric viewpoint [m]: 0.15 m left of and 0.10 m above the shoulder (thesis 8.5.6)."""


class TaskMap(Protocol):
    """A differentiable map x = f(p) with its Jacobian df/dp, shape (dim, 3).

    ``periodic[i]`` marks an angle defined modulo 2 pi: differences of that coordinate are
    wrapped into [-pi, pi) (:func:`wrap_difference`), so crossing the branch cut is a small
    step, not a jump of 2 pi.
    """

    name: str
    dim: int
    periodic: tuple[bool, ...]

    def map(self, p: FloatArray) -> FloatArray:
        """Task coordinates of point p."""

    def jacobian(self, p: FloatArray) -> FloatArray:
        """df/dp at p, shape (dim, 3)."""


_EYE3 = np.eye(3)
_EYE3.setflags(write=False)


def wrap_difference(d: FloatArray, periodic: tuple[bool, ...] | FloatArray) -> FloatArray:
    """A task-space difference with its periodic coordinates wrapped into [-pi, pi).

    Args:
        d: a difference x_a - x_b, shape (dim,) or (k, dim); not modified.
        periodic: per coordinate, whether it is an angle modulo 2 pi.
    """
    mask = np.asarray(periodic, dtype=bool)
    if not mask.any():
        return d
    out = np.array(d, dtype=float)
    out[..., mask] = (out[..., mask] + math.pi) % (2.0 * math.pi) - math.pi
    return out


def periodic_flags(periodic: tuple[bool, ...] | FloatArray | None) -> tuple[bool, ...] | None:
    """``periodic`` as a tuple of bools, or None when no coordinate is periodic (or None)."""
    flags = tuple(bool(b) for b in periodic) if periodic is not None else ()
    return flags if any(flags) else None


def nearest_target(x: FloatArray, target: FloatArray,
                   periodic: tuple[bool, ...] | FloatArray) -> FloatArray:
    """``target`` with each periodic coordinate moved by whole turns to within pi of ``x``.

    So ``target - x`` is the short way round (crossing the branch cut).

    Only whole turns 2 pi k are added, and only where k != 0: a target already within pi of x
    is returned as it is (the same object), bit for bit.

    Args:
        x: the current task position, shape (dim,), or one per row, (k, dim).
        target: the task target, of x's shape (or (dim,) for rows of x); not modified.
        periodic: per coordinate, whether it is an angle modulo 2 pi.
    """
    mask = np.asarray(periodic, dtype=bool)
    if not mask.any():
        return target
    turns = np.round((np.asarray(target, float)[..., mask] - np.asarray(x, float)[..., mask])
                     / (2.0 * math.pi))
    if not turns.any():
        return target
    out = np.array(np.broadcast_to(target, turns.shape[:-1] + mask.shape), dtype=float)
    out[..., mask] -= 2.0 * math.pi * turns
    return out


@dataclass(frozen=True)
class Cartesian:
    """The identity: task coordinates are the point itself [m]."""

    name: str = "cartesian"
    dim: int = 3
    periodic: tuple[bool, ...] = (False, False, False)

    def map(self, p: FloatArray) -> FloatArray:
        """X = p."""
        return np.array(p, dtype=float)

    def jacobian(self, p: FloatArray) -> FloatArray:
        """The 3x3 identity (a fresh array)."""
        return _EYE3.copy()

    def compose(self, p: FloatArray, J_pos: FloatArray) -> FloatArray:
        """J_map(p) @ J_pos = J_pos, as a fresh array.

        ``J_pos + 0.0`` is bit for bit the product ``eye(3) @ J_pos`` the task Jacobian was
        formed with before (it turns -0.0 into +0.0 and leaves every other entry as is),
        without the matrix product.
        """
        return J_pos + 0.0


@dataclass(frozen=True)
class Egocentric:
    """Thesis eq. 8.8: horizontal angle phi [rad], vertical angle psi [rad], distance d.

    With p' = p - viewpoint: phi = atan2(-p'_x, -p'_z), psi = atan2(p'_y, sqrt(p'_x^2 + p'_z^2))
    (equal to sign(p'_y) arccos(sqrt(p'_x^2 + p'_z^2) / d)), d = |p'| / distance_unit.

    ``distance_unit`` [m] is the unit d is counted in: 1 (the default) is metres, 0.01
    centimetres. The space mixes angles and a distance, so the unit weighs the distance against
    the angles in the controller's direction, the learners' errors and the metrics
    (docs/results.md, "The thesis' skip rule, and the unit of the egocentric distance"). With
    the default every value is bit for bit the unscaled one.
    """

    viewpoint: tuple[float, float, float] = DEFAULT_VIEWPOINT
    name: str = "egocentric"
    dim: int = 3
    periodic: tuple[bool, ...] = (True, False, False)
    distance_unit: float = 1.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "_vp", np.asarray(self.viewpoint, dtype=float))
        unit = float(self.distance_unit)
        if not (math.isfinite(unit) and unit > 0):
            raise ConfigError(f"task_space.distance_unit = {self.distance_unit!r}: expected a "
                              "finite length > 0 [m] (1 for metres, 0.01 for centimetres)",
                              field="task_space.distance_unit", value=self.distance_unit,
                              expected="> 0 [m]")
        object.__setattr__(self, "_unit", unit)

    def map(self, p: FloatArray) -> FloatArray:
        """(phi, psi, d) of point p."""
        px, py, pz = (np.asarray(p, dtype=float) - self._vp).tolist()
        r = float(np.hypot(px, pz))  # libm hypot, as before (math.hypot rounds differently)
        d = math.sqrt(r * r + py * py)
        if self._unit != 1.0:
            d /= self._unit
        return np.array([math.atan2(-px, -pz), math.atan2(py, r), d])

    def jacobian(self, p: FloatArray) -> FloatArray:
        """Analytic derivative of (phi, psi, d) by p, shape (3, 3)."""
        px, py, pz = (np.asarray(p, dtype=float) - self._vp).tolist()
        r2 = px * px + pz * pz
        r = math.sqrt(r2)
        d2 = r2 + py * py
        d = math.sqrt(d2)
        if self._unit != 1.0:
            d_row = [px / d / self._unit, py / d / self._unit, pz / d / self._unit]
        else:
            d_row = [px / d, py / d, pz / d]
        return np.array([
            [pz / r2, 0.0, -px / r2],
            [-py * px / (r * d2), r / d2, -py * pz / (r * d2)],
            d_row,
        ])

    def compose(self, p: FloatArray, J_pos: FloatArray) -> FloatArray:
        """J_map(p) @ J_pos: the task Jacobian from the positional one."""
        return self.jacobian(p) @ J_pos


def make_task_map(kind: str, viewpoint: tuple[float, float, float] | None = None,
                  distance_unit: float | None = None) -> TaskMap:
    """A task map by name: ``cartesian`` or ``egocentric``.

    The egocentric map takes an optional viewpoint [m] and the unit of its distance [m]
    (default 1: metres); the Cartesian map takes neither (a distance unit other than 1 is an
    error).
    """
    if kind == "cartesian":
        if distance_unit is not None and float(distance_unit) != 1.0:
            raise ConfigError(f"task_space.distance_unit = {distance_unit!r} applies to the "
                              "egocentric task space only; the Cartesian one is in m",
                              field="task_space.distance_unit", value=distance_unit,
                              expected="1.0 with task_space.kind cartesian")
        return Cartesian()
    if kind == "egocentric":
        vp = DEFAULT_VIEWPOINT if viewpoint is None else tuple(float(v) for v in viewpoint)
        if len(vp) != 3:
            raise ConfigError(f"task_space.viewpoint needs 3 values, got {viewpoint!r}",
                              field="task_space.viewpoint", value=viewpoint, expected="[x, y, z]")
        unit = 1.0 if distance_unit is None else distance_unit
        return Egocentric(viewpoint=vp, distance_unit=unit)  # type: ignore[arg-type]
    raise ConfigError(f"unknown task_space.kind {kind!r}; expected 'cartesian' or 'egocentric'",
                      field="task_space.kind", value=kind, expected=" | ".join(TASK_SPACES))
