"""``learner.init_from`` and ``kinlearn retest``: saved models tested again, on other test sets."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from kinlearn.cli import main
from kinlearn.errors import ConfigError
from kinlearn.experiment.engine import run_direct
from kinlearn.experiment.retest import retest
from kinlearn.scenario import load_scenario

FAST = ["--set", "protocol.train_steps=300", "--set", "protocol.test_every=300",
        "--set", "protocol.test_tasks=8", "--no-progress"]


@pytest.fixture(scope="module")
def linear_results(tmp_path_factory):
    out = tmp_path_factory.mktemp("retest") / "lin"
    assert main(["run", "arm7-cartesian-linear", "--runs", "2", "--out", str(out), *FAST]) == 0
    return out


def test_retest_on_the_protocol_test_set_reproduces_the_final_metrics(linear_results):
    summary = json.loads((linear_results / "summary.json").read_text())
    report = retest(linear_results, [424242])
    assert [r["run"] for r in report["rows"]] == [0, 1]
    for row, run in zip(report["rows"], summary["runs"]):
        for k in ("gr", "pe", "ae_deg", "steps", "jac_err"):
            assert row[k] == pytest.approx(run["final"][k], rel=1e-12, abs=1e-12)


def test_retest_defaults_to_the_folders_own_test_set(tmp_path, capsys):
    out = tmp_path / "seed5"
    assert main(["run", "arm7-cartesian-linear", "--runs", "1", "--out", str(out), *FAST,
                 "--set", "protocol.test_seed=5"]) == 0
    final = json.loads((out / "summary.json").read_text())["runs"][0]["final"]
    report = retest(out)
    assert list(report["median_by_test_seed"]) == [5]
    assert report["rows"][0]["ae_deg"] == pytest.approx(final["ae_deg"], rel=1e-12)
    capsys.readouterr()
    assert main(["retest", str(out), "--no-progress"]) == 0
    assert capsys.readouterr().out.splitlines()[1].split()[0] == "5"


def test_per_task_metrics_are_the_tasks_whose_means_the_row_holds(linear_results, tmp_path):
    out = tmp_path / "rt.json"
    assert main(["retest", str(linear_results), "--run", "0", "--per-task", "--json",
                 str(out), "--no-progress"]) == 0
    (row,) = json.loads(out.read_text())["rows"]
    scenario = load_scenario(str(linear_results / "scenario.yaml"))
    assert len(row["tasks"]) == scenario.protocol.test_tasks
    for k in ("gr", "pe", "ae_deg", "steps"):
        assert np.mean([t[k] for t in row["tasks"]]) == pytest.approx(row[k], rel=1e-12)
    assert {t["gr"] for t in row["tasks"]} <= {0.0, 100.0}
    assert len({t["pe"] for t in row["tasks"]}) > 1          # tasks, not copies of the mean
    assert "tasks" not in retest(linear_results, [424242], runs=[0])["rows"][0]


def test_retest_on_other_test_sets_gives_other_tasks(linear_results, tmp_path, capsys):
    out = tmp_path / "rt.json"
    assert main(["retest", str(linear_results), "--test-seed", "1", "--test-seed", "2",
                 "--run", "1", "--json", str(out), "--figure", str(tmp_path / "rt.png")]) == 0
    assert (tmp_path / "rt.png").stat().st_size > 1000
    report = json.loads(out.read_text())
    assert [(r["run"], r["test_seed"]) for r in report["rows"]] == [(1, 1), (1, 2)]
    assert report["rows"][0]["pe"] != report["rows"][1]["pe"]
    assert set(report["median_by_test_seed"]) == {"1", "2"}
    assert "test_seed" in capsys.readouterr().out


def test_init_from_checks_plugin_and_params(linear_results):
    model = str(linear_results / "runs" / "000" / "model.npz")
    ok = load_scenario("arm7-cartesian-linear", {"learner.init_from": model, "learner.params": {},
                                                "protocol.train_steps": 0,
                                                "protocol.test_tasks": 8})
    assert run_direct(ok, 0).final["n_rfs"] == 1
    with pytest.raises(ConfigError, match="learner.params must be empty"):
        run_direct(load_scenario("arm7-cartesian-linear", {"learner.init_from": model,
                                                           "protocol.train_steps": 0}), 0)
    with pytest.raises(ConfigError, match="plugin 'linear'"):
        run_direct(load_scenario("arm7-cartesian-rbfn", {"learner.init_from": model,
                                                         "learner.params": {},
                                                         "protocol.train_steps": 0}), 0)


def test_a_model_saved_without_the_periodic_flags_goes_on_with_the_task_spaces(tmp_path, capsys):
    """An egocentric model saved before the flags existed takes phi's flag; its state is kept."""
    from kinlearn.experiment.setup import parts_of
    from kinlearn.learning import load
    from kinlearn.learning.persistence import HEADER_KEY

    out = tmp_path / "ego"
    assert main(["run", "arm7-egocentric-linear", "--runs", "1", "--out", str(out), *FAST]) == 0
    model = out / "runs" / "000" / "model.npz"
    with np.load(model) as npz:
        arrays = {k: npz[k] for k in npz.files}
    header = json.loads(bytes(arrays[HEADER_KEY].tobytes()).decode())
    assert header["spec"].pop("periodic") == [True, False, False]
    arrays[HEADER_KEY] = np.frombuffer(json.dumps(header).encode(), dtype=np.uint8)
    old = tmp_path / "old.npz"
    np.savez_compressed(old, **arrays)
    saved = load(old)
    assert saved.spec.periodic == ()
    capsys.readouterr()
    sc = load_scenario("arm7-egocentric-linear", {"learner.init_from": str(old),
                                                  "learner.params": {}, "protocol.train_steps": 0})
    learner = parts_of(sc, 0).source.learner
    assert learner.spec.periodic == (True, False, False)
    for key, value in saved.get_state().items():
        np.testing.assert_array_equal(learner.get_state()[key], value)
    assert "goes on with the task space's [True, False, False]" in capsys.readouterr().err


