"""The plugin as kinlearn sees it: conformance kit, discovery, params, state, schedule."""

import dataclasses
import re

import numpy as np
import pytest
from kinlearn.errors import ConfigError
from kinlearn.kinematics import Kinematics
from kinlearn.learning import LearnerSpec, Sample, create, create_regressor, discover
from kinlearn.robots import load_robot
from kinlearn.testing import kinematic_stream, learner_checks, relative_error
from kinlearn_xcsf import XcsfParams, plugin


@learner_checks(plugin)
def test_xcsf_conformance(check):
    check()


def test_entry_point_finds_the_plugin():
    info = discover(refresh=True).plugins["xcsf"]
    assert info.plugin is plugin
    assert info.distribution == "kinlearn-xcsf"


def test_every_parameter_is_documented_with_a_default():
    doc = XcsfParams.__doc__
    for f in dataclasses.fields(XcsfParams):
        assert f.default is not dataclasses.MISSING, f.name
        assert re.search(rf"^\s+{f.name}:", doc, re.M), f"{f.name} is not documented"


def test_bad_params_are_rejected_by_name():
    spec = LearnerSpec(2, 2, (-1, -1), (1, 1))
    with pytest.raises(ConfigError, match="theta_ga"):
        create("xcsf", spec, theta_gaa=10)
    with pytest.raises(ConfigError, match="tournament"):
        create("xcsf", spec, tournament=1.5)
    with pytest.raises(ConfigError, match="cover_radius_min"):
        create("xcsf", spec, cover_radius_min=0.5, cover_radius_max=0.4)


def _planar_samples(count, seed):
    robot = load_robot("planar2")
    kin = Kinematics(robot)
    spec = robot.spec(n_task=3, seed=5)
    return kin, spec, list(kinematic_stream(kin, spec, count, seed=seed))


def test_restored_state_continues_exactly_like_the_original():
    _, spec, samples = _planar_samples(1200, 3)
    a = create("xcsf", spec, n_max=300, guided_prob=0.5, guided_history=20)
    for s in samples[:600]:
        a.learn(s)
    b = create("xcsf", spec, n_max=300, guided_prob=0.5, guided_history=20)
    b.set_state(a.get_state())
    for s in samples[600:]:
        a.learn(s)
        b.learn(s)
    for q in np.random.default_rng(0).uniform(spec.lower, spec.upper, (30, 2)):
        np.testing.assert_array_equal(a.jacobian(q), b.jacobian(q))
    assert a.n_rfs == b.n_rfs


def test_state_of_another_shape_is_refused():
    _, spec, samples = _planar_samples(200, 4)
    a = create("xcsf", spec, n_max=300)
    for s in samples:
        a.learn(s)
    state = a.get_state()
    state["beta"] = state["beta"][:, :1]
    with pytest.raises(ValueError, match="beta"):
        create("xcsf", spec, n_max=300).set_state(state)


def test_state_saved_before_the_matching_hint_still_loads():
    # model files written before meta gained its 4th entry (the WIDE hint) hold 3 entries
    _, spec, samples = _planar_samples(300, 6)
    a = create("xcsf", spec, n_max=300)
    for s in samples:
        a.learn(s)
    state = a.get_state()
    state["meta"] = state["meta"][:3]
    b = create("xcsf", spec, n_max=300)
    b.set_state(state)
    assert b.n_rfs == a.n_rfs
    q = samples[0].q
    np.testing.assert_array_equal(a.jacobian(q), b.jacobian(q))
    state["meta"] = state["meta"][:2]
    with pytest.raises(ValueError, match="meta"):
        create("xcsf", spec, n_max=300).set_state(state)


def test_inexperienced_rfs_are_left_out_of_the_jacobian():
    _, spec, samples = _planar_samples(1, 5)
    r = 0.2  # every covering RF a sphere of radius 0.2 in normalized joints
    learner = create("xcsf", spec, cover_radius_min=r, cover_radius_max=r, theta_ga=10**6)
    lo, span = np.asarray(spec.lower), np.asarray(spec.upper) - np.asarray(spec.lower)
    s = samples[0]
    for _ in range(3):  # one covering RF with 3 samples: below 2n = 4
        learner.learn(s)
    core = learner.impl.core
    assert core.n_rfs == 1 and int(core.pop.exp[0]) == 3
    # the only RF is inexperienced: it is still used, as a last resort
    J = learner.jacobian(s.q)
    np.testing.assert_allclose(J, core.pop.beta[0].T)
    # a second RF, 1.5 r away along joint 0, made experienced by 10 samples of another slope
    zb = (s.q - lo) / span
    zb[0] += 1.5 * r if zb[0] < 0.5 else -1.5 * r
    qb = lo + zb * span
    other = Sample(q=qb, dq=s.dq, x=s.x, dx=-2.0 * s.dx)
    for _ in range(10):
        learner.learn(other)
    assert core.n_rfs == 2
    exp = core.pop.exp[:2]
    young, old = (0, 1) if exp[0] < exp[1] else (1, 0)
    assert int(exp[young]) == 3 and int(exp[old]) == 10
    # the midpoint lies in both spheres (0.75 r from each centre)
    qm = lo + ((s.q - lo) / span + zb) / 2 * span
    assert (core.pop.num[:2] > 0).all()
    np.testing.assert_allclose(learner.jacobian(qm), core.pop.beta[old].T)
    assert not np.allclose(core.pop.beta[young], core.pop.beta[old])


