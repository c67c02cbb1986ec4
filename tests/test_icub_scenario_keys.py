"""The iCub scenario keys follow DESIGN.md's sections; the older keys name their new ones."""

from __future__ import annotations

import numpy as np
import pytest
import yaml
from kinlearn.errors import ConfigError
from kinlearn.icub.config import (
    IcubScenario,
    TaskSpaceSection,
    load_icub_scenario,
    load_recorded_scenario,
    scenario_dict,
)
from kinlearn.icub.renamed import upgrade
from kinlearn.icub.scene import SceneConfig
from kinlearn.icub.servo import ServoConfig

ANALYTIC, XCSF = "icub-visual-servoing-analytic", "icub-visual-servoing-xcsf"

# the values the shipped scenarios resolved to before the sections were renamed
CONTROLLER = {"kind": "svd", "damping": 0.005, "secondary": "center", "secondary_gain": 0.5,
              "v_max": 0.30, "accel": 0.60, "head_gain": 3.0, "head_speed": 0.30,
              "dq_max": 2.0}
PLANT = {"kind": "physics", "dt": 0.05, "time_step": 0.005, "kp": 100.0, "kd": 4.0,
         "effort_limit": 40.0, "gravity_feedforward": True, "cameras": True,
         "probe_ball": False}
TASK_SPACE = {"kind": "cartesian", "perception": "ideal", "quantum": 0.1, "target_quantum": 0.1}


@pytest.mark.parametrize(("name", "learner", "train_steps", "explore"),
                         [(ANALYTIC, "analytic", 2000, 0.0), (XCSF, "xcsf", 50_000, 0.1)])
def test_shipped_scenarios_resolve_to_the_values_they_had(name, learner, train_steps, explore):
    from kinlearn.icub.description import CATALOG_ROBOT
    from kinlearn.robots import load_robot

    d = scenario_dict(load_icub_scenario(name))
    assert list(d) == ["experiment", "name", "description", "robot", "task_space", "learner",
                       "controller", "plant", "protocol", "asterisk", "runs", "seed"]
    assert d["robot"] == {"name": CATALOG_ROBOT, "joints": list(load_robot(CATALOG_ROBOT).joints),
                          "ee_frame": "ball"}
    assert d["task_space"] == TASK_SPACE
    assert d["controller"] == CONTROLLER and d["plant"] == PLANT
    assert d["learner"]["name"] == learner and (d["runs"], d["seed"]) == (1, 0)
    assert d["protocol"]["train_steps"] == train_steps and d["protocol"]["explore"] == explore
    assert d["asterisk"] == {"center": [-0.31, -0.16, 0.19], "radius": 0.10, "rays": 8}


def test_the_section_defaults_are_unchanged():
    assert {k: v for k, v in vars(ServoConfig()).items()} == CONTROLLER
    assert vars(SceneConfig()) == PLANT
    assert vars(TaskSpaceSection()) == {**TASK_SPACE, "quantum": 1.0, "target_quantum": 1.0}
    assert IcubScenario().plant.dt == 0.05 and IcubScenario().controller.secondary_gain == 0.5


@pytest.mark.parametrize(("text", "message"), [
    ("servo: {v_max: 0.2, arm_center_gain: 0.5}", "`servo` is now `controller` "
     "(servo.arm_center_gain -> controller.secondary_gain; the other keys"),
    ("servo: {v_max: 0.2}", "`servo` is now `controller` (servo.arm_center_gain -> "
     "controller.secondary_gain; the other keys keep their names)"),
    ("scene: {kp: 40, control_dt: 0.05}", "`scene` is now `plant` (scene.control_dt -> plant.dt"),
    ("perception: {mode: ideal}", "`perception` is now `task_space` (perception.mode -> "
     "task_space.perception"),
    ("plant: {control_dt: 0.05}", "`plant.control_dt` is now `plant.dt`"),
    ("controller: {arm_center_gain: 0.5}",
     "`controller.arm_center_gain` is now `controller.secondary_gain`"),
    ("task_space: {mode: stereo}", "`task_space.mode` is now `task_space.perception`"),
])
def test_an_old_key_in_a_file_names_the_new_one(tmp_path, text, message):
    path = tmp_path / "old.yaml"
    path.write_text(f"experiment: icub-visual-servoing\n{text}\n")
    with pytest.raises(ConfigError) as info:
        load_icub_scenario(path)
    assert str(info.value).startswith(f"{path}: ")
    assert message in str(info.value) and "follow the sections of DESIGN.md" in str(info.value)


