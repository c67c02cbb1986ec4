"""The Drake servo loop and the experiment entry point, on very short runs."""

from __future__ import annotations

import json

import numpy as np
import pytest

pytest.importorskip("pydrake")

from kinlearn.icub.config import load_icub_scenario  # noqa: E402

SHORT = {"protocol.train_steps": 40, "protocol.test_every": 40, "protocol.step_limit": 40,
         "asterisk.rays": 2}


def test_run_writes_the_results_folder(tmp_path):
    from kinlearn.icub.experiment import CURVE, FINAL, run

    summary = run("icub-visual-servoing-analytic", tmp_path, SHORT, progress=False)
    assert summary["scenario"] == "icub-visual-servoing-analytic"
    assert set(FINAL) <= set(summary["median"])
    final = summary["runs"][0]["final"]
    assert final["gr"] == 100.0 and final["resets"] == 0.0
    assert final["pe"] > 95.0 and final["ae_deg"] < 10.0
    for name in ("scenario.yaml", "summary.json", "runs/000/curve.csv", "runs/000/result.json",
                 "runs/000/asterisk.npz", "figures/asterisk.png", "figures/curve.png",
                 "figures/final_boxplots.png"):
        assert (tmp_path / name).is_file(), name
    header = (tmp_path / "runs/000/curve.csv").read_text().splitlines()[0].split(",")
    assert header == list(CURVE)
    legs = np.load(tmp_path / "runs/000/asterisk.npz")
    assert legs["t40_targets"].shape == (4, 3) and legs["t40_reached"].all()
    # a second call with the same scenario reuses the finished run
    stamp = (tmp_path / "runs/000/result.json").stat().st_mtime_ns
    again = run("icub-visual-servoing-analytic", tmp_path, SHORT, progress=False)
    assert again["runs"] == summary["runs"]
    assert (tmp_path / "runs/000/result.json").stat().st_mtime_ns == stamp
    # more runs keep the finished one and add the next
    more = run("icub-visual-servoing-analytic", tmp_path, {**SHORT, "runs": 2}, progress=False)
    assert more["runs"][0] == summary["runs"][0] and len(more["runs"]) == 2
    assert (tmp_path / "runs/000/result.json").stat().st_mtime_ns == stamp
    # another scenario into the same folder is refused, and nothing is overwritten
    from kinlearn.errors import ConfigError

    with pytest.raises(ConfigError, match="protocol.step_limit: 40 in the folder, 30 now"):
        run("icub-visual-servoing-analytic", tmp_path, {**SHORT, "protocol.step_limit": 30},
            progress=False)
    assert (tmp_path / "runs/000/result.json").stat().st_mtime_ns == stamp


def test_an_interrupted_icub_run_summarizes_the_runs_it_finished(tmp_path, monkeypatch):
    import kinlearn.icub.experiment as experiment

    real = experiment.run_one

    def second_is_interrupted(sc, index, out, progress=True):
        if index == 1:
            raise KeyboardInterrupt
        return real(sc, index, out, progress=progress)

    # run 2 finished in an earlier call with --runs 3 ... (here: runs 0 and 2 exist on disk)
    experiment.run("icub-visual-servoing-analytic", tmp_path, {**SHORT, "runs": 1},
                   progress=False)
    real(load_icub_scenario("icub-visual-servoing-analytic", {**SHORT, "runs": 3}), 2,
         tmp_path, progress=False)
    monkeypatch.setattr(experiment, "run_one", second_is_interrupted)
    with pytest.raises(KeyboardInterrupt):
        experiment.run("icub-visual-servoing-analytic", tmp_path, {**SHORT, "runs": 3},
                       progress=False)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert [r["seed"] for r in summary["runs"]] == [0, 2]      # every finished run
    assert (tmp_path / "figures" / "curve.png").is_file()


def test_the_figures_come_from_a_finished_run_the_summary_covers(tmp_path, monkeypatch):
    """An unfinished run 0 (its curve.csv on disk, no result.json) is not drawn; run 1 is."""
    import kinlearn.icub.experiment as experiment
    import kinlearn.icub.figures as figures
    from kinlearn.experiment.results import summarized_curves, summarized_runs

    def interrupted(sc, index, out, progress=True):
        raise KeyboardInterrupt

    experiment.run("icub-visual-servoing-analytic", tmp_path, {**SHORT, "runs": 2},
                   progress=False)
    (tmp_path / "runs/000/result.json").unlink()    # run 0 as if it had been interrupted
    drawn = []
    monkeypatch.setattr(experiment, "run_one", interrupted)
    monkeypatch.setattr(figures, "make_figures", lambda out, run=0: drawn.append(run) or [])
    with pytest.raises(KeyboardInterrupt):
        experiment.run("icub-visual-servoing-analytic", tmp_path, {**SHORT, "runs": 2},
                       progress=False)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summarized_runs(summary) == [1] and drawn == [1]
    assert len(summarized_curves(tmp_path, summary)) == 1
    monkeypatch.undo()
    assert figures.make_figures(tmp_path, 0) == []      # no result.json: nothing to draw


