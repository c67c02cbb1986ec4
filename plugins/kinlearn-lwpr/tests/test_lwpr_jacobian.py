"""Analytic Jacobians against finite differences, and the first-order mode's linearity."""

import numpy as np
import pytest
from kinlearn.learning import RegressionSpec, Sample
from kinlearn_lwpr import LwprJacobian, LwprParams, LwprRegressor


def _trained(robot, samples, **params):
    learner = LwprJacobian(robot.spec(3, 0), LwprParams(**params))
    learner.learn_many(samples)
    return learner


@pytest.mark.parametrize("params", [
    {"init_D": 200.0, "cutoff": 0.0},
    {"init_D": 200.0, "cutoff": 0.0, "diag_only": False},
    {"init_D": 200.0, "cutoff": 0.0, "diag_only": False, "meta": True},
    {"init_D": 200.0, "cutoff": 0.0, "kernel": "bisquare"},
    {"init_D": 200.0, "cutoff": 0.0, "min_D": 190.0},  # 15 of 27 RFs end at the bound
], ids=["diag", "full", "full-meta", "bisquare", "min_D"])
def test_zeroth_order_jacobian_is_the_derivative_of_the_prediction(planar2_samples, params,
                                                                    fd_jacobian):
    robot, samples = planar2_samples
    learner = _trained(robot, samples, **params)
    assert learner.n_rfs > 5  # several overlapping RFs: the weights' derivative matters
    rng = np.random.default_rng(0)
    for q in rng.uniform(robot.lower * 0.4, robot.upper * 0.4, size=(10, 2)):
        J = learner.jacobian(q)
        J_fd = fd_jacobian(lambda p: learner.predict(p)[0], q)
        np.testing.assert_allclose(J, J_fd, rtol=1e-5, atol=1e-7)


def test_weights_derivative_is_part_of_the_jacobian(planar2_samples):
    """Dropping the weights' derivative (mean of the local slopes) gives another matrix."""
    robot, samples = planar2_samples
    learner = _trained(robot, samples, init_D=200.0, cutoff=0.0)
    q = np.array([0.3, -0.4])
    z = learner.norm.inputs(q)
    slopes_only = learner.norm.denormalize_jacobian(learner.model.slopes(z).copy())
    assert np.linalg.norm(slopes_only - learner.jacobian(q)) > 1e-3


def test_slopes_jacobian_is_the_weighted_mean_of_the_local_slopes(planar2_samples):
    """``zeroth_jacobian="slopes"``: sum_k w_k b_k / sum_k w_k, recomputed here from the RFs."""
    from kinlearn_lwpr.layout import K_CENTER, K_DDIAG, SLOPE, TRUST

    robot, samples = planar2_samples
    full = _trained(robot, samples, init_D=200.0, cutoff=0.0)
    slopes = _trained(robot, samples, init_D=200.0, cutoff=0.0, zeroth_jacobian="slopes")
    st = full.model.store
    for q in (np.array([0.3, -0.4]), np.array([-0.5, 0.2])):
        z = full.norm.inputs(q)
        full.model.slopes(z)  # the compiled query refreshes every active RF's slope
        Jz = np.zeros((3, 2))
        for d in range(3):
            n_rf = full.model.rfs_per_output[d]
            c, dd = st.kern[d, K_CENTER, :, :n_rf], st.kern[d, K_DDIAG, :, :n_rf]
            w = np.exp(-0.5 * np.sum(dd * (z[:, None] - c) ** 2, axis=0))
            w *= st.scal[d, :n_rf, TRUST] != 0
            Jz[d] = w @ st.rfvec[d, :n_rf, SLOPE, :] / w.sum()
        expected = full.norm.denormalize_jacobian(Jz)
        np.testing.assert_allclose(slopes.jacobian(q), expected, rtol=1e-9, atol=1e-12)
        assert np.linalg.norm(slopes.jacobian(q) - full.jacobian(q)) > 1e-3


