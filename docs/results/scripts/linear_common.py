"""Shared helpers of the linear-baseline study (docs/results/linear.md).

``run_instrumented`` is the direct engine's loop (kinlearn.experiment.engine.run_direct) with
hooks to change one thing at a time without touching the core: a wrapper around the
controller, a replacement Jacobian source, and a per-step log of the training phase (online
goal rate per window, trace of P, joint speeds, samples learned).
"""

from __future__ import annotations

import json
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from kinlearn.control import VelocityProfile, desired_velocity
from kinlearn.experiment.protocol import ProtocolMachine
from kinlearn.experiment.setup import parts_of
from kinlearn.metrics import task_metrics
from kinlearn.scenario import load_scenario

RESULTS = Path("/tmp/linear_data")


def scenario(name: str = "arm7-cartesian-linear", **overrides: Any):  # noqa: ANN201
    """The shipped scenario with dotted overrides (as ``--set``)."""
    return load_scenario(name, overrides)


@dataclass
class Log:
    """Training-phase log, one entry per control step while learning is on."""

    dq_norm: list[float] = field(default_factory=list)
    trace_p: list[float] = field(default_factory=list)
    learned: list[int] = field(default_factory=list)
    q: list[np.ndarray] = field(default_factory=list)
    online: list[dict[str, float]] = field(default_factory=list)
    p_min_eig: list[float] = field(default_factory=list)


def run_instrumented(sc, seed: int, *, wrap_controller: Callable | None = None,  # noqa: ANN001
                     wrap_source: Callable | None = None, log_every: int = 1,
                     on_phase: Callable | None = None,
                     machine_cls: type = ProtocolMachine) -> dict[str, Any]:
    """Run the protocol for one seed with optional wrappers; return curve, log, parts.

    Args:
        sc: the scenario.
        seed: the run's seed.
        wrap_controller: ctrl -> ctrl (e.g. joint-speed limit, other secondary constraint).
        wrap_source: (source, parts) -> source (e.g. other sample timing).
        log_every: log every k-th training step.
        on_phase: called with each curve row.
        machine_cls: the protocol machine (a subclass changes one protocol detail).
    """
    parts = parts_of(sc, seed)
    robot, tk = parts.robot, parts.tk
    source, ctrl = parts.source, parts.controller
    if wrap_controller is not None:
        ctrl = wrap_controller(ctrl)
    if wrap_source is not None:
        source = wrap_source(source, parts)
    dt = sc.plant.dt
    lower, upper = robot.lower, robot.upper
    profile = VelocityProfile(v_max=sc.protocol.v_max, accel=sc.protocol.accel)
    machine = machine_cls(sc.protocol, dt, parts.test_tasks, iter(parts.training),
                              lambda: source.n_rfs, on_phase)
    learner = getattr(source, "learner", None)
    plug = getattr(learner, "_impl", None) or getattr(learner, "impl", None) or learner
    log = Log()
    cmd = machine.start()
    q = cmd.reset.copy()
    learn = False
    k = 0
    traj: list[np.ndarray] = []
    errs: list[float] = []
    while True:
        if cmd.reset is not None:
            q = cmd.reset.copy()
            source.reset()
        p, x, J_true = tk.task_jacobian(q)
        n_before = getattr(plug, "n_samples", 0)
        source.observe(q, x, learn)
        J = source.jacobian(q, J_true)
        mode, task = machine.mode, machine._train_task
        n_tasks, n_reached = machine._train_tasks, machine._train_reached
        cmd = machine.observe(q, p, x, J, J_true)
        if mode == "train":  # online (training) metrics per task, as the offline ones
            traj.append(x.copy())
            if machine._train_tasks > n_tasks:
                X = np.array(traj)
                m = task_metrics(X, machine._train_reached > n_reached, len(X) - 1,
                                 task.x_target)
                m["train_step"] = machine.train_step
                m["jac_err"] = float(np.mean(errs)) if errs else np.nan
                log.online.append(m)
                traj = [x.copy()] if cmd.reset is None else []
                errs = []
            if learn:
                errs.append(float(np.linalg.norm(J - J_true) / np.linalg.norm(J_true)))
        if machine.done:
            break
        if learn and machine.learning:
            k += 1
            if k % log_every == 0:
                log.learned.append(int(getattr(plug, "n_samples", 0) != n_before))
                P = getattr(plug, "P", None)
                log.trace_p.append(float(np.trace(P)) if P is not None else np.nan)
                if P is not None and k % 10 == 0:
                    ok = np.isfinite(P).all()
                    log.p_min_eig.append(float(np.linalg.eigvalsh(0.5 * (P + P.T))[0])
                                         if ok else np.nan)
                log.q.append(q.copy())
        learn = cmd.learn
        if cmd.reset is not None:
            continue
        dx = desired_velocity(x, cmd.target, cmd.t, profile)
        dq = ctrl.step(J, dx, q, dt)
        if learn and machine.learning and k % log_every == 0:
            log.dq_norm.append(float(np.linalg.norm(dq)))
        q = np.clip(q + dq * dt, lower, upper)
    return {"curve": machine.curve, "log": log, "parts": parts, "source": source,
            "learner": plug}


