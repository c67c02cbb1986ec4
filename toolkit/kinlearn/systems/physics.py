"""The physics arm (DESIGN.md ``plant: physics``): a MultibodyPlant tracking the velocity command.

The robot's URDF is loaded into a discrete Drake ``MultibodyPlant`` (SAP solver, no SceneGraph:
dynamics only, so catalog robots with meshes Drake cannot read load too). Its root link is
welded to the world, every joint outside the chain is welded at the robot's locked posture
(:func:`kinlearn.urdf_edit.weld_joints`, the posture :class:`kinlearn.kinematics.Kinematics`
holds them at), and each chain joint gets a PD-controlled actuator (Drake's implicit PD) that
tracks the posture integrated from the joint-velocity command (held over each control period),
with the command as velocity feedforward and gravity as torque feedforward. Inertia, gravity,
the joint limits and the URDF's joint damping act; the measured joint angles lag the command
and overshoot it.

One control period is one call of :meth:`PhysicsCore.advance`: a state vector (the
MultibodyPlant's positions and velocities, and the PD actuators' desired posture and velocity)
and a command in, the state a period later out, by Drake's Simulator on a diagram of its own;
every period starts at time 0, so the result depends on the state and the command alone.
Two ways to drive it, the same numbers bit for bit:

* :class:`PhysicsPlant`, a ``LeafSystem`` with the ports of
  :class:`~kinlearn.systems.KinematicPlant` (inputs ``dq`` and ``reset``, output ``q``) whose
  discrete state is that vector, for the reaching diagram: the physics state lives in the
  outer context (clone a context and you clone the arm), and a reset is a state update.
* :class:`PhysicsStepper`, one control period per call, for the direct engine.
"""

from __future__ import annotations

import hashlib
import xml.etree.ElementTree as ET
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import DiscreteContactApproximation, MultibodyPlant
from pydrake.multibody.tree import PdControllerGains
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import (
    Context,
    DiagramBuilder,
    DiscreteValues,
    EventStatus,
    LeafSystem,
)
from pydrake.systems.primitives import ConstantVectorSource

from kinlearn.errors import ConfigError
from kinlearn.learning.types import FloatArray
from kinlearn.robots import Robot
from kinlearn.systems.actuation import add_gravity_feedforward
from kinlearn.urdf_edit import locked_posture, weld_joints

_URDF_VERSION = 1


@dataclass(frozen=True)
class PhysicsSettings:
    """Physics and actuation of the arm (the ``plant`` section's physics fields).

    Attributes:
        time_step: the MultibodyPlant's discrete step [s]; the control period must be a
            multiple of it.
        kp: PD stiffness of every chain joint [N m/rad].
        kd: PD damping of every chain joint [N m s/rad].
        effort_limit: bound of every actuator's torque [N m]; None: each joint's URDF
            ``<limit effort>`` (unbounded where the URDF gives none).
        gravity_feedforward: add the gravity torque -tau_g(q) to the actuation.
    """

    time_step: float = 0.005
    kp: float = 400.0
    kd: float = 40.0
    effort_limit: float | None = None
    gravity_feedforward: bool = True


def physics_urdf(robot: Robot) -> Path:
    """The robot's URDF for the plant, written once into the cache.

    Every non-chain joint is welded; visuals, collisions, transmissions and the joint tags Drake
    does not read (``safety_controller``, ``calibration``) are dropped: the plant has no
    SceneGraph, its actuators are the chain's PD motors alone, and only links, inertias,
    joints, limits and damping matter to it.
    """
    from kinlearn.icub.meshes import cache_root, write_atomic

    text = robot.urdf.read_text(encoding="utf-8")
    root = ET.fromstring(text)
    weld_joints(root, locked_posture(root, robot.joints, robot.locked))
    for parent, tags in ((root.iter("link"), ("visual", "collision")),
                         (root.iter("joint"), ("safety_controller", "calibration"))):
        for el in parent:
            for child in [c for c in el if c.tag in tags]:
                el.remove(child)
    for tr in list(root.iter("transmission")):
        root.remove(tr)
    out = ET.tostring(root, encoding="unicode")
    key = hashlib.sha256(f"{_URDF_VERSION}\n{robot.urdf}\n{out}".encode()).hexdigest()[:16]
    path = cache_root() / "physics-urdf" / f"{robot.name}_{key}.urdf"
    if not path.is_file():
        write_atomic(path, out)
    return path


def urdf_efforts(robot: Robot) -> dict[str, float]:
    """Each chain joint's URDF ``<limit effort>`` [N m]; inf where it is missing or 0."""
    out = {name: float("inf") for name in robot.joints}
    for j in ET.parse(robot.urdf).getroot().iter("joint"):
        lim = j.find("limit")
        if j.get("name") in out and lim is not None and float(lim.get("effort", 0) or 0) > 0:
            out[j.get("name", "")] = float(lim.get("effort", 0))
    return out