def test_retest_needs_saved_models(tmp_path):
    out = tmp_path / "ana"
    assert main(["run", "arm7-cartesian-analytic", "--runs", "1", "--out", str(out), *FAST]) == 0
    with pytest.raises(ConfigError,
                       match="no runs/NNN/model.npz to retest: its scenario uses the analytic"):
        retest(out, [1])
    with pytest.raises(ConfigError, match="results folder not found"):
        retest(tmp_path / "nothing", [1])
    (tmp_path / "empty").mkdir()
    with pytest.raises(ConfigError, match="not a kinlearn results folder"):
        retest(tmp_path / "empty", [1])


def test_negative_train_steps_is_an_error():
    with pytest.raises(ConfigError, match="protocol.train_steps must be >= 0"):
        load_scenario("arm7-cartesian-linear", {"protocol.train_steps": -1})


def test_the_compare_script_tables_two_learners_on_two_test_sets(linear_results, tmp_path):
    """docs/scripts/compare_test_sets.py: medians per test seed and the paired counts."""
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    assert main(["retest", str(linear_results), "--test-seed", "1", "--test-seed", "2",
                 "--json", str(a)]) == 0
    report = json.loads(a.read_text())
    for r in report["rows"]:            # a second "learner": the same runs, AE one degree lower
        r["ae_deg"] -= 1.0
    b.write_text(json.dumps(report))
    script = Path(__file__).parents[1] / "docs" / "scripts" / "compare_test_sets.py"
    fig = tmp_path / "cmp.png"
    out = subprocess.run([sys.executable, str(script), str(fig), f"A={a}", f"B={b}"],
                         capture_output=True, text=True, check=True).stdout
    assert fig.stat().st_size > 1000
    rows = [line for line in out.splitlines() if line.startswith("| 1 |") or line.startswith("| 2 |")]
    assert len(rows) == 4
    assert all("2/2 runs (median diff -1.00)" in r for r in rows if "| B |" in r)
    ae = {r["run"]: r["ae_deg"] for r in json.loads(a.read_text())["rows"] if r["test_seed"] == 1}
    assert "| 1 | A | 2 | " in out and f"{float(np.median(list(ae.values()))):.1f}" in out


