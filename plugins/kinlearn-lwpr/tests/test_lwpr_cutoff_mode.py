"""Queries off the trained region: ``cutoff_mode`` "absolute" (the library) against "relative"."""

import numpy as np
import pytest
from kinlearn.errors import ConfigError
from kinlearn.kinematics import Kinematics
from kinlearn.testing import relative_error
from kinlearn_lwpr import LwprJacobian, LwprParams
from kinlearn_lwpr import layout as L


def _learner(robot, state=None, **params):
    learner = LwprJacobian(robot.spec(3, 0), LwprParams(**{"init_D": 4000.0, **params}))
    if state is not None:
        learner.set_state(state)
    return learner


def _rim(robot, n=20):
    """Postures just outside the samples' region (the inner half of the joint box)."""
    rng = np.random.default_rng(5)
    return [s * rng.uniform(0.55, 0.65, size=2) * np.where(s > 0, robot.upper, -robot.lower)
            for s in rng.choice([-1.0, 1.0], size=(n, 2))]


@pytest.fixture(scope="module")
def trained(planar2_samples):
    """Narrow RFs (init_D 4000) on planar2's inner half: the rim has no RF above 0.001."""
    robot, samples = planar2_samples
    learner = _learner(robot)
    learner.learn_many(samples)
    return robot, learner.get_state()


@pytest.mark.parametrize("mode", ["zeroth", "first"])
def test_absolute_leaves_holes_that_relative_fills(trained, mode, planar2_samples):
    robot, state = trained
    if mode == "zeroth":
        absolute = _learner(robot, state)
    else:
        absolute = _learner(robot, mode=mode)
        absolute.learn_many(planar2_samples[1])
    relative = _learner(robot, absolute.get_state(), mode=mode, cutoff_mode="relative")
    kin = Kinematics(robot)
    errs = []
    for q in _rim(robot):
        if np.all(absolute.jacobian(q) == 0.0):      # no RF above the cutoff
            J = relative.jacobian(q)
            assert np.all(np.isfinite(J)) and np.linalg.norm(J) > 0
            errs.append(relative_error(J, kin.jacobian(q)))
    assert len(errs) >= 10, len(errs)
    # a zero Jacobian has relative error 1; the nearest RFs' points the right way
    assert np.median(errs) < 0.7, np.median(errs)


def test_relative_jacobian_is_the_derivative_of_its_prediction_off_the_support(trained,
                                                                              fd_jacobian):
    robot, state = trained
    relative = _learner(robot, state, cutoff_mode="relative")
    for q in _rim(robot, 10):
        J_fd = fd_jacobian(lambda p: relative.predict(p)[0], q)
        np.testing.assert_allclose(relative.jacobian(q), J_fd, rtol=1e-5, atol=1e-7)


def test_relative_is_the_absolute_rule_at_cutoff_times_the_best_trustworthy_activation(
        trained):
    """Row d at z equals the library rule with cutoff = 0.001 * w_t(d, z), inside and out."""
    robot, state = trained
    relative = _learner(robot, state, cutoff_mode="relative")
    st = relative.model.store
    rng = np.random.default_rng(6)
    inside = list(rng.uniform(robot.lower * 0.4, robot.upper * 0.4, size=(5, 2)))
    for q in inside + _rim(robot, 5):
        z = relative.norm.inputs(q)
        J = relative.jacobian(q).copy()
        y = relative.predict(q)[0].copy()
        for d in range(3):
            c = st.kern[d, L.K_CENTER, :, :st.count[d]]
            D = st.kern[d, L.K_DDIAG, :, :st.count[d]]
            dist = np.sum(D * (z[:, None] - c) ** 2, axis=0)
            trust = st.scal[d, :st.count[d], L.TRUST] != 0
            w_t = np.exp(-0.5 * dist[trust].min())
            ref = _learner(robot, state, cutoff=0.001 * w_t)
            np.testing.assert_allclose(J[d], ref.jacobian(q)[d], rtol=1e-9, atol=1e-12)
            np.testing.assert_allclose(y[d], ref.predict(q)[0][d], rtol=1e-9, atol=1e-12)


def test_unknown_mode_is_a_clear_error():
    with pytest.raises(ConfigError, match="cutoff_mode.*'absolute' or 'relative'"):
        LwprParams(cutoff_mode="nearest")
