"""QP reaching controller that never commands a joint past its limit (beyond the thesis).

Per step it solves

    min_dq  |J dq - dx*|^2 + rho |dq|^2 + w0 |dq - dq0|^2
    s.t.    lo_i <= q_i + dq_i dt <= hi_i,   |dq_i| <= dq_max,

with lo_i = min(q_i, lower_i + margin) and hi_i = max(q_i, upper_i - margin): the next position
stays ``margin`` inside the limits, and a joint already inside that band may stay or move
inwards but never further out (so dq = 0 is always feasible). As a QP in standard form:
H = J^T J + (rho + w0) I, g = -(J^T dx* + w0 dq0), box bounds only.

Thesis Fig. 7.8 shows why: the SVD controller does not know the limits, so a joint driven into
its limit is clipped and the arm stalls; the QP redistributes the motion to the other joints.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from kinlearn.control._numba import njit
from kinlearn.control.qp_backends import DEFAULT_SOLVER, make_backend
from kinlearn.control.secondary import NoSecondary, SecondaryConstraint
from kinlearn.control.shapes import check_step
from kinlearn.control.svd import _svd_kernel
from kinlearn.errors import ConfigError
from kinlearn.learning.types import FloatArray

__all__ = ["QpController", "step_bounds"]


@njit
def _qp_terms(J: FloatArray, dx: FloatArray, dq0: FloatArray, q: FloatArray, lower: FloatArray,
              upper: FloatArray, margin: float, dq_max: float, dt: float, mu: float, w0: float,
              H: FloatArray, g: FloatArray, lb: FloatArray, ub: FloatArray) -> bool:
    """Fill H, g, lb, ub; False if an input is not finite."""
    m, n = J.shape
    for i in range(m):
        if not math.isfinite(dx[i]):
            return False
        for j in range(n):
            if not math.isfinite(J[i, j]):
                return False
    for j in range(n):
        if not (math.isfinite(dq0[j]) and math.isfinite(q[j])):
            return False
    for a in range(n):
        for b in range(a, n):
            s = 0.0
            for r in range(m):
                s += J[r, a] * J[r, b]
            H[a, b] = s
            H[b, a] = s
        H[a, a] += mu
        s = 0.0
        for r in range(m):
            s += J[r, a] * dx[r]
        g[a] = -(s + w0 * dq0[a])
        lo = min(q[a], lower[a] + margin)
        hi = max(q[a], upper[a] - margin)
        lb[a] = max(-dq_max, (lo - q[a]) / dt)
        ub[a] = min(dq_max, (hi - q[a]) / dt)
    return True


@njit
def _clip_finite(dq: FloatArray, lb: FloatArray, ub: FloatArray) -> bool:
    """Clip dq to [lb, ub] in place; False if dq is not finite."""
    for i in range(dq.shape[0]):
        if not math.isfinite(dq[i]):
            return False
        dq[i] = min(max(dq[i], lb[i]), ub[i])
    return True


def step_bounds(q: FloatArray, lower: FloatArray, upper: FloatArray, dt: float, margin: float,
                dq_max: float) -> tuple[FloatArray, FloatArray]:
    """Joint-velocity bounds [rad/s] of one step: the QP's constraints, also used to clip.

    Args:
        q: joint configuration [rad].
        lower: lower joint limits [rad].
        upper: upper joint limits [rad].
        dt: control period [s].
        margin: distance [rad] kept from the limits.
        dq_max: joint speed limit [rad/s].

    Returns:
        (lb, ub) with lb <= 0 <= ub.

    """
    lo = np.minimum(q, lower + margin)
    hi = np.maximum(q, upper - margin)
    return np.maximum(-dq_max, (lo - q) / dt), np.minimum(dq_max, (hi - q) / dt)


class QpController:
    """Damped least squares as a QP with joint position and velocity limits.

    Args:
        lower: lower joint limits [rad].
        upper: upper joint limits [rad].
        dt: default control period [s] (``step`` takes the actual one).
        solver: QP backend name (see :mod:`kinlearn.control.qp_backends`); default ``box``,
            kinlearn's exact active-set solver.
        rho: damping weight [task units^2 / rad^2]: with it the joint speeds stay bounded at
            singularities (gain at most 1 / (2 sqrt(rho + w0))).
        w0: weight of the secondary velocity [task units^2 / rad^2]; in the nullspace of J the
            solution is w0 / (rho + w0) dq0.
        margin: distance kept from the joint limits [rad].
        dq_max: joint speed limit [rad/s] (the URDF velocity limit of arm7 and planar2).
        secondary: secondary constraint (default none).
        damping: lambda of the SVD fallback step [task units/rad].

    Attributes:
        secondary: current secondary constraint; assign to switch at run time.
        stats: counters ``steps``, ``fallbacks`` (solver failures answered with the SVD step
            clipped to the bounds), ``nonfinite`` (non-finite input, answered with dq = 0).
        solver: name of the backend in use.

    """

    kind = "qp"

    def __init__(self, *, lower: Sequence[float] | FloatArray, upper: Sequence[float] | FloatArray,
                 dt: float = 0.05, solver: str = DEFAULT_SOLVER, rho: float = 1e-6,
                 w0: float = 1e-4, margin: float = 0.01, dq_max: float = 3.0,
                 secondary: SecondaryConstraint | None = None, damping: float = 0.005) -> None:
        lo = np.ascontiguousarray(lower, dtype=np.float64).reshape(-1)
        hi = np.ascontiguousarray(upper, dtype=np.float64).reshape(-1)
        if lo.shape != hi.shape or lo.size == 0 or np.any(~np.isfinite(lo) | ~np.isfinite(hi)):
            raise ConfigError("QpController needs finite lower/upper limits of equal length",
                              field="controller.lower/upper", value=(lo.tolist(), hi.tolist()),
                              expected="two equally long finite vectors [rad]")
        checks = {"dt": (dt, dt > 0), "rho": (rho, rho >= 0), "w0": (w0, w0 >= 0),
                  "margin": (margin, margin >= 0), "dq_max": (dq_max, dq_max > 0),
                  "damping": (damping, damping >= 0)}
        for name, (value, ok) in checks.items():
            if not (math.isfinite(value) and ok):
                raise ConfigError(f"qp controller {name} = {value!r} is out of range",
                                  field=f"controller.{name}", value=value,
                                  expected="> 0" if name in ("dt", "dq_max") else ">= 0")
        if rho + w0 <= 0:
            raise ConfigError("qp controller needs rho + w0 > 0 (a strictly convex QP)",
                              field="controller.rho", value=rho, expected="rho + w0 > 0")
        if np.any(hi - lo < 2 * margin):
            raise ConfigError(f"qp margin {margin} rad leaves no room in a joint range",
                              field="controller.margin", value=margin,
                              expected=f"<= {float(np.min(hi - lo)) / 2:.4g}")
        self.lower, self.upper = lo, hi
        self.n = lo.size
        self.dt = float(dt)
        self.rho, self.w0, self.margin, self.dq_max = float(rho), float(w0), float(margin), \
            float(dq_max)
        self.damping = float(damping)
        self.secondary: SecondaryConstraint = secondary if secondary is not None else NoSecondary()
        self._backend = make_backend(solver, self.n)
        self.solver = solver
        self.stats: dict[str, int] = {"steps": 0, "fallbacks": 0, "nonfinite": 0}
        n = self.n
        self._H = np.empty((n, n))
        self._g = np.empty(n)
        self._lb = np.empty(n)
        self._ub = np.empty(n)

    def step(self, J: FloatArray, dx_des: FloatArray, q: FloatArray, dt: float) -> FloatArray:
        """Joint velocity for one control step.

        Args:
            J: task Jacobian at q, shape (m, n).
            dx_des: desired task velocity, shape (m,).
            q: joint configuration [rad], shape (n,), within the limits.
            dt: control period [s] over which dq is applied.

        Returns:
            dq [rad/s], shape (n,), finite, with q + dq dt inside the limits.

        """
        J = np.ascontiguousarray(J, dtype=np.float64)     # no copy if it already is
        dx_des = np.ascontiguousarray(dx_des, dtype=np.float64)
        q = np.ascontiguousarray(q, dtype=np.float64)
        check_step(J, dx_des, q, self.n)
        st = self.stats
        st["steps"] += 1
        dq0 = np.ascontiguousarray(self.secondary.dq0(q), dtype=np.float64)
        H, g, lb, ub = self._H, self._g, self._lb, self._ub
        if not _qp_terms(J, dx_des, dq0, q, self.lower, self.upper, self.margin, self.dq_max,
                         float(dt), self.rho + self.w0, self.w0, H, g, lb, ub):
            st["nonfinite"] += 1
            return np.zeros(self.n)
        dq = self._backend.solve(H, g, lb, ub)
        if dq is not None and _clip_finite(dq, lb, ub):
            return dq
        st["fallbacks"] += 1
        dq = np.empty(self.n)
        try:
            ok = _svd_kernel(J, dx_des, dq0, self.damping, dq)
        except np.linalg.LinAlgError:
            ok = -1.0
        if ok < 0.0:
            dq[:] = 0.0
        _clip_finite(dq, lb, ub)
        return dq

    def __repr__(self) -> str:
        return (f"QpController(solver={self.solver!r}, rho={self.rho}, w0={self.w0}, "
                f"margin={self.margin}, dq_max={self.dq_max}, secondary={self.secondary!r})")
