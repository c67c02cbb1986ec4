"""The learn-and-test protocol as an engine-agnostic state machine (thesis 8.3-8.5).

The machine sees one observation per control step — joint angles q, Cartesian point p, task
position x, the Jacobian the controller will use and the true one — and answers with a
:class:`Command`: the task-space target, whether learning is on, the time since the task
started (for the velocity profile) and, when a task starts from its own posture, a reset.
The direct engine (:mod:`kinlearn.experiment.engine`) and the Drake supervisor system
(:mod:`kinlearn.systems.supervisor`) both drive this same machine, so both give the same numbers.

Training: ``test_every`` control steps of continuous goal babbling per phase — when a target
is reached the next one follows from where the arm is; after a failed task the arm is reset to
the next task's start posture (with ``train_from_start`` every task starts from its own start
posture). Test: learning off, each task of the fixed test set from its
start posture; metrics gr, pe, ae_deg, steps (kinlearn.metrics) and jac_err (mean relative
Frobenius error of the Jacobian used against Pinocchio along the test trajectories) and
dir_err_deg (the direction error of its inverse there, kinlearn.jacobian_metrics). Beside
pe and ae_deg, measured in the controller's task space, pe_cart and ae_cart_deg are the same
metrics of the hand's Cartesian path p_0..p_k to the target point [m]: in the Cartesian task
space they equal pe and ae_deg; in another one (egocentric: angles [rad] and a distance [m] in
one vector) they put runs of different task spaces on one scale. A task space's periodic
coordinate (the egocentric horizontal angle) is taken the short way round: each command's
target is moved by whole turns to within pi of the arm's position
(:func:`kinlearn.taskspace.nearest_target`), and the metrics wrap its differences.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from kinlearn.jacobian_metrics import direction_error_deg
from kinlearn.learning.types import FloatArray
from kinlearn.metrics import aggregate, task_metrics
from kinlearn.scenario import ProtocolConfig
from kinlearn.tasks import Task
from kinlearn.taskspace import nearest_target, periodic_flags


@dataclass(frozen=True)
class Command:
    """What the machine asks for at one control step.

    Attributes:
        target: task-space target x*.
        t: time since the current task started at the end of the coming step [s]
            (velocity profile; the first step of a task already moves, as in kinlearn.control.reach).
        learn: whether the learner may learn from this step's transition.
        reset: joint angles the arm must be set to before control (None: no reset).
    """

    target: FloatArray
    t: float
    learn: bool
    reset: FloatArray | None = None


CURVE_FIELDS = ("train_step", "gr", "pe", "ae_deg", "steps", "n_rfs", "jac_err", "dir_err_deg",
                "train_gr", "train_tasks", "pe_cart", "ae_cart_deg")

CART_METRICS = ("pe_cart", "ae_cart_deg")
"""pe and ae_deg of the hand's Cartesian path, whatever the task space (module docstring)."""


def _norm(a: FloatArray) -> float:
    """|a| (Frobenius), computed as np.linalg.norm does (sqrt of the dot of the raveled array)."""
    v = a.ravel()
    return math.sqrt(v.dot(v))


def _rel_err(J_hat: FloatArray, J: FloatArray) -> float:
    den = _norm(J)
    return _norm(J_hat - J) / den if den > 0 else _norm(J_hat)


