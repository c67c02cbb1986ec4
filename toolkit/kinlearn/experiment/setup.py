"""Building the pieces of one run from a scenario: robot, task kinematics, source, controller."""

from __future__ import annotations

import dataclasses
import sys
from dataclasses import dataclass

import numpy as np

from kinlearn.control import make_controller
from kinlearn.control.exploring import ExploringController
from kinlearn.errors import ConfigError
from kinlearn.experiment.samples import SampleBuilder
from kinlearn.experiment.sources import AnalyticSource, JacobianSource, LearnedSource
from kinlearn.kinematics import TaskKinematics
from kinlearn.learning import Learner, create, load, params_to_dict, read_header
from kinlearn.robots import Robot, catalog_chain, from_urdf
from kinlearn.scenario import Scenario, check_model_header, learner_params_error
from kinlearn.tasks import TaskStream, test_set


def robot_of(sc: Scenario) -> Robot:
    """The scenario's robot: a catalog robot (its own chain if robot.joints / ee_frame) or a URDF."""
    r = sc.robot
    if r.urdf:
        if not r.joints or not r.ee_frame:
            raise ConfigError("robot.urdf needs robot.joints and robot.ee_frame",
                              field="robot.joints", expected="a list of joint names")
        return from_urdf(r.urdf, joints=r.joints, ee_frame=r.ee_frame)
    return catalog_chain(r.name, r.joints, r.ee_frame)


def task_kinematics_of(sc: Scenario, robot: Robot | None = None) -> TaskKinematics:
    """Pinocchio kinematics composed with the scenario's task map."""
    robot = robot or robot_of(sc)
    ts = sc.task_space
    return TaskKinematics.of(robot, ts.kind, tuple(ts.viewpoint), ts.distance_unit)


def controller_of(sc: Scenario, robot: Robot,  # noqa: ANN201 - a kinlearn.control controller
                  center_gain: float | None = None):
    """The scenario's reaching controller (``center_gain`` replaces controller.secondary_gain)."""
    c = sc.controller
    gain = c.secondary_gain if center_gain is None else center_gain
    secondary = {"center": {"kind": "center", "gain": gain},
                 "posture": {"kind": "posture", "index": c.posture_joint,
                             "value": c.posture_value, "speed": c.posture_speed},
                 "none": {"kind": "none"}}[c.secondary]
    if c.kind == "svd":
        return make_controller("svd", robot, damping=c.damping, secondary=secondary,
                               dq_max=c.dq_max if c.dq_max > 0 else None)
    extra = {"solver": c.solver} if c.solver else {}
    return make_controller("qp", robot, dt=sc.plant.dt, rho=c.rho, w0=c.w0, margin=c.margin,
                           dq_max=c.dq_max, damping=c.damping, secondary=secondary, **extra)


def source_of(sc: Scenario, robot: Robot, n_task: int, seed: int,
              periodic: tuple[bool, ...] | None = None) -> JacobianSource:
    """The Jacobian source: analytic, or a learner built from ``learner.name/params``.

    ``periodic`` marks task coordinates that are angles modulo 2 pi (the task map's): the
    samples difference them across the branch cut correctly, and the learner's spec carries
    them (a zeroth-order learner regresses such a coordinate itself).
    """
    if sc.learner.name == "analytic":
        return AnalyticSource()
    if sc.learner.init_from:
        learner = _with_periodic(_saved_learner(sc, robot, n_task), periodic)
    else:
        try:
            learner = create(sc.learner.name,
                             robot.spec(n_task=n_task, seed=seed, periodic=periodic),
                             **sc.learner.params)
        except ConfigError as exc:   # e.g. a parameter that does not fit this robot
            raise learner_params_error(exc, sc.learner.params,
                                       f"scenario {sc.name!r}" if sc.name else "") from None
    builder = SampleBuilder(robot.lower, robot.upper, sc.plant.dt,
                            learn_at_limits=sc.protocol.learn_at_limits,
                            min_error=sc.protocol.sample_min_error,
                            periodic=periodic)
    return LearnedSource(learner, builder)


