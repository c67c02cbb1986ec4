"""protocol.explore: Gaussian noise on the training command only, the same in both engines."""

import numpy as np
import pytest
from kinlearn.control.exploring import ExploringController
from kinlearn.diagrams import run_drake
from kinlearn.errors import ConfigError
from kinlearn.experiment.engine import run_direct
from kinlearn.experiment.setup import parts_of
from kinlearn.scenario import load_scenario


def _short(name, **extra):
    return load_scenario(name, {"protocol.train_steps": 300, "protocol.test_every": 150,
                                "protocol.test_tasks": 8, **extra})


class _Still:
    kind = "still"
    stats = {"steps": 0}

    def step(self, J, dx_des, q, dt):
        return np.zeros(7)


def test_the_noise_is_gaussian_with_the_given_sigma_and_seeded_per_run():
    a, b, c = (ExploringController(_Still(), 0.2, seed) for seed in (0, 0, 1))
    draws = np.array([a.step(None, None, None, 0.05) for _ in range(20_000)])
    assert draws.shape == (20_000, 7)
    assert np.abs(draws.mean(axis=0)).max() < 0.01            # 5 standard errors: 0.007
    np.testing.assert_allclose(draws.std(axis=0), 0.2, rtol=0.03)
    np.testing.assert_allclose(np.corrcoef(draws.T), np.eye(7), atol=0.05)
    b_draws = np.array([b.step(None, None, None, 0.05) for _ in range(20_000)])
    np.testing.assert_array_equal(draws, b_draws)
    assert not np.allclose(c.step(None, None, None, 0.05), draws[0])
    assert a.kind == "still" and a.stats == {"steps": 0}


@pytest.mark.parametrize("sigma", [0.0, -0.1, float("nan")])
def test_a_bad_noise_level_is_refused(sigma):
    with pytest.raises(ConfigError) as err:
        ExploringController(_Still(), sigma, 0)
    assert err.value.field == "protocol.explore"


def test_a_negative_explore_in_a_scenario_names_the_field():
    with pytest.raises(ConfigError, match=r"protocol\.explore"):
        _short("arm7-cartesian-linear", **{"protocol.explore": -0.1})


def test_only_training_explores_and_both_engines_agree():
    sc = _short("arm7-cartesian-linear", **{"protocol.explore": 0.2})
    parts = parts_of(sc, 0)
    assert isinstance(parts.controller, ExploringController)
    assert not isinstance(parts.test_controller, ExploringController)
    assert parts.test_controller.secondary.gain == sc.protocol.test_secondary_gain
    a, b = run_direct(sc, seed=2), run_drake(sc, seed=2)
    assert a.curve == b.curve and a.tasks == b.tasks
    q = np.full(7, 0.3)
    np.testing.assert_array_equal(a.parts.source.learner.jacobian(q),
                                  b.parts.source.learner.jacobian(q))
    plain = run_direct(_short("arm7-cartesian-linear"), seed=2)
    assert a.curve != plain.curve   # the noise changed what was learned


def test_with_the_training_gain_in_tests_too_only_training_explores():
    """protocol.test_secondary_gain null: the tests get a plain copy of the controller."""
    sc = _short("arm7-cartesian-linear", **{"protocol.explore": 0.2,
                                            "protocol.test_secondary_gain": None})
    parts = parts_of(sc, 0)
    assert isinstance(parts.controller, ExploringController)
    assert parts.test_controller is not None
    assert not isinstance(parts.test_controller, ExploringController)
    assert parts.test_controller.secondary.gain == sc.controller.secondary_gain
    a, b = run_direct(sc, seed=1), run_drake(sc, seed=1)
    assert a.curve == b.curve and a.tasks == b.tasks


def test_a_model_trained_with_noise_tests_the_same_without_training(tmp_path):
    """The final test after noisy training equals a test of the saved model alone."""
    from kinlearn.learning import save

    sc = _short("arm7-cartesian-linear", **{"protocol.explore": 0.3})
    trained = run_direct(sc, seed=0)
    save(trained.parts.source.learner, tmp_path / "m.npz")
    again = run_direct(_short("arm7-cartesian-linear", **{
        "protocol.explore": 0.3, "protocol.train_steps": 0,
        "learner.init_from": str(tmp_path / "m.npz"), "learner.params": {}}), seed=0)
    assert again.tasks == trained.tasks
    for key in ("gr", "pe", "ae_deg", "steps", "jac_err"):
        assert again.final[key] == trained.final[key], key


@pytest.mark.parametrize("extra", [{"controller.kind": "qp"}, {"plant.kind": "physics"}])
def test_both_engines_explore_alike_with_the_qp_and_the_physics_plant(extra):
    sc = load_scenario("arm7-cartesian-linear", {
        "protocol.train_steps": 160, "protocol.test_every": 80, "protocol.test_tasks": 3,
        "protocol.explore": 0.2, **extra})
    a, b = run_direct(sc, seed=3), run_drake(sc, seed=3)
    assert a.curve == b.curve and a.tasks == b.tasks
    assert a.control_steps == b.control_steps


def test_without_training_the_noise_changes_nothing():
    """With train_steps 0 the run is one test phase: explore must not touch it."""
    base = {"protocol.train_steps": 0}
    plain = run_direct(_short("arm7-cartesian-analytic", **base), seed=0)
    noisy = run_direct(_short("arm7-cartesian-analytic", **base, **{"protocol.explore": 0.5}),
                       seed=0)
    assert plain.curve == noisy.curve and plain.tasks == noisy.tasks


def test_the_noise_excites_the_joint_directions_goal_babbling_leaves_still():
    """Within one cell of the 3^7 grid, the learned samples' dq span all 7 joint directions.

    RBFN scenario, seed 0, 5000 training steps; per cell with >= 50 samples, sigma_min /
    sigma_max of its stacked dq, median over the cells: measured 0.072 without noise (6
    directions above 10 % of the largest) and 0.371 with 0.2 rad/s (7).
    """
    without, with_noise = (_local_spread(sigma) for sigma in (0.0, 0.2))
    assert without < 0.15 and with_noise > 3 * without


def _local_spread(sigma):
    sc = load_scenario("arm7-cartesian-rbfn", {
        "protocol.train_steps": 5000, "protocol.test_every": 5000, "protocol.test_tasks": 1,
        "protocol.explore": sigma})
    from kinlearn.experiment import engine

    parts, qs, dqs = parts_of(sc, 0), [], []
    learn = parts.source.learner.learn

    def spy(sample):
        qs.append(np.array(sample.q))
        dqs.append(np.array(sample.dq))
        return learn(sample)

    parts.source.learner.learn = spy
    original, engine.parts_of = engine.parts_of, lambda sc_, seed: parts
    try:
        engine.run_direct(sc, seed=0)
    finally:
        engine.parts_of = original
    r = parts.robot
    cell = np.clip(((np.array(qs) - r.lower) / (r.upper - r.lower) * 3).astype(int), 0, 2)
    cell = cell @ 3 ** np.arange(7)
    dq = np.array(dqs)
    ratios = []
    for c in np.unique(cell):
        if (cell == c).sum() >= 50:
            s = np.linalg.svd(dq[cell == c], compute_uv=False)
            ratios.append(s[-1] / s[0])
    assert len(ratios) >= 10
    return float(np.median(ratios))
