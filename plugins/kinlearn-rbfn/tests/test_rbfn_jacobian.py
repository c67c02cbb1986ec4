"""The RBFN Jacobian learner: formula, backends, learning on arm7, parameters and state."""

import itertools

import numpy as np
import pytest
from kinlearn.errors import ConfigError
from kinlearn.kinematics import Kinematics
from kinlearn.learning import Sample, create
from kinlearn.robots import load_robot
from kinlearn.testing import relative_error

ARM7 = load_robot("arm7")
KIN = Kinematics(ARM7)
SPEC = ARM7.spec(n_task=3, seed=0)


def _inner(n, seed):
    rng = np.random.default_rng(seed)
    margin = 0.1 * (ARM7.upper - ARM7.lower)
    return rng.uniform(ARM7.lower + margin, ARM7.upper - margin, size=(n, 7))


def _stream(n, seed):
    rng = np.random.default_rng(seed + 1000)
    out = []
    for q in _inner(n, seed):
        dq = rng.normal(scale=0.3, size=7)
        x, J = KIN.position_jacobian(q)
        out.append(Sample(q=q, dq=dq, x=x, dx=J @ dq))
    return out


SAMPLES = _stream(2000, seed=1)


def test_thesis_network_has_2187_neurons_and_the_thesis_defaults():
    learner = create("rbfn", SPEC)
    assert learner.n_rfs == 3**7 == 2187
    p = learner.params
    assert (p.grid, p.sigma, p.placement, p.delta, p.forgetting, p.threshold) == \
        (3, 0.25, "cell", 1000.0, 1.0, 1e-3)


