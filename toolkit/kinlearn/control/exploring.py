"""Motor babbling on top of a reaching controller: Gaussian noise on the joint command."""

from __future__ import annotations

from typing import Any

import numpy as np

from kinlearn.errors import ConfigError
from kinlearn.learning.types import FloatArray

EXPLORE_STREAM = 0x6578706C
"""Spawn key of the noise stream in a run's seed sequence (independent of the task stream)."""


class ExploringController:
    """``inner.step(...) + n`` with n ~ N(0, sigma^2 I), one draw of n values per step.

    The protocol's training controller with ``protocol.explore > 0`` (beyond the thesis): the
    noise excites the joint directions that goal babbling and the nullspace constraint leave
    still, so each local model sees them (docs/results.md, "Exploration noise in training").
    The noise is added after the inner controller: its joint-speed bound and (QP) joint-limit
    constraints do not apply to it; the plant clips q to the joint limits as always.

    Args:
        inner: the controller whose command is perturbed (``step(J, dx_des, q, dt)``).
        sigma: standard deviation of the noise on every joint [rad/s], > 0.
        seed: the run's seed; the noise stream is ``SeedSequence(seed, spawn_key=(EXPLORE_STREAM,))``.
    """

    def __init__(self, inner: Any, sigma: float, seed: int) -> None:
        if not (isinstance(sigma, int | float) and np.isfinite(sigma) and sigma > 0):
            raise ConfigError(f"protocol.explore = {sigma!r}: expected a noise level > 0 [rad/s]",
                              field="protocol.explore", value=sigma, expected="> 0")
        self.inner, self.sigma = inner, float(sigma)
        self.kind = getattr(inner, "kind", "exploring")
        self._rng = np.random.default_rng(
            np.random.SeedSequence(seed, spawn_key=(EXPLORE_STREAM,)))

    def step(self, J: FloatArray, dx_des: FloatArray, q: FloatArray, dt: float) -> FloatArray:
        """The inner controller's command plus this step's noise [rad/s]."""
        dq = self.inner.step(J, dx_des, q, dt)
        return dq + self._rng.normal(0.0, self.sigma, dq.shape[0])

    @property
    def stats(self) -> dict[str, int]:
        """The inner controller's statistics."""
        return dict(getattr(self.inner, "stats", {}))