def test_icub_runs_without_their_scenario_file_are_refused_and_kept(tmp_path):
    """As for the arm: which scenario they ran is unknown, so they are neither reused nor
    overwritten."""
    from kinlearn.errors import ConfigError
    from kinlearn.icub.experiment import run

    run("icub-visual-servoing-analytic", tmp_path, SHORT, progress=False)
    (tmp_path / "scenario.yaml").unlink()
    stamp = (tmp_path / "runs/000/result.json").stat().st_mtime_ns
    with pytest.raises(ConfigError, match="no scenario.yaml") as err:
        run("icub-visual-servoing-analytic", tmp_path, SHORT, progress=False)
    assert err.value.field == "--out"
    assert (tmp_path / "runs/000/result.json").stat().st_mtime_ns == stamp
    assert not (tmp_path / "scenario.yaml").exists()


def test_any_learner_plugin_by_name(tmp_path):
    from kinlearn.icub.experiment import run
    from kinlearn.learning import load

    ov = dict(SHORT, **{"learner.name": "linear", "learner.params": {}, "protocol.explore": 0.1})
    summary = run("icub-visual-servoing-xcsf", tmp_path, ov, progress=False)
    assert summary["runs"][0]["final"]["n_rfs"] == 1.0
    model = load(tmp_path / "runs/000/model.npz")
    assert model.jacobian(np.zeros(6)).shape == (3, 6)
    assert json.loads((tmp_path / "summary.json").read_text())["runs"][0]["seed"] == 0

    # kinlearn validate measures the saved model against the servo chain's Pinocchio Jacobian
    from kinlearn.icub.description import servo_robot
    from kinlearn.jacobian_metrics import errors_at
    from kinlearn.kinematics import TaskKinematics
    from kinlearn.validate import validate_model

    report = validate_model(tmp_path / "runs/000/model.npz", n=30, seed=3)
    assert report["robot"] == "icub-visual-servoing" and report["task_space"] == "cartesian"
    truth = TaskKinematics.of(servo_robot(), "cartesian")
    lo, hi = model.spec.lower, model.spec.upper
    qs = np.random.default_rng(3).uniform(lo + 0.1 * (hi - lo), hi - 0.1 * (hi - lo), (30, 6))
    errs, _ = errors_at(model.jacobian, truth.jacobian, qs)
    assert report["jac_err_mean"] == pytest.approx(float(errs.mean()), rel=1e-12)


def test_session_stereo_renders_once_per_tick_and_resets():
    from kinlearn.icub.session import ServoSession

    sc = load_icub_scenario("icub-visual-servoing-analytic", {"task_space.perception": "stereo"})
    s = ServoSession(sc, 0)
    res = s.reach(np.array(sc.asterisk.center) + [0.0, 0.05, 0.0], learn=False, budget=3)
    assert res.steps == 3 and not res.lost
    assert s.sd.sensor.evaluations == 4, "the stereo pair must be rendered once per tick"
    # perceived ball agrees with Drake's ground truth
    obs = s.observe()
    assert np.linalg.norm(obs.x - obs.truth) < 0.005
    # the scripted reset brings the robot home
    s.teleport(s.q_home + np.array([0.1, -0.1, 0.1, 0.1, 0.05, -0.05]))
    steps = s.go_home()
    assert 0 < steps <= sc.protocol.reset_steps and s.resets == 1
    assert np.abs(s.observe().q - s.q_home).max() < sc.protocol.home_tolerance


