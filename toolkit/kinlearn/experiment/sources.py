"""Jacobian sources: the analytic one (Pinocchio) and a learned one (any plugin)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol

from kinlearn.errors import KinlearnError
from kinlearn.experiment.samples import SampleBuilder
from kinlearn.learning.model import Learner
from kinlearn.learning.types import FloatArray


class JacobianSource(Protocol):
    """Gives the Jacobian the controller uses; may learn from consecutive steps."""

    def jacobian(self, q: FloatArray, J_true: FloatArray) -> FloatArray:
        """The Jacobian at q (``J_true`` is Pinocchio's, for the analytic source)."""

    def observe(self, q: FloatArray, x: FloatArray, learn: bool) -> None:
        """Record the state of this step; learn from the last transition if ``learn``."""

    def reset(self) -> None:
        """The arm was reset: the next transition is not a sample."""

    @property
    def n_rfs(self) -> int:
        """Receptive fields in use (0 for the analytic source)."""


class AnalyticSource:
    """Pinocchio's Jacobian; learns nothing."""

    n_rfs = 0

    def jacobian(self, q: FloatArray, J_true: FloatArray) -> FloatArray:
        """J_true itself."""
        return J_true

    def observe(self, q: FloatArray, x: FloatArray, learn: bool) -> None:
        """Nothing to learn."""

    def reset(self) -> None:
        """Nothing to forget."""


class LearnedSource:
    """A plugin learner fed with samples from consecutive control steps.

    Args:
        learner: the learner (from :func:`kinlearn.learning.create`).
        builder: turns consecutive steps into samples.
    """

    def __init__(self, learner: Learner, builder: SampleBuilder) -> None:
        self.learner = learner
        self.builder = builder
        self.learned = 0             # samples handed to the learner
        self._J: FloatArray | None = None

    def jacobian(self, q: FloatArray, J_true: FloatArray) -> FloatArray:
        """The learned Jacobian at q."""
        self._J = self.learner.jacobian(q)
        return self._J

    def observe(self, q: FloatArray, x: FloatArray, learn: bool) -> None:
        """Push the step; learn the resulting sample when learning is on.

        With learning off the step only becomes the start of the next transition.
        """
        if not learn:
            self.builder.reset()
            self.builder.push(q, x)
            return
        sample = self.builder.push(q, x, self._J)
        if sample is not None:
            self.learner.learn(sample)
            self.learned += 1

    def reset(self) -> None:
        """Break the chain of consecutive steps."""
        self.builder.reset()

    @property
    def n_rfs(self) -> int:
        """The learner's receptive fields."""
        return self.learner.n_rfs


def require_samples(source: object, row: dict[str, Any], n_joints: int, n_task: int,
                    controller: str) -> None:
    """Stop a run whose learner got no sample in its first training phase.

    With an untrained Jacobian (J = 0) the arm moves only through the secondary constraint in
    J's nullspace; if it never moves, nothing is ever learned and every further phase would be
    wasted. Call after each test phase (``row`` is the curve row just finished).
    """
    if not isinstance(source, LearnedSource) or source.learned or row["train_step"] == 0:
        return
    why = ""
    if controller == "svd" and n_joints <= n_task:
        why = (f" With J = 0 the svd controller moves the arm only in J's nullspace, and an arm "
               f"of {n_joints} joints in a {n_task}-D task space has none: use "
               "controller.kind=qp (its joint-centre term moves the arm from the start).")
    raise KinlearnError(f"the learner got no training sample in the first {row['train_step']} "
                        f"training steps: the arm never moved.{why}")


def checking_samples(source: object, on_phase: Callable[[dict[str, Any]], None] | None,
                     n_joints: int, n_task: int, controller: str
                     ) -> Callable[[dict[str, Any]], None]:
    """The protocol machine's per-phase callback: :func:`require_samples`, then ``on_phase``."""
    def phase(row: dict[str, Any]) -> None:
        require_samples(source, row, n_joints, n_task, controller)
        if on_phase is not None:
            on_phase(row)

    return phase
