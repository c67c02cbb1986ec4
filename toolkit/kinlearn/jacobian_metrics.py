"""How well a learned Jacobian serves inverse control.

Two measures: its relative error and the direction error of its inverse; and, to see which
task coordinate a model gets wrong, the relative error of each row of J.

The protocol's ``jac_err`` (relative Frobenius error |J_hat - J| / |J|) weighs an error by the
size of the entry it sits in, so it is dominated by the strong directions of J (the big joints'
columns). A controller, though, *inverts* J_hat, and an error along J's weakest singular
direction is amplified by 1 / s_min. When the controller asks for the task motion e and
commands dq = J_hat^+ e, the arm moves by J J_hat^+ e; the direction error is the angle between
that and e:

    dir_err_deg = mean over unit task directions e of angle(J J_hat^+ e, e)     [deg]

It is 0 for J_hat = J (J of full row rank) and for any positive multiple c J (a wrong speed is
not a wrong direction), and 90 deg where J J_hat^+ e = 0 (no motion: no progress). The
directions are the (3^m - 1) / 2 vectors of {-1, 0, 1}^m up to sign, normalized (13 for a
3-D task space: the axes, face and space diagonals) — a fixed, symmetric set, so the number
is deterministic; e and -e give the same angle. J_hat^+ is the plain Moore-Penrose inverse
(numpy.linalg.pinv): the measure is of the model, not of a controller's damping or nullspace
motion. Pure NumPy (no Drake).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterable
from functools import lru_cache

import numpy as np

from kinlearn.learning.types import FloatArray

__all__ = ["direction_error_deg", "errors_at", "relative_error", "row_errors", "row_errors_at",
           "task_directions"]


def relative_error(J_hat: FloatArray, J: FloatArray) -> float:
    """Relative Frobenius error |J_hat - J|_F / |J|_F (absolute if J is zero)."""
    den = float(np.linalg.norm(J))
    num = float(np.linalg.norm(J_hat - J))
    return num / den if den > 0 else num


def row_errors(J_hat: FloatArray, J: FloatArray) -> FloatArray:
    """Per task coordinate i: |row_i(J_hat - J)| / |row_i(J)| (absolute where row_i(J) = 0).

    Row i of J is the gradient of task coordinate i, so this tells which coordinate's motion a
    model predicts badly (e.g. an egocentric angle against the distance); shape (m,).
    """
    J_hat = np.asarray(J_hat, dtype=np.float64)
    J = np.asarray(J, dtype=np.float64)
    if J_hat.shape != J.shape or J.ndim != 2:
        raise ValueError(f"row_errors: J_hat {J_hat.shape} and J {J.shape} must be equal 2-D shapes")
    num = np.linalg.norm(J_hat - J, axis=1)
    den = np.linalg.norm(J, axis=1)
    return np.where(den > 0, num / np.where(den > 0, den, 1.0), num)


def row_errors_at(jacobian: Callable[[FloatArray], FloatArray],
                  truth: Callable[[FloatArray], FloatArray],
                  postures: Iterable[FloatArray]) -> FloatArray:
    """:func:`row_errors` of ``jacobian(q)`` against ``truth(q)`` per posture, shape (n, m).

    No postures give shape (0, 0): without a Jacobian evaluated, m is not known.
    """
    rows = [row_errors(jacobian(q), truth(q)) for q in postures]
    return np.array(rows) if rows else np.empty((0, 0))


@lru_cache(maxsize=8)
def _directions(m: int) -> FloatArray:
    rows = []
    for v in itertools.product((-1.0, 0.0, 1.0), repeat=m):
        nz = [x for x in v if x != 0.0]
        if nz and nz[0] > 0:          # one of each pair +-v
            rows.append(v)
    d = np.array(rows, dtype=np.float64)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    d.setflags(write=False)
    return d


def task_directions(m: int) -> FloatArray:
    """The (3^m - 1) / 2 unit directions the measure averages over, shape (k, m), read-only."""
    if not (isinstance(m, int) and 1 <= m <= 8):
        raise ValueError(f"task dimension must be an int in [1, 8], got {m!r}")
    return _directions(m)


def direction_error_deg(J_hat: FloatArray, J: FloatArray) -> float:
    """Mean angle [deg] between e and J J_hat^+ e over :func:`task_directions` (module doc).

    Args:
        J_hat: the learned Jacobian, shape (m, n).
        J: the true Jacobian (Pinocchio's), shape (m, n).
    """
    J_hat = np.asarray(J_hat, dtype=np.float64)
    J = np.asarray(J, dtype=np.float64)
    if J_hat.shape != J.shape or J.ndim != 2:
        raise ValueError(f"J_hat {J_hat.shape} and J {J.shape} must be equal 2-D shapes")
    if not np.isfinite(J_hat).all():  # the controllers move nothing on it (dq = 0): 90 deg
        return 90.0
    return float(_mean_angle(J_hat, J, task_directions(J.shape[0])))


def errors_at(jacobian: Callable[[FloatArray], FloatArray], truth: Callable[[FloatArray], FloatArray],
              postures: Iterable[FloatArray]) -> tuple[FloatArray, FloatArray]:
    """Per-posture relative Frobenius errors and direction errors.

    For each posture q: the relative Frobenius error of ``jacobian(q)`` against ``truth(q)`` and
    :func:`direction_error_deg`; two arrays of shape (number of postures,).
    """
    pairs = [(jacobian(q), truth(q)) for q in postures]
    return (np.array([relative_error(Jh, J) for Jh, J in pairs]),
            np.array([direction_error_deg(Jh, J) for Jh, J in pairs]))


def _mean_angle_py(J_hat: FloatArray, J: FloatArray, E: FloatArray) -> float:
    M = J @ np.linalg.pinv(J_hat)
    total = 0.0
    for k in range(E.shape[0]):
        y = M @ E[k]
        norm = math.sqrt(y @ y)
        if norm <= 1e-300:
            total += 90.0
        else:
            c = (y @ E[k]) / norm
            total += math.degrees(math.acos(min(1.0, max(-1.0, c))))
    return total / E.shape[0]


try:  # optional: compiled; the same code runs as plain Python without Numba
    from numba import njit

    _mean_angle = njit(cache=True)(_mean_angle_py)
except ImportError:  # pragma: no cover
    _mean_angle = _mean_angle_py
