"""Scenario values: every number in its range, errors that name the file, the key and the value.

The user review's findings: values accepted silently (negative or NaN dt, negative thresholds,
a physics time step that does not divide dt, ``robot.joints`` on a catalog robot), errors raised
below the schema without the file or dotted key, and ``learner.init_from`` models that do not fit.
"""

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from kinlearn.cli import main
from kinlearn.errors import ConfigError
from kinlearn.experiment.setup import parts_of
from kinlearn.learning import create, save
from kinlearn.resources import scenarios_dir
from kinlearn.robots import load_robot
from kinlearn.scenario import dump_scenario, load_scenario, scenario_from_dict


def _nest(dotted: str, value):
    out = value
    for part in reversed(dotted.split(".")):
        out = {part: out}
    return out


def _write(tmp_path: Path, data: dict, name: str = "bad.yaml") -> Path:
    base = {"robot": {"name": "arm7"}, "learner": {"name": "linear"},
            "protocol": {"train_steps": 0, "test_tasks": 5}}
    for key, value in data.items():
        node = base
        parts = key.split(".")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
        node[parts[-1]] = value
    path = tmp_path / name
    path.write_text(yaml.safe_dump(base))
    return path


def _error(tmp_path: Path, data: dict) -> tuple[str, ConfigError, Path]:
    path = _write(tmp_path, data)
    with pytest.raises(ConfigError) as info:
        load_scenario(str(path))
    return str(info.value), info.value, path


NAN, INF = float("nan"), float("inf")
BAD_NUMBERS = [
    ("plant.dt", -0.05, "> 0"), ("plant.dt", 0, "> 0"), ("plant.dt", NAN, "> 0"),
    ("plant.dt", INF, "> 0"),
    ("protocol.goal_threshold", -1.0, "> 0"), ("protocol.goal_threshold", 0.0, "> 0"),
    ("protocol.task_distance", 0.0, "> 0"), ("protocol.task_distance", NAN, "> 0"),
    ("protocol.v_max", 0.0, "> 0"), ("protocol.accel", -0.6, "> 0"),
    ("protocol.sample_min_error", -1e-3, ">= 0"),
    ("protocol.test_secondary_gain", NAN, ">= 0"), ("protocol.test_secondary_gain", -1.0, ">= 0"),
    ("protocol.train_steps", -1, ">= 0"), ("protocol.test_every", 0, "> 0"),
    ("protocol.test_tasks", 0, "> 0"), ("protocol.step_limit", -5, "> 0"),
    ("protocol.test_seed", -1, ">= 0"),
    ("controller.dq_max", -1, ">= 0"), ("controller.dq_max", NAN, ">= 0"),
    ("controller.damping", -0.005, ">= 0"), ("controller.damping", NAN, ">= 0"),
    ("controller.secondary_gain", -1.0, ">= 0"), ("controller.posture_speed", 0.0, "> 0"),
    ("controller.posture_joint", -1, ">= 0"), ("controller.posture_value", NAN, "finite"),
    ("controller.rho", -1e-6, ">= 0"), ("controller.w0", -1.0, ">= 0"),
    ("controller.margin", -0.01, ">= 0"),
    ("seed", -3, ">= 0"), ("runs", 0, "> 0"),
]


@pytest.mark.parametrize(("key", "value", "bound"), BAD_NUMBERS,
                         ids=[f"{k}={v}" for k, v, _ in BAD_NUMBERS])
def test_out_of_range_numbers_name_file_key_value_and_range(tmp_path, key, value, bound):
    msg, exc, path = _error(tmp_path, {key: value})
    float_field = isinstance(value, float) or key.startswith(("plant.", "controller.d"))
    shown = repr(float(value)) if float_field and key != "controller.posture_joint" else repr(value)
    assert str(path) in msg
    assert f"{key} must be" in msg and bound in msg and f"got {shown}" in msg, msg
    assert exc.field == key
    assert exc.source == str(path)


def test_the_same_checks_apply_to_command_line_overrides():
    with pytest.raises(ConfigError, match=r"with --set overrides\): plant.dt must be > 0 \[s\]"):
        load_scenario("arm7-cartesian-linear", {"plant.dt": -0.05})
    with pytest.raises(ConfigError, match=r"seed must be >= 0 \(a NumPy seed\), got -3"):
        load_scenario("arm7-cartesian-linear", {"seed": -3})


