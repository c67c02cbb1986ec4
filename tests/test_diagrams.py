"""The Drake reaching diagram: same numbers as the direct engine, swappable Jacobian source."""

import numpy as np
import pytest
from kinlearn.diagrams import build_reaching, run_drake, simulate
from kinlearn.experiment.engine import run_direct
from kinlearn.scenario import load_scenario


def _short(name, **extra):
    return load_scenario(name, {"protocol.train_steps": 300, "protocol.test_every": 150,
                                "protocol.test_tasks": 8, **extra})


@pytest.mark.parametrize("name", ["arm7-cartesian-analytic", "arm7-cartesian-linear",
                                  "arm7-egocentric-linear-forget"])
def test_drake_and_direct_engines_give_the_same_numbers(name):
    sc = _short(name)
    a, b = run_direct(sc, seed=2), run_drake(sc, seed=2)
    assert a.curve == b.curve
    assert a.tasks == b.tasks and len(a.tasks) == sc.protocol.test_tasks
    assert a.control_steps == b.control_steps > 300   # every tick, resets included
    if hasattr(a.parts.source, "learner"):
        q = np.full(7, 0.3)
        np.testing.assert_array_equal(a.parts.source.learner.jacobian(q),
                                      b.parts.source.learner.jacobian(q))


def test_both_engines_take_the_branch_cut_the_short_way():
    """Test set 1's tasks 29 and 32 cross phi = +-pi (tests/test_tasks.py)."""
    sc = _short("arm7-egocentric-analytic", **{"protocol.test_seed": 1,
                                                "protocol.test_tasks": 33})
    a, b = run_direct(sc, seed=0), run_drake(sc, seed=0)
    assert a.curve == b.curve and a.tasks == b.tasks
    assert a.tasks[29]["gr"] == a.tasks[32]["gr"] == 100.0


def test_both_engines_agree_when_every_training_task_starts_from_its_posture():
    sc = _short("arm7-cartesian-linear", **{"protocol.train_from_start": True})
    a, b = run_direct(sc, seed=4), run_drake(sc, seed=4)
    assert a.curve == b.curve and a.final["train_tasks"] > 0
    assert a.control_steps == b.control_steps


def test_qp_controller_runs_in_the_diagram():
    sc = _short("arm7-cartesian-analytic", **{"controller.kind": "qp"})
    assert run_drake(sc, seed=0).final["gr"] == 100.0


def test_diagram_exposes_named_systems_and_logs():
    rd = build_reaching(_short("arm7-cartesian-linear"), log=True)
    for name in ("plant", "sensor", "truth", "jacobian", "controller", "supervisor", "q_log"):
        assert name in rd.systems
    assert rd.systems["jacobian"] is not rd.systems["truth"]
    sim = simulate(rd, max_ticks=50)
    assert sim.get_context().get_time() == pytest.approx(50 * 0.05)
    log = rd.systems["q_log"].FindLog(sim.get_context())
    assert log.data().shape[0] == 7 and log.data().shape[1] >= 50
    assert np.isfinite(log.data()).all()
