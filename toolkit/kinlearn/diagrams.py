"""``build_reaching(scenario)``: the reaching loop of DESIGN.md as a Drake diagram.

::

    Supervisor --target, t--> ReachingController --dq--> KinematicPlant --q--+
        ^  ^ learn -> LearnedJacobian (or AnalyticJacobian) --J--^           |
        |  +-- p, x -- TaskSensor <--------------------------------------- q-+
        +-- reset ---------------------------------------------> plant.reset

Swapping the Jacobian source (analytic <-> any plugin) changes nothing else: both have the input
``q`` and the output ``J``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import Diagram, DiagramBuilder, System
from pydrake.systems.primitives import VectorLogSink

from kinlearn.control import VelocityProfile
from kinlearn.control.switched import SwitchedController
from kinlearn.experiment.engine import RunResult
from kinlearn.experiment.protocol import ProtocolMachine
from kinlearn.experiment.setup import RunParts, parts_of
from kinlearn.experiment.sources import LearnedSource, checking_samples
from kinlearn.scenario import Scenario
from kinlearn.systems import (
    AnalyticJacobian,
    KinematicPlant,
    LearnedJacobian,
    ReachingController,
    Supervisor,
    TaskSensor,
)


@dataclass
class ReachingDiagram:
    """A built reaching diagram with named handles.

    Attributes:
        diagram: the Drake diagram.
        systems: ``plant``, ``sensor``, ``truth`` (AnalyticJacobian), ``jacobian`` (the source
            the controller uses: ``truth`` itself or a LearnedJacobian), ``controller``,
            ``supervisor``, and ``q_log``/``x_log`` if logging.
        parts: robot, task kinematics, controller, test set, training stream.
        machine: the protocol machine (its ``curve`` holds the results).
    """

    diagram: Diagram
    systems: dict[str, System]
    parts: RunParts
    machine: ProtocolMachine
    ports: dict[str, Any] = field(default_factory=dict)


def build_reaching(sc: Scenario, seed: int | None = None, *, log: bool = False,
                   on_phase: Callable[[dict[str, Any]], None] | None = None) -> ReachingDiagram:
    """Build the diagram of scenario ``sc`` for run seed ``seed`` (default ``sc.seed``)."""
    seed = sc.seed if seed is None else seed
    parts = parts_of(sc, seed)
    robot, tk, dt = parts.robot, parts.tk, sc.plant.dt
    n, m = robot.n_joints, tk.dim
    b = DiagramBuilder()
    truth = b.AddNamedSystem("truth", AnalyticJacobian(task_kin=tk))
    if isinstance(parts.source, LearnedSource):
        source: System = b.AddNamedSystem("jacobian", LearnedJacobian(
            learner=parts.source.learner, lower=robot.lower, upper=robot.upper, dt=dt,
            learn_at_limits=sc.protocol.learn_at_limits,
            min_error=sc.protocol.sample_min_error, periodic=tk.task_map.periodic))
    else:
        source = truth
    learned = getattr(source, "source", None)   # the LearnedJacobian's LearnedSource
    machine = ProtocolMachine(sc.protocol, dt, parts.test_tasks, iter(parts.training),
                              lambda: source.n_rfs,
                              checking_samples(learned, on_phase, n, m, sc.controller.kind),
                              periodic=tk.task_map.periodic)
    sup = b.AddNamedSystem("supervisor", Supervisor(machine=machine, n=n, m=m, dt=dt))
    q0 = sup._cmd.reset  # the machine's first command resets to the first start posture
    if sc.plant.kind == "physics":
        from kinlearn.systems.physics import PhysicsPlant

        plant: System = b.AddNamedSystem("plant", PhysicsPlant(
            robot=robot, settings=sc.plant.physics_settings(), dt=dt, q0=q0))
    else:
        plant = b.AddNamedSystem("plant", KinematicPlant(lower=robot.lower, upper=robot.upper,
                                                         dt=dt, q0=q0))
    sensor = b.AddNamedSystem("sensor", TaskSensor(task_kin=tk))
    profile = VelocityProfile(v_max=sc.protocol.v_max, accel=sc.protocol.accel)
    controller = parts.controller if parts.test_controller is None else SwitchedController(
        parts.controller, parts.test_controller, lambda: not machine.learning)
    ctrl = b.AddNamedSystem("controller", ReachingController(
        controller=controller, n=n, m=m, dt=dt, profile=profile))
    connect(b, plant=plant, sensor=sensor, truth=truth, source=source, controller=ctrl,
            supervisor=sup)
    systems: dict[str, System] = {"plant": plant, "sensor": sensor, "truth": truth,
                                      "jacobian": source, "controller": ctrl, "supervisor": sup}
    if log:
        systems["q_log"] = b.AddNamedSystem("q_log", VectorLogSink(n, dt))
        systems["x_log"] = b.AddNamedSystem("x_log", VectorLogSink(m, dt))
        b.Connect(plant.GetOutputPort("q"), systems["q_log"].get_input_port())
        b.Connect(sensor.GetOutputPort("x"), systems["x_log"].get_input_port())
    return ReachingDiagram(b.Build(), systems, parts, machine)


def connect(b: DiagramBuilder, *, plant: System, sensor: System, truth: System,
            source: System, controller: System, supervisor: System) -> None:
    """Wire the reaching loop by port names (also used by docs/diagrams.md)."""
    q = plant.GetOutputPort("q")
    for sys in (sensor, truth, controller, supervisor):
        b.Connect(q, sys.GetInputPort("q"))
    if source is not truth:
        b.Connect(q, source.GetInputPort("q"))
        b.Connect(sensor.GetOutputPort("x"), source.GetInputPort("x"))
        b.Connect(supervisor.GetOutputPort("learn"), source.GetInputPort("learn"))
    b.Connect(source.GetOutputPort("J"), controller.GetInputPort("J"))
    b.Connect(source.GetOutputPort("J"), supervisor.GetInputPort("J"))
    b.Connect(truth.GetOutputPort("J"), supervisor.GetInputPort("J_true"))
    b.Connect(sensor.GetOutputPort("x"), controller.GetInputPort("x"))
    b.Connect(sensor.GetOutputPort("p"), supervisor.GetInputPort("p"))
    b.Connect(sensor.GetOutputPort("x"), supervisor.GetInputPort("x"))
    b.Connect(supervisor.GetOutputPort("target"), controller.GetInputPort("target"))
    b.Connect(supervisor.GetOutputPort("t"), controller.GetInputPort("t"))
    b.Connect(controller.GetOutputPort("dq"), plant.GetInputPort("dq"))
    b.Connect(supervisor.GetOutputPort("reset"), plant.GetInputPort("reset"))


def simulate(rd: ReachingDiagram, *, max_ticks: int | None = None) -> Simulator:
    """Run the diagram until the protocol is done (or ``max_ticks``); return the simulator.

    The plant ends the simulation in the update of the tick at which the machine finishes
    (``KinematicPlant.stop_when``), so the context time is then that tick's; see
    :func:`ticks_of`.
    """
    plant = rd.systems["plant"]
    dt = rd.systems["supervisor"].dt
    machine = rd.machine
    plant.stop_when = lambda: machine.done  # type: ignore[attr-defined]
    sim = Simulator(rd.diagram)
    sim.Initialize()
    horizon = 1e9 if max_ticks is None else max_ticks * dt
    sim.AdvanceTo(horizon)
    return sim


def ticks_of(rd: ReachingDiagram, sim: Simulator) -> int:
    """Control ticks simulated: every update up to the context time, including the last."""
    dt = rd.systems["supervisor"].dt
    ticks = int(round(sim.get_context().get_time() / dt))
    return ticks + 1 if rd.machine.done else ticks


def run_drake(sc: Scenario, seed: int,
              on_phase: Callable[[dict[str, Any]], None] | None = None) -> RunResult:
    """Run the whole protocol for one seed through the Drake diagram."""
    rd = build_reaching(sc, seed, on_phase=on_phase)
    sim = simulate(rd)
    ticks = ticks_of(rd, sim)
    return RunResult(seed=seed, curve=rd.machine.curve, final=dict(rd.machine.curve[-1]),
                     parts=rd.parts, control_steps=ticks,
                     stats=dict(getattr(rd.parts.controller, "stats", {})),
                     tasks=rd.machine.last_tasks)