def test_qp_needs_a_positive_speed_limit_a_convex_qp_and_room_for_the_margin(tmp_path):
    msg, exc, _ = _error(tmp_path, {"controller.kind": "qp", "controller.dq_max": 0.0})
    assert "controller.dq_max must be > 0 [rad/s] with controller.kind: qp" in msg
    msg, exc, _ = _error(tmp_path, {"controller.kind": "qp", "controller.rho": 0.0,
                                    "controller.w0": 0.0})
    assert "controller.rho" in msg and "rho + w0 > 0" in msg
    msg, exc, _ = _error(tmp_path, {"controller.kind": "qp", "controller.margin": 5.0})
    assert exc.field == "controller.margin" and "got 5.0" in msg and "arm7" in msg
    # svd takes dq_max 0 (no limit) and ignores the qp-only fields
    load_scenario(str(_write(tmp_path, {"controller.dq_max": 0.0, "controller.margin": 5.0},
                             "ok.yaml")))


def test_viewpoint_needs_three_finite_numbers(tmp_path):
    for vp in ([0.0, 0.1], [0.0, NAN, 0.0], [0.0, 0.1, 0.2, 0.3]):
        msg, exc, path = _error(tmp_path, {"task_space.kind": "egocentric",
                                           "task_space.viewpoint": vp})
        assert str(path) in msg and "task_space.viewpoint must be 3 finite numbers" in msg
        assert exc.field == "task_space.viewpoint"


def test_distance_unit_is_a_positive_length_of_the_egocentric_space_only(tmp_path):
    for unit in (0.0, -0.01, NAN):
        msg, exc, path = _error(tmp_path, {"task_space.kind": "egocentric",
                                           "task_space.distance_unit": unit})
        assert str(path) in msg and "task_space.distance_unit must be a finite length > 0" in msg
        assert exc.field == "task_space.distance_unit"
    msg, exc, _ = _error(tmp_path, {"task_space.distance_unit": 0.01})   # a Cartesian scenario
    assert "1.0 unless task_space.kind is egocentric" in msg
    sc = load_scenario(str(_write(tmp_path, {"task_space.kind": "egocentric",
                                             "task_space.distance_unit": 0.01}, "cm.yaml")))
    tk = parts_of(sc, 0).tk
    assert tk.task_map.distance_unit == 0.01
    q = (tk.robot.lower + tk.robot.upper) / 2
    p = tk.position(q)
    assert tk.task(q)[2] == pytest.approx(100 * np.linalg.norm(p - np.array([-0.15, 0.10, 0.0])))


def test_physics_time_step_must_divide_the_control_period(tmp_path):
    msg, exc, path = _error(tmp_path, {"plant.kind": "physics", "plant.time_step": 0.003})
    assert str(path) in msg and "plant.time_step must be dt / k for a whole k" in msg
    assert "0.003" in msg and exc.field == "plant.time_step"
    # the kinematic plant has no time step: the same value is not an error there
    load_scenario(str(_write(tmp_path, {"plant.time_step": 0.003}, "ok.yaml")))


@pytest.mark.parametrize("key,value,bound", [
    ("plant.kp", 0.0, "> 0"), ("plant.kd", -1.0, ">= 0"), ("plant.time_step", NAN, "> 0"),
    ("plant.effort_limit", -5.0, "> 0")])
def test_physics_settings_out_of_range_are_refused(tmp_path, key, value, bound):
    msg, exc, path = _error(tmp_path, {"plant.kind": "physics", key: value})
    assert str(path) in msg and f"{key} must be {bound}" in msg and exc.field == key


def test_a_catalog_robot_takes_a_chain_of_its_own_and_bad_names_are_refused_at_load(tmp_path):
    msg, exc, path = _error(tmp_path, {"robot.joints": ["a", "b"]})
    assert str(path) in msg and "joint(s) a, b not found among movable joints" in msg
    assert exc.field == "robot.joints"
    msg, exc, _ = _error(tmp_path, {"robot.ee_frame": "nope"})
    assert "ee_frame 'nope' is not a link of the URDF" in msg and exc.field == "robot.ee_frame"
    # panda's first four joints, to the link after them: a 4-joint chain of the same URDF
    joints = ["panda_joint1", "panda_joint2", "panda_joint3", "panda_joint4"]
    sc = load_scenario(str(_write(tmp_path, {"robot.name": "panda", "robot.joints": joints,
                                             "robot.ee_frame": "panda_link5"}, "ok.yaml")))
    robot = parts_of(sc, 0).robot
    assert robot.joints == tuple(joints) and robot.ee_frame == "panda_link5"
    assert robot.n_joints == 4 and robot.name == "panda"