@pytest.mark.parametrize("cutoff_mode,cutoff", [("absolute", 0.0), ("absolute", 0.05),
                                               ("relative", 0.05)])
@pytest.mark.parametrize("scale", [0.5, 0.25, 2.0])
def test_slopes_D_scale_weights_the_slopes_by_the_scaled_kernel(planar2_samples, cutoff_mode,
                                                                cutoff, scale):
    """w_k = exp(-d_k scale / 2) over the RFs above the cutoff of those weights, recomputed here.

    Relative: the RFs with w_k > cutoff * w_t, w_t the scaled weight of the nearest trustworthy
    RF; absolute: w_k > cutoff.
    """
    from kinlearn_lwpr.layout import K_CENTER, K_DDIAG, SLOPE, TRUST

    robot, samples = planar2_samples
    kw = {"init_D": 200.0, "cutoff": cutoff, "cutoff_mode": cutoff_mode,
          "zeroth_jacobian": "slopes"}
    own = _trained(robot, samples, **kw)
    scaled = _trained(robot, samples, **kw, slopes_D_scale=scale)
    st = own.model.store
    rng = np.random.default_rng(3)
    differ = []
    for q in rng.uniform(robot.lower * 0.6, robot.upper * 0.6, size=(8, 2)):
        z = own.norm.inputs(q)
        own.model.slopes(z, 0.1)  # a wide query refreshes the slope of every RF it weights
        Jz = np.zeros((3, 2))
        for d in range(3):
            n_rf = own.model.rfs_per_output[d]
            c, dd = st.kern[d, K_CENTER, :, :n_rf], st.kern[d, K_DDIAG, :, :n_rf]
            w = np.exp(-0.5 * scale * np.sum(dd * (z[:, None] - c) ** 2, axis=0))
            trust = st.scal[d, :n_rf, TRUST] != 0
            floor = cutoff * (w[trust].max() if cutoff_mode == "relative" else 1.0)
            w = np.where(trust & (w > floor), w, 0.0)
            Jz[d] = w @ st.rfvec[d, :n_rf, SLOPE, :] / w.sum()
        np.testing.assert_allclose(scaled.jacobian(q), own.norm.denormalize_jacobian(Jz),
                                   rtol=1e-9, atol=1e-12)
        differ.append(np.linalg.norm(scaled.jacobian(q) - own.jacobian(q)))
    assert max(differ) > 1e-4  # (where one RF alone passes the cutoff, both are its slope)


@pytest.mark.parametrize("diag_only", [True, False], ids=["diag", "full-metric"])
@pytest.mark.parametrize("mode", ["zeroth", "first"])
def test_slopes_D_scale_equals_the_same_model_with_every_D_scaled(planar2_samples, diag_only,
                                                                  mode):
    """J with slopes_D_scale a is J of a twin whose stored D (and M, by sqrt(a)) is a times D."""
    from kinlearn_lwpr.layout import D_METRIC, K_DDIAG, M_CHOL

    robot, samples = planar2_samples
    a = 0.5
    kw = {"init_D": 200.0, "cutoff": 0.001, "cutoff_mode": "relative", "diag_only": diag_only,
          "mode": mode, "zeroth_jacobian": "slopes"}
    learner = _trained(robot, samples, **kw)
    state = learner.get_state()
    twin_state = {k: v.copy() for k, v in state.items()}
    twin_state["kern"][:, :, K_DDIAG] *= a
    twin_state["metric"][:, :, M_CHOL] *= np.sqrt(a)
    twin_state["metric"][:, :, D_METRIC] *= a
    twin = LwprJacobian(robot.spec(3, 0), LwprParams(**kw))
    twin.set_state(twin_state)
    scaled = LwprJacobian(robot.spec(3, 0), LwprParams(**kw, slopes_D_scale=a))
    scaled.set_state(state)
    rng = np.random.default_rng(4)
    for q in rng.uniform(robot.lower * 0.6, robot.upper * 0.6, size=(8, 2)):
        np.testing.assert_allclose(scaled.jacobian(q), twin.jacobian(q), rtol=1e-9, atol=1e-12)
    assert np.linalg.norm(scaled.jacobian(q) - learner.jacobian(q)) > 1e-4


