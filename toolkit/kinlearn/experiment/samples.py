"""Learning samples from consecutive control steps (spec ALGORITHMS.md section 6)."""

from __future__ import annotations

import numpy as np

from kinlearn.learning.types import FloatArray, Sample
from kinlearn.taskspace import periodic_flags, wrap_difference


class SampleBuilder:
    """Builds the sample of step t from (q_{t-1}, x_{t-1}) and (q_t, x_t).

    dq = (q_t - q_{t-1}) / dt and dx = (x_t - x_{t-1}) / dt, at q_{t-1}. No sample is made
    across a reset, while a joint sits at a limit (unless ``learn_at_limits``), for a step that
    did not move, or when |dx - J(q_{t-1}) dq| is below ``min_error``. Periodic task coordinates
    (the egocentric horizontal angle) are differenced modulo 2 pi: a step across the branch cut
    at +-pi is the small step it is, not a jump of 2 pi / dt.

    Args:
        lower: lower joint limits [rad].
        upper: upper joint limits [rad].
        dt: control period [s].
        learn_at_limits: keep samples while a joint is at a limit.
        min_error: skip samples the current model already predicts this well [task units/s].
        periodic: per task coordinate, whether it is an angle modulo 2 pi (a task map's
            ``periodic``); default: none.
    """

    def __init__(self, lower: FloatArray, upper: FloatArray, dt: float, *,
                 learn_at_limits: bool = False, min_error: float = 0.0,
                 periodic: tuple[bool, ...] | None = None) -> None:
        self.lower, self.upper, self.dt = np.asarray(lower), np.asarray(upper), float(dt)
        self.periodic = periodic_flags(periodic)
        self.learn_at_limits = learn_at_limits
        self.min_error = min_error
        self.q_prev: FloatArray | None = None
        self.x_prev: FloatArray | None = None
        self.skipped = 0
        self.made = 0

    def reset(self) -> None:
        """Forget the previous step (after a reset of the arm)."""
        self.q_prev = self.x_prev = None

    def push(self, q: FloatArray, x: FloatArray, J_prev: FloatArray | None = None
             ) -> Sample | None:
        """Record step t; return the sample (q_{t-1}, dq, x_{t-1}, dx) or None.

        Args:
            q: joint angles at step t [rad].
            x: task position at step t.
            J_prev: the model's Jacobian at q_{t-1} (for the min_error rule).
        """
        q_prev, x_prev = self.q_prev, self.x_prev
        self.q_prev, self.x_prev = q.copy(), x.copy()
        if q_prev is None or x_prev is None:
            return None
        if not self.learn_at_limits and (
            (q <= self.lower).any() or (q >= self.upper).any()
        ):
            self.skipped += 1
            return None
        dq = (q - q_prev) / self.dt
        if not dq.any():
            self.skipped += 1
            return None
        dx = (x - x_prev if self.periodic is None
              else wrap_difference(x - x_prev, self.periodic)) / self.dt
        if self.min_error > 0 and J_prev is not None and \
                np.linalg.norm(dx - J_prev @ dq) < self.min_error:
            self.skipped += 1
            return None
        self.made += 1
        return Sample(q=q_prev, dq=dq, x=x_prev, dx=dx)