def test_unknown_robot_and_incomplete_urdf_chain_name_the_key(tmp_path):
    msg, exc, path = _error(tmp_path, {"robot.name": "arm8"})
    assert str(path) in msg and "robot.name = 'arm8'" in msg and "did you mean 'arm7'" in msg
    urdf = str(load_robot("planar2").urdf)
    msg, exc, _ = _error(tmp_path, {"robot.urdf": urdf, "robot.ee_frame": "x"})
    assert "needs robot.joints" in msg and exc.field == "robot.joints"


def test_posture_joint_and_value_are_checked_against_the_robot(tmp_path):
    msg, exc, path = _error(tmp_path, {"controller.secondary": "posture",
                                       "controller.posture_joint": 12})
    assert str(path) in msg and "controller.posture_joint must be a joint index in [0, 6]" in msg
    assert "got 12" in msg and "7 joints" in msg
    robot = load_robot("arm7")
    msg, exc, _ = _error(tmp_path, {"controller.secondary": "posture",
                                    "controller.posture_value": 10.0})
    assert exc.field == "controller.posture_value" and "got 10.0" in msg
    assert f"{robot.upper[5]:.6g}" in msg
    # the posture fields do not matter to the centre constraint
    load_scenario(str(_write(tmp_path, {"controller.posture_joint": 12}, "ok.yaml")))


def test_errors_below_the_schema_are_now_raised_by_it_with_the_dotted_key(tmp_path):
    """The review's examples: VelocityProfile, task delta_min, PreferredPosture, svd damping."""
    for key, value in (("protocol.v_max", 0.0), ("protocol.task_distance", 0.0),
                       ("controller.damping", -1.0)):
        msg, *_ = _error(tmp_path, {key: value})
        assert key in msg and "VelocityProfile" not in msg and "delta_min" not in msg


def test_learner_param_errors_carry_file_and_prefix(tmp_path):
    msg, exc, path = _error(tmp_path, {"learner.params": {"forgetting": 2.0}})
    assert str(path) in msg and "learner.params.forgetting = 2.0" in msg and "(0, 1]" in msg
    assert exc.field == "learner.params.forgetting"
    msg, exc, _ = _error(tmp_path, {"learner.params": {"forgeting": 0.5}})
    assert "learner.params.forgeting" in msg and "did you mean 'forgetting'" in msg
    msg, exc, _ = _error(tmp_path, {"learner.params": {"delta": "big"}})
    assert "learner.params.delta = 'big'" in msg and "wrong type" in msg


def test_learner_param_errors_that_need_the_robot_carry_the_prefix():
    pytest.importorskip("kinlearn_lwpr")
    sc = load_scenario("arm7-cartesian-lwpr", {"learner.params.init_D_diagonal": [1.0, 2.0],
                                               "protocol.train_steps": 0})
    with pytest.raises(ConfigError) as info:
        parts_of(sc, 0)
    assert "learner.params.init_D_diagonal = [1.0, 2.0]" in str(info.value)
    assert "arm7-cartesian-lwpr" in str(info.value) and "expected 7" in str(info.value)
    assert info.value.field == "learner.params.init_D_diagonal"


# --- learner.init_from ---------------------------------------------------------------------

def _model(path: Path, extra: dict | None, *, plugin: str = "linear") -> Path:
    robot = load_robot("arm7")
    learner = create(plugin, robot.spec(n_task=3, seed=0))
    save(learner, path, extra=extra)
    return path


def _extra(task_space="cartesian", robot="arm7", viewpoint=(-0.15, 0.10, 0.0)):
    return {"robot": robot, "task_space": task_space, "viewpoint": list(viewpoint),
            "scenario": "test", "seed": 0}


def test_a_cartesian_model_in_an_egocentric_scenario_is_rejected(tmp_path):
    model = _model(tmp_path / "cart.npz", _extra("cartesian"))
    path = _write(tmp_path, {"task_space.kind": "egocentric", "learner.init_from": str(model)})
    with pytest.raises(ConfigError) as info:
        load_scenario(str(path))
    msg = str(info.value)
    assert str(path) in msg and str(model) in msg
    assert "task_space 'cartesian'" in msg and "task_space.kind = 'egocentric'" in msg
    assert info.value.field == "task_space.kind"
    # the same check when the scenario comes from a mapping (results folders, workers)
    sc = load_scenario(str(_write(tmp_path, {"task_space.kind": "egocentric"}, "ego.yaml")))
    sc.learner.init_from = str(model)
    with pytest.raises(ConfigError, match="task_space 'cartesian'"):
        parts_of(scenario_from_dict(yaml.safe_load(dump_scenario(sc))), 0)