def test_jacobian_is_the_activity_weighted_mean_of_the_local_models():
    learner = create("rbfn", SPEC)
    learner.learn_many(SAMPLES[:300])
    beta = learner.get_state()["beta"]
    axis = (np.arange(3) + 0.5) / 3
    C = np.array(list(itertools.product(axis, repeat=7)))
    for q in _inner(5, seed=2):
        qn = SPEC.normalize(q)
        phi = np.exp(-np.sum((C - qn) ** 2, axis=1) / 0.25**2)
        phi[phi < 1e-3] = 0.0
        J = np.einsum("r,rdk->kd", phi, beta) / phi.sum()
        np.testing.assert_allclose(learner.jacobian(q), J, rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("backend", ["numba", "numpy"])
def test_min_experience_leaves_inexperienced_neurons_out_of_the_mean(backend):
    learner = create("rbfn", SPEC, min_experience=40, backend=backend)
    learner.learn_many(SAMPLES[:300])
    state = learner.get_state()
    beta, counts = state["beta"], state["counts"]
    axis = (np.arange(3) + 0.5) / 3
    C = np.array(list(itertools.product(axis, repeat=7)))
    mixed = 0
    for q in _inner(40, seed=2):
        qn = SPEC.normalize(q)
        phi = np.exp(-np.sum((C - qn) ** 2, axis=1) / 0.25**2)
        phi[phi < 1e-3] = 0.0
        keep = (phi > 0) & (counts >= 40)
        if keep.any():                   # the experienced active neurons only
            mixed += bool(((phi > 0) & (counts < 40)).any())
            phi = np.where(keep, phi, 0.0)
        J = np.einsum("r,rdk->kd", phi, beta) / phi.sum()
        np.testing.assert_allclose(learner.jacobian(q), J, rtol=1e-10, atol=1e-12)
    assert mixed >= 10       # the postures do mix experienced and inexperienced active neurons


def test_min_experience_minus_one_means_2n_and_bad_values_are_named():
    assert create("rbfn", SPEC, min_experience=-1).params.experience_for(7) == 14
    with pytest.raises(ConfigError, match="min_experience"):
        create("rbfn", SPEC, min_experience=-2)
    with pytest.raises(ConfigError, match="min_experience"):
        create("rbfn", SPEC, min_experience=2.5)


@pytest.mark.parametrize("params", [
    {},
    {"weighting": "normalized", "placement": "edge"},
    {"forgetting": 0.98},
    {"trainer": "gradient", "learning_rate": 0.3},
    {"trainer": "gradient", "error": "global"},
    {"trainer": "gradient", "error": "global", "normalized": False},
], ids=lambda p: ",".join(f"{k}={v}" for k, v in p.items()) or "thesis")
def test_numba_and_numpy_backends_agree(params):
    a = create("rbfn", SPEC, **params)
    b = create("rbfn", SPEC, backend="numpy", **params)
    a.learn_many(SAMPLES[:150])
    for s in SAMPLES[:150]:
        b.learn(s)
    sa, sb = a.get_state(), b.get_state()
    np.testing.assert_array_equal(sa["counts"], sb["counts"])
    np.testing.assert_allclose(sa["beta"], sb["beta"], rtol=1e-7, atol=1e-9)
    for q in _inner(10, seed=3):
        np.testing.assert_allclose(a.jacobian(q), b.jacobian(q), rtol=1e-7, atol=1e-9)


def test_learn_many_equals_learning_one_by_one():
    a, b = create("rbfn", SPEC), create("rbfn", SPEC)
    a.learn_many(SAMPLES[:200])
    for s in SAMPLES[:200]:
        b.learn(s)
    for key, value in a.get_state().items():
        np.testing.assert_array_equal(value, b.get_state()[key], err_msg=key)


def test_learns_the_arm7_jacobian():
    """Measured: mean relative error 0.56 after 500 and 0.50 after 2000 uniform samples."""
    learner = create("rbfn", SPEC)
    tests = _inner(100, seed=4)

    def err():
        return np.mean([relative_error(learner.jacobian(q), KIN.jacobian(q)) for q in tests])

    learner.learn_many(SAMPLES[:500])
    e500 = err()
    learner.learn_many(SAMPLES[500:])
    e2000 = err()
    assert e2000 < e500 < 0.62
    assert e2000 < 0.55
    assert 200 < learner.impl.mean_active < 290


def test_zero_velocity_samples_are_skipped():
    learner = create("rbfn", SPEC)
    s = SAMPLES[0]
    learner.learn(Sample(q=s.q, dq=np.zeros(7), x=s.x, dx=np.zeros(3)))
    assert learner.impl.n_samples == 0 and not learner.get_state()["counts"].any()


def test_without_active_neurons_the_nearest_neuron_answers():
    learner = create("rbfn", SPEC, sigma=0.01)
    learner.learn_many(SAMPLES[:50])   # nothing is learned: no neuron reaches 1e-3
    assert learner.impl.n_samples == 0
    beta = np.random.default_rng(5).normal(size=(2187, 7, 3))
    state = learner.get_state()
    learner.set_state({**state, "beta": beta})
    q = SAMPLES[0].q
    r = int(np.ravel_multi_index(tuple(np.floor(SPEC.normalize(q) * 3).astype(int)), (3,) * 7))
    np.testing.assert_array_equal(learner.jacobian(q), beta[r].T)


@pytest.mark.parametrize("params,field", [
    ({"model": "constant"}, "model"),
    ({"trainer": "rls", "error": "global"}, "error"),
    ({"trainer": "gradient", "normalized": False}, "normalized"),
    ({"sigma": 0.0}, "sigma"),
    ({"grid": 0}, "grid"),
    ({"forgetting": 1.5}, "forgetting"),
    ({"placement": "corner"}, "placement"),
    ({"sigmaa": 0.3}, "sigma"),
])
def test_bad_parameters_raise_config_errors_naming_the_field(params, field):
    with pytest.raises(ConfigError, match=field):
        create("rbfn", SPEC, **params)


def test_set_state_rejects_a_state_of_another_network():
    small = create("rbfn", SPEC, grid=2)
    big = create("rbfn", SPEC)
    with pytest.raises(ValueError, match="shape"):
        big.set_state(small.get_state())
    with pytest.raises(ValueError, match="lacks"):
        big.set_state({"beta": big.get_state()["beta"]})
