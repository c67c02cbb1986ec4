"""Scenario files: YAML mapped onto the dataclasses below (the dataclasses *are* the schema).

As with Drake's ``yaml_load_typed``, every key must be a field of its dataclass: an unknown or
ill-typed key is an error that names the file, the key and the valid keys. Any field can be
overridden with a dotted key, e.g. ``protocol.train_steps=20000`` or ``learner.params.sigma=0.3``.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from kinlearn.errors import ConfigError, UnknownNameError
from kinlearn.learning.params import _matches
from kinlearn.resources import scenarios_dir
from kinlearn.robots import catalog_names
from kinlearn.taskspace import TASK_SPACES


@dataclass
class RobotConfig:
    """The robot: a catalog name, or a URDF with its chain.

    Attributes:
        name: catalog name (``kinlearn robots``), e.g. ``arm7``; not used with ``urdf``, and
            then null in the resolved scenario (``OUT/scenario.yaml``).
        urdf: path of a URDF of your own (then ``joints`` and ``ee_frame`` are required). A
            relative path written in a scenario file is looked up in that file's folder first,
            then in the current directory; one given with ``--set`` (or to
            :func:`scenario_from_dict`) is relative to the current directory.
            :func:`load_scenario` makes it absolute.
        joints: chain joints of that URDF, in order; with a catalog robot: another chain of
            its URDF (default: the catalog's).
        ee_frame: end-effector frame of that URDF; with a catalog robot: another end effector
            (default: the catalog's).
    """

    name: str | None = "arm7"
    urdf: str | None = None
    joints: list[str] | None = None
    ee_frame: str | None = None


@dataclass
class TaskSpaceConfig:
    """The controlled coordinates (thesis 8.5.6).

    Attributes:
        kind: ``cartesian`` (x, y, z [m]) or ``egocentric`` (phi [rad], psi [rad], d).
        viewpoint: egocentric viewpoint [m] in the robot frame: 3 finite numbers.
        distance_unit: the unit of the egocentric distance d [m], > 0: 1 is metres (the
            spec), 0.01 centimetres. It weighs d against the two angles in the controller,
            the learners and the metrics. Egocentric only (1 with ``cartesian``). The velocity
            profile (``protocol.v_max``, ``accel``) is in these units too.
    """

    kind: str = "cartesian"
    viewpoint: list[float] = field(default_factory=lambda: [-0.15, 0.10, 0.0])
    distance_unit: float = 1.0


@dataclass
class LearnerConfig:
    """The Jacobian source.

    Attributes:
        name: ``analytic`` (Pinocchio, no learning) or an installed plugin (``kinlearn learners``).
        params: the plugin's parameters (validated against its params dataclass).
        init_from: a saved model (``.npz`` from ``kinlearn run`` or ``kinlearn.learning.save``)
            to start from instead of a fresh learner; it must come from the plugin ``name``, and
            its own saved params apply (``params`` must then be empty). With
            ``protocol.train_steps: 0`` the run only tests that model (``kinlearn retest``).
            The model's header must agree with the scenario where it records them
            (``robot``, ``task_space``, the egocentric ``viewpoint``). A relative path written
            in the scenario file is looked up in that file's folder first, then in the
            current directory; a relative path given with ``--set`` (or to
            :func:`scenario_from_dict`) is relative to the current directory.
    """

    name: str = "analytic"
    params: dict[str, Any] = field(default_factory=dict)
    init_from: str | None = None


@dataclass
class ControllerConfig:
    """The reaching controller (thesis ch. 7; docs/controllers.md).

    Attributes:
        kind: ``svd`` (eq. 7.17, smooth damping) or ``qp`` (joint-limit aware).
        damping: lambda of the smooth damping h(w) [dimensionless singular value], >= 0;
            thesis 0.005.
        secondary: nullspace constraint: ``center`` (eq. 8.7), ``posture`` (eq. 7.15) or ``none``.
        secondary_gain: gain of the centre constraint [1/s], >= 0; thesis 1.
        posture_joint: joint index (0-based, below the robot's number of joints) of the
            preferred-posture constraint.
        posture_value: its preferred angle [rad], within that joint's limits.
        posture_speed: its speed [rad/s], > 0.
        solver: QP backend (qp only; default ``box``, kinlearn's exact box-QP solver; ``osqp``,
            ``proxsuite``, ``daqp``, ``qpsolvers:<name>`` by name).
        rho: QP regularization on |dq|^2 [m^2/rad^2], >= 0 (qp: rho + w0 > 0).
        w0: QP weight of the secondary velocity [m^2/rad^2], >= 0.
        margin: QP distance kept from the joint limits [rad], >= 0 and at most half of every
            joint range.
        dq_max: joint speed limit [rad/s] of both controllers (svd scales a faster command
            down, qp constrains it); 3 rad/s, the velocity limit of robots/arm7/arm7.urdf;
            0 removes it from svd (qp needs > 0).
    """

    kind: str = "svd"
    damping: float = 0.005
    secondary: str = "center"
    secondary_gain: float = 1.0
    posture_joint: int = 5
    posture_value: float = 1.4
    posture_speed: float = 1.0
    solver: str | None = None
    rho: float = 1e-6
    w0: float = 1e-4
    margin: float = 0.01
    dq_max: float = 3.0


@dataclass
class PlantConfig:
    """The simulated arm.

    Attributes:
        kind: ``kinematic`` (q <- clip(q + dq dt), no dynamics: the thesis' plant) or
            ``physics`` (a Drake MultibodyPlant whose chain joints have PD actuators tracking
            the integrated velocity command, with gravity feedforward; the learner learns from
            the measured motion; :mod:`kinlearn.systems.physics`).
        dt: control period [s], > 0; thesis 0.05.
        time_step: ``physics``: the plant's discrete step [s], > 0, dividing ``dt``.
        kp: ``physics``: PD stiffness of every chain joint [N m/rad], > 0.
        kd: ``physics``: PD damping of every chain joint [N m s/rad], >= 0.
        effort_limit: ``physics``: torque bound of every actuator [N m], > 0; null: each
            joint's URDF ``<limit effort>``.
        gravity_feedforward: ``physics``: add the gravity torque to the actuation.
    """

    kind: str = "kinematic"
    dt: float = 0.05
    time_step: float = 0.005
    kp: float = 400.0
    kd: float = 40.0
    effort_limit: float | None = None
    gravity_feedforward: bool = True

    def physics_settings(self) -> Any:
        """The physics fields as :class:`kinlearn.systems.physics.PhysicsSettings`."""
        from kinlearn.systems.physics import PhysicsSettings

        return PhysicsSettings(time_step=self.time_step, kp=self.kp, kd=self.kd,
                               effort_limit=self.effort_limit,
                               gravity_feedforward=self.gravity_feedforward)


@dataclass
class ProtocolConfig:
    """The learn-and-test protocol of thesis ch. 8 (spec ALGORITHMS.md section 8).

    Attributes:
        train_steps: control steps of online learning in all, >= 0 (0: one test phase only).
        test_every: training steps between two test phases, > 0.
        test_tasks: tasks in the fixed test set, > 0.
        test_seed: seed of the fixed test set (the same for every run), >= 0.
        task_distance: minimal Cartesian task displacement delta_min [m], > 0.
        goal_threshold: Cartesian distance below which a goal counts as reached [m], > 0.
        step_limit: steps per task before it counts as failed, > 0.
        v_max: maximal desired task speed [task units/s], > 0.
        accel: desired task acceleration [task units/s^2], > 0.
        sample_min_error: skip samples whose |dx - J dq| is below this [task units/s], >= 0;
            0 keeps all.
        learn_at_limits: also learn while a joint sits at its limit (thesis: no).
        train_from_start: start every training task from its own start posture, as the test
            tasks do (a reset after each task, reached or not); default ``False``: continuous
            goal babbling, the next task starts where the arm is and only a failed task resets
            it (spec ALGORITHMS.md section 8). A diagnostic of how much the training postures
            decide (docs/results.md).
        test_secondary_gain: gain [1/s] of the joint-centre constraint during test phases;
            ``None`` (default): the controller's ``secondary_gain`` in both phases. In training
            the constraint's nullspace motion is the exploration that excites the joint
            directions the task does not; in a test (learning off) it only leaks through the
            learned Jacobian's wrong nullspace into the task space (docs/results.md); >= 0.
        explore: training only: standard deviation [rad/s] of Gaussian noise added to every
            joint's velocity command (motor babbling, beyond the thesis; one draw per training
            step from the run's own stream, :class:`kinlearn.control.exploring.ExploringController`);
            it excites the joint directions goal babbling leaves still (docs/results.md,
            "Exploration noise in training"); >= 0, 0 (default): none, the thesis' protocol.
    """

    train_steps: int = 200_000
    test_every: int = 1000
    test_tasks: int = 100
    test_seed: int = 424242
    task_distance: float = 0.10
    goal_threshold: float = 0.03
    step_limit: int = 100
    v_max: float = 0.30
    accel: float = 0.60
    sample_min_error: float = 0.0
    learn_at_limits: bool = False
    train_from_start: bool = False
    test_secondary_gain: float | None = None
    explore: float = 0.0


@dataclass
class Scenario:
    """One experiment: robot, task space, learner, controller, plant, protocol, runs, seed.

    Attributes:
        name: scenario name (default: the file's stem).
        description: one line on what it reproduces.
        engine: ``direct`` (the pure-Python loop, fast) or ``drake`` (the Drake diagram);
            both give the same numbers.
        runs: independent runs, > 0.
        seed: seed of run 0, >= 0 (a NumPy seed); run i uses seed + i.
    """

    name: str = ""
    description: str = ""
    robot: RobotConfig = field(default_factory=RobotConfig)
    task_space: TaskSpaceConfig = field(default_factory=TaskSpaceConfig)
    learner: LearnerConfig = field(default_factory=LearnerConfig)
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    plant: PlantConfig = field(default_factory=PlantConfig)
    protocol: ProtocolConfig = field(default_factory=ProtocolConfig)
    engine: str = "direct"
    runs: int = 20
    seed: int = 0


_CHOICES = {
    "task_space.kind": TASK_SPACES,
    "controller.kind": ("svd", "qp"),
    "controller.secondary": ("center", "posture", "none"),
    "plant.kind": ("kinematic", "physics"),
    "engine": ("direct", "drake"),
}


def _build(cls: type, data: Any, *, source: str, prefix: str) -> Any:
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: {prefix or 'the scenario'} must be a mapping, got "
                          f"{data!r}", source=source, field=prefix, value=data,
                          expected="a mapping")
    hints = typing.get_type_hints(cls)
    names = [f.name for f in dataclasses.fields(cls)]
    kwargs: dict[str, Any] = {}
    for key, value in data.items():
        dotted = f"{prefix}.{key}" if prefix else str(key)
        if key not in names:
            close = difflib.get_close_matches(str(key), names, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ConfigError(
                f"{source}: unknown key {dotted!r}{hint}; valid keys"
                f"{' of ' + prefix if prefix else ''}: {', '.join(names)}",
                source=source, field=dotted, value=value, expected=", ".join(names))
        tp = hints[key]
        if dataclasses.is_dataclass(tp):
            kwargs[key] = _build(tp, value, source=source, prefix=dotted)
            continue
        ok, coerced = _matches(value, tp)
        if not ok:
            tname = getattr(tp, "__name__", None) if isinstance(tp, type) else None
            tname = tname or str(tp).replace("typing.", "")
            hint = ""
            number = _as_number(value)
            if number is not None and not math.isfinite(number):
                what = "whole number" if tname == "int" else "number"
                hint = f" (a finite {what} is required)"
            elif number is not None:
                spelled = (f"the digits, {int(number)}" if tname == "int" and number.is_integer()
                           else f"a decimal point and a signed exponent, {number:.6e}")
                hint = f" (YAML reads {value!r} as text: write {spelled})"
            raise ConfigError(f"{source}: {dotted} = {value!r} has the wrong type; expected "
                              f"{tname}{hint}", source=source, field=dotted, value=value,
                              expected=tname)
        if dotted in _CHOICES and coerced not in _CHOICES[dotted]:
            raise ConfigError(
                f"{source}: {dotted} = {coerced!r}; expected one of {', '.join(_CHOICES[dotted])}",
                source=source, field=dotted, value=coerced, expected=" | ".join(_CHOICES[dotted]))
        kwargs[key] = coerced
    return cls(**kwargs)


def _set_dotted(data: dict[str, Any], key: str, value: Any) -> None:
    parts = key.split(".")
    node = data
    for p in parts[:-1]:
        nxt = node.setdefault(p, {})
        if not isinstance(nxt, dict):
            raise ConfigError(f"--set {key}: {p!r} is not a section", source="<command line>",
                              field=key, value=value)
        node = nxt
    node[parts[-1]] = value


def find_scenario(name_or_path: str) -> Path:
    """A scenario file: an existing path, or the name of a shipped scenario."""
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml") or p.exists():
        if not p.is_file():
            raise ConfigError(f"{p}: scenario file not found", source=str(p), field="scenario",
                              value=str(p), expected="an existing YAML file")
        return p
    shipped = scenarios_dir() / f"{name_or_path}.yaml"
    if shipped.is_file():
        return shipped
    names = sorted(f.stem for f in scenarios_dir().glob("*.yaml"))
    close = difflib.get_close_matches(name_or_path, names, n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    raise UnknownNameError(f"unknown scenario {name_or_path!r}{hint} (shipped: {', '.join(names)})")


def _as_number(value: Any) -> float | None:
    """The number a string spells (YAML 1.1 reads e.g. ``1e3`` as text), else None."""
    if not isinstance(value, str):
        return None
    try:
        return float(value)
    except ValueError:
        return None


class _UniqueKeyLoader(yaml.SafeLoader):
    """A safe loader that refuses a key given twice in one mapping (YAML keeps the last)."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: dict[Any, int] = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            line = key_node.start_mark.line + 1
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"key {key!r} appears twice (lines {seen[key]} and {line})",
                    key_node.start_mark)
            seen[key] = line
        return super().construct_mapping(node, deep=deep)


def read_yaml(path: Path) -> dict[str, Any]:
    """The raw mapping of a YAML scenario file (clear error if it is not one)."""
    try:
        data = yaml.load(path.read_text(encoding="utf-8"), Loader=_UniqueKeyLoader) or {}
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: not valid YAML: {exc}", source=str(path)) from exc
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path}: not a text file in UTF-8 ({exc.reason} at byte "
                          f"{exc.start})", source=str(path), expected="a UTF-8 YAML file") from exc
    except OSError as exc:
        raise ConfigError(f"{path}: cannot be read ({exc.strerror})", source=str(path)) from exc
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: a scenario must be a mapping at the top level",
                          source=str(path), value=data, expected="a mapping")
    return data


def load_scenario(name_or_path: str, overrides: dict[str, Any] | None = None, *,
                  fixed: dict[str, Any] | None = None) -> Scenario:
    """Read a scenario, apply ``overrides`` (dotted keys), and check every key, type and value.

    A relative ``learner.init_from`` or ``robot.urdf`` written in the file is looked up in the
    file's folder first, then in the current directory; one given in ``overrides`` is relative
    to the current directory. Either way the scenario holds it as an absolute path, so that a
    results folder's scenario.yaml names the same file from anywhere. The model it names must
    exist and agree with the scenario.

    Args:
        name_or_path: a scenario file, or the name of a shipped scenario.
        overrides: the user's ``--set`` values; the messages then say "with --set overrides".
        fixed: dotted values the caller sets itself (``kinlearn retest``: the saved model, no
            training), applied last; the messages do not blame ``--set`` for them.

    Raises:
        ConfigError: naming the file, the dotted key, the value and what was expected.
    """
    path = find_scenario(name_or_path)
    data = read_yaml(path)
    data.setdefault("name", path.stem)
    for section, key in _FILE_PATHS:
        _resolve_beside(data, path, section, key)
    source = str(path)
    for key, value in (overrides or {}).items():
        _set_dotted(data, key, value)
        source = f"{path} (with --set overrides)"
    for key, value in (fixed or {}).items():
        _set_dotted(data, key, value)
    sc = scenario_from_dict(data, source=source)
    if sc.learner.init_from:
        check_init_from(sc, source=source)   # errors quote the path as written
    return _absolute_paths(sc)


_FILE_PATHS = (("learner", "init_from"), ("robot", "urdf"))
"""The fields of a scenario that name a file: a relative one is looked up beside the file."""


def given_by(overrides: dict[str, Any] | None, key: str) -> str | None:
    """The ``--set`` key among ``overrides`` that sets the dotted ``key`` (or its section).

    ``"learner.name"`` for ``--set learner.name=x``, ``"learner"`` for ``--set
    'learner={name: x}'``; None when the value is the scenario file's.
    """
    for k, value in (overrides or {}).items():
        if k == key:
            return k
        if key.startswith(k + "."):   # a section: does it hold the key?
            node: Any = value
            for part in key[len(k) + 1:].split("."):
                if not isinstance(node, dict) or part not in node:
                    break
                node = node[part]
            else:
                return k
    return None


def _absolute_paths(sc: Scenario) -> Scenario:
    """The file paths of :data:`_FILE_PATHS` still relative, made absolute.

    Against the current directory, so that a results folder's scenario.yaml names the same
    files from anywhere.
    """
    for section, key in _FILE_PATHS:
        part = getattr(sc, section)
        value = getattr(part, key)
        if value and not Path(value).is_absolute():
            sc = dataclasses.replace(sc, **{section: dataclasses.replace(
                part, **{key: str(Path(value).resolve())})})
    return sc


def _resolve_beside(data: dict[str, Any], path: Path, section: str, key: str) -> None:
    """Resolve a relative file path ``section.key`` of the file against the file's folder.

    Only if the file is there; otherwise the path stays relative to the current directory.
    """
    node = data.get(section)
    value = node.get(key) if isinstance(node, dict) else None
    if isinstance(value, str) and value and not Path(value).is_absolute():
        beside = path.parent / value
        if beside.is_file():
            node[key] = str(beside.resolve())


def scenario_from_dict(data: dict[str, Any], *, source: str = "<dict>") -> Scenario:
    """Build and check a :class:`Scenario` from a mapping (every key, type and value range).

    Raises:
        ConfigError: naming ``source``, the dotted key, the value and what was expected.
    """
    sc = _build(Scenario, data, source=source, prefix="")
    if sc.robot.urdf and sc.robot.name is not None:   # the URDF is the robot, not a catalog name
        sc = dataclasses.replace(sc, robot=dataclasses.replace(sc.robot, name=None))
    _check_values(sc, source)
    return sc


_GT0, _GE0 = "> 0", ">= 0"
_RANGES: tuple[tuple[str, str, str, str], ...] = (
    # dotted key, bound, unit, note (for the message)
    ("runs", _GT0, "", ""),
    ("seed", _GE0, "", "(a NumPy seed)"),
    ("plant.dt", _GT0, "[s]", ""),
    ("plant.time_step", _GT0, "[s]", ""),
    ("plant.kp", _GT0, "[N m/rad]", ""),
    ("plant.kd", _GE0, "[N m s/rad]", ""),
    ("plant.effort_limit", _GT0, "[N m]", "or null (the URDF's effort limits)"),
    ("protocol.train_steps", _GE0, "", "(0: one test phase only)"),
    ("protocol.test_every", _GT0, "[training steps]", ""),
    ("protocol.test_tasks", _GT0, "[tasks]", ""),
    ("protocol.test_seed", _GE0, "", "(a NumPy seed)"),
    ("protocol.task_distance", _GT0, "[m]", ""),
    ("protocol.goal_threshold", _GT0, "[m]", ""),
    ("protocol.step_limit", _GT0, "[steps]", ""),
    ("protocol.v_max", _GT0, "[task units/s]", ""),
    ("protocol.accel", _GT0, "[task units/s^2]", ""),
    ("protocol.sample_min_error", _GE0, "[task units/s]", "(0 keeps all samples)"),
    ("protocol.test_secondary_gain", _GE0, "[1/s]", "or null"),
    ("protocol.explore", _GE0, "[rad/s]", "(0: no noise)"),
    ("controller.damping", _GE0, "", ""),
    ("controller.secondary_gain", _GE0, "[1/s]", ""),
    ("controller.posture_joint", _GE0, "", "(a 0-based joint index)"),
    ("controller.posture_speed", _GT0, "[rad/s]", ""),
    ("controller.rho", _GE0, "[m^2/rad^2]", ""),
    ("controller.w0", _GE0, "[m^2/rad^2]", ""),
    ("controller.margin", _GE0, "[rad]", ""),
    ("controller.dq_max", _GE0, "[rad/s]", "(0: no limit, svd only)"),
)


def _get(sc: Scenario, dotted: str) -> Any:
    node: Any = sc
    for part in dotted.split("."):
        node = getattr(node, part)
    return node


def _bad(source: str, key: str, value: Any, expected: str, why: str = "") -> ConfigError:
    text = f"{source}: {key} must be {expected}, got {value!r}"
    return ConfigError(text + (f"; {why}" if why else ""), source=source, field=key,
                       value=value, expected=expected)


def _check_values(sc: Scenario, source: str) -> None:
    """Every numeric field in its valid range, and the cross-field rules of the schema."""
    for key, bound, unit, note in _RANGES:
        v = _get(sc, key)
        if v is None and key in ("protocol.test_secondary_gain", "plant.effort_limit"):
            continue
        finite = not isinstance(v, float) or math.isfinite(v)
        if not (finite and (v > 0 if bound == _GT0 else v >= 0)):
            parts = [bound, unit, "and finite" if isinstance(v, float) else "", note]
            raise _bad(source, key, v, " ".join(p for p in parts if p))
    c = sc.controller
    if not math.isfinite(c.posture_value):
        raise _bad(source, "controller.posture_value", c.posture_value, "a finite angle [rad]")
    if c.kind == "qp":
        if c.dq_max <= 0:
            raise _bad(source, "controller.dq_max", c.dq_max, "> 0 [rad/s] with controller.kind: qp",
                       "only svd accepts 0 (no limit)")
        if c.rho + c.w0 <= 0:
            raise _bad(source, "controller.rho", c.rho,
                       "> 0 when controller.w0 is 0 (rho + w0 > 0: a strictly convex QP)")
    if c.kind == "qp":
        from kinlearn.control.qp_backends import _accepted, available_solvers

        if c.solver is not None and c.solver not in _accepted():
            raise _bad(source, "controller.solver", c.solver,
                       "an installed QP solver: " + ", ".join(available_solvers()),
                       "see docs/controllers.md")
    gain = sc.protocol.test_secondary_gain
    if gain is not None and c.secondary != "center":
        raise _bad(source, "protocol.test_secondary_gain", gain,
                   "null unless controller.secondary is center",
                   f"it is the test phases' joint-centre gain, and controller.secondary is "
                   f"{c.secondary!r}; add --set protocol.test_secondary_gain=null")
    vp = sc.task_space.viewpoint
    if len(vp) != 3 or not all(math.isfinite(v) for v in vp):
        raise _bad(source, "task_space.viewpoint", vp, "3 finite numbers [x, y, z] in m")
    unit = sc.task_space.distance_unit
    if not (math.isfinite(unit) and unit > 0):
        raise _bad(source, "task_space.distance_unit", unit, "a finite length > 0 [m]",
                   "1 for metres, 0.01 for centimetres")
    if sc.task_space.kind != "egocentric" and unit != 1.0:
        raise _bad(source, "task_space.distance_unit", unit,
                   "1.0 unless task_space.kind is egocentric",
                   f"the {sc.task_space.kind} task space is in m")
    if sc.name in (".", "..") or any(c in "/\\" or ord(c) < 32 for c in sc.name):
        raise _bad(source, "name", sc.name, "a folder name (no '/', '\\', '.' or '..')",
                   "it names the results folder results/<name>")
    pl = sc.plant
    ratio = pl.dt / pl.time_step
    if pl.kind == "physics" and abs(ratio - round(ratio)) > 1e-9:
        raise _bad(source, "plant.time_step", pl.time_step, f"dt / k for a whole k (dt {pl.dt})",
                   "the plant takes a whole number of steps per control period")
    _check_robot(sc, source)
    _check_learner(sc, source)


def _check_robot(sc: Scenario, source: str) -> None:
    r = sc.robot
    if r.urdf is None:
        names = catalog_names()
        if r.name is None:
            raise ConfigError(f"{source}: robot.name = null needs robot.urdf (with robot.joints "
                              f"and robot.ee_frame); expected one of {', '.join(names)}",
                              source=source, field="robot.name", value=None,
                              expected=" | ".join(names))
        if r.name not in names:
            close = difflib.get_close_matches(r.name, names, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ConfigError(f"{source}: robot.name = {r.name!r} is not a catalog robot{hint}; "
                              f"expected one of {', '.join(names)}, or robot.urdf with "
                              "robot.joints and robot.ee_frame", source=source,
                              field="robot.name", value=r.name, expected=" | ".join(names))
    else:
        for key in ("joints", "ee_frame"):
            if not getattr(r, key):
                what = "joint names, in order" if key == "joints" else "end-effector frame"
                raise ConfigError(f"{source}: robot.urdf = {r.urdf!r} needs robot.{key} (its "
                                  f"chain's {what})", source=source, field=f"robot.{key}",
                                  value=getattr(r, key), expected=what)
        if not Path(r.urdf).is_file():
            where = "" if Path(r.urdf).is_absolute() else (
                " (a relative path written in a scenario file is looked up beside it, then in "
                f"the current directory {str(Path.cwd())!r})")
            raise ConfigError(f"{source}: robot.urdf = {r.urdf!r}: no such URDF file{where}",
                              source=source, field="robot.urdf", value=r.urdf,
                              expected="an existing URDF file")
    from kinlearn.experiment.setup import robot_of

    try:   # the chain exists (URDF file, joints, frames): found now, not inside a run
        robot = robot_of(sc)
    except ConfigError as exc:
        raise ConfigError(f"{source}: robot: {exc}", source=source,
                          field=exc.field and f"robot.{exc.field}", value=exc.value,
                          expected=exc.expected) from exc
    c = sc.controller
    if c.secondary != "posture" and c.kind != "qp":
        return
    if c.secondary == "posture":
        n = robot.n_joints
        if c.posture_joint >= n:
            raise _bad(source, "controller.posture_joint", c.posture_joint,
                       f"a joint index in [0, {n - 1}]", f"robot {robot.name!r} has {n} joints")
        lo, hi = float(robot.lower[c.posture_joint]), float(robot.upper[c.posture_joint])
        if not lo <= c.posture_value <= hi:
            raise _bad(source, "controller.posture_value", c.posture_value,
                       f"within [{lo:.6g}, {hi:.6g}] rad",
                       f"the limits of joint {robot.joints[c.posture_joint]!r}")
    if c.kind == "qp":
        room = float((robot.upper - robot.lower).min()) / 2
        if c.margin > room:
            raise _bad(source, "controller.margin", c.margin, f"<= {room:.6g} rad",
                       f"half the smallest joint range of robot {robot.name!r}")


def _check_learner(sc: Scenario, source: str) -> None:
    ln = sc.learner
    if ln.init_from is not None and ln.name == "analytic":
        raise ConfigError(f"{source}: learner.init_from = {ln.init_from!r} needs a learner "
                          "plugin as learner.name (the model's), got 'analytic'", source=source,
                          field="learner.name", value=ln.name, expected="the model's plugin")
    if ln.name == "analytic" and ln.params:
        raise ConfigError(f"{source}: learner.name 'analytic' (Pinocchio's Jacobian) takes no "
                          f"parameters, got learner.params = {ln.params!r}", source=source,
                          field="learner.params", value=ln.params, expected="{}")
    if ln.init_from:
        if ln.params:
            raise ConfigError(f"{source}: learner.init_from = {ln.init_from!r} restores the "
                              f"model's own params; learner.params must be empty, got "
                              f"{ln.params!r}", source=source, field="learner.params",
                              value=ln.params, expected="{}")
        return
    learner_params(sc, source)


def learner_params(sc: Scenario, source: str = "") -> Any:
    """The learner plugin's params dataclass instance for ``learner.params`` (all defaults in).

    None for the analytic source, for ``learner.init_from`` (the model's saved params rule) and
    for a plugin that is not installed (kinlearn.learning.create says so when it is used).

    Raises:
        ConfigError: a bad parameter, naming the file and ``learner.params.<name>``.
    """
    ln = sc.learner
    if ln.name == "analytic" or ln.init_from:
        return None
    from kinlearn.learning import build_params, discover

    info = discover().plugins.get(ln.name)
    if info is None:
        return None
    try:
        return build_params(info.plugin.params, ln.params, owner=f"learner {ln.name!r}")
    except ConfigError as exc:
        raise learner_params_error(exc, ln.params, source) from None


def installed_learner(name: str, source: str) -> Any:
    """The installed plugin ``name`` (a ``PluginInfo``), or a ConfigError naming ``learner.name``.

    ``source`` is the file (or ``--set learner.name``, or ``--set <section>``) it came from.

    Raises:
        ConfigError: no such plugin, or it failed to load (the message names the installed
            ones and suggests the closest).
    """
    from kinlearn.errors import PluginLoadError, UnknownNameError
    from kinlearn.learning import discover

    catalog = discover()
    try:
        return catalog.get(name)
    except (UnknownNameError, PluginLoadError) as exc:
        known = ", ".join(["analytic", *sorted(catalog.plugins)])
        head = source if source == "--set learner.name" else f"{source}: learner.name"
        raise ConfigError(f"{head} = {name!r}: {exc}", source=source,
                          field="learner.name", value=name,
                          expected=f"an installed learner ({known})") from None


def learner_params_error(exc: ConfigError, params: dict[str, Any], source: str) -> ConfigError:
    """``exc`` (from checking a learner's params) restated with the file and dotted key.

    The key is ``learner.params.<name>`` if the error names one parameter, else
    ``learner.params``.
    """
    key = exc.field
    if not key:   # a check of the params dataclass itself: the one key its message names
        named = [k for k in params if k in str(exc)]
        key = named[0] if len(named) == 1 else ""
    dotted = f"learner.params.{key}" if key else "learner.params"
    where = f"{source}: " if source else ""
    shown = f"{dotted} = {params[key]!r}" if key in params else dotted
    return ConfigError(f"{where}{shown}: {exc}", source=source, field=dotted,
                       value=params.get(key, params) if key else params, expected=exc.expected)


def model_robot_fields(sc: Scenario) -> dict[str, Any]:
    """The robot as ``kinlearn run`` records it in a model's header (``extra``).

    A catalog robot: its name. A URDF of the user's: the URDF's absolute path, the chain
    joints and the end-effector frame. :func:`check_model_header` compares these.
    """
    if sc.robot.urdf:
        return {"robot": str(Path(sc.robot.urdf).resolve()),
                "joints": list(sc.robot.joints or []), "ee_frame": sc.robot.ee_frame}
    if sc.robot.joints or sc.robot.ee_frame:   # a catalog robot with a chain of its own
        return {"robot": sc.robot.name,
                **_catalog_chain_fields(sc.robot.name, sc.robot.joints, sc.robot.ee_frame)}
    return {"robot": sc.robot.name}


def _catalog_chain_fields(name: str, joints: list[str] | None = None,
                          ee_frame: str | None = None) -> dict[str, Any]:
    """A catalog robot's chain as a header records it: the catalog's where none is given."""
    from kinlearn.robots import load_robot

    base = load_robot(name)
    return {"joints": list(joints or base.joints), "ee_frame": ee_frame or base.ee_frame}


def check_model_header(sc: Scenario, header: dict[str, Any], model: str, source: str = "") -> None:
    """A saved model's header against the scenario that starts from it (``learner.init_from``).

    Checks the plugin and, where the header's ``extra`` records them (models of ``kinlearn
    run``), the robot (catalog name; for a URDF, its path, chain joints and end-effector frame),
    the task space and the egocentric viewpoint. Models without those fields are accepted.

    Raises:
        ConfigError: naming the model file, the field and both values.
    """
    where = f"{source}: " if source else ""
    plugin = header.get("plugin")
    if plugin != sc.learner.name:
        raise ConfigError(f"{where}learner.init_from = {model!r} is a model of plugin "
                          f"{plugin!r}, but learner.name is {sc.learner.name!r}",
                          source=source or model, field="learner.name", value=sc.learner.name,
                          expected=str(plugin))
    extra = header.get("extra")
    if not isinstance(extra, dict):
        return
    checks: list[tuple[str, str, Any]] = [("task_space", "task_space.kind", sc.task_space.kind)]
    if not sc.robot.urdf:
        checks.insert(0, ("robot", "robot.name", sc.robot.name))
        if "joints" in extra or sc.robot.joints or sc.robot.ee_frame:   # a chain of its own
            ours = _catalog_chain_fields(sc.robot.name, sc.robot.joints, sc.robot.ee_frame)
            checks[1:1] = [("joints", "robot.joints", ours["joints"]),
                           ("ee_frame", "robot.ee_frame", ours["ee_frame"])]
            # a catalog header without a chain is the catalog's chain
            if "joints" not in extra:
                extra = {**extra, **_catalog_chain_fields(sc.robot.name)}
    elif "joints" in extra:   # a URDF run's header: the URDF's path and its chain
        ours = model_robot_fields(sc)
        checks[:0] = [("robot", "robot.urdf", ours["robot"]),
                      ("joints", "robot.joints", ours["joints"]),
                      ("ee_frame", "robot.ee_frame", ours["ee_frame"])]
    # (older headers of URDF runs recorded robot.name, which says nothing about the URDF)
    for name, key, ours in checks:
        theirs = extra.get(name)
        if theirs is not None and theirs != ours:
            raise ConfigError(f"{where}learner.init_from = {model!r} was learned with "
                              f"{name} {theirs!r} (its header), but the scenario has {key} = "
                              f"{ours!r}", source=source or model, field=key, value=ours,
                              expected=str(theirs))
    vp = extra.get("viewpoint")
    if sc.task_space.kind == "egocentric" and extra.get("task_space") == "egocentric" \
            and isinstance(vp, list) and len(vp) == 3:
        if any(abs(float(a) - float(b)) > 1e-12 for a, b in zip(vp, sc.task_space.viewpoint)):
            raise ConfigError(f"{where}learner.init_from = {model!r} was learned with the "
                              f"egocentric viewpoint {vp} (its header), but the scenario has "
                              f"task_space.viewpoint = {list(sc.task_space.viewpoint)}",
                              source=source or model, field="task_space.viewpoint",
                              value=list(sc.task_space.viewpoint), expected=str(vp))
    if sc.task_space.kind == "egocentric" and extra.get("task_space") == "egocentric":
        unit = float(extra.get("distance_unit", 1.0))   # older headers: metres
        if unit != sc.task_space.distance_unit:
            raise ConfigError(f"{where}learner.init_from = {model!r} was learned with the "
                              f"egocentric distance in units of {unit} m (its header), but the "
                              f"scenario has task_space.distance_unit = "
                              f"{sc.task_space.distance_unit}", source=source or model,
                              field="task_space.distance_unit",
                              value=sc.task_space.distance_unit, expected=str(unit))


def check_init_from(sc: Scenario, *, source: str = "") -> None:
    """``learner.init_from``: the model file exists, is a kinlearn model, and fits ``sc``.

    Raises:
        ConfigError: a missing file or a model that does not fit (naming file, key, values).
        ModelFileError: a corrupt or foreign model file.
    """
    from kinlearn.learning import read_header

    model = sc.learner.init_from
    if not model:
        return
    if not Path(model).is_file():
        where = f"{source}: " if source else ""
        raise ConfigError(f"{where}learner.init_from = {model!r}: no such model file (a relative "
                          f"path is looked up beside the scenario file, then in the current "
                          f"directory {str(Path.cwd())!r})", source=source, field="learner.init_from",
                          value=model, expected="an existing .npz model file")
    check_model_header(sc, read_header(model), model, source)


def scenario_to_dict(sc: Scenario) -> dict[str, Any]:
    """The fully resolved scenario as plain data (all defaults filled in)."""
    return dataclasses.asdict(sc)


def dump_scenario(sc: Scenario) -> str:
    """YAML text of the fully resolved scenario."""
    return yaml.safe_dump(scenario_to_dict(sc), sort_keys=False)
