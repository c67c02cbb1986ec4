"""The scenario schema of the iCub visual-servoing experiment (``experiment: icub-visual-servoing``).

The sections are those of every scenario (DESIGN.md): ``robot``, ``task_space``, ``learner``,
``controller``, ``plant``, ``protocol``, ``runs``, ``seed``, plus this experiment's
``asterisk``. The dataclasses below *are* the schema: every YAML key must be one of their fields
(an unknown or ill-typed key is an error naming the file, the dotted key and the valid keys; a
key of the older schema, ``servo``, ``scene``, ``perception``, names its new key:
:mod:`kinlearn.icub.renamed`). Overrides use dotted keys: ``protocol.train_steps=5000``,
``learner.name=rbfn``, ``learner.params.eps0=0.02``, ``task_space.perception=stereo``,
``plant.kd=2``.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from kinlearn.errors import ConfigError
from kinlearn.icub import renamed
from kinlearn.icub.description import ARM_JOINTS, BALL_FRAME, CATALOG_ROBOT, NECK_JOINTS
from kinlearn.icub.servo import ServoConfig

EXPERIMENT = "icub-visual-servoing"
"""Value of the top-level ``experiment`` key that selects this experiment."""


def _fixed(key: str, value: Any, fixed: Any, why: str) -> ConfigError:
    """``key`` must be ``fixed`` in this experiment (a section's own check)."""
    return ConfigError(f"{key} = {value!r}: {why}; expected {fixed!r}", field=key, value=value,
                       expected=repr(fixed))


@dataclass(frozen=True)
class SceneConfig:
    """Physics and actuation of the scene: the scenario's ``plant`` section.

    Attributes:
        kind: ``physics``, the only plant here (a Drake MultibodyPlant with the head cameras).
        dt: period of the velocity command [s] (thesis ch. 8: 0.05).
        time_step: discrete plant step [s]; ``dt`` is a whole number of them.
        kp: PD stiffness of every chain joint [N m/rad].
        kd: PD damping of every chain joint [N m s/rad].
        effort_limit: actuator torque bound [N m].
        gravity_feedforward: add -tau_g(q) to the actuation.
        cameras: add the two head cameras (RenderEngineVtk); the experiment's sessions set it
            from ``task_space.perception`` (no cameras for ``ideal``).
        probe_ball: add a free ball of the same size (perception accuracy tests).

    """

    kind: str = "physics"
    dt: float = 0.05
    time_step: float = 0.005
    kp: float = 100.0
    kd: float = 4.0
    effort_limit: float = 40.0
    gravity_feedforward: bool = True
    cameras: bool = True
    probe_ball: bool = False

    def __post_init__(self) -> None:
        if self.kind != "physics":
            raise _fixed("plant.kind", self.kind, "physics", "the iCub experiment runs on "
                         "Drake physics only (PD actuators, the head cameras)")
        for name in ("time_step", "dt", "kp", "effort_limit"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise ConfigError(f"plant.{name} must be a positive number, got {v!r}",
                                  field=f"plant.{name}", value=v, expected="> 0")
        if not (np.isfinite(self.kd) and self.kd >= 0):
            raise ConfigError(f"plant.kd must be >= 0, got {self.kd!r}", field="plant.kd",
                              value=self.kd, expected=">= 0")
        ratio = self.dt / self.time_step
        if abs(ratio - round(ratio)) > 1e-9:
            raise ConfigError(f"plant.dt ({self.dt}) must be a multiple of "
                              f"plant.time_step ({self.time_step})", field="plant.dt",
                              value=self.dt, expected="k * time_step")


@dataclass
class RobotSection:
    """The robot: fixed by the experiment, reported in the resolved scenario.

    Attributes:
        name: catalog robot ``icub-left-arm-neck`` (its URDF, limits and default posture).
        joints: the chain: the four arm joints, then neck pitch and yaw (the servo law splits
            the Jacobian's columns so).
        ee_frame: ``ball``: the centre of the ball on the left hand, the point the cameras see.
    """

    name: str = CATALOG_ROBOT
    joints: list[str] = field(default_factory=lambda: [*ARM_JOINTS, *NECK_JOINTS])
    ee_frame: str = BALL_FRAME

    def __post_init__(self) -> None:
        for key, fixed, why in (
                ("name", CATALOG_ROBOT, "the iCub visual-servoing experiment drives this "
                 "catalog robot only (its ball and cameras: robots/icub/additions.yaml)"),
                ("joints", [*ARM_JOINTS, *NECK_JOINTS], "the experiment's chain is fixed: four "
                 "arm joints, then neck pitch and yaw"),
                ("ee_frame", BALL_FRAME, "the experiment's task point is fixed: the centre of "
                 "the ball on the hand")):
            if getattr(self, key) != fixed:
                raise _fixed(f"robot.{key}", getattr(self, key), fixed, why)


@dataclass
class LearnerSection:
    """The Jacobian source.

    Attributes:
        name: ``analytic`` (Pinocchio) or an installed learner plugin (``kinlearn learners``).
        params: the plugin's parameters (checked against its params dataclass).
    """

    name: str = "analytic"
    params: dict[str, Any] = field(default_factory=dict)


@dataclass
class TaskSpaceSection:
    """The controlled coordinates and how the ball is seen.

    Attributes:
        kind: ``cartesian``, the only kind here: the *perceived* ball centre, x, y, z [m] in
            the head frame (the reference frame of catalog robot ``icub-left-arm-neck``; a saved
            model's header records ``cartesian``).
        perception: ``ideal`` (projection of the true centre, no rendering), ``stereo``
            (rendered colour pair) or ``pointcloud`` (rendered depth image, Open3D).
        quantum: ideal perception: pixel quantization [px] (1: the camera's pixel grid; 0:
            exact).
        target_quantum: the same for the targets (world points seen by the cameras) [px].
    """

    kind: str = "cartesian"
    perception: str = "ideal"
    quantum: float = 1.0
    target_quantum: float = 1.0

    def __post_init__(self) -> None:
        if self.kind != "cartesian":
            raise _fixed("task_space.kind", self.kind, "cartesian", "the iCub servo law "
                         "controls the perceived ball centre in the head frame")


@dataclass
class ProtocolSection:
    """Goal-babbling training and the asterisk tests (thesis 8.3, 9.3).

    Attributes:
        train_steps: control steps of training in all (learning on; scripted resets count).
        test_every: training steps between two asterisk tests.
        task_distance: minimal displacement of the ball between two training targets [m]
            (0.05: at 0.25-0.35 m from the eyes the cameras' +-25 deg field of view spans
            +-12-16 cm, and a target must be in view when its task starts).
        goal_threshold: distance between perceived ball and target that counts as reached [m].
        step_limit: control steps per task before it counts as failed.
        walk_box: training postures stay within home +- walk_box * range for each arm joint
            (and inside the joint box shrunk by 10 %) [fraction of the joint range].
        step_fraction: joint-space walk increment, fraction of the smallest arm range.
        view_margin: a training target must be seeable with the ball this far inside both
            images when the head is aimed at it, and so must the previous target [px].
        min_distance: training targets lie at least this far from the eyes [m].
        neck_margin: the neck aimed at a training target stays this far inside its limits
            [rad].
        sample_min_error: skip samples already predicted this well [m/s]; 0 keeps all.
        learn_at_limits: also learn while a joint sits at its limit.
        explore: training only: Gaussian exploration noise added to every joint's command
            [rad/s] (motor babbling: a learner starts from J = 0, and the neck, which has no
            secondary constraint, would never move to show it its columns); 0 for none.
        learn_during_reset: training only: learn from the scripted reset's motion while the
            ball is in view.
        home_tolerance: the scripted reset ends when every joint is this close to home [rad].
        reset_steps: the scripted reset takes at most this many control steps.
    """

    train_steps: int = 50_000
    test_every: int = 1000
    task_distance: float = 0.05
    goal_threshold: float = 0.01
    step_limit: int = 100
    walk_box: float = 0.25
    step_fraction: float = 0.01
    view_margin: float = 5.0
    min_distance: float = 0.25
    neck_margin: float = 0.05
    sample_min_error: float = 0.0
    learn_at_limits: bool = False
    explore: float = 0.0
    learn_during_reset: bool = True
    home_tolerance: float = 0.02
    reset_steps: int = 60


@dataclass
class AsteriskSection:
    """The test figure of thesis Fig. 9.5-9.6: rays from a centre, drawn out and back.

    Attributes:
        center: centre in the world (root_link: x backward, y right, z up) [m]; its posture
            (arm by inverse kinematics from the catalog default, head aimed) is the home
            posture of every test and of the scripted reset.
        radius: ray length [m].
        rays: number of rays (evenly spaced, the first to the robot's right, +y).
    """

    center: list[float] = field(default_factory=lambda: [-0.31, -0.16, 0.19])
    radius: float = 0.10
    rays: int = 8


@dataclass
class IcubScenario:
    """One iCub visual-servoing experiment.

    Attributes:
        experiment: must be ``icub-visual-servoing``.
        name: scenario name (default: the file's stem).
        description: one line on what it reproduces.
        robot: the servoing chain (fixed: catalog ``icub-left-arm-neck``, the ball centre).
        task_space: the perceived ball centre in the head frame, and its perception.
        learner: the Jacobian source.
        controller: the servo law (kinlearn.icub.servo.ServoConfig).
        plant: physics and actuation (SceneConfig; ``cameras`` follows
            ``task_space.perception``).
        protocol: training and tests.
        asterisk: the test figure.
        runs: independent runs (run i uses seed + i).
        seed: seed of run 0.
    """

    experiment: str = EXPERIMENT
    name: str = ""
    description: str = ""
    robot: RobotSection = field(default_factory=RobotSection)
    task_space: TaskSpaceSection = field(default_factory=TaskSpaceSection)
    learner: LearnerSection = field(default_factory=LearnerSection)
    controller: ServoConfig = field(default_factory=ServoConfig)
    plant: SceneConfig = field(default_factory=SceneConfig)
    protocol: ProtocolSection = field(default_factory=ProtocolSection)
    asterisk: AsteriskSection = field(default_factory=AsteriskSection)
    runs: int = 1
    seed: int = 0


_CHOICES = {"task_space.perception": ("ideal", "stereo", "pointcloud"),
            "experiment": (EXPERIMENT,)}
_POSITIVE = ("protocol.train_steps", "protocol.test_every", "protocol.step_limit",
             "protocol.task_distance", "protocol.goal_threshold", "protocol.walk_box",
             "protocol.step_fraction", "protocol.reset_steps", "asterisk.radius",
             "asterisk.rays", "runs")


_WHY_POSITIVE = {
    "protocol.train_steps": "the iCub experiment has no test-only mode (unlike the arm "
                            "scenarios it has no learner.init_from, and each asterisk test ends a "
                            "training phase); --set protocol.train_steps=1 gives one test after a "
                            "single step",
}
"""Why a field of :data:`_POSITIVE` cannot be 0 where the arm scenarios accept it."""

_NON_NEGATIVE = ("task_space.quantum", "task_space.target_quantum", "protocol.explore",
                 "protocol.home_tolerance", "protocol.view_margin", "protocol.min_distance",
                 "protocol.neck_margin", "protocol.sample_min_error", "seed")


def _check_values(sc: IcubScenario, source: str) -> None:
    """The checks that need the whole scenario: ranges, the asterisk centre, the learner."""
    data = dataclasses.asdict(sc)
    for dotted in _NON_NEGATIVE:
        section, _, key = dotted.rpartition(".")
        v = data[section][key] if section else data[key]
        if not (math.isfinite(v) and v >= 0):
            raise ConfigError(f"{source}: {dotted} must be >= 0, got {v!r}", source=source,
                              field=dotted, value=v, expected=">= 0")
    center = sc.asterisk.center
    if len(center) != 3 or not all(math.isfinite(c) for c in center):
        raise ConfigError(f"{source}: asterisk.center = {center!r}; expected 3 finite numbers "
                          "[m] (x backward, y right, z up)", source=source,
                          field="asterisk.center", value=center, expected="[x, y, z] in m")
    if sc.learner.name == "analytic":
        if sc.learner.params:
            raise ConfigError(f"{source}: learner.name 'analytic' (Pinocchio's Jacobian) takes "
                              f"no parameters, got learner.params = {sc.learner.params!r}",
                              source=source, field="learner.params", value=sc.learner.params,
                              expected="{}")
        return
    from kinlearn.learning import build_params
    from kinlearn.scenario import installed_learner, learner_params_error

    info = installed_learner(sc.learner.name, source)
    try:
        build_params(info.plugin.params, sc.learner.params, owner=f"learner {sc.learner.name!r}")
    except ConfigError as exc:
        raise learner_params_error(exc, sc.learner.params, source) from None


_TYPE_NAMES = {bool: "true or false", int: "a whole number", float: "a number",
               str: "a string"}


def _coerce(value: Any, tp: Any, dotted: str, source: str) -> Any:
    origin = typing.get_origin(tp)
    what = _TYPE_NAMES.get(tp, str(tp).replace("typing.", ""))
    bad = ConfigError(f"{source}: {dotted} = {value!r} has the wrong type; expected {what}",
                      source=source, field=dotted, value=value, expected=what)
    if tp is bool:
        if not isinstance(value, bool):
            raise bad
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise bad
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise bad
        return float(value)
    if tp is str:
        if not isinstance(value, str):
            raise bad
        return value
    if origin is list:
        (arg,) = typing.get_args(tp)
        if not isinstance(value, list | tuple):
            raise bad
        return [_coerce(v, arg, f"{dotted}[{i}]", source) for i, v in enumerate(value)]
    if origin is dict:
        if not isinstance(value, dict):
            raise bad
        return dict(value)
    return value


def _check_keys(cls: type, data: Any, source: str, prefix: str) -> None:
    """Refuse a key of ``data`` (or of its sections) that is not a field of ``cls``.

    Checked before any value, so that a misspelt key is named, not hidden behind another key's
    bad value.
    """
    if not isinstance(data, dict):
        return   # (_build names a section that is not a mapping)
    hints = typing.get_type_hints(cls)
    names = [f.name for f in dataclasses.fields(cls)]
    for key, value in data.items():
        dotted = f"{prefix}.{key}" if prefix else str(key)
        if key not in names:
            close = difflib.get_close_matches(str(key), names, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ConfigError(f"{source}: unknown key {dotted!r}{hint}; valid keys"
                              f"{' of ' + prefix if prefix else ''}: {', '.join(names)}",
                              source=source, field=dotted, value=value,
                              expected=", ".join(names))
        if dataclasses.is_dataclass(hints[key]):
            _check_keys(hints[key], value, source, dotted)


def _build(cls: type, data: Any, source: str, prefix: str) -> Any:
    """``cls`` from ``data``, every value coerced and checked (its keys: :func:`_check_keys`)."""
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: {prefix or 'the scenario'} must be a mapping, got "
                          f"{data!r}", source=source, field=prefix, value=data,
                          expected="a mapping")
    hints = typing.get_type_hints(cls)
    kwargs = {}
    for key, value in data.items():
        dotted = f"{prefix}.{key}" if prefix else str(key)
        tp = hints[key]
        if dataclasses.is_dataclass(tp):
            kwargs[key] = _build(tp, value, source, dotted)
            continue
        v = _coerce(value, tp, dotted, source)
        if dotted in _CHOICES and v not in _CHOICES[dotted]:
            raise ConfigError(f"{source}: {dotted} = {v!r}; expected one of "
                              f"{', '.join(_CHOICES[dotted])}", source=source, field=dotted,
                              value=v, expected=" | ".join(_CHOICES[dotted]))
        if dotted in _POSITIVE and not (math.isfinite(v) and v > 0):
            why = f"; {_WHY_POSITIVE[dotted]}" if dotted in _WHY_POSITIVE else ""
            raise ConfigError(f"{source}: {dotted} must be positive, got {v!r}{why}",
                              source=source, field=dotted, value=v, expected="> 0")
        kwargs[key] = v
    try:
        return cls(**kwargs)
    except ConfigError as exc:  # a section's own checks (robot, task space, controller, plant)
        raise ConfigError(f"{source}: {exc}", source=source, field=exc.field, value=exc.value,
                          expected=exc.expected) from None


def set_dotted(data: dict[str, Any], key: str, value: Any) -> None:
    """Set ``data[a][b][c] = value`` for ``key = "a.b.c"`` (creating sections)."""
    node = data
    parts = key.split(".")
    for p in parts[:-1]:
        nxt = node.setdefault(p, {})
        if not isinstance(nxt, dict):
            raise ConfigError(f"--set {key}: {p!r} is not a section", source="<command line>",
                              field=key, value=value, expected="a section")
        node = nxt
    node[parts[-1]] = value


def load_icub_scenario(scenario: str | Path | dict[str, Any],
                       overrides: dict[str, Any] | None = None) -> IcubScenario:
    """Read (a path or a mapping), apply dotted overrides, check every key and type.

    Raises:
        ConfigError: unknown key, a key of the older schema (naming the new one), wrong type,
            bad value (the message names the key).
    """
    if isinstance(scenario, dict):
        data, source, stem = dict(scenario), "<dict>", ""
    else:
        path = Path(scenario)
        if not path.is_file():
            from kinlearn.scenario import find_scenario

            path = find_scenario(str(scenario))
        from kinlearn.scenario import read_yaml

        data = read_yaml(path)   # the arm scenarios' reader: a key given twice is an error
        source, stem = str(path), path.stem
    renamed.check(data, source)
    renamed.check_overrides(overrides or {})
    return _load(data, source, stem, overrides)


def load_recorded_scenario(path: Path) -> IcubScenario:
    """A results folder's ``scenario.yaml``; one written with the older keys reads the same."""
    from kinlearn.scenario import read_yaml

    return _load(renamed.upgrade(read_yaml(path)), str(path), path.stem, None)


def _load(data: dict[str, Any], source: str, stem: str,
          overrides: dict[str, Any] | None) -> IcubScenario:
    data = _deep_copy(data)
    data.setdefault("name", stem or "icub-visual-servoing")
    for key, value in (overrides or {}).items():
        set_dotted(data, key, value)
    if overrides:
        source = f"{source} (with --set overrides)"
    _check_keys(IcubScenario, data, source, "")
    sc = _build(IcubScenario, data, source, "")
    _check_values(sc, source)
    return sc


def _deep_copy(data: Any) -> Any:
    if isinstance(data, dict):
        return {k: _deep_copy(v) for k, v in data.items()}
    if isinstance(data, list):
        return [_deep_copy(v) for v in data]
    return data


def scenario_dict(sc: IcubScenario) -> dict[str, Any]:
    """The fully resolved scenario as plain data (the learner's params with every default)."""
    out = dataclasses.asdict(sc)
    if sc.learner.name != "analytic":
        from kinlearn.learning import build_params, discover, params_to_dict

        info = discover().plugins.get(sc.learner.name)
        if info is not None:   # checked at load; a plugin gone since then keeps the given keys
            out["learner"]["params"] = params_to_dict(build_params(
                info.plugin.params, sc.learner.params, owner=f"learner {sc.learner.name!r}"))
    return out
