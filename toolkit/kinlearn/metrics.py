"""Reaching metrics of the thesis protocol (8.4): goals reached, path efficiency, angular error.

Per task, from the task-space trajectory x_0..x_k (the controller's task space) and the target
x*:

- ``gr`` [%]: 100 if the goal was reached (the Cartesian distance fell below the threshold
  within the step limit), else 0;
- ``pe`` [%]: path efficiency 100 |x_k - x_0| / sum_i |x_i - x_{i-1}| (thesis eq. 8.5);
- ``ae_deg`` [deg]: mean over the steps of the angle between the direction to the target,
  x* - x_{i-1}, and the step taken, x_i - x_{i-1};
- ``steps``: control steps taken (the step limit for a failed task).

In a task space with periodic coordinates (the egocentric horizontal angle, modulo 2 pi) every
difference of such a coordinate, step or direction to the target, is taken the short way round,
as the controller moves (:func:`kinlearn.taskspace.nearest_target`).

Choices: steps that did not move (or started on the target) have no direction and are left out
of the AE mean; a task that never moved gets pe = 0 and ae_deg = 90 (no progress), one that
started on its goal (0 steps) pe = 100 and ae_deg = 0. :func:`aggregate` averages all tasks,
failed ones included; ``gr`` is then the percentage of goals reached.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping

import numpy as np

from kinlearn.learning.types import FloatArray
from kinlearn.taskspace import nearest_target, wrap_difference

try:  # optional: the kernel below runs as plain Python without Numba
    from numba import njit as _njit

    _kernel_jit = _njit(cache=True)
except ImportError:  # pragma: no cover
    def _kernel_jit(f):  # type: ignore[no-untyped-def]
        return f

__all__ = ["METRICS", "aggregate", "task_metrics"]

METRICS = ("gr", "pe", "ae_deg", "steps")
"""Metric names, in report order."""

_EPS = 1e-12


@_kernel_jit
def _path_metrics(x: FloatArray, x_target: FloatArray) -> tuple[float, float, float, int]:
    """(path length, |x_k - x_0|, sum of step angles [rad], steps with a direction)."""
    k, m = x.shape
    path = 0.0
    ang = 0.0
    n_ang = 0
    for i in range(1, k):
        dd = 0.0
        tt = 0.0
        dt = 0.0
        for j in range(m):
            d = x[i, j] - x[i - 1, j]
            t = x_target[j] - x[i - 1, j]
            dd += d * d
            tt += t * t
            dt += d * t
        seg = math.sqrt(dd)
        path += seg
        tn = math.sqrt(tt)
        if seg > _EPS and tn > _EPS:
            c = min(1.0, max(-1.0, dt / (seg * tn)))
            ang += math.acos(c)
            n_ang += 1
    net = 0.0
    for j in range(m):
        net += (x[k - 1, j] - x[0, j]) ** 2
    return path, math.sqrt(net), ang, n_ang


def _wraps(x: FloatArray, x_target: FloatArray, mask: np.ndarray) -> bool:
    """Whether a step or a direction to the target of a periodic column is >= pi long.

    If so, the short way round differs from the raw difference.
    """
    xp = x[:, mask]
    return bool((np.abs(np.diff(xp, axis=0)) >= math.pi).any()
                or (np.abs(x_target[mask] - xp[:-1]) >= math.pi).any())


def _unwrapped(x: FloatArray, x_target: FloatArray,
               mask: np.ndarray) -> tuple[FloatArray, FloatArray]:
    """(trajectory, per-step targets) with the periodic columns' differences the short way round.

    The trajectory is unwrapped (its steps wrapped into [-pi, pi)), and for step i the target is
    moved by whole turns to within pi of x_{i-1} (row i - 1 of the targets).
    """
    xu = x.copy()
    steps = wrap_difference(np.diff(x, axis=0), mask)[:, mask]
    xu[1:, mask] = x[0, mask] + np.cumsum(steps, axis=0)
    T = np.array(np.broadcast_to(nearest_target(xu[:-1], x_target, mask), xu[:-1].shape))
    return xu, T


def _path_metrics_targets(x: FloatArray, T: FloatArray) -> tuple[float, float, float, int]:
    """:func:`_path_metrics` with a target per step (row i - 1 for step i)."""
    d = np.diff(x, axis=0)
    t = T - x[:-1]
    seg = np.sqrt((d * d).sum(axis=1))
    tn = np.sqrt((t * t).sum(axis=1))
    ok = (seg > _EPS) & (tn > _EPS)
    c = np.clip((d[ok] * t[ok]).sum(axis=1) / (seg[ok] * tn[ok]), -1.0, 1.0)
    net = math.sqrt(float(((x[-1] - x[0]) ** 2).sum()))
    return float(seg.sum()), net, float(np.arccos(c).sum()), int(ok.sum())


def task_metrics(x_traj: FloatArray, reached: bool, steps: int,
                 x_target: FloatArray, periodic: tuple[bool, ...] | None = None,
                 ) -> dict[str, float]:
    """Metrics of one task.

    Args:
        x_traj: task-space trajectory x_0..x_k, shape (k + 1, m).
        reached: whether the goal was reached.
        steps: control steps taken.
        x_target: target x*, shape (m,).
        periodic: per task coordinate, whether it is an angle modulo 2 pi (a task map's
            ``periodic``); its differences are taken the short way round. Default: none.

    Returns:
        ``{"gr", "pe", "ae_deg", "steps"}`` as floats.

    """
    x = np.ascontiguousarray(x_traj, dtype=np.float64)
    xt = np.ascontiguousarray(x_target, dtype=np.float64).reshape(-1)
    if x.ndim != 2 or x.shape[0] < 1 or xt.shape[0] != x.shape[1]:
        raise ValueError(f"x_traj must have shape (k + 1, m) and x_target (m,), got {x.shape}, "
                         f"{xt.shape}")
    gr = 100.0 if reached else 0.0
    if x.shape[0] == 1:
        return {"gr": gr, "pe": 100.0, "ae_deg": 0.0, "steps": float(steps)}
    mask = np.asarray(periodic if periodic is not None else (), dtype=bool)
    if mask.any() and mask.shape != (x.shape[1],):
        raise ValueError(f"periodic has {mask.shape[0]} entries for {x.shape[1]} coordinates")
    if mask.any() and _wraps(x, xt, mask):
        path, net, ang, n_ang = _path_metrics_targets(*_unwrapped(x, xt, mask))
    else:   # nothing to wrap: the sequential kernel, bit for bit as without ``periodic``
        path, net, ang, n_ang = _path_metrics(x, xt)
    if path < _EPS:
        return {"gr": gr, "pe": 0.0, "ae_deg": 90.0, "steps": float(steps)}
    ae = math.degrees(ang / n_ang) if n_ang else 90.0
    return {"gr": gr, "pe": 100.0 * net / path, "ae_deg": ae, "steps": float(steps)}


def aggregate(per_task: Iterable[Mapping[str, float]]) -> dict[str, float]:
    """Means over tasks: ``gr`` = % of goals reached, ``pe``, ``ae_deg``, ``steps``.

    Raises:
        ValueError: no tasks, or a task without one of the metrics.

    """
    rows = list(per_task)
    if not rows:
        raise ValueError("aggregate needs at least one task's metrics")
    out = {}
    for key in METRICS:
        try:
            out[key] = float(np.mean([r[key] for r in rows]))
        except KeyError:
            raise ValueError(f"a task's metrics lack {key!r}; expected keys {METRICS}") from None
    return out