@pytest.mark.parametrize(("key", "value", "message", "new"), [
    ("servo.arm_center_gain", 0.3, "--set servo.arm_center_gain: `servo` is now `controller` "
     "(servo.arm_center_gain -> controller.secondary_gain;", "controller.secondary_gain"),
    ("servo.v_max", 0.2, "(servo.v_max -> controller.v_max; servo.arm_center_gain -> "
     "controller.secondary_gain;", "controller.v_max"),
    ("scene.control_dt", 0.04, "--set scene.control_dt: `scene` is now `plant` "
     "(scene.control_dt -> plant.dt;", "plant.dt"),
    ("scene.kd", 2.0, "(scene.kd -> plant.kd; scene.control_dt -> plant.dt;", "plant.kd"),
    ("perception.mode", "stereo", "`perception` is now `task_space` (perception.mode -> "
     "task_space.perception;", "task_space.perception"),
    ("perception", {"mode": "stereo"}, "--set perception: `perception` is now `task_space`",
     "task_space"),
    ("plant.control_dt", 0.04, "--set plant.control_dt: `plant.control_dt` is now `plant.dt`",
     "plant.dt"),
])
def test_an_old_key_in_a_set_names_the_new_one(key, value, message, new):
    with pytest.raises(ConfigError) as info:
        load_icub_scenario(ANALYTIC, {key: value})
    assert message in str(info.value)
    assert (info.value.field, info.value.expected) == (key, new)


def test_an_old_key_inside_a_whole_section_set_names_the_new_one():
    with pytest.raises(ConfigError) as info:
        load_icub_scenario(ANALYTIC, {"plant": {"control_dt": 0.04}})
    assert "`plant.control_dt` is now `plant.dt`" in str(info.value)
    assert (info.value.field, info.value.value, info.value.expected) == (
        "plant.control_dt", 0.04, "plant.dt")


def test_the_error_of_a_renamed_key_in_an_old_section_carries_its_value(tmp_path):
    path = tmp_path / "old.yaml"
    path.write_text("experiment: icub-visual-servoing\nservo: {v_max: 0.2, arm_center_gain: 0.7}\n")
    with pytest.raises(ConfigError) as info:
        load_icub_scenario(path)
    assert (info.value.field, info.value.value) == ("servo.arm_center_gain", 0.7)


def test_an_old_key_on_the_command_line_is_a_one_line_error(capsys):
    from kinlearn.cli import main

    assert main(["run", ANALYTIC, "--set", "scene.kd=2", "--no-progress"]) == 2
    assert "--set scene.kd: `scene` is now `plant` (scene.kd -> plant.kd;" in capsys.readouterr().err


@pytest.mark.parametrize(("key", "value", "message"), [
    ("controller.kind", "qp", "controller.kind = 'qp': the iCub servo law is svd only"),
    ("controller.secondary", "posture", "controller.secondary = 'posture': the iCub servo law's "
     "arm has the joint-centre constraint or none; expected center | none"),
    ("plant.kind", "kinematic", "plant.kind = 'kinematic': the iCub experiment runs on Drake "
     "physics only"),
    ("robot.name", "arm7", "robot.name = 'arm7': the iCub visual-servoing experiment drives this "
     "catalog robot only"),
    ("robot.joints", ["neck_pitch", "neck_yaw"], "robot.joints = ['neck_pitch', 'neck_yaw']: "
     "the experiment's chain is fixed"),
    ("robot.ee_frame", "l_hand_dh_frame", "robot.ee_frame = 'l_hand_dh_frame': the experiment's "
     "task point is fixed: the centre of the ball on the hand; expected 'ball'"),
    ("task_space.kind", "egocentric", "task_space.kind = 'egocentric': the iCub servo law "
     "controls the perceived ball centre in the head frame; expected 'cartesian'"),
    ("robot.urdf", "my.urdf", "unknown key 'robot.urdf'; valid keys of robot: name, joints, "
     "ee_frame"),
])
def test_what_the_experiment_fixes_is_refused_clearly(key, value, message):
    with pytest.raises(ConfigError, match="with --set overrides") as info:
        load_icub_scenario(ANALYTIC, {key: value})
    assert message in str(info.value) and info.value.field == key


def test_secondary_none_is_the_centre_at_gain_zero():
    from kinlearn.control import JointCenter, NoSecondary
    from kinlearn.icub.servo import ServoLaw

    def arm_secondary(**cfg):
        return ServoLaw(view_origin=np.zeros(3), view_rotation=np.eye(3), lower=-np.ones(6),
                        upper=np.ones(6), config=ServoConfig(**cfg)).arm.secondary

    assert isinstance(arm_secondary(secondary="none"), NoSecondary)
    assert isinstance(arm_secondary(secondary_gain=0.0), NoSecondary)
    centre = arm_secondary(secondary_gain=0.2)
    assert isinstance(centre, JointCenter) and centre.gain == 0.2


def _old_schema(d: dict) -> dict:
    """A resolved scenario as the iCub run wrote it before the sections were renamed."""
    d = {k: v for k, v in d.items() if k != "robot"}
    ts, ctrl, plant = d.pop("task_space"), d.pop("controller"), d.pop("plant")
    d["perception"] = {"mode": ts["perception"], "quantum": ts["quantum"],
                       "target_quantum": ts["target_quantum"]}
    d["servo"] = {"damping": ctrl["damping"], "v_max": ctrl["v_max"], "accel": ctrl["accel"],
                  "arm_center_gain": ctrl["secondary_gain"], "head_gain": ctrl["head_gain"],
                  "head_speed": ctrl["head_speed"], "dq_max": ctrl["dq_max"]}
    d["scene"] = {"time_step": plant["time_step"], "control_dt": plant["dt"],
                  **{k: plant[k] for k in ("kp", "kd", "effort_limit", "gravity_feedforward",
                                           "cameras", "probe_ball")}}
    return d


