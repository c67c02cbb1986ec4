"""PLS projections: the slope of sum_j beta_j s_j(x) and the deflation."""

import numpy as np
from kinlearn_lwpr.layout import BETA, N_RFVEC, P_BLK, SLOPE, U0, U_BLK, proj_width
from kinlearn_lwpr.projection import project, project_residuals, slope


def _random_rf(n, n_reg, seed):
    rng = np.random.default_rng(seed)
    proj = np.zeros((1, 1, n, proj_width(n)))
    for j in range(n_reg):
        u = rng.normal(size=n)
        proj[0, 0, j, U0 + U_BLK * n: U0 + (U_BLK + 1) * n] = u / np.linalg.norm(u)
        proj[0, 0, j, U0 + P_BLK * n: U0 + (P_BLK + 1) * n] = rng.normal(size=n)
        proj[0, 0, j, BETA] = rng.normal()
    return proj


def _predict(proj, n_reg, x):
    n = x.shape[0]
    s = np.zeros(n)
    project(proj, 0, 0, n_reg, x, s, np.zeros(n), n)
    return float(proj[0, 0, :n_reg, BETA] @ s[:n_reg])


def test_projection_deflates_step_by_step():
    n, n_reg = 5, 3
    proj = _random_rf(n, n_reg, 1)
    x = np.random.default_rng(2).normal(size=n)
    s, xres = np.zeros(n), np.zeros((n, n))
    project_residuals(proj, 0, 0, n_reg, x, s, xres, n)
    r = x.copy()
    for j in range(n_reg):
        u = proj[0, 0, j, U0 + U_BLK * n: U0 + (U_BLK + 1) * n]
        p = proj[0, 0, j, U0 + P_BLK * n: U0 + (P_BLK + 1) * n]
        np.testing.assert_allclose(xres[j], r)
        assert np.isclose(s[j], u @ r)
        r = r - p * (u @ r)
    s2 = np.zeros(n)
    project(proj, 0, 0, n_reg, x, s2, np.zeros(n), n)
    np.testing.assert_allclose(s2[:n_reg], s[:n_reg])


def test_slope_is_the_gradient_of_the_local_model():
    n, n_reg = 7, 4
    proj = _random_rf(n, n_reg, 3)
    rfvec = np.zeros((1, 1, N_RFVEC, n))
    slope(proj, rfvec, 0, 0, n_reg, n)
    g = rfvec[0, 0, SLOPE]
    rng = np.random.default_rng(4)
    x = rng.normal(size=n)
    for dx in rng.normal(size=(5, n)):  # the model is linear in x
        assert np.isclose(_predict(proj, n_reg, x + dx) - _predict(proj, n_reg, x), g @ dx)