def test_learner_set_rebuilds_each_model_with_other_params_and_its_state(linear_results, tmp_path):
    base = retest(linear_results, [7])
    # forgetting acts only while learning: the test (learning off) must not change at all
    changed = retest(linear_results, [7], learner_params={"forgetting": 0.9})
    assert changed["learner_params"] == {"forgetting": 0.9}
    for a, b in zip(base["rows"], changed["rows"]):
        assert {k: a[k] for k in ("gr", "pe", "ae_deg", "jac_err")} == \
            {k: b[k] for k in ("gr", "pe", "ae_deg", "jac_err")}
    with pytest.raises(ConfigError, match="no_such_param"):
        retest(linear_results, [7], learner_params={"no_such_param": 1})
    out = tmp_path / "ls.json"
    assert main(["retest", str(linear_results), "--run", "0", "--learner-set", "forgetting=0.9",
                 "--json", str(out)]) == 0
    assert json.loads(out.read_text())["learner_params"] == {"forgetting": 0.9}
    # the saved models themselves are untouched
    assert retest(linear_results, [7])["rows"] == base["rows"]
    # what the test runs: the model rebuilt with the new params and the saved state
    from kinlearn.experiment.retest import with_params
    from kinlearn.learning import load

    model = linear_results / "runs" / "000" / "model.npz"
    rebuilt = load(with_params(model, {"forgetting": 0.9}, tmp_path / "rebuilt.npz"))
    saved = load(model)
    assert rebuilt.params.forgetting == 0.9 and saved.params.forgetting != 0.9
    for key, value in saved.get_state().items():
        np.testing.assert_array_equal(rebuilt.get_state()[key], value)


def test_retest_refuses_set_overrides_of_what_it_fixes(linear_results):
    for key, value in (("protocol.test_seed", 5), ("learner.params.forgetting", 0.5),
                       ("learner.init_from", "/nonexistent.npz"), ("protocol.train_steps", 10)):
        with pytest.raises(ConfigError, match=f"--set {key}: kinlearn retest fixes it"):
            retest(linear_results, [7], overrides={key: value})


def test_a_relative_init_from_is_kept_absolute_in_the_results_folder(linear_results, tmp_path,
                                                                     monkeypatch):
    import shutil

    shutil.copy(linear_results / "runs" / "000" / "model.npz", tmp_path / "m.npz")
    monkeypatch.chdir(tmp_path)
    out = tmp_path / "rel"
    assert main(["run", "arm7-cartesian-linear", "--runs", "1", "--out", str(out),
                 "--set", "learner.init_from=m.npz", "--set", "learner.params={}", *FAST]) == 0
    text = (out / "scenario.yaml").read_text()
    assert str(tmp_path / "m.npz") in text
    monkeypatch.chdir(linear_results)          # elsewhere: the folder still names its model
    assert len(retest(out)["rows"]) == 1


def test_after_runs_1_into_a_two_run_folder_figures_and_retest_cover_the_summarized_run(
        linear_results, tmp_path, monkeypatch):
    import shutil

    import kinlearn.experiment.report as report

    out = tmp_path / "lin"
    shutil.copytree(linear_results, out)
    assert main(["run", "arm7-cartesian-linear", "--runs", "1", "--out", str(out), *FAST]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert [r["index"] for r in summary["runs"]] == [0]
    read = []
    import kinlearn.experiment.results as results

    real_read = results.read_curve
    monkeypatch.setattr(results, "read_curve", lambda p: read.append(p.parent.name) or real_read(p))
    report.make_figures(out)
    assert read == ["000"]  # run 001 is on disk but not in the summary
    rows = retest(out, [424242])["rows"]
    assert [r["run"] for r in rows] == [0]
    assert rows[0]["pe"] == pytest.approx(summary["runs"][0]["final"]["pe"], rel=1e-12)
    assert [r["run"] for r in retest(out, [424242], runs=[0, 1])["rows"]] == [0, 1]


def test_an_icub_results_folder_is_refused_by_name(tmp_path):
    folder = tmp_path / "icub"
    (folder / "runs" / "000").mkdir(parents=True)
    (folder / "runs" / "000" / "model.npz").write_bytes(b"")
    (folder / "scenario.yaml").write_text("experiment: icub-visual-servoing\nname: x\n")
    with pytest.raises(ConfigError, match="experiment 'icub-visual-servoing'; kinlearn retest "
                                          "tests the arm scenarios"):
        retest(folder, [424242])


def test_retest_shows_progress_on_stderr_and_the_same_numbers(linear_results, capsys):
    quiet = retest(linear_results, [424242, 1])
    shown = retest(linear_results, [424242, 1], progress=True)
    err = capsys.readouterr().err
    assert f"retest {linear_results.name}" in err and "4/4" in err
    assert shown["rows"] == quiet["rows"]


def test_init_from_a_model_of_another_robots_joint_limits_is_refused(tmp_path):
    from kinlearn.learning import create, save
    from kinlearn.robots import load_robot

    panda = load_robot("panda")  # 7 joints, 3 task dimensions, like arm7, other limits
    model = tmp_path / "panda.npz"
    save(create("linear", panda.spec(n_task=3, seed=0)), model)  # no header extra: no robot
    sc = load_scenario("arm7-cartesian-linear", {"learner.init_from": str(model),
                                                 "learner.params": {}, "protocol.train_steps": 0,
                                                 "protocol.test_tasks": 4})
    with pytest.raises(ConfigError, match="panda.npz: a model learned for the joint limits .*"
                                          "the scenario's robot 'arm7' has"):
        run_direct(sc, 0)


ARM7_JOINTS = ["shoulder_flexion", "shoulder_abduction", "shoulder_rotation", "elbow_flexion",
               "forearm_pronation", "wrist_abduction", "wrist_flexion"]


def _own_urdf_scenario(folder: Path) -> Path:
    """A scenario beside a URDF of its own (a copy of arm7's), named relatively."""
    import shutil

    from kinlearn.robots import load_robot

    folder.mkdir()
    shutil.copy(load_robot("arm7").urdf, folder / "mine.urdf")
    path = folder / "own.yaml"
    path.write_text(f"robot: {{urdf: mine.urdf, joints: {ARM7_JOINTS}, ee_frame: hand_tip}}\n"
                    "learner: {name: linear}\n")
    return path


def test_a_results_folder_of_a_relative_urdf_is_retested_from_anywhere(tmp_path, monkeypatch):
    import yaml

    path = _own_urdf_scenario(tmp_path / "exp")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)        # the URDF is found beside the scenario file
    out = tmp_path / "out"
    assert main(["run", str(path), "--runs", "1", "--out", str(out), *FAST]) == 0
    robot = yaml.safe_load((out / "scenario.yaml").read_text())["robot"]
    assert robot["urdf"] == str((tmp_path / "exp" / "mine.urdf").resolve())
    assert robot["name"] is None        # not the misleading default 'arm7'
    monkeypatch.chdir(tmp_path)         # elsewhere again: the folder still names its URDF
    assert len(retest(out)["rows"]) == 1