@dataclass
class PhysicsArm:
    """Handles to what :func:`add_physics_arm` put into a builder.

    Attributes:
        plant: the MultibodyPlant.
        desired_state: the plant's desired-state input [q_d; dq_d] of the PD actuators (free:
            :class:`PhysicsCore` holds it fixed over a control period).
        robot: the chain.
        q_index: index in the plant's q of each chain joint.
    """

    plant: MultibodyPlant
    desired_state: object
    robot: Robot
    q_index: np.ndarray



def _check(settings: PhysicsSettings, dt: float) -> None:
    ratio = dt / settings.time_step
    if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
        raise ConfigError(f"plant.dt ({dt}) must be a multiple of plant.time_step "
                          f"({settings.time_step})", field="plant.time_step",
                          value=settings.time_step, expected="dt / k for a whole k >= 1")


def add_physics_arm(builder: DiagramBuilder, robot: Robot, settings: PhysicsSettings, *,
                    dt: float) -> PhysicsArm:
    """Add the plant, its PD actuators and the gravity feedforward (desired state left free)."""
    _check(settings, dt)
    plant = builder.AddSystem(MultibodyPlant(time_step=settings.time_step))
    plant.set_name("multibody_plant")
    plant.set_discrete_contact_approximation(DiscreteContactApproximation.kSap)
    (model,) = Parser(plant).AddModels(str(physics_urdf(robot)))
    if robot.root != "world":   # a URDF link named ``world`` is Drake's world already
        plant.WeldFrames(plant.world_frame(), plant.GetFrameByName(robot.root, model))
    gains = PdControllerGains(p=settings.kp, d=settings.kd)
    efforts = urdf_efforts(robot)
    for name in robot.joints:
        limit = settings.effort_limit if settings.effort_limit is not None else efforts[name]
        act = plant.AddJointActuator(f"{name}_motor", plant.GetJointByName(name, model), limit)
        act.set_controller_gains(gains)
    plant.Finalize()
    q_index = np.array([plant.GetJointByName(n, model).position_start() for n in robot.joints])
    if settings.gravity_feedforward:
        add_gravity_feedforward(builder, plant)
    else:
        zero = builder.AddSystem(ConstantVectorSource(np.zeros(plant.num_actuators())))
        builder.Connect(zero.get_output_port(), plant.get_actuation_input_port())
    return PhysicsArm(plant=plant, desired_state=plant.get_desired_state_input_port(model),
                      robot=robot, q_index=q_index)


class PhysicsCore:
    """One control period of the physics arm as a function of a state vector.

    The state x = [plant positions; plant velocities; q_d; dq_d]: the MultibodyPlant's state
    and the PD actuators' desired state. :meth:`advance` integrates the command into the
    desired state, q_d <- clip(q_d + dq dt, limits) and dq_d <- dq (velocity feedforward),
    holds it over the period (zero-order hold), and lets Drake's Simulator step the plant
    ``dt / time_step`` times from x, on a private diagram (plant, PD actuators, gravity
    feedforward). Every period starts at time 0, so the result depends on (x, dq) alone: the
    same call gives the same state whatever ran before.

    Args:
        robot: the chain.
        settings: physics and actuation.
        dt: control period [s].
        q0: posture of the initial state [rad].
    """

    def __init__(self, *, robot: Robot, settings: PhysicsSettings, dt: float,
                 q0: FloatArray) -> None:
        b = DiagramBuilder()
        self.arm = add_physics_arm(b, robot, settings, dt=dt)
        desired = b.ExportInput(self.arm.desired_state, "desired_state")
        self.diagram = b.Build()
        self.robot, self.dt = robot, float(dt)
        self.steps = int(round(self.dt / settings.time_step))
        self.sim = Simulator(self.diagram)
        self.context = self.sim.get_mutable_context()
        self._desired = self.diagram.get_input_port(desired)
        n = robot.n_joints
        self._desired.FixValue(self.context, np.zeros(2 * n))
        self._plant_ctx = self.arm.plant.GetMyMutableContextFromRoot(self.context)
        self.n_plant = self.arm.plant.num_multibody_states()
        self.size = self.n_plant + 2 * n
        self._lo, self._hi = np.asarray(robot.lower, float), np.asarray(robot.upper, float)
        # the plant steps at k * time_step for k < steps, all before dt (a margin of half a
        # step against rounding in Drake's event times)
        self._end = (self.steps - 0.5) * settings.time_step
        self.initial = self.at_rest(q0)

    def at_rest(self, q: FloatArray) -> FloatArray:
        """The state with the chain at rest at q [rad] (clipped to the limits), q_d = q."""
        q = self.robot.clip(np.asarray(q, dtype=float))
        x = np.zeros(self.size)
        positions = self.arm.plant.GetDefaultPositions()
        positions[self.arm.q_index] = q
        x[:positions.size] = positions
        n = self.robot.n_joints
        x[self.n_plant:self.n_plant + n] = q
        return x

    def q_of(self, x: FloatArray) -> FloatArray:
        """The chain's joint angles [rad] in state x."""
        return x[self.arm.q_index]

    def advance(self, x: FloatArray, dq: FloatArray) -> FloatArray:
        """The state one control period after x under the command dq [rad/s]."""
        n, m = self.robot.n_joints, self.n_plant
        dq = np.nan_to_num(np.asarray(dq, dtype=float), nan=0.0, posinf=0.0, neginf=0.0)
        desired = np.empty(2 * n)
        desired[:n] = np.clip(x[m:m + n] + dq * self.dt, self._lo, self._hi)
        desired[n:] = dq
        self.context.SetTime(0.0)
        self.arm.plant.SetPositionsAndVelocities(self._plant_ctx, x[:m])
        self._desired.FixValue(self.context, desired)
        self.sim.Initialize()
        self.sim.AdvanceTo(self._end)
        out = np.empty(self.size)
        out[:m] = self.arm.plant.GetPositionsAndVelocities(self._plant_ctx)
        out[m:] = desired
        return out


