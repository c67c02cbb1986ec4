"""`kinlearn bench fa` (toolkit/kinlearn/bench/fa.py) and the test functions it draws from."""

import argparse
import json

import numpy as np
import pytest
from kinlearn.bench import fa
from kinlearn.errors import ConfigError, UnknownNameError
from kinlearn.functions import constant_error_factor, get_function, optimal_population


def _args(**kw):
    parser = argparse.ArgumentParser()
    fa.add_arguments(parser)
    argv = []
    for k, v in kw.items():
        flag = "--" + k.replace("_", "-")
        if v is True:
            argv.append(flag)
        elif isinstance(v, list):
            for item in v:
                argv += [flag, str(item)]
        else:
            argv += [flag, str(v)]
    return parser.parse_args(argv)


def test_functions_match_their_definitions():
    sine = get_function("sine", 6)
    assert sine(np.full(6, 0.125))[0] == pytest.approx(1.0)  # sin(4 pi / 8)
    assert sine(np.zeros(6))[0] == pytest.approx(0.0)
    cross = get_function("cross2d", 2)
    assert cross(np.zeros(2))[0] == pytest.approx(1.25)
    assert cross(np.array([0.0, 1.0]))[0] == pytest.approx(1.0)
    ridge = get_function("crossed-ridge", 10)  # a, b: sums of the halves (the spec)
    x = np.r_[np.full(5, 0.02), np.full(5, 0.08)]  # a = 0.1, b = 0.4
    f2 = max(np.exp(-0.1), np.exp(-8.0), 1.25 * np.exp(-5 * 0.17))
    assert ridge(x)[0] == pytest.approx(f2)
    assert ridge(np.r_[np.full(5, 0.5), np.full(5, -0.5)])[0] < 1e-10  # a = 2.5, b = -2.5
    mean = get_function("crossed-ridge-mean", 10)  # a, b: their means
    x = np.r_[np.zeros(5), np.full(5, 0.4)]  # a = 0, b = 0.4
    assert mean(x)[0] == pytest.approx(max(1.0, np.exp(-8.0), 1.25 * np.exp(-0.8)))
    assert get_function("crossed-ridge", 2)(np.array([[0.3, -0.2]]))[0] == pytest.approx(
        cross(np.array([0.3, -0.2]))[0])  # in 2-D all three are the LWPR cross
    lin = get_function("linear", 3, gamma=2.0)
    assert lin(np.ones(3))[0] == pytest.approx(6.0)
    assert lin.lower == (0.0,) * 3
    assert get_function("sine", 2).grid(5).shape == (25, 2)
    with pytest.raises(UnknownNameError, match="did you mean 'sine'"):
        get_function("sinus", 2)
    with pytest.raises(ConfigError):
        get_function("cross2d", 3)


def test_scalability_theory_of_thesis_6_1():
    assert constant_error_factor(1) == 0.25
    assert constant_error_factor(3, samples=200_000) == pytest.approx(0.406, abs=0.005)
    w, n_opt = optimal_population(1.0, 0.01, 1)
    assert w == pytest.approx(0.04) and n_opt == pytest.approx(25.0)


def test_curves_protocol_reports_reach_counts_curves_and_figure(tmp_path):
    fig = tmp_path / "fa.png"
    args = _args(learner="xcsf", function="sine", dims=1, iterations=900, runs=2,
                 eval_every=300, test_points=50, target=0.05, reach_by="600,900",
                 set=["n_max=200"], compare="guided_prob=0,0.5", figure=fig, quiet=True)
    out = fa.run(args)
    json.dumps(out)  # JSON-able
    assert out["protocol"] == "curves" and out["seeds"] == [0, 1]
    assert set(out["variants"]) == {"guided_prob=0", "guided_prob=0.5"}
    v = out["variants"]["guided_prob=0.5"]
    assert v["params"] == {"n_max": 200, "guided_prob": 0.5}
    assert v["iterations"] == [300, 600, 900]
    assert len(v["reached_at"]) == 2 and set(v["reached"]) == {"600", "900"}
    assert v["reached"]["600"] <= v["reached"]["900"] <= 2
    for field in ("train_error", "test_error", "n_rfs"):
        st = v["curves"][field]
        assert len(st) == 3 and all(s["min"] <= s["median"] <= s["max"] for s in st)
    assert out["samples_per_s"] > 0 and "cpu_model" in out
    assert fig.stat().st_size > 1000


def test_reached_at_takes_the_first_evaluation_below_target():
    curve = [{"iteration": 1000, "train_error": 0.2}, {"iteration": 2000, "train_error": 0.009},
             {"iteration": 3000, "train_error": 0.02}]
    assert fa.reached_at(curve, "train_error", 0.01) == 2000
    assert fa.reached_at(curve, "train_error", 0.001) is None


def test_cross2d_protocol_is_generic_over_plugins(tmp_path):
    args = _args(learner="linear", function="cross2d", iterations=2000, grid=11,
                 figure=tmp_path / "c.png", quiet=True)
    out = fa.run(args)
    assert out["protocol"] == "cross2d" and out["noise"] == {"kind": "uniform", "level": 0.05}
    run = out["variants"]["default"]["runs"][0]
    # a single plane cannot fit the cross: nMSE near 1, one RF
    assert 0.5 < run["nmse"] < 1.5 and run["n_rfs"] == 1
    assert out["nmse"] == run["nmse"] and out["samples_per_s"] > 0