def test_model_of_another_robot_or_viewpoint_is_rejected(tmp_path):
    model = _model(tmp_path / "m.npz", _extra(robot="panda"))
    msg, exc, _ = _error(tmp_path, {"learner.init_from": str(model)})
    assert "robot 'panda'" in msg and "robot.name = 'arm7'" in msg and exc.field == "robot.name"
    model = _model(tmp_path / "ego.npz", _extra("egocentric", viewpoint=(0.0, 0.0, 0.0)))
    msg, exc, _ = _error(tmp_path, {"learner.init_from": str(model),
                                    "task_space.kind": "egocentric"})
    assert "viewpoint [0.0, 0.0, 0.0]" in msg and exc.field == "task_space.viewpoint"
    # the distance's unit: recorded since session 18; older egocentric headers are metres
    cm = _model(tmp_path / "cm.npz", {**_extra("egocentric"), "distance_unit": 0.01})
    msg, exc, _ = _error(tmp_path, {"learner.init_from": str(cm), "task_space.kind": "egocentric"})
    assert "units of 0.01 m" in msg and exc.field == "task_space.distance_unit"
    old = _model(tmp_path / "old.npz", _extra("egocentric"))
    msg, exc, _ = _error(tmp_path, {"learner.init_from": str(old), "task_space.kind": "egocentric",
                                    "task_space.distance_unit": 0.01})
    assert "units of 1.0 m" in msg
    load_scenario(str(_write(tmp_path, {"learner.init_from": str(cm), "task_space.kind":
                                        "egocentric", "task_space.distance_unit": 0.01}, "ok.yaml")))


def test_urdf_models_are_checked_on_their_chain(tmp_path):
    robot = load_robot("planar2")
    urdf = str(robot.urdf.resolve())
    fields = {"robot.urdf": urdf, "robot.joints": list(robot.joints), "robot.ee_frame": "tip"}

    def model(name, extra):
        save(create("linear", robot.spec(n_task=3, seed=0)), tmp_path / name, extra=extra)
        return str(tmp_path / name)

    other = model("other.npz", {"robot": urdf, "joints": list(robot.joints), "ee_frame": "link2",
                                "task_space": "cartesian"})
    msg, exc, _ = _error(tmp_path, {**fields, "learner.init_from": other})
    assert "ee_frame 'link2'" in msg and "robot.ee_frame = 'tip'" in msg
    assert exc.field == "robot.ee_frame"
    same = model("same.npz", {"robot": urdf, "joints": list(robot.joints), "ee_frame": "tip",
                              "task_space": "cartesian"})
    old = model("old.npz", {"robot": "arm7", "task_space": "cartesian"})  # header before URDFs
    for m in (same, old):
        sc = load_scenario(str(_write(tmp_path, {**fields, "learner.init_from": m}, "ok.yaml")))
        assert parts_of(sc, 0).robot.n_joints == 2


def test_matching_models_and_models_without_header_fields_are_accepted(tmp_path):
    for name, extra in (("full.npz", _extra("egocentric")), ("bare.npz", None)):
        model = _model(tmp_path / name, extra)
        sc = load_scenario(str(_write(tmp_path, {"learner.init_from": str(model),
                                                 "task_space.kind": "egocentric"}, "ok.yaml")))
        parts = parts_of(sc, 0)
        assert parts.source.learner.name == "linear"


def test_init_from_file_plugin_params_and_analytic_are_checked_at_load(tmp_path):
    msg, exc, path = _error(tmp_path, {"learner.init_from": "missing.npz"})
    assert str(path) in msg and "learner.init_from = 'missing.npz': no such model file" in msg
    model = _model(tmp_path / "lin.npz", _extra())
    msg, exc, _ = _error(tmp_path, {"learner.init_from": str(model), "learner.name": "rbfn"})
    assert "plugin 'linear'" in msg and "learner.name is 'rbfn'" in msg
    msg, exc, _ = _error(tmp_path, {"learner.init_from": str(model),
                                    "learner.params": {"forgetting": 0.5}})
    assert "learner.params must be empty" in msg
    msg, exc, _ = _error(tmp_path, {"learner.init_from": str(model), "learner.name": "analytic"})
    assert "needs a learner plugin" in msg and exc.field == "learner.name"