def test_closed_loop_diagram_with_analytic_jacobian():
    from kinlearn.icub.posture import view_frame
    from kinlearn.icub.servo import ServoLaw
    from kinlearn.icub.session import ServoSession
    from kinlearn.icub.systems import MODE_HOME, MODE_SERVO, build_servo_loop
    from kinlearn.kinematics import TaskKinematics
    from kinlearn.systems.jacobian import AnalyticJacobian
    from pydrake.systems.analysis import Simulator

    sc = load_icub_scenario("icub-visual-servoing-analytic")
    q_home = ServoSession(sc, 0).q_home

    def law(rig, robot):
        o, R = view_frame(rig)
        return ServoLaw(view_origin=o, view_rotation=R, lower=robot.lower, upper=robot.upper)

    loop = build_servo_loop(perception="ideal", q_home=q_home, law_factory=law,
                            jacobian_factory=lambda robot: AnalyticJacobian(
                                task_kin=TaskKinematics.of(robot)))
    d = loop.diagram
    ctx = d.CreateDefaultContext()
    loop.scene.set_posture(ctx, q_home)
    target = np.array(sc.asterisk.center) + [0.0, 0.0, 0.05]
    d.GetInputPort("target_W").FixValue(ctx, target)
    d.GetInputPort("mode").FixValue(ctx, [MODE_SERVO])
    d.GetInputPort("t").FixValue(ctx, [1.0])
    sim = Simulator(d, ctx)
    sim.AdvanceTo(1.5)
    ball, tgt = d.GetOutputPort("ball").Eval(ctx), d.GetOutputPort("target").Eval(ctx)
    assert np.linalg.norm(ball - tgt) < 0.01
    assert d.GetOutputPort("visible").Eval(ctx)[0] == 1.0
    d.GetInputPort("mode").FixValue(ctx, [MODE_HOME])
    sim.AdvanceTo(4.0)
    assert np.abs(d.GetOutputPort("q").Eval(ctx) - q_home).max() < 0.02


def test_a_reset_cut_short_by_the_test_is_finished_before_training_goes_on(tmp_path, monkeypatch):
    """A task lost 3 steps before the phase ends: its reset stops at the phase's end; after
    the test the arm is put home (where the reset was taking it), not back mid-way."""
    from kinlearn.icub.experiment import run_one
    from kinlearn.icub.session import ServoSession, TaskResult

    real_reach, real_teleport = ServoSession.reach, ServoSession.teleport
    calls = {"reach": 0, "teleport": []}

    def lost_once(self, target_W, *, learn, budget=None):
        calls["reach"] += 1
        if learn and calls["reach"] == 1:
            self.command(np.full(6, 0.5))              # move away from home for 37 steps
            for _ in range(36):
                self.command(np.full(6, 0.5))
            empty = np.zeros((1, 3))
            return TaskResult(target_W=target_W, reached=False, lost=True, steps=37, x=empty,
                              target=empty, ball_W=empty, jac_err=[])
        return real_reach(self, target_W, learn=learn, budget=budget)

    def record(self, q):
        calls["teleport"].append(np.array(q))
        return real_teleport(self, q)

    monkeypatch.setattr(ServoSession, "reach", lost_once)
    monkeypatch.setattr(ServoSession, "teleport", record)
    sc = load_icub_scenario("icub-visual-servoing-analytic", SHORT)
    result = run_one(sc, 0, tmp_path, progress=False)
    home = ServoSession(sc, 0).q_home
    # the test teleports to its own postures; the last teleport puts training back: at home
    assert np.allclose(calls["teleport"][-1], home)
    assert result["final"]["gr"] == 100.0


def test_an_icub_scenario_file_with_a_key_given_twice_is_refused(tmp_path):
    from kinlearn.errors import ConfigError
    from kinlearn.resources import scenarios_dir

    text = (scenarios_dir() / "icub-visual-servoing-analytic.yaml").read_text()
    path = tmp_path / "twice.yaml"
    path.write_text(text + "\nseed: 5\nseed: 7\n")
    with pytest.raises(ConfigError, match="appears twice") as info:
        load_icub_scenario(str(path))
    assert str(path) in str(info.value)


def test_icub_scenario_checks_and_the_resolved_learner_params():
    from kinlearn.errors import ConfigError
    from kinlearn.icub.config import scenario_dict
    from kinlearn.learning import discover

    with pytest.raises(ConfigError, match="'analytic'.*takes no parameters"):
        load_icub_scenario("icub-visual-servoing-analytic", {"learner.params": {"foo": 1}})
    with pytest.raises(ConfigError, match="plant.kp = 'abc' has the wrong type; expected a number"):
        load_icub_scenario("icub-visual-servoing-analytic", {"plant.kp": "abc"})
    sc = load_icub_scenario("icub-visual-servoing-xcsf")
    params = scenario_dict(sc)["learner"]["params"]
    import dataclasses

    fields = {f.name for f in dataclasses.fields(discover().plugins["xcsf"].plugin.params)}
    assert set(params) == fields and len(sc.learner.params) < len(fields)


def test_options_an_icub_run_cannot_use_are_named_not_dropped(tmp_path, capsys):
    from kinlearn.cli import main

    out = tmp_path / "icub"
    code = main(["run", "icub-visual-servoing-analytic", "--runs", "1", "--workers", "2",
                 "--engine", "direct", "--no-progress", "--out", str(out),
                 "--set", "protocol.train_steps=20", "--set", "protocol.test_every=20"])
    assert code == 0
    err = capsys.readouterr().err
    assert "kinlearn: --engine ignored: every iCub run is its Drake diagram" in err
    assert "--workers" not in err          # honoured (tests/test_icub_parallel.py)
