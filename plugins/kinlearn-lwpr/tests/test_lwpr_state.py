"""get_state / set_state: exact round trip, growth, and bad states."""

import numpy as np
import pytest
from kinlearn_lwpr import LwprJacobian, LwprParams


def test_round_trip_continues_identically(planar2_samples):
    robot, samples = planar2_samples
    spec = robot.spec(3, 0)
    a = LwprJacobian(spec, LwprParams(init_D=400.0))
    a.learn_many(samples[:1000])
    b = LwprJacobian(spec, LwprParams(init_D=400.0))
    b.set_state(a.get_state())
    assert b.rfs_per_output == a.rfs_per_output and a.n_rfs > 10
    restored = b.model.store.capacity  # exactly the RFs in use
    for s in samples[1000:3000]:
        a.learn(s)
        b.learn(s)
    assert b.model.store.capacity > restored
    for s in samples[:20]:
        np.testing.assert_array_equal(a.jacobian(s.q), b.jacobian(s.q))
        np.testing.assert_array_equal(a.predict(s.q)[0], b.predict(s.q)[0])


def test_state_holds_only_numeric_arrays(planar2_samples):
    robot, samples = planar2_samples
    a = LwprJacobian(robot.spec(3, 0), LwprParams())
    a.learn_many(samples[:50])
    for key, value in a.get_state().items():
        assert isinstance(value, np.ndarray) and value.dtype != object, key


def test_foreign_state_is_rejected(planar2_samples):
    robot, samples = planar2_samples
    a = LwprJacobian(robot.spec(3, 0), LwprParams())
    a.learn_many(samples[:50])
    state = a.get_state()
    other = LwprJacobian(robot.spec(2, 0), LwprParams())
    with pytest.raises(ValueError, match="shape"):
        other.set_state(state)
    broken = dict(state)
    del broken["proj"]
    with pytest.raises(ValueError, match="proj"):
        a.set_state(broken)


def test_regressor_state_round_trip_continues_identically():
    from kinlearn.learning import RegressionSpec
    from kinlearn_lwpr.regressor import LwprRegressor

    rng = np.random.default_rng(3)
    X = rng.uniform(-1, 1, (1500, 2))
    y = np.sin(3 * X[:, :1]) * X[:, 1:]
    spec = RegressionSpec(2, 1, (-1.0, -1.0), (1.0, 1.0))
    a = LwprRegressor(spec, LwprParams(init_D=25.0))
    for x, t in zip(X[:1000], y[:1000]):
        a.learn_one(x, t)
    b = LwprRegressor(spec, LwprParams(init_D=25.0))
    b.set_state(a.get_state())
    assert b.rfs_per_output == a.rfs_per_output and a.n_rfs > 5
    for x, t in zip(X[1000:], y[1000:]):
        a.learn_one(x, t)
        b.learn_one(x, t)
    for x in X[:30]:
        np.testing.assert_array_equal(a.predict_one(x), b.predict_one(x))


def test_a_non_finite_state_is_refused_and_the_model_kept(planar2_samples):
    robot, samples = planar2_samples
    a = LwprJacobian(robot.spec(3, 0), LwprParams())
    a.learn_many(samples[:300])
    good = a.get_state()
    bad = {k: np.array(v, copy=True) for k, v in good.items()}
    bad["proj"].reshape(-1)[0] = np.nan
    with pytest.raises(ValueError, match=r"\['proj'\] hold non-finite"):
        a.set_state(bad)
    for k, v in a.get_state().items():
        np.testing.assert_array_equal(v, good[k])


@pytest.mark.parametrize("key, value, match", [
    ("n_pruned", np.zeros(2, dtype=np.int64), "n_pruned"),
    ("stats", np.zeros(5), "stats"),
])
def test_a_state_with_bad_counters_is_refused_before_anything_is_restored(
        planar2_samples, key, value, match):
    robot, samples = planar2_samples
    a = LwprJacobian(robot.spec(3, 0), LwprParams())
    a.learn_many(samples[:300])
    b = LwprJacobian(robot.spec(3, 0), LwprParams())
    b.learn_many(samples[:50])
    before = b.get_state()
    bad = {k: np.array(v, copy=True) for k, v in a.get_state().items()}
    bad[key] = value
    with pytest.raises(ValueError, match=match):
        b.set_state(bad)
    for k, v in b.get_state().items():
        np.testing.assert_array_equal(v, before[k], err_msg=k)