def test_bad_compare_spec_is_a_config_error():
    with pytest.raises(ConfigError, match="--compare"):
        fa.variants({}, "guided_prob")


def test_separate_runs_merge_into_one_figure(tmp_path):
    paths = []
    for gp in (0, 0.5):
        args = _args(learner="xcsf", function="sine", dims=1, iterations=400, runs=1,
                     eval_every=200, test_points=0, set=["n_max=100", f"guided_prob={gp}"],
                     quiet=True)
        path = tmp_path / f"gp{gp}.json"
        path.write_text(json.dumps(fa.run(args)))
        paths.append(str(path))
    merged = fa.run(_args(from_json=",".join(paths), figure=tmp_path / "m.png"))
    assert list(merged["variants"]) == ["guided_prob=0", "guided_prob=0.5"]
    assert (tmp_path / "m.png").stat().st_size > 1000
    assert "test_error" not in merged["variants"]["guided_prob=0"]["curves"]


def _sine1d(**kw):
    base = dict(learner="xcsf", function="sine", dims=1, iterations=400, eval_every=200,
                test_points=20, set=["n_max=100"], quiet=True)
    return _args(**{**base, **kw})


def test_runs_of_one_variant_from_two_invocations_join_into_the_single_invocation(tmp_path):
    both = fa.run(_sine1d(runs=2, seed=0))
    paths = []
    for seed in (1, 0):  # the order of the files does not matter
        path = tmp_path / f"s{seed}.json"
        path.write_text(json.dumps(fa.run(_sine1d(runs=1, seed=seed))))
        paths.append(str(path))
    joined = fa.run(_args(from_json=",".join(paths)))
    assert list(joined["variants"]) == ["params"] and joined["seeds"] == [0, 1]
    v, ref = joined["variants"]["params"], both["variants"]["params"]
    assert v["seeds"] == [0, 1] and v["runs"] == 2
    for key in ("reached_at", "reached", "final", "curves", "iterations"):
        assert v[key] == ref[key], key
    assert [r["curve"] for r in v["per_run"]] == [r["curve"] for r in ref["per_run"]]


def test_joining_the_same_seed_twice_or_other_protocols_is_refused(tmp_path):
    a, b, c = tmp_path / "a.json", tmp_path / "b.json", tmp_path / "c.json"
    a.write_text(json.dumps(fa.run(_sine1d(runs=1, seed=3))))
    b.write_text(json.dumps(fa.run(_sine1d(runs=1, seed=3))))
    c.write_text(json.dumps(fa.run(_sine1d(runs=1, seed=4, iterations=200))))
    with pytest.raises(ConfigError, match="seed 3") as err:
        fa.run(_args(from_json=f"{a},{b}"))
    assert err.value.field == "seeds"
    with pytest.raises(ConfigError, match="iterations = 200") as err:
        fa.run(_args(from_json=f"{a},{c}"))
    assert err.value.field == "iterations" and err.value.source == str(c)


def test_a_stopped_invocation_keeps_its_finished_runs(tmp_path, monkeypatch):
    path = tmp_path / "partial.json"
    real, calls = fa.run_curve, []

    def stop_at_third_run(*a, **kw):
        calls.append(kw["seed"])
        if len(calls) == 3:
            raise KeyboardInterrupt
        return real(*a, **kw)

    monkeypatch.setattr(fa, "run_curve", stop_at_third_run)
    args = _sine1d(runs=3, seed=5)
    args.json = str(path)  # the option `kinlearn bench` adds to every benchmark
    with pytest.raises(KeyboardInterrupt):
        fa.run(args)
    kept = json.loads(path.read_text())
    assert kept["complete"] is False
    v = kept["variants"]["params"]
    assert [r["seed"] for r in v["per_run"]] == [5, 6] and v["runs"] == 2
    # the kept runs join with the missing seed run later
    rest = tmp_path / "rest.json"
    monkeypatch.setattr(fa, "run_curve", real)
    rest.write_text(json.dumps(fa.run(_sine1d(runs=1, seed=7))))
    joined = fa.run(_args(from_json=f"{path},{rest}"))
    assert joined["variants"]["params"]["seeds"] == [5, 6, 7] and joined["complete"] is False


def test_runs_in_worker_processes_are_the_runs_of_one_process(tmp_path):
    kw = dict(runs=2, seed=0, compare="guided_prob=0,0.5")
    one = fa.run(_sine1d(**kw))
    args = _sine1d(**kw, workers=2)
    args.json = str(tmp_path / "w.json")
    two = fa.run(args)
    assert list(two["variants"]) == list(one["variants"]) and two["workers"] == 2
    for label, v in one["variants"].items():
        w = two["variants"][label]
        assert [r["seed"] for r in w["per_run"]] == [0, 1]
        assert [r["curve"] for r in w["per_run"]] == [r["curve"] for r in v["per_run"]]
        assert w["reached_at"] == v["reached_at"] and w["curves"] == v["curves"]
    # the last partial write holds every run, still marked incomplete until the CLI writes
    kept = json.loads((tmp_path / "w.json").read_text())
    assert kept["complete"] is False
    assert all(len(v["per_run"]) == 2 for v in kept["variants"].values())