def inner(learner):  # noqa: ANN001, ANN201
    """The plugin object inside a kinlearn Learner wrapper."""
    for name in ("_impl", "impl", "_learner", "learner", "model", "_model"):
        obj = getattr(learner, name, None)
        if obj is not None and hasattr(obj, "jacobian"):
            return obj
    return learner


def save_json(name: str, data: Any) -> Path:
    """Write /tmp/linear_data/<name>.json (numbers behind the figures)."""
    RESULTS.mkdir(parents=True, exist_ok=True)
    path = RESULTS / f"{name}.json"
    path.write_text(json.dumps(data, indent=1, default=float))
    return path


def say(*args: Any) -> None:
    """Print and flush (long runs)."""
    print(*args, flush=True)
    sys.stdout.flush()


def stable_learn(impl, *, p_max: float, p_min: float = 0.0, sym_only: bool = False,  # noqa: ANN001, ANN201
                 tr_max: float | None = None):
    """A replacement for LinearJacobian.learn with a positive-definite, bounded P.

    The core update (kinlearn.rls.rls_update) is applied, then P is symmetrized and its
    eigenvalues are clipped to [p_min, p_max] (``sym_only``: symmetrize only; ``tr_max``: then
    scale P down to that trace, as the core's trace_max does). This is the
    proposed core change: bound the eigenvalues of P, not only its trace — under forgetting
    the round-off of P - g u^T P grows by 1/lambda per step, P turns indefinite with its trace
    still bounded, and then diverges (measured in linear_forget.py / linear.md).
    """
    from kinlearn.rls import rls_update

    lam = impl.params.forgetting

    def learn(sample) -> None:  # noqa: ANN001
        if np.linalg.norm(sample.dq) < impl.params.min_excitation:
            return
        rls_update(impl.beta, impl.P, sample.dq, sample.dx, forgetting=lam)
        P = 0.5 * (impl.P + impl.P.T)
        if not sym_only:
            w, V = np.linalg.eigh(P)
            P = (V * np.clip(w, p_min, p_max)) @ V.T
        if tr_max is not None and np.trace(P) > tr_max:
            P *= tr_max / np.trace(P)
        impl.P[...] = P
        impl.n_samples += 1

    impl.learn = learn
    return impl


def rls_update_symmetric(beta, P, u, y, *, forgetting: float = 1.0, weight: float = 1.0,  # noqa: ANN001
                         trace_max: float | None = None) -> None:
    """kinlearn.rls.rls_update with the one-line fix proposed for the core.

    The downdate is written ``P -= outer(Pu, Pu) / den`` (bitwise symmetric) instead of
    ``P -= outer(g, Pu)`` with ``g = Pu / den`` (symmetric only up to round-off, which the
    division by lambda then amplifies by 1/lambda per step). Everything else is unchanged.
    """
    Pu = P @ u
    den = forgetting / weight + u @ Pu
    beta += np.outer(Pu / den, y - u @ beta)
    P -= np.outer(Pu, Pu) / den
    if forgetting != 1.0:
        P /= forgetting
    if trace_max is not None:
        tr = np.trace(P)
        if tr > trace_max:
            P *= trace_max / tr


def patch_symmetric(impl):  # noqa: ANN001, ANN201
    """LinearJacobian.learn using :func:`rls_update_symmetric` (core trace bound kept)."""
    def learn(sample) -> None:  # noqa: ANN001
        if np.linalg.norm(sample.dq) < impl.params.min_excitation:
            return
        rls_update_symmetric(impl.beta, impl.P, sample.dq, sample.dx,
                             forgetting=impl.params.forgetting, trace_max=impl.trace_max)
        impl.n_samples += 1

    impl.learn = learn
    return impl
