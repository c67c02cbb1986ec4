"""iCub runs in worker processes and as Ray tasks: the numbers of runs one after another."""

from __future__ import annotations

import json
import shutil

import pytest

pytest.importorskip("pydrake")

from kinlearn.cli import main  # noqa: E402

# short runs whose numbers depend on the seed: a learner from J = 0 with exploration noise
SHORT = ["--set", "learner.name=linear", "--set", "learner.params={}",
         "--set", "protocol.explore=0.1", "--set", "protocol.train_steps=40",
         "--set", "protocol.test_every=20", "--set", "protocol.step_limit=40",
         "--set", "asterisk.rays=2", "--no-progress"]
SCENARIO = "icub-visual-servoing-xcsf"

# one xdist worker for the module: the sequential runs once, and each test's own workers
# (2 processes or Ray CPUs) do not compete with another test's
pytestmark = pytest.mark.xdist_group("icub_parallel")


def _run(out, *options):
    return main(["run", SCENARIO, "--out", str(out), *options, *SHORT])


def _curve(folder):
    """curve.csv without its wall-clock column (``seconds``, the last)."""
    return [line.rsplit(",", 1)[0] for line in (folder / "curve.csv").read_text().splitlines()]


def _same_runs(a, b, indices):
    for i in indices:
        assert _curve(a / "runs" / f"{i:03d}") == _curve(b / "runs" / f"{i:03d}"), i
        ra, rb = (json.loads((x / "runs" / f"{i:03d}" / "result.json").read_text())
                  for x in (a, b))
        assert (ra["seed"], ra["final"], ra["ticks"]) == (rb["seed"], rb["final"], rb["ticks"])


@pytest.fixture(scope="module")
def sequential(tmp_path_factory):
    out = tmp_path_factory.mktemp("icub") / "one"
    assert _run(out, "--runs", "2", "--seed", "3", "--workers", "1") == 0
    return out


def test_workers_give_the_numbers_of_runs_one_after_another(sequential, tmp_path, capsys):
    out = tmp_path / "two"
    assert _run(out, "--runs", "2", "--seed", "3", "--workers", "2") == 0
    assert "ignored" not in capsys.readouterr().err
    _same_runs(sequential, out, [0, 1])
    a, b = (json.loads((x / "summary.json").read_text()) for x in (sequential, out))
    assert a == b and [r["seed"] for r in a["runs"]] == [3, 4]
    assert a["runs"][0]["final"] != a["runs"][1]["final"]     # the seeds do matter
    assert (out / "figures" / "curve.png").is_file()


def test_ray_backend_gives_the_same_numbers(sequential, tmp_path):
    ray = pytest.importorskip("ray")
    out = tmp_path / "ray"
    try:
        assert _run(out, "--runs", "2", "--seed", "3", "--workers", "2",
                    "--backend", "ray") == 0
    finally:
        ray.shutdown()
    _same_runs(sequential, out, [0, 1])
    a, b = (json.loads((x / "summary.json").read_text()) for x in (sequential, out))
    assert a == b


def test_a_resumed_folder_keeps_its_finished_run(sequential, tmp_path):
    out = tmp_path / "resumed"
    shutil.copytree(sequential, out)
    shutil.rmtree(out / "runs" / "001")
    stamp = (out / "runs/000/result.json").stat().st_mtime_ns
    assert _run(out, "--runs", "3", "--seed", "3", "--workers", "2") == 0   # runs 1, 2 at once
    assert (out / "runs/000/result.json").stat().st_mtime_ns == stamp
    _same_runs(sequential, out, [0, 1])
    summary = json.loads((out / "summary.json").read_text())
    assert [r["seed"] for r in summary["runs"]] == [3, 4, 5]


def test_runs_of_an_unknown_scenario_are_refused_and_kept(sequential, tmp_path, capsys):
    """A folder with finished runs but no scenario.yaml: refused (exit 2), nothing touched."""
    from kinlearn.experiment.results import completed_runs

    out = tmp_path / "unknown"
    shutil.copytree(sequential, out)
    (out / "scenario.yaml").unlink()
    before = {i: (out / f"runs/{i:03d}/result.json").stat().st_mtime_ns
              for i in completed_runs(out)}
    assert before and _run(out, "--runs", "2", "--workers", "2") == 2
    assert "no scenario.yaml" in capsys.readouterr().err
    assert {i: (out / f"runs/{i:03d}/result.json").stat().st_mtime_ns
            for i in completed_runs(out)} == before