class ProtocolMachine:
    """Per-step state machine of the protocol.

    Args:
        cfg: protocol settings.
        dt: control period [s].
        test_tasks: the fixed test set.
        training: an endless iterator of training tasks.
        n_rfs: callable giving the learner's current number of receptive fields.
        on_phase: called with each finished curve row (progress reporting).
        periodic: per task coordinate, whether it is an angle modulo 2 pi (the task map's
            ``periodic``): targets and metrics take it the short way round. Default: none.
    """

    def __init__(self, cfg: ProtocolConfig, dt: float, test_tasks: Sequence[Task],
                 training: Iterator[Task], n_rfs: Callable[[], int],
                 on_phase: Callable[[dict[str, Any]], None] | None = None,
                 periodic: tuple[bool, ...] | None = None) -> None:
        self.cfg, self.dt = cfg, dt
        self.periodic = periodic_flags(periodic)
        self.test_tasks = list(test_tasks)
        self.training = training
        self.n_rfs = n_rfs
        self.on_phase = on_phase
        self.curve: list[dict[str, Any]] = []
        self.last_tasks: list[dict[str, float]] = []   # per-task metrics of the latest test
        self.done = False
        self.n_phases = -(-cfg.train_steps // cfg.test_every)
        self.train_step = 0
        self.phase_end = min(cfg.test_every, cfg.train_steps)
        self.mode = "train"
        self._fresh = True           # the next observation is a task start (no step counted)
        self._train_task = next(training)
        self._train_steps_in_task = 0
        self._train_t = 0.0
        self._train_q: FloatArray | None = None
        self._train_reached = 0
        self._train_tasks = 0
        self._test_i = 0
        self._results: list[dict[str, float]] = []
        self._errs: list[float] = []
        self._dir_errs: list[float] = []

    # -- the two entry points -------------------------------------------------------------
    def start(self) -> Command:
        """The first command: reset to the first training task's start posture."""
        self._fresh = True
        return Command(self._train_task.x_target, 0.0, False, self._train_task.q_start)

    def observe(self, q: FloatArray, p: FloatArray, x: FloatArray, J_used: FloatArray,
                J_true: FloatArray) -> Command:
        """Account for the state reached by the last command and return the next one."""
        if self.mode == "train":
            cmd = self._observe_train(q, p, x)
        else:
            cmd = self._observe_test(q, p, x, J_used, J_true)
        if self.periodic is not None and cmd.reset is None:
            target = nearest_target(x, cmd.target, self.periodic)
            if target is not cmd.target:
                cmd = replace(cmd, target=target)
        return cmd

    # -- training -------------------------------------------------------------------------
    def _observe_train(self, q: FloatArray, p: FloatArray, x: FloatArray) -> Command:
        cfg = self.cfg
        if self._fresh:
            self._fresh = False
        else:
            self.train_step += 1
            self._train_steps_in_task += 1
            self._train_t += self.dt
        task = self._train_task
        if self.train_step >= self.phase_end:
            self._train_q = q.copy()
            return self._begin_test()
        if _norm(p - task.p_target) < cfg.goal_threshold:
            self._train_reached += 1
            self._train_tasks += 1
            self._next_train_task()
            if cfg.train_from_start:
                self._fresh = True
                return Command(self._train_task.x_target, 0.0, False, self._train_task.q_start)
            return Command(self._train_task.x_target, self.dt, True)
        if self._train_steps_in_task >= cfg.step_limit:
            self._train_tasks += 1
            self._next_train_task()
            self._fresh = True
            return Command(self._train_task.x_target, 0.0, False, self._train_task.q_start)
        return Command(task.x_target, self._train_t + self.dt, True)

    def _next_train_task(self) -> None:
        self._train_task = next(self.training)
        self._train_steps_in_task = 0
        self._train_t = 0.0

    # -- test -----------------------------------------------------------------------------
    def _begin_test(self) -> Command:
        self.mode = "test"
        self._test_i = 0
        self._results, self._errs, self._dir_errs = [], [], []
        return self._start_test_task()

    def _start_test_task(self) -> Command:
        task = self.test_tasks[self._test_i]
        self._xs: list[FloatArray] = []
        self._ps: list[FloatArray] = []
        self._steps = 0
        self._fresh = True
        return Command(task.x_target, 0.0, False, task.q_start)

    def _observe_test(self, q: FloatArray, p: FloatArray, x: FloatArray, J_used: FloatArray,
                      J_true: FloatArray) -> Command:
        cfg = self.cfg
        task = self.test_tasks[self._test_i]
        if self._fresh:
            self._fresh = False
        else:
            self._steps += 1
        self._xs.append(x.copy())
        self._ps.append(p.copy())
        self._errs.append(_rel_err(J_used, J_true))
        self._dir_errs.append(direction_error_deg(J_used, J_true))
        reached = bool(_norm(p - task.p_target) < cfg.goal_threshold)
        if not reached and self._steps < cfg.step_limit:
            return Command(task.x_target, (self._steps + 1) * self.dt, False)
        metrics = task_metrics(np.array(self._xs), reached, self._steps, task.x_target,
                               self.periodic)
        hand = task_metrics(np.array(self._ps), reached, self._steps, task.p_target)
        metrics["pe_cart"], metrics["ae_cart_deg"] = hand["pe"], hand["ae_deg"]
        self._results.append(metrics)
        self._test_i += 1
        if self._test_i < len(self.test_tasks):
            return self._start_test_task()
        return self._end_test()

    def _end_test(self) -> Command:
        row = {"train_step": self.train_step, **aggregate(self._results),
               **{k: float(np.mean([r[k] for r in self._results])) for k in CART_METRICS},
               "n_rfs": int(self.n_rfs()), "jac_err": float(np.mean(self._errs)),
               "dir_err_deg": float(np.mean(self._dir_errs)),
               "train_gr": 100.0 * self._train_reached / max(self._train_tasks, 1),
               "train_tasks": self._train_tasks}
        self._train_reached = self._train_tasks = 0
        self.last_tasks = list(self._results)
        self.curve.append(row)
        if self.on_phase is not None:
            self.on_phase(row)
        if self.train_step >= self.cfg.train_steps:
            self.done = True
            return Command(self._train_task.x_target, 0.0, False)
        self.phase_end = min(self.train_step + self.cfg.test_every, self.cfg.train_steps)
        self.mode = "train"
        self._fresh = True
        assert self._train_q is not None
        return Command(self._train_task.x_target, self._train_t, False, self._train_q)

    @property
    def learning(self) -> bool:
        """Whether the current phase is a training phase."""
        return self.mode == "train"