class PhysicsPlant(LeafSystem):
    """The physics arm with the ports of :class:`~kinlearn.systems.KinematicPlant`.

    Input ports:
        dq (n): commanded joint velocity [rad/s].
        reset (n + 1): [flag, q...]; flag > 0.5 puts the arm at rest at the given posture
            instead of a period of physics. Optional: unconnected means no reset.
    Output ports:
        q (n): measured chain joint angles [rad].

    The discrete state is :class:`PhysicsCore`'s vector; every ``dt`` it advances by one
    :meth:`PhysicsCore.advance`.

    Args:
        robot: the chain.
        settings: physics and actuation.
        dt: control period [s].
        q0: initial posture [rad].

    Attributes:
        core: the :class:`PhysicsCore`.
        stop_when: as :attr:`kinlearn.systems.KinematicPlant.stop_when`.
    """

    def __init__(self, *, robot: Robot, settings: PhysicsSettings, dt: float,
                 q0: FloatArray) -> None:
        super().__init__()
        self.core = PhysicsCore(robot=robot, settings=settings, dt=dt, q0=q0)
        n = robot.n_joints
        self._state = self.DeclareDiscreteState(self.core.initial)
        self.dq_port = self.DeclareVectorInputPort("dq", n)
        self.reset_port = self.DeclareVectorInputPort("reset", n + 1)
        self.q_port = self.DeclareVectorOutputPort("q", n, self._calc_q,
                                                   {self.xd_ticket()})
        self.DeclarePeriodicDiscreteUpdateEvent(float(dt), 0.0, self._update)
        self.stop_when: Callable[[], bool] | None = None

    def _calc_q(self, context: Context, out: object) -> None:
        out.SetFromVector(self.core.q_of(context.get_discrete_state(self._state).get_value()))

    def _update(self, context: Context, state: DiscreteValues) -> EventStatus | None:
        r = self.reset_port.Eval(context) if self.reset_port.HasValue(context) else None
        if r is not None and r[0] > 0.5:
            x = self.core.at_rest(r[1:])
        else:
            x = self.core.advance(context.get_discrete_state(self._state).get_value(),
                                  self.dq_port.Eval(context))
        state.set_value(self._state, x)
        if self.stop_when is not None and self.stop_when():
            return EventStatus.ReachedTermination(self, "stop_when")
        return None

    def set_posture(self, context: Context, q: FloatArray) -> None:
        """The arm at rest at q [rad], in this system's context."""
        context.get_mutable_discrete_state(self._state).SetFromVector(self.core.at_rest(q))


class PhysicsStepper:
    """The physics arm advanced one control period per call (the direct engine's plant).

    Args:
        robot: the chain.
        settings: physics and actuation.
        dt: control period [s].
        q0: initial posture [rad].
    """

    def __init__(self, *, robot: Robot, settings: PhysicsSettings, dt: float,
                 q0: FloatArray) -> None:
        self.core = PhysicsCore(robot=robot, settings=settings, dt=dt, q0=q0)
        self.x = self.core.initial

    def reset(self, q: FloatArray) -> FloatArray:
        """The arm at rest at q [rad]; returns the posture taken."""
        self.x = self.core.at_rest(q)
        return self.core.q_of(self.x)

    def step(self, dq: FloatArray) -> FloatArray:
        """Command dq [rad/s] for one control period; returns the measured joint angles."""
        self.x = self.core.advance(self.x, dq)
        return self.core.q_of(self.x)