def test_retest_errors_do_not_blame_set_overrides_that_were_not_given(tmp_path, monkeypatch):
    path = _own_urdf_scenario(tmp_path / "exp")
    out = tmp_path / "out"
    assert main(["run", str(path), "--runs", "1", "--out", str(out), *FAST]) == 0
    (tmp_path / "exp" / "mine.urdf").unlink()   # the URDF the folder names is gone
    with pytest.raises(ConfigError) as info:
        retest(out)
    msg = str(info.value)
    assert msg.startswith(f"{out / 'scenario.yaml'}: robot.urdf = ") and "no such URDF" in msg
    assert "--set" not in msg


def test_retest_refuses_runs_and_seed_and_says_why(linear_results):
    for key, why in (("runs", "use --run to choose them"),
                     ("seed", "each saved model keeps the seed it was learned with")):
        with pytest.raises(ConfigError, match=f"--set {key}: kinlearn retest fixes it .*{why}"):
            retest(linear_results, overrides={key: 5})
    with pytest.raises(ConfigError, match="--set protocol: kinlearn retest fixes it"):
        retest(linear_results, overrides={"protocol": {"test_seed": 5}})
    with pytest.raises(ConfigError, match="--set learner: kinlearn retest fixes it"):
        retest(linear_results, overrides={"learner": {"name": "rbfn"}})


def test_per_task_without_json_is_an_error_naming_both_options(linear_results, capsys):
    assert main(["retest", str(linear_results), "--per-task", "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("kinlearn: error: --per-task adds each test task's metrics to the "
                          "--json file; give --json PATH with it"), err


def test_the_results_folder_names_the_qp_solver_and_old_folders_with_null_still_load(
        linear_results, tmp_path, capsys):
    import shutil

    import yaml

    text = (linear_results / "scenario.yaml").read_text()
    data = yaml.safe_load(text)
    assert data["controller"]["kind"] == "svd" and data["controller"]["solver"] == "box"
    old = tmp_path / "old"
    shutil.copytree(linear_results, old)
    (old / "scenario.yaml").write_text(text.replace("solver: box", "solver: null"))
    assert len(retest(old)["rows"]) == 2
    results = [old / "runs" / f"{i:03d}" / "result.json" for i in range(2)]
    before = [r.stat().st_mtime_ns for r in results]
    assert main(["run", "arm7-cartesian-linear", "--runs", "2", "--out", str(old), *FAST]) == 0
    assert [r.stat().st_mtime_ns for r in results] == before   # the same experiment: kept
    assert "different scenario" not in capsys.readouterr().err