def test_relative_init_from_is_found_beside_the_scenario_then_in_the_cwd(tmp_path, monkeypatch):
    exp = tmp_path / "exp"
    exp.mkdir()
    _model(exp / "beside.npz", _extra())
    _model(tmp_path / "here.npz", _extra())
    monkeypatch.chdir(tmp_path)
    sc = load_scenario(str(_write(exp, {"learner.init_from": "beside.npz"}, "a.yaml")))
    assert Path(sc.learner.init_from) == (exp / "beside.npz").resolve()
    sc = load_scenario(str(_write(exp, {"learner.init_from": "here.npz"}, "b.yaml")))
    assert sc.learner.init_from == str((tmp_path / "here.npz").resolve())   # kept absolute
    assert parts_of(sc, 0).source.learner.name == "linear"
    # a --set path is relative to the current directory only
    with pytest.raises(ConfigError, match="'beside.npz': no such model file"):
        load_scenario(str(exp / "b.yaml"), {"learner.init_from": "beside.npz"})


# --- the CLI prints these errors without a traceback, the shipped scenarios still load --------

def test_cli_prints_the_error_with_file_and_key(tmp_path, capsys):
    path = _write(tmp_path, {"plant.dt": -0.05})
    assert main(["run", str(path), "--out", str(tmp_path / "out"), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "plant.dt must be > 0 [s] and finite, got -0.05" in err and str(path) in err
    assert "Traceback" not in err


_PLUGINS = scenarios_dir().parent / "plugins"   # a source checkout: the plugins' own scenarios
SHIPPED = sorted(str(p) for p in scenarios_dir().glob("*.yaml")
                 if "experiment:" not in p.read_text())
SHIPPED += sorted(str(p) for p in _PLUGINS.glob("*/scenarios/*.yaml"))


@pytest.mark.parametrize("path", SHIPPED,
                         ids=[str(Path(p).relative_to(scenarios_dir().parent)) for p in SHIPPED])
def test_shipped_scenarios_pass_the_value_checks(path):
    sc = load_scenario(path)
    assert math.isfinite(sc.plant.dt)
    assert sc.plant.kind == ("physics" if "physics" in Path(path).stem else "kinematic")
    assert np.all(np.isfinite(sc.task_space.viewpoint))


def test_a_key_given_twice_is_an_error(tmp_path):
    f = tmp_path / "dup.yaml"
    f.write_text("seed: 1\nprotocol: {train_steps: 100}\nseed: 2\n")
    with pytest.raises(ConfigError, match=r"key 'seed' appears twice \(lines 1 and 3\)"):
        load_scenario(str(f))


def test_a_number_yaml_reads_as_text_gets_a_hint(tmp_path):
    f = tmp_path / "e3.yaml"
    f.write_text("protocol: {train_steps: 1e3}\n")
    with pytest.raises(ConfigError, match=r"protocol.train_steps = '1e3'.*write the digits, 1000"):
        load_scenario(str(f))


def test_the_analytic_source_takes_no_params(tmp_path):
    from kinlearn.errors import ConfigError
    from kinlearn.scenario import load_scenario

    with pytest.raises(ConfigError, match="'analytic' .* takes no parameters"):
        load_scenario("arm7-cartesian-analytic", {"learner.params.sigma": 0.3})


def test_an_unknown_qp_solver_and_a_name_that_is_a_path_are_refused_at_load(tmp_path):
    msg, exc, path = _error(tmp_path, {"controller.kind": "qp", "controller.solver": "nosuch"})
    assert str(path) in msg and "controller.solver must be an installed QP solver" in msg
    assert "'nosuch'" in msg and "box" in msg and exc.field == "controller.solver"
    for name in ("a/../../b", "../x", "/abs", "..", "a\\b"):
        msg, exc, path = _error(tmp_path, {"name": name})
        assert "name must be a folder name" in msg and exc.field == "name"
    # a file name with a space or a plus still names its scenario (the name defaults to it)
    for stem in ("arm7 my run", "arm7+v2"):
        assert load_scenario(str(_write(tmp_path, {}, f"{stem}.yaml"))).name == stem


def test_a_catalog_chain_and_its_model_header_must_agree(tmp_path):
    from kinlearn.scenario import check_model_header

    custom = load_scenario(str(_write(tmp_path, {"robot.name": "panda",
                                                 "robot.ee_frame": "panda_link7"}, "c.yaml")))
    default = load_scenario(str(_write(tmp_path, {"robot.name": "panda"}, "d.yaml")))
    old_header = {"plugin": "linear", "extra": {"robot": "panda", "task_space": "cartesian"}}
    with pytest.raises(ConfigError, match="ee_frame 'panda_hand_tcp'"):
        check_model_header(custom, old_header, "m.npz")
    check_model_header(default, old_header, "m.npz")
    # a chain joint left out of the chain is held at its catalog default, not at 0
    from kinlearn.robots import catalog_chain, load_robot

    six = catalog_chain("panda", [f"panda_joint{i}" for i in range(1, 7)])
    assert six.locked["panda_joint7"] == load_robot("panda").default[6]


def test_nan_and_inf_written_as_text_are_told_to_be_finite_numbers(capsys):
    for value in ("nan", "inf", "-inf", "NaN"):
        assert main(["run", "arm7-cartesian-linear", "--set", f"plant.dt={value}",
                     "--no-progress"]) == 2
        err = capsys.readouterr().err
        assert f"plant.dt = '{value}' has the wrong type; expected float (a finite number is " \
               "required)" in err, err
        assert "exponent" not in err and "decimal point" not in err
    with pytest.raises(ConfigError, match=r"train_steps = 'inf' .*a finite whole number"):
        load_scenario("arm7-cartesian-linear", {"protocol.train_steps": "inf"})


def _urdf_scenario(folder: Path, urdf: str) -> Path:
    planar = load_robot("planar2")
    return _write(folder, {"robot.urdf": urdf, "robot.joints": list(planar.joints),
                           "robot.ee_frame": "tip"}, "own.yaml")


def test_a_relative_urdf_is_looked_up_beside_the_scenario_and_held_absolute(tmp_path,
                                                                           monkeypatch):
    import shutil

    exp, elsewhere = tmp_path / "exp", tmp_path / "elsewhere"
    exp.mkdir()
    elsewhere.mkdir()
    shutil.copy(load_robot("planar2").urdf, exp / "mine.urdf")
    path = _urdf_scenario(exp, "mine.urdf")
    monkeypatch.chdir(elsewhere)
    sc = load_scenario(str(path))
    assert sc.robot.urdf == str((exp / "mine.urdf").resolve())
    assert sc.robot.name is None   # the URDF is the robot: no catalog name to mislead
    data = yaml.safe_load(dump_scenario(sc))
    assert data["robot"]["urdf"] == str((exp / "mine.urdf").resolve())
    assert data["robot"]["name"] is None
    assert scenario_from_dict(data).robot.urdf == sc.robot.urdf   # the resolved file reloads
    # then the current directory (as before), held absolute as well
    shutil.copy(load_robot("planar2").urdf, elsewhere / "here.urdf")
    sc = load_scenario(str(_urdf_scenario(exp, "here.urdf")))
    assert sc.robot.urdf == str((elsewhere / "here.urdf").resolve())
    # a --set path is relative to the current directory only
    with pytest.raises(ConfigError, match=r"robot.urdf = 'mine.urdf': no such URDF file \(a "
                                          r"relative path .* beside it, then in the current "
                                          "directory"):
        load_scenario(str(path), {"robot.urdf": "mine.urdf"})


def test_a_null_robot_name_needs_a_urdf(tmp_path):
    msg, exc, _ = _error(tmp_path, {"robot.name": None})
    assert "robot.name = null needs robot.urdf" in msg and exc.field == "robot.name"


def test_an_unknown_learner_names_the_file_or_the_set_option(tmp_path, capsys):
    path = _write(tmp_path, {"learner.name": "rbfm", "name": "unklearner"})
    out = ["--out", str(tmp_path / "out"), "--no-progress"]
    assert main(["run", str(path), *out]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"kinlearn: error: {path}: learner.name = 'rbfm': unknown learner "
                          "'rbfm'; did you mean 'rbfn'?"), err
    assert main(["run", "arm7-cartesian-linear", "--set", "learner.name=rbfm",
                 "--set", "learner.params={}", *out]) == 2
    assert capsys.readouterr().err.startswith(
        "kinlearn: error: --set learner.name = 'rbfm': unknown learner 'rbfm'")
    assert main(["run", "arm7-cartesian-linear", "--set", "learner={name: rbfm}", *out]) == 2
    assert capsys.readouterr().err.startswith(
        "kinlearn: error: --set learner: learner.name = 'rbfm': unknown learner")
    assert not (tmp_path / "out").exists()