def test_slopes_D_scale_is_read_at_every_query(planar2_samples):
    """Setting it on a trained learner changes J and nothing else; 1 gives J back bit for bit."""
    import dataclasses

    robot, samples = planar2_samples
    learner = _trained(robot, samples, init_D=200.0, cutoff=0.001, cutoff_mode="relative",
                       zeroth_jacobian="slopes")
    q = np.array([0.2, -0.3])
    J1, x1 = learner.jacobian(q).copy(), learner.predict(q)[0].copy()
    learner.params = dataclasses.replace(learner.params, slopes_D_scale=0.5)
    assert np.linalg.norm(learner.jacobian(q) - J1) > 1e-4
    np.testing.assert_array_equal(learner.predict(q)[0], x1)
    learner.params = dataclasses.replace(learner.params, slopes_D_scale=1.0)
    np.testing.assert_array_equal(learner.jacobian(q), J1)


def test_jacobian_at_the_last_learned_point_matches_a_full_scan(planar2_samples):
    robot, samples = planar2_samples
    learner = _trained(robot, samples[:2000], init_D=200.0)
    for s in samples[2000:2100]:
        learner.learn(s)
        cached = learner.jacobian(s.q)
        learner.model.work.invalidate()
        np.testing.assert_array_equal(cached, learner.jacobian(s.q))


def test_first_order_predicts_linear_velocities(planar2_samples):
    robot, samples = planar2_samples
    learner = _trained(robot, samples, init_D=200.0, mode="first")
    rng = np.random.default_rng(1)
    q = np.array([0.2, 0.5])
    J = learner.jacobian(q)
    for dq in rng.normal(size=(5, 2)):
        dx, conf = learner.predict(q, dq)
        np.testing.assert_allclose(dx, J @ dq, rtol=1e-9, atol=1e-12)
        assert np.all(np.isfinite(conf))


def test_first_order_learns_planar2(planar2_samples):
    """Against Pinocchio, with the conformance kit's planar2 bound (measured median: 0.10)."""
    from kinlearn.kinematics import Kinematics
    from kinlearn.testing import relative_error

    robot, samples = planar2_samples
    learner = _trained(robot, samples, init_D=1000.0, mode="first")
    kin = Kinematics(robot)
    rng = np.random.default_rng(2)
    errs = [relative_error(learner.jacobian(q), kin.jacobian(q))
            for q in rng.uniform(robot.lower * 0.4, robot.upper * 0.4, size=(100, 2))]
    assert np.median(errs) < 0.2, np.median(errs)


def test_first_order_skips_still_samples(planar2_samples):
    robot, samples = planar2_samples
    learner = LwprJacobian(robot.spec(3, 0), LwprParams(mode="first"))
    s = samples[0]
    learner.learn(Sample(q=s.q, dq=np.zeros(2), x=s.x, dx=np.zeros(3)))
    assert learner.n_rfs == 0
    learner.learn(s)
    assert learner.n_rfs == 1


def test_regressor_gradient_matches_finite_differences(fd_jacobian):
    rng = np.random.default_rng(4)
    reg = LwprRegressor(RegressionSpec(2, 1), LwprParams(init_D=20.0, cutoff=0.0))
    X = rng.uniform(-1, 1, size=(3000, 2))
    reg.learn_many(X, np.sin(2 * X[:, :1]) * X[:, 1:])
    for x in rng.uniform(-0.8, 0.8, size=(5, 2)):
        np.testing.assert_allclose(reg.gradient(x), fd_jacobian(reg.predict_one, x),
                                   rtol=1e-5, atol=1e-7)
