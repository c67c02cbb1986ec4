"""The min_D lower bound on the distance metric's diagonal (beyond the LWPR library)."""

import numpy as np
import pytest
from kinlearn.errors import ConfigError
from kinlearn.learning import RegressionSpec
from kinlearn.robots import load_robot
from kinlearn_lwpr import LwprJacobian, LwprParams, LwprRegressor
from kinlearn_lwpr import layout as L
from kinlearn_lwpr.distance_metric import bound_metric, metric_from_cholesky
from kinlearn_lwpr.model import LwprModel

_BOX = RegressionSpec(2, 1, (-1.0, -1.0), (1.0, 1.0))
_BOUND = 0.25  # min_D = 1 on a range of 2: D_ii >= 1 / 2^2


def _linear_stream_metric(**params):
    """D_ii of every RF after 50 k noisy samples of y = x0 / 2 on [-1, 1]^2.

    The output is linear, so both the leave-one-out term (more data, no bias) and the
    penalty favour wider RFs: the library rule shrinks D without limit.
    """
    rng = np.random.default_rng(0)
    reg = LwprRegressor(_BOX, LwprParams(init_D=25.0, penalty=1e-2, **params))
    X = rng.uniform(-1, 1, size=(50_000, 2))
    reg.learn_many(X, 0.5 * X[:, :1] + rng.normal(scale=0.05, size=(50_000, 1)))
    st = reg.model.store
    return st.metric[0, :st.count[0], L.D_METRIC, :2], st.kern[0, L.K_DDIAG, :, :st.count[0]].T


@pytest.mark.parametrize("diag_only", [True, False], ids=["diag", "full"])
def test_min_D_holds_where_the_library_rule_lets_the_metric_collapse(diag_only):
    free, _ = _linear_stream_metric(diag_only=diag_only)
    assert free.min() < 0.5 * _BOUND  # measured 0.064: the library rule does collapse D
    bounded, scan = _linear_stream_metric(diag_only=diag_only, min_D=1.0)
    assert bounded.min() >= _BOUND * (1 - 1e-12)
    np.testing.assert_array_equal(scan, bounded)  # the activation scan sees the same D


def test_bound_metric_scales_columns_of_M():
    """D -> S D S: D_ii raised to its bound, the others and the correlations kept."""
    n = 4
    rng = np.random.default_rng(1)
    M = np.triu(rng.normal(size=(n, n)))
    D = M.T @ M
    lo = np.array([0.0, 2.0 * D[1, 1], 0.5 * D[2, 2], 3.0 * D[3, 3]])
    pos = [(i, i) for i in range(n)] + [(i, j) for i in range(n) for j in range(i + 1, n)]
    metric = np.zeros((1, 1, L.N_METRIC, len(pos)))
    metric[0, 0, L.M_CHOL] = [M[i, j] for i, j in pos]
    assert bound_metric(metric, 0, 0, lo, False, n)
    metric_from_cholesky(metric, 0, 0, False, n)
    D2 = np.zeros((n, n))
    for t, (i, j) in enumerate(pos):
        D2[i, j] = D2[j, i] = metric[0, 0, L.D_METRIC, t]
    s = np.sqrt(np.maximum(1.0, lo / np.diag(D)))
    np.testing.assert_allclose(D2, D * np.outer(s, s), rtol=1e-12)
    np.testing.assert_allclose(np.diag(D2), np.maximum(np.diag(D), lo), rtol=1e-12)
    assert not bound_metric(metric, 0, 0, lo * (1 - 1e-9), False, n)  # already inside


def _model_with_collapsed_neighbour(min_D):
    """One trustworthy RF at (0.5, 0.5) whose D_11 is set to 1e-8 (as in a model trained
    without the bound), then a sample where a new RF is made from its metric."""
    m = LwprModel(2, 1, LwprParams(init_D=25.0, min_D=min_D, update_D=False))
    rng = np.random.default_rng(0)
    for z in 0.5 + 0.05 * rng.normal(size=(300, 2)):
        m.update(z, z, np.array([z[0] ** 2]))
    st = m.store
    st.metric[0, 0, L.M_CHOL, 1] = 1e-4
    st.metric[0, 0, L.D_METRIC, 1] = 1e-8
    st.kern[0, L.K_DDIAG, 1, 0] = 1e-8
    m.work.invalidate()
    z = np.array([0.5 + np.sqrt(2 * np.log(20.0) / 25.0), 0.5])
    out = m.update(z, z, np.array([0.0]))
    assert 0.01 < out[0, 1] <= 0.1 and st.count[0] == 2 and st.scal[0, 0, L.TRUST] == 1.0
    return st.metric[0, 1, L.D_METRIC, :2], st.kern[0, L.K_DDIAG, :, 1]


def test_a_new_rf_does_not_inherit_a_collapsed_metric():
    copied, _ = _model_with_collapsed_neighbour(0.0)
    np.testing.assert_array_equal(copied, [25.0, 1e-8])  # the library copies it as it is
    clamped, scan = _model_with_collapsed_neighbour(4.0)
    np.testing.assert_allclose(clamped, [25.0, 4.0], rtol=1e-12)
    np.testing.assert_array_equal(scan, clamped)


def test_min_D_is_relative_to_the_joint_ranges():
    robot = load_robot("arm7")
    span = np.asarray(robot.upper) - np.asarray(robot.lower)
    rad = LwprJacobian(robot.spec(3, 0), LwprParams(init_D=20.0, joint_units="rad", min_D=1.0))
    np.testing.assert_allclose(rad.model.init[L.INIT_MIN_D, :7], 1.0 / span**2, rtol=1e-12)
    unit = LwprJacobian(robot.spec(3, 0), LwprParams(min_D=1.0, norm_in=(0.5,)))
    np.testing.assert_allclose(unit.model.init[L.INIT_MIN_D, :7], 0.25, rtol=1e-12)
    off = LwprJacobian(robot.spec(3, 0), LwprParams())
    np.testing.assert_array_equal(off.model.init[L.INIT_MIN_D], 0.0)


def test_an_initial_metric_below_the_bound_is_a_config_error():
    with pytest.raises(ConfigError) as exc:
        LwprRegressor(_BOX, LwprParams(init_D=0.1, min_D=1.0))
    assert "min_D" in str(exc.value)
