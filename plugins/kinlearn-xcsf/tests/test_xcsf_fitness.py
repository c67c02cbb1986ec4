"""The match set's updates against the formulas (thesis eqs. 4.2-4.6, spec 4 steps 2-3)."""

import numpy as np
import pytest
from kinlearn_xcsf import XcsfParams
from kinlearn_xcsf.fitness import accuracy, update_fitness, update_match_set
from kinlearn_xcsf.params import pack
from xcsf_helpers import build


def _prm(**kw):
    return pack(XcsfParams(**kw), 2)


def test_accuracy_is_one_below_eps0_and_a_power_law_above():
    prm = _prm(eps0=0.01, alpha=0.1, nu=5.0)
    assert accuracy(0.0099, prm) == 1.0
    assert accuracy(0.02, prm) == pytest.approx(0.1 * 2.0 ** -5)
    assert accuracy(0.05, prm) == pytest.approx(0.1 * 5.0 ** -5)


def test_error_and_match_set_size_follow_the_moyenne_adaptive_modifiee():
    """A running mean for the first 1/beta updates, the delta rule with beta afterwards; the
    error is the a-priori one (before the RLS step), the size the set's numerosity."""
    beta = 0.2
    prm = _prm(beta=beta)
    pop, _, _ = build([[0.5, 0.5], [0.52, 0.5]], 0.3, d=2, k=1)
    pop.num[1] = 3
    pop.err[:2] = 0.0
    pop.msize[:2] = 0.0
    midx = np.array([0, 1], dtype=np.int64)
    rng = np.random.default_rng(0)
    err = np.zeros(2)
    size = np.zeros(2)
    errors = [[], []]
    for t in range(1, 13):
        u = rng.normal(size=2)
        y = np.array([2.0 * u[0] - u[1]]) + rng.normal(scale=0.1)
        e = [abs(y[0] - pop.beta[j][:, 0] @ u) for j in (0, 1)]   # before the update
        update_match_set(pop, midx, 2, np.array([0.5, 0.5]), u, y, prm)
        for j in (0, 1):
            errors[j].append(e[j])
            rate = max(1.0 / t, beta)
            err[j] += rate * (e[j] - err[j])
            size[j] += rate * (4 - size[j])
            if t <= 1 / beta:
                assert err[j] == pytest.approx(np.mean(errors[j]), rel=1e-12)
    np.testing.assert_allclose(pop.err[:2], err, rtol=1e-12)
    np.testing.assert_allclose(pop.msize[:2], size, rtol=1e-12)
    assert list(pop.exp[:2]) == [12, 12]


def test_fitness_is_shared_by_accuracy_times_numerosity():
    prm = _prm(eps0=0.01, alpha=0.1, nu=5.0, beta=0.2)
    pop, _, _ = build([[0.5, 0.5], [0.52, 0.5], [0.1, 0.1]], 0.3, d=2, k=1)
    pop.err[:3] = [0.005, 0.02, 0.5]
    pop.num[:3] = [1, 2, 1]
    pop.fit[:3] = [0.3, 0.6, 0.9]
    update_fitness(pop, np.array([0, 1], dtype=np.int64), 2, prm)   # RF 2 is not in the set
    kappa = np.array([1.0 * 1, 0.1 * 2.0 ** -5 * 2])
    expected = np.array([0.3, 0.6]) + 0.2 * (kappa / kappa.sum() - np.array([0.3, 0.6]))
    np.testing.assert_allclose(pop.fit[:2], expected, rtol=1e-12)
    assert pop.fit[2] == 0.9