def test_an_old_results_record_reads_as_the_same_scenario(tmp_path):
    new = scenario_dict(load_icub_scenario(XCSF, {"plant.kd": 2.0}))
    record = tmp_path / "scenario.yaml"
    record.write_text(yaml.safe_dump(_old_schema(new), sort_keys=False))
    assert scenario_dict(load_recorded_scenario(record)) == new
    assert upgrade(_old_schema(new))["task_space"]["perception"] == "ideal"
    with pytest.raises(ConfigError, match="is now `task_space`"):   # but not as an input
        load_icub_scenario(record)


def test_a_results_folder_with_an_old_record_keeps_its_runs(tmp_path):
    pytest.importorskip("pydrake")
    from kinlearn.icub.experiment import run
    from kinlearn.icub.figures import make_figures

    short = {"protocol.train_steps": 20, "protocol.test_every": 20, "protocol.step_limit": 20,
             "asterisk.rays": 2}
    summary = run(ANALYTIC, tmp_path, short, progress=False)
    record = tmp_path / "scenario.yaml"
    record.write_text(yaml.safe_dump(_old_schema(yaml.safe_load(record.read_text())),
                                     sort_keys=False))
    assert [p.name for p in make_figures(tmp_path)] == ["asterisk.png", "curve.png"]
    stamp = (tmp_path / "runs/000/result.json").stat().st_mtime_ns
    assert run(ANALYTIC, tmp_path, short, progress=False)["runs"] == summary["runs"]
    assert (tmp_path / "runs/000/result.json").stat().st_mtime_ns == stamp
    assert "plant" in yaml.safe_load(record.read_text())   # the record is written anew


def test_plant_and_controller_overrides_reach_the_simulation():
    pytest.importorskip("pydrake")
    from kinlearn.cli_util import parse_overrides
    from kinlearn.icub.session import ServoSession
    from pydrake.multibody.tree import JointActuatorIndex

    sets = ["plant.kd=2", "plant.kp=40", "plant.dt=0.04", "plant.time_step=0.004",
            "plant.effort_limit=30", "controller.secondary_gain=0.2", "controller.dq_max=1.5",
            "task_space.quantum=0.5", "task_space.target_quantum=0.3"]
    sc = load_icub_scenario(ANALYTIC, parse_overrides(sets))
    s = ServoSession(sc, 0)
    plant = s.sd.scene.plant
    assert plant.time_step() == 0.004 and s.dt == 0.04 and s.sd.scene.integrator.dt == 0.04
    for i in range(plant.num_actuators()):
        act = plant.get_joint_actuator(JointActuatorIndex(i))
        gains = act.get_controller_gains()
        assert (gains.p, gains.d, act.effort_limit()) == (40.0, 2.0, 30.0)
    assert s.law.arm.secondary.gain == 0.2 and s.law.config.dq_max == 1.5
    assert s.sd.sensor.quantum == 0.5 and s.sc.task_space.target_quantum == 0.3


def test_every_set_in_the_icub_docs_and_scenarios_names_a_current_key():
    import re
    from pathlib import Path

    from kinlearn.resources import scenarios_dir

    root = Path(__file__).resolve().parents[1]
    texts = [(root / "docs" / "icub.md").read_text()]
    texts += [(scenarios_dir() / f"{n}.yaml").read_text() for n in (ANALYTIC, XCSF)]
    keys = {k for t in texts for k in re.findall(r"--set '?([\w.]+)=", t)}
    assert {"task_space.perception", "plant.kd", "learner.params.eps0"} <= keys
    resolved = scenario_dict(load_icub_scenario(XCSF))
    for key in sorted(keys):
        node = resolved
        for part in key.split("."):
            assert isinstance(node, dict) and part in node, f"--set {key} in the docs"
            node = node[part]


def test_zero_training_steps_are_refused_with_the_reason():
    with pytest.raises(ConfigError, match=r"protocol.train_steps must be positive, got 0; the "
                                          "iCub experiment has no test-only mode") as info:
        load_icub_scenario(ANALYTIC, {"protocol.train_steps": 0})
    assert "--set protocol.train_steps=1" in str(info.value)


@pytest.mark.parametrize("typo", ["protocol.tset_every", "asterisk.radiu", "plant.kpp"])
def test_a_misspelt_key_is_named_before_another_keys_bad_value(typo):
    with pytest.raises(ConfigError, match=f"unknown key '{typo}'"):
        load_icub_scenario(ANALYTIC, {"protocol.train_steps": 0, "runs": 0, typo: 5})
