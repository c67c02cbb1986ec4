"""``kinlearn run``: the results folder of DESIGN.md, resume, atomic files, the CLI."""

import json
import subprocess
import sys

import pytest
from kinlearn.cli import main
from kinlearn.experiment.results import read_curve
from kinlearn.learning import load

FAST = ["--set", "protocol.train_steps=200", "--set", "protocol.test_every=100",
        "--set", "protocol.test_tasks=10", "--no-progress"]


def test_results_folder_layout_and_resume(tmp_path, capsys):
    out = tmp_path / "res"
    assert main(["run", "arm7-cartesian-linear", "--runs", "2", "--out", str(out), *FAST]) == 0
    assert (out / "scenario.yaml").is_file()
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary) == {"scenario", "runs", "median", "q25", "q75", "min", "max"}
    assert [r["seed"] for r in summary["runs"]] == [0, 1]
    for m in ("gr", "pe", "ae_deg", "steps", "n_rfs", "jac_err", "dir_err_deg"):
        assert m in summary["median"]
    curve = read_curve(out / "runs" / "000" / "curve.csv")
    assert list(curve["train_step"]) == [100.0, 200.0]
    # an angle in (0, 180] deg; after 100 training steps a linear model can point the
    # inverse more than 90 deg off (measured: 104 deg on one host), so no tighter bound here
    assert all(0.0 < v <= 180.0 for v in curve["dir_err_deg"])
    # the summary's figures are the runs' last test phase
    finals = [curve["dir_err_deg"][-1],
              read_curve(out / "runs" / "001" / "curve.csv")["dir_err_deg"][-1]]
    # the CSV keeps 6 digits
    assert summary["median"]["dir_err_deg"] == pytest.approx(sum(finals) / 2, rel=1e-5)
    assert summary["min"]["dir_err_deg"] == pytest.approx(min(finals), rel=1e-5)
    assert load(out / "runs" / "001" / "model.npz").name == "linear"
    assert (out / "figures" / "final_boxplots.png").is_file()
    assert (out / "figures" / "learning_curves.png").is_file()
    assert "gr" in capsys.readouterr().out
    # a third run is added; the two finished ones are kept, not recomputed
    before = (out / "runs" / "000" / "result.json").stat().st_mtime_ns
    assert main(["run", "arm7-cartesian-linear", "--runs", "3", "--out", str(out), *FAST]) == 0
    assert (out / "runs" / "000" / "result.json").stat().st_mtime_ns == before
    assert len(json.loads((out / "summary.json").read_text())["runs"]) == 3
    assert not list(out.rglob(".*.tmp"))


