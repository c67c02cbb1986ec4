"""Scenario files: typed loading, clear errors, overrides, every shipped scenario loads."""

import pytest
from kinlearn.errors import ConfigError, UnknownNameError
from kinlearn.resources import scenarios_dir
from kinlearn.scenario import dump_scenario, load_scenario, scenario_from_dict

SHIPPED = sorted(p.stem for p in scenarios_dir().glob("*.yaml")
                 if "experiment:" not in p.read_text())


@pytest.mark.parametrize("name", SHIPPED)
def test_every_shipped_scenario_loads(name):
    sc = load_scenario(name)
    assert sc.name == name
    assert sc.protocol.train_steps > 0


def test_unknown_key_names_file_key_and_valid_keys(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("protocol: {train_step: 10}\n")
    with pytest.raises(ConfigError) as info:
        load_scenario(str(path))
    msg = str(info.value)
    assert str(path) in msg and "protocol.train_step" in msg
    assert "did you mean 'train_steps'" in msg and "test_every" in msg


def test_ill_typed_value_is_rejected(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("runs: many\n")
    with pytest.raises(ConfigError, match=r"bad.yaml: runs = 'many' has the wrong type; expected int"):
        load_scenario(str(path))
    path.write_text("controller: {kind: pid}\n")
    with pytest.raises(ConfigError, match="controller.kind = 'pid'; expected one of svd, qp"):
        load_scenario(str(path))


def test_overrides_reach_every_field_including_learner_params():
    sc = load_scenario("arm7-cartesian-linear", {"protocol.train_steps": 500,
                                                 "learner.params.forgetting": 0.9,
                                                 "task_space.kind": "egocentric"})
    assert sc.protocol.train_steps == 500
    assert sc.learner.params["forgetting"] == 0.9
    assert sc.task_space.kind == "egocentric"
    with pytest.raises(ConfigError, match="with --set overrides.*protocol.nope"):
        load_scenario("arm7-cartesian-linear", {"protocol.nope": 1})


def test_unknown_scenario_suggests_the_closest():
    with pytest.raises(UnknownNameError, match="did you mean 'arm7-cartesian-linear'"):
        load_scenario("arm7-cartesian-linaer")


def test_resolved_scenario_round_trips():
    import yaml

    sc = load_scenario("arm7-egocentric-linear-forget")
    again = scenario_from_dict(yaml.safe_load(dump_scenario(sc)))
    assert again == sc


@pytest.mark.parametrize("space", ["cartesian", "egocentric"])
def test_the_wide_lwpr_scenarios_differ_from_the_shipped_ones_in_the_rf_and_jacobian_rule_only(
        space):
    """Session 21's wide setting: init_D 12, w_gen 0.3 and the library's full derivative.

    The shipped scenarios weight the slopes by a wider kernel (session 23), which the full
    derivative does not take: the wide ones leave slopes_D_scale at its default.
    """
    import dataclasses

    base = load_scenario(f"arm7-{space}-lwpr")
    wide = load_scenario(f"arm7-{space}-lwpr-wide")
    assert base.learner.params["zeroth_jacobian"] == "slopes"
    assert base.learner.params["slopes_D_scale"] == 0.5
    shared = {k: v for k, v in base.learner.params.items() if k != "slopes_D_scale"}
    assert wide.learner.params == {**shared, "init_D": 12.0, "w_gen": 0.3,
                                   "zeroth_jacobian": "full"}
    strip = {"name": "", "description": "", "learner": base.learner}
    assert dataclasses.replace(wide, **strip) == dataclasses.replace(base, **strip)
