"""The RBFN regressor: constant/linear local models, RLS/gradient, and thesis Fig. 2.8."""

import numpy as np
import pytest
from kinlearn.learning import RegressionSpec, create_regressor
from kinlearn_rbfn import RbfnParams, RbfnRegressor
from kinlearn_rbfn.toy import toy_function, toy_samples

SPEC_1D = RegressionSpec(1, 1, (0.0,), (1.0,), 0)


def test_toy_function_and_samples():
    x, y = toy_samples()
    assert x.shape == (10,) and np.all(np.diff(x) > 0) and np.all((0 <= x) & (x < 1))
    np.testing.assert_allclose(y, np.sin(10 * np.exp(-2 * x)) * np.exp(-2 * x))
    grid = np.linspace(0, 1, 1001)
    assert -0.55 < toy_function(grid).min() < -0.54 and 0.79 < toy_function(grid).max() < 0.80


def test_constant_rls_neuron_holds_the_activity_weighted_mean():
    params = RbfnParams(grid=3, sigma=0.3, model="constant", delta=1e8, threshold=0.0)
    reg = RbfnRegressor(SPEC_1D, params)
    rng = np.random.default_rng(0)
    xs, ys = rng.uniform(0, 1, 300), rng.normal(size=300)
    for x, y in zip(xs, ys, strict=True):
        reg.learn_one(np.array([x]), np.array([y]))
    phi = np.exp(-((xs[:, None] - reg.grid.axis[None, :]) ** 2) / 0.09)
    np.testing.assert_allclose(reg.theta[:, 0, 0], phi.T @ ys / phi.sum(0), rtol=1e-6)


@pytest.mark.parametrize("trainer", ["rls", "gradient"])
def test_linear_local_models_reproduce_a_plane(trainer):
    spec = RegressionSpec(2, 2, (-1.0, 0.0), (1.0, 2.0), 0)
    reg = create_regressor("rbfn", spec, grid=4, sigma=0.3, model="linear", trainer=trainer,
                           learning_rate=0.5)
    rng = np.random.default_rng(1)
    A = np.array([[0.5, -1.0], [2.0, 0.3]])
    for x in rng.uniform((-1, 0), (1, 2), size=(3000, 2)):
        reg.learn_one(x, A @ x + 0.1)
    for x in rng.uniform((-0.9, 0.1), (0.9, 1.9), size=(20, 2)):
        np.testing.assert_allclose(reg.predict_one(x), A @ x + 0.1, atol=1e-3 if trainer == "rls"
                                   else 2e-2)


def test_state_round_trip_continues_identically_and_bad_states_are_refused():
    rng = np.random.default_rng(4)
    spec = RegressionSpec(2, 1, (0.0, 0.0), (1.0, 1.0), 0)
    X = rng.uniform(0, 1, (400, 2))
    y = np.sin(4 * X[:, :1]) + X[:, 1:]
    a = RbfnRegressor(spec, RbfnParams(grid=5, sigma=0.2))
    for x, t in zip(X[:200], y[:200]):
        a.learn_one(x, t)
    b = RbfnRegressor(spec, RbfnParams(grid=5, sigma=0.2))
    b.set_state(a.get_state())
    for x, t in zip(X[200:], y[200:]):
        a.learn_one(x, t)
        b.learn_one(x, t)
    for x in X[:20]:
        np.testing.assert_array_equal(a.predict_one(x), b.predict_one(x))
    before = b.get_state()
    other = RbfnRegressor(spec, RbfnParams(grid=4, sigma=0.2)).get_state()
    with pytest.raises(ValueError, match="'theta' has shape"):
        b.set_state(other)
    with pytest.raises(ValueError, match="lacks 'P'"):
        b.set_state({"theta": before["theta"]})
    bad = dict(before, P=np.full_like(before["P"], np.nan))
    with pytest.raises(ValueError, match="non-finite"):
        b.set_state(bad)
    for key, value in b.get_state().items():  # a refused state leaves the model unchanged
        np.testing.assert_array_equal(value, before[key])
