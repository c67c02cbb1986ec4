"""The command line's error paths: a clear one-line error (exit code 2), never a traceback."""

from __future__ import annotations

import json

import numpy as np
import pytest
from kinlearn.cli import main
from kinlearn.errors import PluginError
from kinlearn.learning import create

FAST = ["--set", "protocol.train_steps=200", "--set", "protocol.test_every=200",
        "--set", "protocol.test_tasks=5", "--no-progress"]


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "lin"
    assert main(["run", "arm7-cartesian-linear", "--runs", "2", "--out", str(out), *FAST]) == 0
    return out


@pytest.mark.parametrize("argv, message", [
    (["run", "arm7-cartesian-linear", "--seed", "-1"], "--seed: expected an integer >= 0"),
    (["run", "arm7-cartesian-linear", "--runs", "0"], "--runs: expected a positive integer"),
    (["run", "arm7-cartesian-linear", "--workers", "two"], "--workers: expected a positive"),
    (["validate", "m.npz", "--samples", "0"], "--samples: expected a positive integer"),
    (["retest", "somewhere", "--test-seed", "-3"], "--test-seed: expected an integer >= 0"),
])
def test_bad_numbers_are_rejected_by_the_parser(argv, message, capsys):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    assert message in capsys.readouterr().err


def test_bench_counts_must_be_positive(capsys):
    assert main(["bench", "learner", "linear", "--repeats", "0"]) == 2
    assert "--repeats must be a positive integer, got 0" in capsys.readouterr().err


def test_out_must_be_a_folder(tmp_path, capsys):
    f = tmp_path / "afile"
    f.write_text("x")
    assert main(["run", "arm7-cartesian-linear", "--out", str(f), *FAST]) == 2
    err = capsys.readouterr().err
    assert "--out" in err and "not a folder" in err and "Traceback" not in err


def test_unwritable_out_is_an_error_not_a_traceback(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["run", "arm7-cartesian-linear", "--out", str(blocker / "sub"), *FAST]) == 2
    err = capsys.readouterr().err
    assert err.startswith("kinlearn: error:") and str(blocker) in err


def test_reused_folder_names_what_differs_and_accepts_another_engine(two_runs, capsys):
    assert main(["run", "arm7-cartesian-linear", "--runs", "2", "--out", str(two_runs),
                 *FAST, "--set", "protocol.goal_threshold=0.02"]) == 2
    err = capsys.readouterr().err
    assert "different scenario" in err and "protocol.goal_threshold: 0.03 in the folder, 0.02" in err
    # the engine does not make another experiment (same numbers): nothing is rerun
    results = [two_runs / "runs" / f"{i:03d}" / "result.json" for i in range(2)]
    before = [r.stat().st_mtime_ns for r in results]
    assert main(["run", "arm7-cartesian-linear", "--runs", "2", "--out", str(two_runs),
                 "--engine", "drake", *FAST]) == 0
    assert [r.stat().st_mtime_ns for r in results] == before


def test_fewer_runs_than_the_folder_holds_summarize_the_first(two_runs, capsys):
    assert main(["run", "arm7-cartesian-linear", "--runs", "1", "--out", str(two_runs),
                 *FAST]) == 0
    assert "beyond --runs 1 kept on disk" in capsys.readouterr().err
    assert len(json.loads((two_runs / "summary.json").read_text())["runs"]) == 1
    assert main(["run", "arm7-cartesian-linear", "--runs", "2", "--out", str(two_runs),
                 *FAST]) == 0
    assert len(json.loads((two_runs / "summary.json").read_text())["runs"]) == 2


def test_retest_of_a_missing_run_or_folder(two_runs, tmp_path, capsys):
    assert main(["retest", str(two_runs), "--run", "5"]) == 2
    assert "no saved model for run(s) [5] (runs with a model: [0, 1])" in capsys.readouterr().err
    assert main(["retest", str(tmp_path / "nope")]) == 2
    assert "results folder not found" in capsys.readouterr().err


