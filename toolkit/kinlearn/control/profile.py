"""Desired task velocity: a straight line to the target with the thesis velocity profile (7.4)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from kinlearn.errors import ConfigError
from kinlearn.learning.types import FloatArray

__all__ = ["VelocityProfile", "desired_velocity", "profile_speed"]


@dataclass(frozen=True)
class VelocityProfile:
    """Trapezoid-like speed profile of thesis Fig. 7.7.

    Attributes:
        v_max: cruise speed [task units/s]; thesis 0.30 m/s.
        accel: acceleration and deceleration [task units/s^2]; thesis v_max / 0.5 s = 0.60.

    """

    v_max: float = 0.30
    accel: float = 0.60

    def __post_init__(self) -> None:
        for name in ("v_max", "accel"):
            v = getattr(self, name)
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
                raise ConfigError(f"VelocityProfile.{name} must be a finite number > 0, got {v!r}",
                                  field=f"profile.{name}", value=v, expected="> 0")


def profile_speed(distance: float, t: float, profile: VelocityProfile,
                  dt: float | None = None) -> float:
    """Speed s = min(v_max, a t, sqrt(2 a d)) [task units/s] (thesis 7.4).

    Args:
        distance: remaining distance d = |x* - x| [task units].
        t: time since the task started [s].
        profile: the profile.
        dt: control period [s]. If given, s is also capped at d / dt so that one step cannot
            overshoot the target (a choice beyond the thesis: with the defaults it only acts
            within 2 a dt^2 = 3 mm of the target and stops the +-a dt^2 / 2 chatter there).

    """
    s = min(profile.v_max, profile.accel * max(t, 0.0), math.sqrt(2.0 * profile.accel * distance))
    if dt is not None and dt > 0:
        s = min(s, distance / dt)
    return s


def desired_velocity(x: FloatArray, x_target: FloatArray, t: float,
                     profile: VelocityProfile = VelocityProfile(),
                     dt: float | None = None) -> FloatArray:
    """Desired task velocity dx* = s (x* - x) / |x* - x| [task units/s].

    Args:
        x: current task position.
        x_target: target task position.
        t: time since the task started [s].
        profile: speed profile.
        dt: control period [s]; see :func:`profile_speed`.

    Returns:
        dx*, shape like x; zero at the target.

    """
    e = x_target - x
    # the sequential sum of squares, not e @ e: NumPy's dot of a short vector is not
    # sequential on every CPU (with AVX-512 it differs in the last bit in ~1 in 5 cases), and
    # the direct loop's compiled step computes exactly this sum
    dd = 0.0
    for v in e.tolist():
        dd += v * v
    d = math.sqrt(dd)
    if d == 0.0:
        return np.zeros_like(e)
    # profile_speed inlined (the same operations; one Python call less per control step)
    a = profile.accel
    s = min(profile.v_max, a * max(t, 0.0), math.sqrt(2.0 * a * d))
    if dt is not None and dt > 0:
        s = min(s, d / dt)
    return e * (s / d)
