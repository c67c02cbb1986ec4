"""Distance metric: derivatives of w and of the penalty with respect to M, and the update."""

import numpy as np
import pytest
from kinlearn.learning import RegressionSpec
from kinlearn_lwpr import LwprParams, LwprRegressor
from kinlearn_lwpr.distance_metric import metric_derivatives
from kinlearn_lwpr.layout import ALPHA, D_METRIC, M_CHOL, N_METRIC


def _packed(A):
    """Upper triangle of A packed with the diagonal first (kernel.tri)."""
    n = A.shape[0]
    return np.concatenate([np.diag(A), [A[i, j] for i in range(n) for j in range(i + 1, n)]])


def _positions(n):
    return [(i, i) for i in range(n)] + [(i, j) for i in range(n) for j in range(i + 1, n)]


def _w(M, dx):
    return np.exp(-0.5 * np.sum((M @ dx) ** 2))


def _j2(M, gamma):
    return gamma * np.sum((M.T @ M) ** 2)


@pytest.mark.parametrize("diag_only", [True, False], ids=["diag", "full"])
def test_metric_derivatives_match_finite_differences(diag_only):
    n = 4
    rng = np.random.default_rng(0)
    M = np.diag(rng.uniform(1, 3, n))
    if not diag_only:
        M += np.triu(rng.normal(scale=0.5, size=(n, n)), 1)
    dx = rng.normal(scale=0.3, size=n)
    gamma = 0.01
    metric = np.zeros((1, 1, N_METRIC, n * (n + 1) // 2))
    metric[0, 0, M_CHOL] = _packed(M)
    metric[0, 0, D_METRIC] = _packed(M.T @ M)
    w = _w(M, dx)
    out = [np.zeros(n * (n + 1) // 2) for _ in range(4)]
    metric_derivatives(metric, 0, 0, dx, -0.5 * w, 0.25 * w, diag_only, gamma, True, *out, n)
    dwdM, dJ2dM, ddwdMdM, ddJ2dMdM = out
    # steps: the first difference's error is ~h^2 + eps/h, the second's ~h^2 + eps/h^2, so the
    # second takes a larger step (with h = 1e-5 its rounding alone is ~1e-6 relative to w,
    # which the last bits of a CPU's SIMD sums decide)
    h1, h2 = 1e-5, 1e-4
    elements = _positions(n)[:n] if diag_only else _positions(n)
    for t, (i, j) in enumerate(elements):
        E = np.zeros((n, n))
        E[i, j] = 1.0
        for f, first, second in ((lambda A: _w(A, dx), dwdM, ddwdMdM),
                                 (lambda A: _j2(A, gamma), dJ2dM, ddJ2dMdM)):
            fp, fm = f(M + h1 * E), f(M - h1 * E)
            assert np.isclose(first[t], (fp - fm) / (2 * h1), rtol=1e-6, atol=1e-9), (i, j)
            fp, f0, fm = f(M + h2 * E), f(M), f(M - h2 * E)
            assert np.isclose(second[t], (fp - 2 * f0 + fm) / h2**2, rtol=1e-5, atol=1e-8), (i, j)


def _cross_learner(**params):
    rng = np.random.default_rng(5)
    reg = LwprRegressor(RegressionSpec(2, 1), LwprParams(init_D=50.0, init_alpha=250.0,
                                                          w_gen=0.2, **params))
    X = rng.uniform(-1, 1, size=(3000, 2))
    Y = np.exp(-10 * X[:, :1] ** 2) + rng.uniform(-0.05, 0.05, size=(3000, 1))
    reg.learn_many(X, Y)
    return reg


def _used(reg, field):
    st = reg.model.store
    return st.metric[0, :st.count[0], field, :2]


def test_update_D_off_keeps_the_initial_metric():
    reg = _cross_learner(update_D=False)
    np.testing.assert_array_equal(_used(reg, D_METRIC), 50.0)


def test_distance_metric_adapts_to_the_function():
    """exp(-10 x^2) varies along x only: the RFs narrow along x more than along y."""
    D = _used(_cross_learner(), D_METRIC)
    assert not np.allclose(D, 50.0)
    assert np.median(D[:, 0]) > np.median(D[:, 1])


def test_meta_learning_adapts_the_rates():
    fixed = _used(_cross_learner(), ALPHA)
    meta = _used(_cross_learner(meta=True), ALPHA)
    # without meta learning alpha only ever halves (library safety rule)
    assert np.all(np.isin(fixed / 250.0, 0.5 ** np.arange(40)))
    assert not np.all(np.isin(meta / 250.0, 0.5 ** np.arange(40)))


def test_an_overflowing_meta_trace_restarts_instead_of_poisoning_the_metric():
    """Egocentric arm7 with meta learning (session 19): a negative second derivative made the
    trace h of a phi RF grow geometrically to -7.2e307; the library's next step overflowed it to
    -inf and the one after made b, alpha and M NaN (5 RFs in a 200 k run). The trace restarts."""
    from kinlearn_lwpr.distance_metric import _meta_step
    from kinlearn_lwpr.layout import B_LOG, H_META

    metric = np.zeros((1, 1, N_METRIC, 1))
    metric[0, 0, M_CHOL, 0] = 1.3
    metric[0, 0, B_LOG, 0] = 10.0
    metric[0, 0, ALPHA, 0] = np.exp(10.0)
    metric[0, 0, H_META, 0] = -7.2e307
    # ddJdMdM < 0: the factor 1 - alpha ddJdMdM trans is 1 + 2.2e4 * 1e-3 > 1
    for _ in range(3):
        _meta_step(metric, 0, 0, 0, 1e-6, -1e-3, 250.0, 1.0)
        assert np.all(np.isfinite(metric)), metric
    # a finite trace is the library's arithmetic, unchanged
    metric[0, 0, H_META, 0] = 0.5
    metric[0, 0, B_LOG, 0] = 1.0
    _meta_step(metric, 0, 0, 0, 0.01, 0.2, 250.0, 0.5)
    aux = min(max(250.0 * 0.5 * 0.01 * 0.5, -0.1), 0.1)
    b = 1.0 - aux
    alpha = np.exp(b)
    h = 0.5 * max(1.0 - alpha * 0.2 * 0.5, 0.0) - alpha * 0.5 * 0.01
    assert metric[0, 0, B_LOG, 0] == b and metric[0, 0, ALPHA, 0] == alpha
    assert metric[0, 0, H_META, 0] == pytest.approx(h, rel=1e-15)
