"""``learner.init_from`` and ``kinlearn retest``: saved models tested again, on other test sets."""

import json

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


def test_retest_needs_saved_models(tmp_path):
    out = tmp_path / "ana"
    assert main(["run", "arm7-cartesian-analytic", "--runs", "1", "--out", str(out), *FAST]) == 0
    with pytest.raises(ConfigError, match="no runs/NNN/model.npz"):
        retest(out, [1])
    with pytest.raises(ConfigError, match="results folder not found"):
        retest(tmp_path / "nothing", [1])
    (tmp_path / "empty").mkdir()
    with pytest.raises(ConfigError, match="not a kinlearn results folder"):
        retest(tmp_path / "empty", [1])


def test_negative_train_steps_is_an_error():
    with pytest.raises(ConfigError, match="protocol.train_steps must be >= 0"):
        load_scenario("arm7-cartesian-linear", {"protocol.train_steps": -1})
