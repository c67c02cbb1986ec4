"""The direct engine: the protocol machine driven by a plain Python loop (no Drake).

Per control step: learn from the last transition, query the Jacobian, let the protocol machine
decide, compute the desired task velocity, invert the Jacobian, integrate
q <- clip(q + dq dt). The Drake diagram (kinlearn.diagrams) runs the same steps as systems.
With the SVD controller the last three are one compiled call
(:meth:`~kinlearn.control.svd.SvdController.reach_stepper`, the same numbers bit for bit).
With ``plant.kind: physics`` the last step is a control period of the Drake MultibodyPlant
(:class:`kinlearn.systems.physics.PhysicsStepper`) instead, and q is what it measures.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

try:  # the ufunc np.clip ends in, without its Python-level argument handling (~3 us a call)
    from numpy._core.umath import clip as _clip
except ImportError:  # pragma: no cover - NumPy < 2
    from numpy.core.umath import clip as _clip

from kinlearn.control import VelocityProfile, desired_velocity
from kinlearn.experiment.protocol import ProtocolMachine
from kinlearn.experiment.setup import RunParts, parts_of
from kinlearn.experiment.sources import checking_samples
from kinlearn.scenario import Scenario


@dataclass
class RunResult:
    """Outcome of one run.

    Attributes:
        seed: the run's seed.
        curve: one row per test phase (see protocol.CURVE_FIELDS).
        final: the metrics of the last test phase.
        parts: the run's pieces (the learner is ``parts.source.learner`` for learned sources).
        control_steps: control ticks simulated: training, test and reset ticks and the last
            one, as the Drake diagram counts them (:func:`kinlearn.diagrams.ticks_of`).
        stats: the training controller's counters (e.g. the QP's solves); when the test
            phases have their own controller (``protocol.test_secondary_gain`` set, or
            ``protocol.explore`` > 0) its steps are not counted.
        tasks: the last test phase per task, in the test set's order: ``{gr, pe, ae_deg,
            steps}`` each (``final`` holds their means).
    """

    seed: int
    curve: list[dict[str, Any]]
    final: dict[str, Any]
    parts: RunParts
    control_steps: int = 0
    tasks: list[dict[str, float]] = field(default_factory=list)
    stats: dict[str, Any] = field(default_factory=dict)


def run_direct(sc: Scenario, seed: int,
               on_phase: Callable[[dict[str, Any]], None] | None = None) -> RunResult:
    """Run the whole protocol for one seed with the direct loop."""
    parts = parts_of(sc, seed)
    robot, tk, source, ctrl = parts.robot, parts.tk, parts.source, parts.controller
    test_ctrl = parts.test_controller or ctrl   # protocol.test_secondary_gain
    dt = sc.plant.dt
    lower, upper = robot.lower, robot.upper
    profile = VelocityProfile(v_max=sc.protocol.v_max, accel=sc.protocol.accel)
    machine = ProtocolMachine(sc.protocol, dt, parts.test_tasks, iter(parts.training),
                              lambda: source.n_rfs,
                              checking_samples(source, on_phase, robot.n_joints, tk.dim,
                                               sc.controller.kind),
                              periodic=tk.task_map.periodic)
    cmd = machine.start()
    q = cmd.reset.copy()
    physics = None
    if sc.plant.kind == "physics":
        from kinlearn.systems.physics import PhysicsStepper

        physics = PhysicsStepper(robot=robot, settings=sc.plant.physics_settings(), dt=dt, q0=q)
    steppers = {} if physics is not None else {   # SVD, kinematic plant: one compiled call
        c: c.reach_stepper(profile, dt, lower, upper)
        for c in {id(ctrl): ctrl, id(test_ctrl): test_ctrl}.values()
        if hasattr(c, "reach_stepper")}
    steps = 0
    learn = False
    while True:
        steps += 1   # one tick: a reset or a step, and the last one that ends the protocol
        if cmd.reset is not None:
            q = cmd.reset.copy() if physics is None else physics.reset(cmd.reset)
            source.reset()
        p, x, J_true = tk.task_jacobian(q)
        source.observe(q, x, learn)
        J = source.jacobian(q, J_true)
        cmd = machine.observe(q, p, x, J, J_true)
        if machine.done:
            break
        learn = cmd.learn
        if cmd.reset is not None:
            continue
        c = ctrl if learn else test_ctrl
        stepper = steppers.get(c)
        if stepper is not None:
            q = stepper(J, x, cmd.target, cmd.t, q)
        else:
            dq = c.step(J, desired_velocity(x, cmd.target, cmd.t, profile, dt=dt), q, dt)
            q = _clip(q + dq * dt, lower, upper) if physics is None else physics.step(dq)
    final = dict(machine.curve[-1])
    return RunResult(seed=seed, curve=machine.curve, final=final, parts=parts,
                     control_steps=steps, stats=dict(getattr(ctrl, "stats", {})),
                     tasks=machine.last_tasks)