def _with_periodic(learner: Learner, periodic: tuple[bool, ...] | None) -> Learner:
    """``learner`` with the task map's periodic flags in its spec (its learned state kept).

    A model saved before the flags existed (or in another space) has none; it goes on learning
    with the task map's, and a notice says so.
    """
    spec = dataclasses.replace(learner.spec, periodic=() if periodic is None else periodic)
    if spec.periodic == learner.spec.periodic:   # LearnerSpec normalizes the flags
        return learner
    rebuilt = create(learner.name, spec, **params_to_dict(learner.params))
    rebuilt.set_state(learner.get_state())
    print(f"notice: the model of learner.init_from has periodic task coordinates "
          f"{list(learner.spec.periodic)}; it goes on with the task space's {list(spec.periodic)}",
          file=sys.stderr)
    return rebuilt


def _saved_learner(sc: Scenario, robot: Robot, n_task: int) -> Learner:
    """The model of ``learner.init_from``, checked against the scenario.

    A relative path is relative to the current directory here (:func:`kinlearn.scenario.
    load_scenario` has already resolved one written in a scenario file against its folder).
    """
    path = sc.learner.init_from
    assert path
    if sc.learner.params:
        raise ConfigError(f"learner.init_from={path!r} restores the model's own params; "
                          f"learner.params must be empty, got {sorted(sc.learner.params)}",
                          field="learner.params", value=sc.learner.params, expected="{}")
    check_model_header(sc, read_header(path), path)
    learner = load(path)
    if (learner.spec.n_joints, learner.spec.n_task) != (robot.n_joints, n_task):
        raise ConfigError(f"{path}: a model of {learner.spec.n_joints} joints and "
                          f"{learner.spec.n_task} task dimensions; the scenario has "
                          f"{robot.n_joints} and {n_task}", source=str(path), field="spec",
                          value=(learner.spec.n_joints, learner.spec.n_task),
                          expected=str((robot.n_joints, n_task)))
    if not (np.allclose(learner.spec.lower, robot.lower, rtol=0, atol=1e-9)
            and np.allclose(learner.spec.upper, robot.upper, rtol=0, atol=1e-9)):
        def box(lo: np.ndarray, hi: np.ndarray) -> str:
            return f"{np.round(lo, 4).tolist()} .. {np.round(hi, 4).tolist()} [rad]"

        raise ConfigError(f"{path}: a model learned for the joint limits "
                          f"{box(learner.spec.lower, learner.spec.upper)}; the scenario's robot "
                          f"{robot.name!r} has {box(robot.lower, robot.upper)}", source=str(path),
                          field="spec.joint_limits", expected=f"the limits of {robot.name!r}")
    return learner


def test_controller_of(sc: Scenario, robot: Robot):  # noqa: ANN201 - a controller or None
    """The controller of the test phases if ``protocol.test_secondary_gain`` asks for another."""
    gain = sc.protocol.test_secondary_gain
    if gain is None:
        return None
    if sc.controller.secondary != "center":
        raise ConfigError(f"protocol.test_secondary_gain={gain} needs controller.secondary: "
                          f"center, got {sc.controller.secondary!r}",
                          field="protocol.test_secondary_gain", value=gain,
                          expected="null unless controller.secondary is center")
    return controller_of(sc, robot, center_gain=gain)


@dataclass
class RunParts:
    """Everything one run needs (``test_controller``: None = the training controller)."""

    robot: Robot
    tk: TaskKinematics
    source: JacobianSource
    controller: object
    test_tasks: list
    training: TaskStream
    test_controller: object = None


def parts_of(sc: Scenario, seed: int) -> RunParts:
    """Build the pieces of the run with this seed (the test set depends on test_seed only)."""
    robot = robot_of(sc)
    tk = task_kinematics_of(sc, robot)
    p = sc.protocol
    tests = test_set(tk, p.test_tasks, seed=p.test_seed, delta_min=p.task_distance)
    training = TaskStream(tk, seed=seed, delta_min=p.task_distance)
    controller, test_controller = controller_of(sc, robot), test_controller_of(sc, robot)
    if p.explore > 0:   # the noise in training only: the tests get the plain controller
        test_controller = test_controller or controller_of(sc, robot)
        controller = ExploringController(controller, p.explore, seed)
    return RunParts(robot, tk, source_of(sc, robot, tk.dim, seed, tk.task_map.periodic),
                    controller, tests, training, test_controller)