def test_validate_refuses_another_robot_than_the_models(two_runs, capsys):
    model = two_runs / "runs" / "000" / "model.npz"
    assert main(["validate", str(model), "--samples", "20"]) == 0
    assert "jac_err_mean" in capsys.readouterr().out
    assert main(["validate", str(model), "--robot", "panda"]) == 2
    assert "learned for robot 'arm7', not 'panda'" in capsys.readouterr().err
    before = model.read_bytes()
    assert main(["validate", str(model), "--json", str(model)]) == 2   # it would replace it
    assert "that is the model file" in capsys.readouterr().err
    assert model.read_bytes() == before


def test_demo_reports_the_settings_it_ran(tmp_path, capsys):
    assert main(["demo", "--runs", "1", "--seed", "7", "--out", str(tmp_path),
                 "--set", "protocol.train_steps=100", "--set", "protocol.test_every=100",
                 "--set", "protocol.test_tasks=5", "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert "100 training steps, test on 5 fixed tasks every 100 steps, medians over 1 run(s) " \
           "from seed 7" in out
    summary = json.loads((tmp_path / "arm7-cartesian-linear" / "summary.json").read_text())
    assert [r["seed"] for r in summary["runs"]] == [7]


def test_demo_runs_on_the_engine_it_is_given(tmp_path, capsys):
    import yaml

    assert main(["demo", "--runs", "1", "--engine", "drake", "--out", str(tmp_path),
                 "--set", "protocol.train_steps=50", "--set", "protocol.test_every=50",
                 "--set", "protocol.test_tasks=3", "--no-progress"]) == 0
    for name in ("arm7-cartesian-analytic", "arm7-cartesian-linear", "arm7-cartesian-rbfn"):
        resolved = yaml.safe_load((tmp_path / name / "scenario.yaml").read_text())
        assert resolved["engine"] == "drake", name


def test_scenarios_command_lists_the_shipped_scenarios(capsys):
    assert main(["scenarios"]) == 0
    out = capsys.readouterr().out
    for name in ("arm7-cartesian-rbfn", "arm7-egocentric-lwpr", "icub-visual-servoing-xcsf"):
        assert name in out


def test_a_plugin_jacobian_of_the_wrong_shape_is_a_plugin_error():
    from kinlearn.robots import load_robot

    learner = create("linear", load_robot("arm7").spec(n_task=3, seed=0))
    learner.impl.jacobian = lambda q: np.zeros((7, 3))   # transposed, as a buggy plugin might
    with pytest.raises(PluginError, match=r"returned shape \(7, 3\), expected \(3, 7\)"):
        learner.jacobian(np.zeros(7))


def test_ray_backend_gives_the_same_numbers(two_runs, tmp_path):
    ray = pytest.importorskip("ray")
    out = tmp_path / "ray"
    try:
        assert main(["run", "arm7-cartesian-linear", "--runs", "2", "--workers", "2",
                     "--backend", "ray", "--out", str(out), *FAST]) == 0
    finally:
        ray.shutdown()
    a = json.loads((out / "summary.json").read_text())
    b = json.loads((two_runs / "summary.json").read_text())
    assert a["runs"] == b["runs"][:2]


def test_an_arm_that_never_moves_under_j_zero_stops_with_the_reason(tmp_path, capsys):
    scenario = tmp_path / "planar.yaml"
    scenario.write_text("robot: {name: planar2}\nlearner: {name: linear}\n")
    args = ["run", str(scenario), "--set", "protocol.train_steps=300", "--set",
            "protocol.test_every=300", "--set", "protocol.test_tasks=3", "--no-progress"]
    assert main([*args, "--out", str(tmp_path / "svd")]) == 2
    err = capsys.readouterr().err
    assert "no training sample in the first 300 training steps" in err
    assert "2 joints in a 3-D task space" in err and "controller.kind=qp" in err
    assert main([*args, "--out", str(tmp_path / "qp"), "--set", "controller.kind=qp"]) == 0


def test_scenario_yaml_is_fully_resolved_and_resumable(tmp_path):
    import dataclasses

    import yaml
    from kinlearn.learning import discover

    out = tmp_path / "rbfn"
    args = ["run", "arm7-cartesian-rbfn", "--runs", "1", "--out", str(out),
            "--set", "controller.kind=qp", *FAST]
    assert main(args) == 0
    data = yaml.safe_load((out / "scenario.yaml").read_text())
    fields = {f.name for f in dataclasses.fields(discover().get("rbfn").plugin.params)}
    assert set(data["learner"]["params"]) == fields
    assert data["learner"]["params"]["sigma"] == 0.25
    assert data["controller"]["solver"] == "box"
    before = (out / "runs" / "000" / "result.json").stat().st_mtime_ns
    assert main(args) == 0      # the resolved file is the same experiment: the run is kept
    assert (out / "runs" / "000" / "result.json").stat().st_mtime_ns == before


def test_a_choice_parameter_lists_its_choices(tmp_path, capsys):
    assert main(["run", "arm7-cartesian-rbfn", "--set", "learner.params.model=cubic",
                 "--out", str(tmp_path)]) == 2
    assert "parameter 'model' = 'cubic' is not one of 'constant', 'linear'" in \
        capsys.readouterr().err


def test_bench_warmup_and_seed_must_not_be_negative(capsys):
    assert main(["bench", "learner", "linear", "--warmup", "-5"]) == 2
    assert "--warmup must be an integer >= 0, got -5" in capsys.readouterr().err
    assert main(["bench", "learner", "linear", "--seed", "-1"]) == 2
    assert "--seed must be an integer >= 0, got -1" in capsys.readouterr().err


CURVE = "train_step,gr,pe,ae_deg,steps,n_rfs,jac_err\n100,50,90,5,10,1,0.1\n200,60,91,4,9,1,0.1\n"


def _results(folder, final=None, stats=None, curve=CURVE):
    """A tiny results folder: summary.json of one run (seed 0), runs/000/curve.csv."""
    metrics = {"gr": 50.0, "pe": 90.0, "ae_deg": 5.0, "steps": 10.0}
    summary = {"scenario": "fake", "runs": [{"seed": 0, "index": 0,
                                             "final": {**metrics, **(final or {})}}]}
    for stat in ("median", "q25", "q75", "min", "max"):
        summary[stat] = {**metrics, **(stats or {}).get(stat, {})}
    (folder / "runs" / "000").mkdir(parents=True)
    (folder / "summary.json").write_text(json.dumps(summary))
    (folder / "runs" / "000" / "curve.csv").write_text(curve)
    return folder


@pytest.mark.parametrize("final, stats, message", [
    ({"gr": "x"}, None, 'runs[0].final.gr = "x"; expected a number'),
    (None, {"median": {"gr": None}}, "median.gr = null; expected a number"),
])
def test_compare_names_the_summary_field_of_the_wrong_type(tmp_path, capsys, final, stats,
                                                           message):
    a, b = _results(tmp_path / "a"), _results(tmp_path / "b", final, stats)
    assert main(["compare", str(a), str(b)]) == 2
    err = capsys.readouterr().err
    assert f"{b / 'summary.json'}: {message}" in err and "Traceback" not in err


def test_a_non_numeric_curve_value_names_the_file_line_and_column(tmp_path, capsys):
    a = _results(tmp_path / "a")
    b = _results(tmp_path / "b", curve=CURVE.replace("100,50,", "100,abc,"))
    curve = b / "runs" / "000" / "curve.csv"
    assert main(["compare", str(a), str(b), "--figure", str(tmp_path / "c.png")]) == 2
    assert f"{curve}: line 2, column 'gr' = 'abc'; expected a number" in capsys.readouterr().err
    assert main(["report", str(b)]) == 2
    err = capsys.readouterr().err
    assert "a corrupt results file" in err and f"{curve}: line 2, column 'gr' = 'abc'" in err


def test_report_names_the_corrupt_summary_field(tmp_path, capsys):
    b = _results(tmp_path / "b", {"gr": "x"})
    assert main(["report", str(b)]) == 2
    err = capsys.readouterr().err
    assert f"{b / 'summary.json'}: runs[0].final.gr = \"x\"" in err and "TypeError" not in err


def test_retest_of_a_summary_without_runs_is_an_error(tmp_path, capsys):
    from kinlearn.learning import save
    from kinlearn.robots import load_robot

    (tmp_path / "runs" / "000").mkdir(parents=True)
    (tmp_path / "scenario.yaml").write_text("robot: {name: arm7}\nlearner: {name: linear}\n")
    save(create("linear", load_robot("arm7").spec(n_task=3, seed=0)),
         tmp_path / "runs" / "000" / "model.npz")
    (tmp_path / "summary.json").write_text('{"scenario": "fake", "runs": []}')
    assert main(["retest", str(tmp_path), "--no-progress"]) == 2
    captured = capsys.readouterr()
    assert f"{tmp_path / 'summary.json'}: no finished runs in {tmp_path}" in captured.err
    assert "nan" not in captured.out and "RuntimeWarning" not in captured.err


FA = ["bench", "fa", "--learner", "rbfn", "--function", "sine", "--dims", "2", "--iterations",
      "200", "--eval-every", "100", "--runs", "1", "--quiet"]


@pytest.mark.parametrize("extra, message", [
    (["--reach-by", "100,abc"], "--reach-by '100,abc': 'abc' is not an iteration"),
    (["--noise", "nan"], "--noise must be a finite number >= 0, got nan"),
    (["--noise", "inf"], "--noise must be a finite number >= 0, got inf"),
    (["--noise", "-1"], "--noise must be a finite number >= 0, got -1.0"),
    (["--function", "linear", "--gamma", "nan"], "--gamma must be a finite number, got nan"),
    (["--test-points", "0", "--measure", "test"], "--measure test needs a test set"),
])
def test_bench_fa_refuses_bad_values_by_option(extra, message, capsys):
    assert main([*FA, *extra]) == 2
    assert message in capsys.readouterr().err


def test_bench_fa_with_no_test_points_reports_the_training_error_only(tmp_path, capsys):
    out = tmp_path / "fa.json"
    assert main([*FA, "--test-points", "0", "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    assert data["test_points"] == 0
    assert set(data["variants"]["default"]["final"]) == {"train_error", "n_rfs"}


@pytest.mark.parametrize("text, message", [
    ("{not json", "is not valid JSON"),
    ("[1, 2]", ": a JSON array; expected a JSON object written by `kinlearn bench fa --json`"),
    ('{"protocol": "curves"}', ": reach_checkpoints = null; expected a list of iterations"),
])
def test_bench_fa_from_json_names_the_bad_file(tmp_path, capsys, text, message):
    path = tmp_path / "a.json"
    path.write_text(text)
    assert main(["bench", "fa", "--from-json", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"--from-json: {path}" in err and message in err and "Traceback" not in err


@pytest.mark.parametrize("argv, message", [
    (["diagram", "--engines", ""], "--engines '': no engine; expected comma-separated engines"),
    (["diagram", "--engines", "direct,foo"], "--engines 'direct,foo': 'foo' is not an engine"),
    (["diagram", "--scenario", "nosuch"], "--scenario 'nosuch': unknown scenario 'nosuch'"),
    (["diagram", "--scenario", "arm7-cartesian-linear"],
     "--scenario 'arm7-cartesian-linear': an arm scenario"),
    (["control", "--robots", ""], "--robots '': no catalog robot; expected comma-separated catalog"),
    (["control", "--robots", "arm7,arm8"], "--robots 'arm7,arm8': 'arm8' is not a catalog robot"),
    (["control", "--controllers", "svd,qp:"], "--controllers 'svd,qp:': 'qp:' is not a controller"),
    (["control", "--controllers", "qp:nosuch"],
     "--controllers 'qp:nosuch': QP solver 'nosuch' is not a known QP solver"),
])
def test_bench_lists_are_checked_before_any_timing(argv, message, capsys):
    assert main(["bench", *argv]) == 2
    assert message in capsys.readouterr().err


def test_an_output_path_that_is_a_folder_is_named(tmp_path, capsys):
    a, b = _results(tmp_path / "a"), _results(tmp_path / "b")
    folder = tmp_path / "out"
    folder.mkdir()
    for argv, option in ((["compare", str(a), str(b), "--json", str(folder)], "--json"),
                         (["compare", str(a), str(b), "--figure", str(folder)], "--figure"),
                         (["retest", str(a), "--figure", str(folder)], "--figure"),
                         (["bench", "learner", "linear", "--json", str(folder)], "--json")):
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert f"{option} {folder}: is a folder" in err and ".tmp" not in err, argv
    (a / "report.html").mkdir()  # a file the command writes itself: the error names it
    assert main(["report", str(a)]) == 2
    err = capsys.readouterr().err
    assert err.strip().endswith(f"Is a directory: {a / 'report.html'}") and ".tmp" not in err


def test_learner_set_errors_name_learner_set(capsys):
    assert main(["retest", "somewhere", "--learner-set", "=3"]) == 2
    assert "--learner-set expects KEY=VALUE, got '=3'" in capsys.readouterr().err
    assert main(["retest", "somewhere", "--learner-set", "k=[1,"]) == 2
    assert "--learner-set value '[1,' is not valid YAML" in capsys.readouterr().err


def test_validate_checks_a_header_without_robot_against_the_robots_spec(tmp_path, capsys):
    from kinlearn.learning import save
    from kinlearn.robots import load_robot

    model = tmp_path / "panda.npz"   # 7 joints and 3 task rows like arm7; no robot in its header
    save(create("linear", load_robot("panda").spec(n_task=3, seed=0)), model)
    assert main(["validate", str(model), "--robot", "arm7", "--samples", "5"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"kinlearn: error: {model}: a model learned for the joint limits ")
    assert "(its header's spec); robot 'arm7' has" in err
    assert main(["validate", str(model), "--robot", "planar2", "--samples", "5"]) == 2
    assert "model has 7 joints, robot 'planar2' 2" in capsys.readouterr().err
    assert main(["validate", str(model), "--robot", "panda", "--samples", "5"]) == 0


def test_validate_names_the_option_that_disagrees_with_the_header(two_runs, capsys):
    model = two_runs / "runs" / "000" / "model.npz"
    assert main(["validate", str(model), "--task-space", "polar"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("kinlearn: error: --task-space 'polar': expected one of cartesian, "
                          "egocentric"), err
    assert main(["validate", str(model), "--task-space", "egocentric"]) == 2
    err = capsys.readouterr().err
    assert "learned for task_space 'cartesian', not 'egocentric'; --task-space must agree with " \
           "the model's header" in err
    assert main(["validate", str(model), "--robot", "panda"]) == 2
    assert "--robot must agree with the model's header" in capsys.readouterr().err


def test_validate_help_says_the_options_must_agree_with_the_header(capsys):
    with pytest.raises(SystemExit):
        main(["validate", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "--robot must agree with it" in text and "override" not in text
    assert "where the header names one, it must agree with it" in text


def test_demo_help_says_what_the_demo_runs(capsys):
    from kinlearn.experiment.demo import DEMO_SCENARIOS, DEMO_SETTINGS

    with pytest.raises(SystemExit):
        main(["demo", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert f"--runs RUNS independent runs (default: {DEMO_SETTINGS['runs']}, the demo's)" in text
    assert f"{DEMO_SETTINGS['protocol.train_steps']:,} training steps" in text
    assert f"a test every {DEMO_SETTINGS['protocol.test_every']:,}" in text
    assert all(name in text for name in DEMO_SCENARIOS)
    assert "(default: the scenario's)" not in text.split("--seed")[0]


def test_bench_icub_modes_are_checked_by_option_before_any_timing(capsys):
    assert main(["bench", "icub", "--modes", "ideal,foo"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("kinlearn: error: --modes 'ideal,foo': 'foo' is not a perception "
                          "mode; expected comma-separated perception modes out of ideal, stereo, "
                          "pointcloud"), err
    assert "task_space.perception" not in err and "--set" not in err
