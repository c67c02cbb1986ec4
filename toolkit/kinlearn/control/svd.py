"""SVD inverse kinematics with adaptive smooth damping and nullspace projection (thesis 7.3).

With J = U W V^T (singular values w_i, i = 1..k, k = min(m, n)):

    h(w) = lambda^2 (1 + cos(pi w / (2 lambda))) / 2   if w < 2 lambda, else 0   (eq. 7.12)
    dq   = sum_{i<=k} v_i w_i / (w_i^2 + h(w_i)) u_i^T dx*  +  sum_{i>k} v_i v_i^T dq0  (eq. 7.17)

The nullspace sum over the last n - k columns of the full V equals (I - V_k V_k^T) dq0 with the
thin V_k, which is what the kernel computes (one thin SVD, no n x n matrix). At w = 0 the gain
w / (w^2 + h(w)) is 0, and it never exceeds about 0.7 / lambda, so dq stays finite and bounded
at exact singularities.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

try:  # the ufunc np.clip ends in
    from numpy._core.umath import clip as _clip
except ImportError:  # pragma: no cover - NumPy < 2
    from numpy.core.umath import clip as _clip

from kinlearn.control._numba import lapack_dgesdd, njit
from kinlearn.control.profile import VelocityProfile, desired_velocity
from kinlearn.control.secondary import JointCenter, NoSecondary, SecondaryConstraint
from kinlearn.control.shapes import check_step
from kinlearn.errors import ConfigError
from kinlearn.learning.types import FloatArray

__all__ = ["SvdController", "smooth_damping", "svd_solve"]


def smooth_damping(w: FloatArray | float, damping: float = 0.005) -> FloatArray:
    """Return the smooth damping term h(w) of thesis eq. 7.12.

    Args:
        w: singular value(s) [task units/rad], >= 0.
        damping: lambda, the singular value below half of which damping is strongest.

    Returns:
        h(w) = lambda^2 (1 + cos(pi w / (2 lambda))) / 2 for w < 2 lambda, else 0.

    """
    w = np.asarray(w, dtype=np.float64)
    lam = float(damping)
    h = 0.5 * lam * lam * (1.0 + np.cos(np.pi * w / (2.0 * lam))) if lam > 0 else np.zeros_like(w)
    return np.where(w < 2.0 * lam, h, 0.0)


@njit
def _finite_inputs(J: FloatArray, dx: FloatArray, dq0: FloatArray) -> bool:
    """Whether every entry of J, dx and dq0 is finite."""
    m, n = J.shape
    for i in range(m):
        if not math.isfinite(dx[i]):
            return False
        for j in range(n):
            if not math.isfinite(J[i, j]):
                return False
    for j in range(n):
        if not math.isfinite(dq0[j]):
            return False
    return True


@njit
def _damped_combination(U: FloatArray, s: FloatArray, V: FloatArray, dx: FloatArray,
                        dq0: FloatArray, lam: float, out: FloatArray) -> float:
    """Eq. 7.17 from a thin SVD J = U diag(s) V^T into ``out``; the smallest singular value.

    ``U[r, i]`` and ``V[j, i]`` index the i-th left and right singular vectors (any memory
    layout: NumPy's C-order result and LAPACK's Fortran-order buffers both pass as views).
    """
    m, n, k = U.shape[0], out.shape[0], s.shape[0]
    lam2 = lam * lam
    two_lam = 2.0 * lam
    for j in range(n):
        out[j] = dq0[j]
    for i in range(k):
        w = s[i]
        h = 0.5 * lam2 * (1.0 + math.cos(math.pi * w / two_lam)) if w < two_lam else 0.0
        den = w * w + h
        gain = w / den if den > 0.0 else 0.0
        u_dx = 0.0
        for r in range(m):
            u_dx += U[r, i] * dx[r]
        v_dq0 = 0.0
        for j in range(n):
            v_dq0 += V[j, i] * dq0[j]
        c = gain * u_dx - v_dq0
        for j in range(n):
            out[j] += c * V[j, i]
    return s[k - 1] if k > 0 else 0.0


@njit
def _svd_kernel(J: FloatArray, dx: FloatArray, dq0: FloatArray, lam: float,
                out: FloatArray) -> float:
    """Eq. 7.17 into ``out``; returns the smallest singular value, or -1 for non-finite input."""
    if not _finite_inputs(J, dx, dq0):
        return -1.0
    U, s, Vt = np.linalg.svd(J, full_matrices=False)
    return _damped_combination(U, s, Vt.T, dx, dq0, lam, out)


_DGESDD = lapack_dgesdd()


if _DGESDD is not None:
    @njit
    def _gesdd_lwork(m: int, n: int) -> int:
        """The optimal workspace size dgesdd reports for a thin SVD of an (m, n) matrix."""
        k = min(m, n)
        ints = np.array([m, n, m, m, k, -1, 0], dtype=np.int32)  # m n lda ldu ldvt lwork info
        jobz = np.array([ord("S")], dtype=np.int8)
        a = np.zeros(m * n)
        s = np.empty(k)
        u = np.empty(m * k)
        vt = np.empty(k * n)
        work = np.empty(1)
        iwork = np.empty(8 * k, dtype=np.int32)
        _DGESDD(jobz.ctypes, ints[0:].ctypes, ints[1:].ctypes, a.ctypes, ints[2:].ctypes,
                s.ctypes, u.ctypes, ints[3:].ctypes, vt.ctypes, ints[4:].ctypes, work.ctypes,
                ints[5:].ctypes, iwork.ctypes, ints[6:].ctypes)
        return int(work[0])

    @njit
    def _svd_center_kernel(J: FloatArray, dx: FloatArray, q: FloatArray, center: FloatArray,
                           gain: float, lam: float, out: FloatArray, fbuf: FloatArray,
                           ibuf: np.ndarray) -> float:
        """:func:`_svd_kernel` with dq0 = gain (center - q) and a direct dgesdd call.

        The same numbers as computing dq0 in NumPy and calling ``np.linalg.svd`` (the same
        IEEE operations elementwise; the same LAPACK routine with the same arguments and
        workspace size), with one dispatch per control step instead of several array
        operations, and without the workspace query and allocations Numba's svd makes on
        every call. ``fbuf``/``ibuf`` come from :func:`_workspace`.
        """
        m, n = J.shape
        k = min(m, n)
        o = 0
        a = fbuf[o:o + m * n].reshape((n, m))   # J in Fortran order (dgesdd overwrites it)
        o += m * n
        s = fbuf[o:o + k]
        o += k
        u = fbuf[o:o + k * m].reshape((k, m))   # U (m, k) in Fortran order: U[r, i] = u[i, r]
        o += k * m
        vt = fbuf[o:o + n * k].reshape((n, k))  # Vt (k, n) in Fortran order: Vt[i, j] = vt[j, i]
        o += n * k
        dq0 = fbuf[o:o + n]
        o += n
        work = fbuf[o:]
        for j in range(n):
            dq0[j] = gain * (center[j] - q[j])
        if not _finite_inputs(J, dx, dq0):
            return -1.0
        for i in range(m):
            for j in range(n):
                a[j, i] = J[i, j]
        ibuf[0], ibuf[1], ibuf[2], ibuf[3], ibuf[4], ibuf[6] = m, n, m, m, k, 0
        ibuf[5] = work.shape[0]
        ibuf[7] = ord("S")
        _DGESDD(ibuf[7:].view(np.int8).ctypes, ibuf[0:].ctypes, ibuf[1:].ctypes, a.ctypes,
                ibuf[2:].ctypes, s.ctypes, u.ctypes, ibuf[3:].ctypes, vt.ctypes,
                ibuf[4:].ctypes, work.ctypes, ibuf[5:].ctypes, ibuf[8:].ctypes,
                ibuf[6:].ctypes)
        if ibuf[6] != 0:              # np.linalg.svd raises LinAlgError here
            return -1.0
        return _damped_combination(u.T, s, vt, dx, dq0, lam, out)

    @njit
    def _reach_step_kernel(J: FloatArray, x: FloatArray, target: FloatArray, t: float,
                           q: FloatArray, par: FloatArray, vec: FloatArray, out: FloatArray,
                           fbuf: FloatArray, ibuf: np.ndarray) -> float:
        """One direct-loop control step: desired velocity, eq. 7.17, speed cap, integration.

        The same IEEE operations in the same order as ``desired_velocity`` (with ``dt``),
        :meth:`SvdController.step` and ``clip(q + dq dt, lower, upper)`` in NumPy (the
        task-space distance is a sequential sum of squares in both; checked bit for bit in
        tests/test_svd_fused.py), in one compiled call.

        Args:
            J: Jacobian (m, n), C-ordered.
            x: task position (m,).
            target: task target (m,).
            t: time since the task started, at the end of the step [s].
            q: joint angles (n,) [rad].
            par: [gain, lambda, v_max, accel, dt, dq_max (< 0: none)].
            vec: [center (n), lower (n), upper (n)].
            out: [dq (n), q_next (n), scaled flag].
            fbuf: float workspace of :func:`_workspace`.
            ibuf: int32 workspace of :func:`_workspace`.

        Returns:
            the smallest singular value, or -1 for non-finite input (dq = 0 then).
        """
        m = x.shape[0]
        n = q.shape[0]
        gain, lam, v_max, accel, dt, dq_max = par[0], par[1], par[2], par[3], par[4], par[5]
        dx = np.empty(m)
        dd = 0.0
        for i in range(m):
            dx[i] = target[i] - x[i]
            dd += dx[i] * dx[i]
        d = math.sqrt(dd)
        if d == 0.0:
            for i in range(m):
                dx[i] = 0.0
        else:
            sp = min(v_max, accel * max(t, 0.0), math.sqrt(2.0 * accel * d))
            if dt > 0:
                sp = min(sp, d / dt)
            f = sp / d
            for i in range(m):
                dx[i] = dx[i] * f
        dq = out[:n]
        w_min = _svd_center_kernel(J, dx, q, vec[:n], gain, lam, dq, fbuf, ibuf)
        out[2 * n] = 0.0
        if w_min < 0.0:
            for j in range(n):
                dq[j] = 0.0
        elif dq_max >= 0.0:
            peak = 0.0
            for j in range(n):
                a = abs(dq[j])
                if a > peak:
                    peak = a
            if peak > dq_max:
                f = dq_max / peak
                for j in range(n):
                    dq[j] *= f
                out[2 * n] = 1.0
        for j in range(n):
            v = q[j] + dq[j] * dt
            lo, hi = vec[n + j], vec[2 * n + j]
            out[n + j] = min(max(v, lo), hi)
        return w_min
else:  # pragma: no cover - without Numba/SciPy: dq0 in NumPy, np.linalg.svd
    def _gesdd_lwork(m: int, n: int) -> int:
        return 0

    def _svd_center_kernel(J: FloatArray, dx: FloatArray, q: FloatArray, center: FloatArray,
                           gain: float, lam: float, out: FloatArray, fbuf: FloatArray,
                           ibuf: np.ndarray) -> float:
        return _svd_kernel(J, dx, gain * (center - q), lam, out)

    _reach_step_kernel = None


_WORKSPACES: dict[tuple[int, int], tuple[FloatArray, np.ndarray]] = {}


def _workspace(m: int, n: int) -> tuple[FloatArray, np.ndarray]:
    """Buffers of :func:`_svd_center_kernel` for (m, n) (per process, made once per shape).

    The float buffer holds a, s, u, vt, dq0 and dgesdd's work array of exactly the queried
    optimal size (the size decides dgesdd's algorithm path); the int32 buffer the scalar
    arguments, jobz and iwork.
    """
    ws = _WORKSPACES.get((m, n))
    if ws is None:
        k = min(m, n)
        lwork = _gesdd_lwork(m, n)
        fbuf = np.zeros(m * n + k + k * m + n * k + n + lwork)
        ibuf = np.zeros(8 + 8 * k, dtype=np.int32)
        ws = _WORKSPACES[(m, n)] = (fbuf, ibuf)
    return ws


def svd_solve(J: FloatArray, dx: FloatArray, dq0: FloatArray | None = None,
              damping: float = 0.005) -> FloatArray:
    """Thesis eq. 7.17 for one Jacobian: the damped inverse of dx plus the projected dq0.

    Args:
        J: Jacobian, shape (m, n) [task units/rad].
        dx: desired task velocity, shape (m,) [task units/s].
        dq0: secondary joint velocity, shape (n,) [rad/s]; ``None`` for zero.
        damping: lambda of h(w).

    Returns:
        dq, shape (n,) [rad/s]; zeros if any input is not finite.

    """
    J = np.ascontiguousarray(J, dtype=np.float64)
    dx = np.ascontiguousarray(dx, dtype=np.float64)
    dq0 = np.zeros(J.shape[1]) if dq0 is None else np.ascontiguousarray(dq0, dtype=np.float64)
    out = np.empty(J.shape[1])
    try:
        ok = _svd_kernel(J, dx, dq0, float(damping), out)
    except np.linalg.LinAlgError:
        ok = -1.0
    if ok < 0.0:
        out[:] = 0.0
    return out


class SvdController:
    """The thesis controller: eq. 7.17 with a swappable secondary constraint.

    Args:
        damping: lambda of the smooth damping h(w) [task units/rad]; thesis 0.005.
        secondary: the secondary constraint realized in the nullspace (default none).
        dq_max: optional bound on the joint speeds [rad/s]; a larger dq is scaled down as a
            whole (direction kept). ``None`` (default) is the thesis formula unchanged.

    Attributes:
        secondary: the current secondary constraint; assign another to switch at run time.
        stats: counters: ``steps``; ``damped`` (steps whose smallest singular value was below
            2 lambda); ``nonfinite`` (steps with a non-finite J, dx* or dq0, answered with
            dq = 0); ``scaled`` (steps shortened to dq_max).

    """

    kind = "svd"

    def __init__(self, *, damping: float = 0.005, secondary: SecondaryConstraint | None = None,
                 dq_max: float | None = None) -> None:
        if not (math.isfinite(damping) and damping >= 0):
            raise ConfigError(f"svd damping must be finite and >= 0, got {damping}",
                              field="controller.damping", value=damping, expected=">= 0")
        if dq_max is not None and not dq_max > 0:
            raise ConfigError(f"svd dq_max must be > 0 or None, got {dq_max}",
                              field="controller.dq_max", value=dq_max, expected="> 0 [rad/s]")
        self.damping = float(damping)
        self.dq_max = None if dq_max is None else float(dq_max)
        self.secondary: SecondaryConstraint = secondary if secondary is not None else NoSecondary()
        self.stats: dict[str, int] = {"steps": 0, "damped": 0, "nonfinite": 0, "scaled": 0}

    def step(self, J: FloatArray, dx_des: FloatArray, q: FloatArray, dt: float) -> FloatArray:
        """Joint velocity for one control step.

        Args:
            J: task Jacobian at q, shape (m, n).
            dx_des: desired task velocity, shape (m,).
            q: joint configuration [rad], shape (n,).
            dt: control period [s] (unused by eq. 7.17; part of the controller interface).

        Returns:
            dq [rad/s], shape (n,), always finite.

        """
        J = np.ascontiguousarray(J, dtype=np.float64)     # no copy if it already is
        dx_des = np.ascontiguousarray(dx_des, dtype=np.float64)
        check_step(J, dx_des, q)
        out = np.empty(J.shape[1])
        sec = self.secondary
        try:
            if type(sec) is JointCenter and np.shape(q) == sec.center.shape and J.size:
                w_min = _svd_center_kernel(J, dx_des, np.ascontiguousarray(q, dtype=np.float64),
                                           sec.center, sec.gain, self.damping, out,
                                           *_workspace(*J.shape))
            else:
                w_min = _svd_kernel(J, dx_des, np.ascontiguousarray(sec.dq0(q),
                                                                    dtype=np.float64),
                                    self.damping, out)
        except np.linalg.LinAlgError:
            w_min = -1.0
        st = self.stats
        st["steps"] += 1
        if w_min < 0.0:
            st["nonfinite"] += 1
            out[:] = 0.0
            return out
        if w_min < 2.0 * self.damping:
            st["damped"] += 1
        if self.dq_max is not None:
            peak = float(np.abs(out).max())  # the method: no np.max argument handling
            if peak > self.dq_max:
                out *= self.dq_max / peak
                st["scaled"] += 1
        return out

    def velocity_stepper(self, profile: VelocityProfile, dt: float,
                         n: int) -> Callable[..., FloatArray]:
        """A function ``stepper(J, x, x_target, t, q) -> dq`` for the Drake controller system.

        ``dq = step(J, desired_velocity(x, x_target, t, profile, dt), q, dt)`` bit for bit,
        counted in :attr:`stats`; see :meth:`reach_stepper` (this is its step without the
        integration).

        Args:
            profile: desired-velocity profile.
            dt: control period [s].
            n: joints.
        """
        inf = np.full(n, np.inf)
        fused = self.reach_stepper(profile, dt, -inf, inf, _dq=True)
        return fused

    def reach_stepper(self, profile: VelocityProfile, dt: float, lower: FloatArray,
                      upper: FloatArray, _dq: bool = False) -> Callable[..., FloatArray]:
        """A function for the direct loop: ``stepper(J, x, x_target, t, q) -> q_next``.

        ``q_next = clip(q + step(J, desired_velocity(x, x_target, t, profile, dt), q, dt) dt,
        lower, upper)``, counted in :attr:`stats` like :meth:`step`, with the same numbers
        bit for bit. With the joint-centre secondary constraint (and Numba) the whole step is
        one compiled call; otherwise, or once :attr:`secondary` is replaced, it is that
        composition of the Python calls. ``profile``, ``dt`` and the limits are read now;
        the constraint's centre array and gain at every call.
        """
        lower = np.ascontiguousarray(lower, dtype=np.float64)
        upper = np.ascontiguousarray(upper, dtype=np.float64)
        sec0 = self.secondary
        dt = float(dt)

        def generic(J: FloatArray, x: FloatArray, x_target: FloatArray, t: float,
                    q: FloatArray) -> FloatArray:
            dx = desired_velocity(x, x_target, t, profile, dt=dt)
            if _dq:
                return self.step(J, dx, q, dt)
            return _clip(q + self.step(J, dx, q, dt) * dt, lower, upper)

        n = lower.shape[0]
        if (_reach_step_kernel is None or type(sec0) is not JointCenter
                or sec0.center.shape != (n,)):
            return generic
        par = np.array([sec0.gain, self.damping, profile.v_max, profile.accel, dt,
                        -1.0 if self.dq_max is None else self.dq_max])
        vec = np.empty(3 * n)
        vec[n:2 * n], vec[2 * n:] = lower, upper
        two_lam = 2.0 * self.damping
        st = self.stats
        kernel = _reach_step_kernel

        ws: dict[int, tuple[FloatArray, np.ndarray]] = {}

        def fused(J: FloatArray, x: FloatArray, x_target: FloatArray, t: float,
                  q: FloatArray) -> FloatArray:
            # any memory layout of float arrays gives the numbers of step() (which makes
            # C-ordered float64 copies first): the kernel reads elements, computes in float64
            sec = self.secondary
            m = x.shape[0]
            if sec is not sec0 or J.shape != (m, n) or q.shape != (n,) or m > 8:
                return generic(J, x, x_target, t, q)
            w = ws.get(m)
            if w is None:
                w = ws[m] = _workspace(m, n)
            vec[:n] = sec.center
            par[0] = sec.gain
            out = np.empty(2 * n + 1)
            w_min = kernel(J, x, x_target, float(t), q, par, vec, out, w[0], w[1])
            st["steps"] += 1
            if w_min < 0.0:
                st["nonfinite"] += 1
            elif w_min < two_lam:
                st["damped"] += 1
            if out[2 * n] != 0.0:
                st["scaled"] += 1
            return out[:n] if _dq else out[n:2 * n]

        return fused

    def __repr__(self) -> str:
        return f"SvdController(damping={self.damping}, secondary={self.secondary!r})"
