"""``kinlearn bench learner NAME --scenario S``: the scenario's problem and parameters."""

import json

from kinlearn.cli import main
from kinlearn.scenario import load_scenario


def test_the_scenario_supplies_task_space_and_params_and_set_overrides_them(tmp_path):
    out = tmp_path / "bench.json"
    assert main(["bench", "learner", "rbfn", "--scenario", "arm7-egocentric-rbfn",
                 "--set", "sigma=0.3", "--samples", "100", "--warmup", "100",
                 "--repeats", "1", "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    expected = {**load_scenario("arm7-egocentric-rbfn").learner.params, "sigma": 0.3}
    assert data["params"] == expected and data["params"]["grid"] == 3
    assert (data["scenario"], data["robot"], data["task_space"]) == (
        "arm7-egocentric-rbfn", "arm7", "egocentric")


def test_a_scenario_of_another_learner_or_a_second_problem_is_refused(capsys):
    assert main(["bench", "learner", "rbfn", "--scenario", "arm7-cartesian-xcsf"]) == 2
    err = capsys.readouterr().err
    assert "learner.name is 'xcsf'" in err and "asked for 'rbfn'" in err
    assert main(["bench", "learner", "rbfn", "--scenario", "arm7-cartesian-rbfn",
                 "--task-space", "egocentric"]) == 2
    assert "--task-space egocentric and --scenario arm7-cartesian-rbfn" in capsys.readouterr().err


def test_progress_lines_go_to_stderr_between_repeats_unless_quiet(tmp_path, capsys):
    args = ["bench", "learner", "linear", "--samples", "50", "--warmup", "50", "--repeats", "2"]
    assert main(args) == 0
    err = capsys.readouterr().err
    assert "repeat 1/2:" in err and "repeat 2/2:" in err
    assert main([*args, "--quiet"]) == 0
    assert "repeat" not in capsys.readouterr().err
