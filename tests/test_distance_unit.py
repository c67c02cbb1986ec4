"""``task_space.distance_unit``: the egocentric distance in other units, end to end."""

from __future__ import annotations

import json

import numpy as np
import pytest
from kinlearn.cli import main
from kinlearn.jacobian_metrics import errors_at
from kinlearn.kinematics import TaskKinematics
from kinlearn.learning import load, read_header
from kinlearn.robots import load_robot
from kinlearn.validate import validate_model

FAST = ["--set", "protocol.train_steps=300", "--set", "protocol.test_every=300",
        "--set", "protocol.test_tasks=5", "--no-progress"]
CM = ["--set", "task_space.distance_unit=0.01"]


@pytest.fixture(scope="module")
def cm_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("cm") / "lin"
    assert main(["run", "arm7-egocentric-linear", "--runs", "1", "--out", str(out),
                 *FAST, *CM]) == 0
    return out


def test_the_model_records_the_unit_and_validate_measures_in_it(cm_run):
    path = cm_run / "runs/000/model.npz"
    assert read_header(path)["extra"]["distance_unit"] == 0.01
    report = validate_model(path, n=30, seed=3)
    model = load(path)
    truth = TaskKinematics.of(load_robot("arm7"), "egocentric", None, 0.01)
    lo, hi = model.spec.lower, model.spec.upper
    qs = np.random.default_rng(3).uniform(lo + 0.1 * (hi - lo), hi - 0.1 * (hi - lo), (30, 7))
    errs, _ = errors_at(model.jacobian, truth.jacobian, qs)
    assert report["jac_err_mean"] == pytest.approx(float(errs.mean()), rel=1e-12)
    metres = TaskKinematics.of(load_robot("arm7"), "egocentric")
    wrong, _ = errors_at(model.jacobian, metres.jacobian, qs)
    assert abs(float(wrong.mean()) - report["jac_err_mean"]) > 0.05   # the unit matters


def test_a_retest_of_the_folder_keeps_the_unit(cm_run, tmp_path):
    out = tmp_path / "rt.json"
    assert main(["retest", str(cm_run), "--json", str(out), "--no-progress"]) == 0
    final = json.loads((cm_run / "runs/000/result.json").read_text())["final"]
    (row,) = json.loads(out.read_text())["rows"]
    assert row["ae_deg"] == pytest.approx(final["ae_deg"], abs=1e-12)
    assert row["jac_err"] == pytest.approx(final["jac_err"], abs=1e-12)


def _analytic_test(out, *options):
    assert main(["run", "arm7-egocentric-analytic", "--runs", "1", "--out", str(out),
                 "--set", "protocol.train_steps=0", "--no-progress", *options]) == 0
    return json.loads((out / "runs/000/result.json").read_text())["final"]


def test_the_velocity_profile_is_in_the_units_of_the_task_space(tmp_path):
    """docs/results.md (session 18): in cm, v_max 0.3 is 0.3 cm/s along d and misses goals;
    v_max 4 (accel 8) gives the analytic J the metre space's mean steps per task (12.4 / 12.5)."""
    metres = _analytic_test(tmp_path / "m")
    slow = _analytic_test(tmp_path / "slow", *CM)
    cm = _analytic_test(tmp_path / "cm", *CM, "--set", "protocol.v_max=4",
                        "--set", "protocol.accel=8")
    assert metres["gr"] == 100.0 and cm["gr"] == 100.0 and cm["pe"] > 99.0
    assert slow["gr"] < 60.0
    assert cm["steps"] == pytest.approx(metres["steps"], abs=0.5)