def test_jacobian_mode_learns_planar2():
    kin, spec, samples = _planar_samples(6000, 6)
    learner = create("xcsf", spec, n_max=800, cover_radius_min=0.15, cover_radius_max=0.15)
    for s in samples:
        learner.learn(s)
    rng = np.random.default_rng(9)
    c, h = 0.5 * (spec.lower + spec.upper), 0.25 * (spec.upper - spec.lower)
    errs = [relative_error(learner.jacobian(q), kin.jacobian(q))
            for q in rng.uniform(c - h, c + h, (200, 2))]
    assert np.median(errs) < 0.25  # 6000 uniform samples over +-3 rad: 0.16 measured


def test_regressor_learn_predict_returns_the_prediction_before_the_update():
    from kinlearn.learning import RegressionSpec

    reg = create_regressor("xcsf", RegressionSpec(1, 1, (-1.0,), (1.0,), seed=0))
    p0 = reg.learn_predict_one(np.array([0.3]), np.array([2.0]))
    assert p0.shape == (1,)
    # the covering RF starts with intercept = y, so its first prediction is the target
    np.testing.assert_allclose(p0, [2.0])
    with pytest.raises(ValueError):
        reg.learn_one(np.array([np.nan]), np.array([1.0]))


@pytest.mark.parametrize("damage, match", [
    (lambda s: s.pop("condensing"), "condensing"),
    (lambda s: s["radii"].__setitem__((0, 0), -0.1), "radii"),
    (lambda s: s["beta"].__setitem__((1, 0, 0), np.nan), "beta"),
    (lambda s: s["num"].__setitem__(2, 0), "num"),
    (lambda s: s.__setitem__("condensing", np.array(0.5)), "condensing"),
])
def test_a_damaged_state_is_refused_before_anything_is_restored(damage, match):
    _, spec, samples = _planar_samples(300, 7)
    a = create("xcsf", spec, n_max=300)
    for s in samples:
        a.learn(s)
    b = create("xcsf", spec, n_max=300)
    for s in samples[:100]:
        b.learn(s)
    before = b.get_state()
    state = {k: np.array(v, copy=True) for k, v in a.get_state().items()}
    damage(state)
    with pytest.raises(ValueError, match=match):
        b.set_state(state)
    after = b.get_state()
    assert set(after) == set(before)
    for k in before:
        np.testing.assert_array_equal(after[k], before[k], err_msg=k)


def test_a_state_that_fails_to_rebuild_leaves_the_learner_unchanged(monkeypatch):
    """A radius whose square underflows is refused; a failure while the shapes are rebuilt
    restores the learner as it was (population, RNG and GA mode)."""
    import kinlearn_xcsf.core as core

    robot = load_robot("planar2")
    spec = robot.spec(n_task=3, seed=5)
    samples = list(kinematic_stream(Kinematics(robot), spec, 300, seed=1))
    a, b = create("xcsf", spec, n_max=100), create("xcsf", spec, n_max=100)
    for s in samples:
        a.learn(s)
    for s in samples[:50]:
        b.learn(s)
    before = b.get_state()

    def unchanged():
        after = b.get_state()
        assert set(after) == set(before)
        for key, value in before.items():
            np.testing.assert_array_equal(after[key], value, err_msg=key)

    tiny = a.get_state()
    tiny["radii"] = tiny["radii"].copy()
    tiny["radii"][0, 0] = 1e-170
    with pytest.raises(ValueError, match="radii"):
        b.set_state(tiny)
    unchanged()
    real, calls = core.refresh_all_packed, []

    def fails_once(*args):
        calls.append(1)
        if len(calls) == 1:
            raise ZeroDivisionError("division by zero")
        return real(*args)

    monkeypatch.setattr(core, "refresh_all_packed", fails_once)
    with pytest.raises(ValueError, match="the learner is unchanged"):
        b.set_state(a.get_state())
    assert calls == [1, 1]   # the failed rebuild, then the rebuild of the state before
    unchanged()