def test_parallel_workers_give_the_same_numbers(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    assert main(["run", "arm7-cartesian-linear", "--runs", "2", "--out", str(a), *FAST]) == 0
    assert main(["run", "arm7-cartesian-linear", "--runs", "2", "--workers", "2",
                 "--out", str(b), *FAST]) == 0
    sa = json.loads((a / "summary.json").read_text())
    sb = json.loads((b / "summary.json").read_text())
    assert sa["runs"] == sb["runs"]


def test_bad_override_is_a_clear_error(tmp_path, capsys):
    assert main(["run", "arm7-cartesian-linear", "--out", str(tmp_path), "--set",
                 "protocol.trainsteps=5"]) == 2
    err = capsys.readouterr().err
    assert "protocol.trainsteps" in err and "train_steps" in err


def test_console_script_lists_learners_and_robots():
    out = subprocess.run([sys.executable, "-m", "kinlearn.cli", "learners"], capture_output=True,
                         text=True, check=True).stdout
    assert "linear" in out and "kinlearn" in out
    out = subprocess.run([sys.executable, "-m", "kinlearn.cli", "robots"], capture_output=True,
                         text=True, check=True).stdout
    for name in ("arm7", "planar2", "icub-left-arm", "icub-left-arm-neck", "panda", "ur5"):
        assert name in out


def test_report_draws_folders_written_before_dir_err_was_recorded(tmp_path):
    from kinlearn.experiment.report import make_figures

    out = tmp_path / "old"
    assert main(["run", "arm7-cartesian-linear", "--runs", "1", "--out", str(out), *FAST]) == 0
    csv_path = out / "runs" / "000" / "curve.csv"
    header, *rows = csv_path.read_text().splitlines()
    drop = header.split(",").index("dir_err_deg")
    csv_path.write_text("\n".join(",".join(c for i, c in enumerate(line.split(",")) if i != drop)
                                  for line in [header, *rows]) + "\n")
    assert "dir_err_deg" not in read_curve(csv_path)
    (out / "figures" / "learning_curves.png").unlink()
    assert out / "figures" / "learning_curves.png" in make_figures(out)


def test_an_interrupt_of_the_worker_pool_keeps_the_runs_it_finished(tmp_path, monkeypatch):
    """Ctrl-C with --workers 2: the summary covers every run whose result.json is on disk."""
    import kinlearn.experiment.runner as runner

    def finish_one_then_interrupt(run, todo, out, workers, bar):
        run(todo[0], str(out), None)  # a worker finished run 000
        raise KeyboardInterrupt

    monkeypatch.setattr(runner, "_parallel", finish_one_then_interrupt)
    out = tmp_path / "res"
    assert main(["run", "arm7-cartesian-linear", "--runs", "3", "--workers", "2", "--out",
                 str(out), *FAST]) == 130
    summary = json.loads((out / "summary.json").read_text())
    assert [r["seed"] for r in summary["runs"]] == [0]
    assert (out / "figures" / "final_boxplots.png").is_file()


def test_a_failing_or_terminated_single_worker_run_keeps_the_runs_it_finished(tmp_path,
                                                                              monkeypatch):
    """One worker: a run that raises, or SIGTERM, still summarizes the finished runs."""
    import os
    import signal

    import kinlearn.experiment.runner as runner

    real = runner.execute_run
    for how in ("error", "sigterm"):
        calls = []

        def second_run_fails(sc_dict, index, out, queue=None, how=how, calls=calls):
            calls.append(index)
            if len(calls) == 2:
                if how == "sigterm":
                    os.kill(os.getpid(), signal.SIGTERM)   # handled as Ctrl-C by the runner
                raise RuntimeError("a plugin broke")
            return real(sc_dict, index, out, queue)

        monkeypatch.setattr(runner, "execute_run", second_run_fails)
        out = tmp_path / how
        if how == "error":
            with pytest.raises(RuntimeError, match="a plugin broke"):
                main(["run", "arm7-cartesian-linear", "--runs", "3", "--out", str(out), *FAST])
        else:
            assert main(["run", "arm7-cartesian-linear", "--runs", "3", "--out", str(out),
                         *FAST]) == 130
        summary = json.loads((out / "summary.json").read_text())
        assert [r["seed"] for r in summary["runs"]] == [0], how


def test_finished_runs_without_their_scenario_file_are_refused(tmp_path, capsys):
    out = tmp_path / "res"
    assert main(["run", "arm7-cartesian-linear", "--runs", "1", "--out", str(out), *FAST]) == 0
    (out / "scenario.yaml").unlink()
    stamp = (out / "runs" / "000" / "result.json").read_bytes()
    assert main(["run", "arm7-cartesian-rbfn", "--runs", "1", "--out", str(out), *FAST]) == 2
    assert "no scenario.yaml, so which scenario they ran is unknown" in capsys.readouterr().err
    assert (out / "runs" / "000" / "result.json").read_bytes() == stamp


def test_an_uninstalled_learner_is_refused_before_anything_is_written(tmp_path, capsys):
    out = tmp_path / "typo"
    assert main(["run", "arm7-cartesian-linear", "--set", "learner.name=lwpr_typo",
                 "--out", str(out), *FAST]) == 2
    err = capsys.readouterr().err
    assert "learner.name = 'lwpr_typo'" in err and "did you mean 'lwpr'" in err
    assert not out.exists()


def test_corrupt_files_in_a_results_folder_are_clear_errors_or_rerun(tmp_path, capsys):
    out = tmp_path / "res"
    assert main(["run", "arm7-cartesian-linear", "--runs", "2", "--out", str(out), *FAST]) == 0
    (out / "runs" / "001" / "result.json").write_text("[]")  # not a run's record: run again
    assert main(["run", "arm7-cartesian-linear", "--runs", "2", "--out", str(out), *FAST]) == 0
    assert "1 completed run(s) kept, 1 to run" in capsys.readouterr().err
    (out / "summary.json").write_text("{not json")
    assert main(["report", str(out)]) == 2
    assert "a corrupt results file" in capsys.readouterr().err
    (out / "scenario.yaml").write_bytes(b"\xff\xfe garbage")
    assert main(["run", "arm7-cartesian-linear", "--runs", "2", "--out", str(out), *FAST]) == 2
    assert "not a text file in UTF-8" in capsys.readouterr().err


def test_learning_curves_add_the_hand_path_panels_where_they_differ(tmp_path):
    from kinlearn.experiment.report import curve_panels

    panels = {}
    for name in ("arm7-cartesian-linear", "arm7-egocentric-linear"):
        out = tmp_path / name
        assert main(["run", name, "--runs", "1", "--out", str(out), *FAST]) == 0
        curve = read_curve(out / "runs" / "000" / "curve.csv")
        assert {"pe_cart", "ae_cart_deg"} <= set(curve)
        panels[name] = curve_panels([curve])
        assert "ae_deg" in panels[name] and "dir_err_deg" in panels[name]
    assert "ae_cart_deg" not in panels["arm7-cartesian-linear"]         # equal to ae_deg there
    assert panels["arm7-egocentric-linear"][-2:] == ["pe_cart", "ae_cart_deg"]
    old = {k: v for k, v in read_curve(tmp_path / "arm7-egocentric-linear" / "runs" / "000"
                                       / "curve.csv").items() if "cart" not in k}
    assert "pe_cart" not in curve_panels([old])                        # folders before session 14
