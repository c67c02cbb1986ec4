"""Closest-classifier matching at query time (`closest_k`, the Java XCSF's compaction type 1)."""

import numpy as np
import pytest
from kinlearn.kinematics import Kinematics
from kinlearn.learning import create
from kinlearn.robots import load_robot
from kinlearn.testing import kinematic_stream
from kinlearn_xcsf.fields import sqdist_rows
from kinlearn_xcsf.system import closest_model, kernel_model, mixed_model
from xcsf_helpers import build, ref_sqdists


def _reference(centers, radii, angles, num, exp, fit, beta, x, min_exp, k_micro):
    d2 = ref_sqdists(centers, radii, angles, x)
    order = [j for j in np.argsort(d2, kind="stable") if exp[j] >= min_exp]
    taken, micro = [], 0
    for j in order:
        taken.append(j)
        micro += num[j]
        if micro >= k_micro:
            break
    w = fit[taken]
    return np.einsum("r,rdk->dk", w, beta[taken]) / w.sum(), len(taken)


def _population(rng, m, n, k):  # noqa: ANN001, ANN202
    """A hand-built population of m random RFs in n-D with (n, k) models, and its arrays."""
    centers = rng.uniform(0, 1, (m, n))
    radii = rng.uniform(0.05, 0.3, (m, n))
    angles = rng.uniform(-np.pi, np.pi, (m, n * (n - 1) // 2))
    pop, _, _ = build(centers, radii, angles, d=n, k=k)
    num = rng.integers(1, 6, m)
    exp = rng.integers(0, 30, m)
    fit = rng.uniform(0.01, 1.0, m)
    beta = rng.normal(size=(m, n, k))
    pop.num[:m], pop.exp[:m], pop.fit[:m], pop.beta[:m] = num, exp, fit, beta
    return pop, (centers, radii, angles, num, exp, fit, beta)


def test_closest_model_mixes_the_nearest_experienced_rfs_up_to_k_micro_classifiers():
    rng = np.random.default_rng(3)
    n, k = 3, 2
    pop, (centers, radii, angles, num, exp, fit, beta) = _population(rng, 40, n, k)
    out = np.empty((n, k))
    far_from_all = 0
    for x in rng.uniform(-0.2, 1.2, (50, n)):
        for min_exp, k_micro in ((0, 20), (14, 20), (6, 1), (0, 10_000)):
            used = closest_model(pop, x, min_exp, k_micro, out)
            ref, n_ref = _reference(centers, radii, angles, num, exp, fit, beta, x, min_exp,
                                    k_micro)
            assert used == n_ref
            np.testing.assert_allclose(out, ref, rtol=1e-12, atol=1e-12)
        far_from_all += bool(ref_sqdists(centers, radii, angles, x).min() > 1.0)
    assert far_from_all > 10      # the queries include inputs no RF contains
    # no RF with the experience asked for: nothing taken, the caller falls back
    assert closest_model(pop, centers[0], 10_000, 20, out) == 0 and not out.any()
    # k_micro 1 near an RF's center is that RF's model alone (it is the nearest)
    j = int(np.argmax(exp))
    used = closest_model(pop, centers[j], int(exp[j]), 1, out)
    assert used == 1
    np.testing.assert_allclose(out, beta[j], rtol=1e-14)
    # threshold matching is a different rule (it uses only the RFs containing x)
    x = rng.uniform(0, 1, n)
    mixed = np.empty((n, k))
    mixed_model(pop, x, 0, True, mixed)
    closest_model(pop, x, 0, 20, out)
    assert not np.allclose(mixed, out)


def test_closest_k_acts_on_queries_once_condensation_runs():
    robot = load_robot("arm7")
    spec = robot.spec(n_task=3, seed=0)
    samples = list(kinematic_stream(Kinematics(robot), spec, 3000, seed=4))
    plain = create("xcsf", spec, n_max=600)
    ccm = create("xcsf", spec, n_max=600, closest_k=20)
    for s in samples:
        plain.learn(s)
        ccm.learn(s)
    qs = [s.q for s in samples[::300]]
    # before condensation the two are the same learner (learning never uses closest_k)
    for q in qs:
        np.testing.assert_array_equal(plain.jacobian(q), ccm.jacobian(q))
    ccm.impl.condense()
    core = ccm.impl.core
    assert core.query_ccm == 20
    pop = core.pop
    size = core.n_rfs
    min_exp = ccm.impl._min_exp
    lo, scale = ccm.impl._lo, ccm.impl._scale
    changed = 0
    for q in qs:
        x = (q - lo) * scale
        ref = np.empty((7, 3))
        closest_model(pop, x, min_exp, 20, ref)
        J = ccm.jacobian(q)
        np.testing.assert_array_equal(J, ref.T)
        changed += not np.array_equal(J, plain.jacobian(q))
    assert changed >= 5 and size > 20


def _kernel_reference(centers, exp, fit, beta, x, min_exp, sigma):
    """The ``hole_sigma`` rule from scratch: fitness * exp(-|x - c|^2 / sigma^2) over the RFs.

    The exponent is taken relative to the nearest centre (the same mean); returns the mean
    and the number of RFs with a positive weight.
    """
    ok = exp >= min_exp
    e2 = ((x - centers[ok]) ** 2).sum(axis=1)
    w = fit[ok] * np.exp(-(e2 - e2.min()) / sigma**2)
    return np.einsum("r,rdk->dk", w, beta[ok]) / w.sum(), int((w > 0).sum())


@pytest.mark.parametrize("rule", ["hole_k", "hole_sigma"])
def test_a_hole_rule_mixes_its_rfs_only_where_no_experienced_rf_matches(rule):
    rng = np.random.default_rng(5)
    n, k = 3, 2
    pop, (centers, radii, angles, num, exp, fit, beta) = _population(rng, 40, n, k)
    out, plain = np.empty((n, k)), np.empty((n, k))
    holes = covered = 0
    for x in rng.uniform(-0.2, 1.2, (80, n)):
        for min_exp in (0, 14):
            if rule == "hole_k":
                used = mixed_model(pop, x, min_exp, True, out, 20)
            else:
                used = mixed_model(pop, x, min_exp, True, out, 0, 0.25)
            mixed_model(pop, x, min_exp, True, plain)
            d2 = ref_sqdists(centers, radii, angles, x)
            if np.any((d2 <= 1.0) & (exp >= min_exp)):      # covered: threshold matching
                np.testing.assert_array_equal(out, plain)
                covered += 1
                continue
            if rule == "hole_k":                            # a hole: the nearest up to 20
                ref, n_ref = _reference(centers, radii, angles, num, exp, fit, beta, x,
                                        min_exp, 20)
            else:                                           # a hole: the kernel over all
                ref, n_ref = _kernel_reference(centers, exp, fit, beta, x, min_exp, 0.25)
            assert used == n_ref
            np.testing.assert_allclose(out, ref, rtol=1e-12, atol=1e-12)
            assert not np.allclose(out, plain)              # not the nearest RF's model
            holes += 1
    assert holes > 20 and covered > 20


def test_the_kernel_rule_is_finite_far_from_every_centre_and_empty_without_experience():
    rng = np.random.default_rng(9)
    n, k = 3, 2
    pop, (centers, _, _, _, exp, fit, beta) = _population(rng, 40, n, k)
    out = np.empty((n, k))
    far = np.full(n, 40.0)           # exp(-|x - c|^2 / sigma^2) underflows to 0 for every c
    ref, n_ref = _kernel_reference(centers, exp, fit, beta, far, 0, 0.25)
    assert kernel_model(pop, far, 0, 0.25, out) == n_ref and 1 <= n_ref < 40
    assert np.all(np.isfinite(out))
    np.testing.assert_allclose(out, ref, rtol=1e-12, atol=1e-12)
    assert kernel_model(pop, centers[0], 10_000, 0.25, out) == 0 and not out.any()
    ref, _ = _kernel_reference(centers, exp, fit, beta, centers[3], 0, 5.0)  # wide: all RFs
    kernel_model(pop, centers[3], 0, 5.0, out)
    np.testing.assert_allclose(out, ref, rtol=1e-12)


@pytest.mark.parametrize(("params", "ccm", "sigma"),
                         [({"hole_k": 20}, -20, 0.0), ({"hole_sigma": 0.25}, 0, 0.25)])
def test_a_hole_rule_changes_the_jacobian_in_holes_only(params, ccm, sigma):
    robot = load_robot("arm7")
    spec = robot.spec(n_task=3, seed=0)
    samples = list(kinematic_stream(Kinematics(robot), spec, 3000, seed=4))
    arm = {"n_max": 600, "cover_radius_min": 0.3, "cover_radius_max": 0.3,   # the arm's RFs
           "control_min_experience": 2}
    plain = create("xcsf", spec, **arm)
    hole = create("xcsf", spec, **arm, **params)
    for s in samples:                  # open loop: learning never queries the Jacobian
        plain.learn(s)
        hole.learn(s)
    core = hole.impl.core
    assert (core.query_ccm, core.query_sigma) == (ccm, sigma)
    pop, size = core.pop, core.n_rfs
    min_exp = hole.impl._min_exp
    lo, scale = hole.impl._lo, hole.impl._scale
    rng = np.random.default_rng(8)
    postures = [s.q for s in samples[-500::10]] + list(rng.uniform(spec.lower, spec.upper, (20, 7)))
    holes = covered = 0
    for q in postures:
        x = (q - lo) * scale
        d2 = np.array([sqdist_rows(pop.tri[j], pop.center[j], x) for j in range(size)])
        J = hole.jacobian(q)
        if np.any((d2 <= 1.0) & (pop.exp[:size] >= min_exp)):
            np.testing.assert_array_equal(J, plain.jacobian(q))
            covered += 1
            continue
        ref = np.empty((7, 3))
        if sigma:
            assert kernel_model(pop, x, min_exp, sigma, ref) > 0
        else:
            assert closest_model(pop, x, min_exp, 20, ref) > 0
        np.testing.assert_array_equal(J, ref.T)
        holes += 1
    assert holes >= 5 and covered >= 5


@pytest.mark.parametrize(("params", "field"), [
    ({"hole_sigma": -0.1}, "hole_sigma"), ({"hole_sigma": float("nan")}, "hole_sigma"),
    ({"hole_sigma": 0.25, "hole_k": 20}, "hole_sigma"),
    ({"hole_sigma": 0.25, "closest_match": False}, "hole_sigma")])
def test_bad_hole_rules_are_refused_by_name(params, field):
    spec = load_robot("arm7").spec(n_task=3, seed=0)
    with pytest.raises(ValueError, match=field):
        create("xcsf", spec, **params)


@pytest.mark.parametrize("rule", [(20, 0.0), (0, 0.25)])
def test_with_no_experienced_rf_a_hole_rule_falls_back_to_the_nearest_rf_of_any_experience(rule):
    rng = np.random.default_rng(12)
    n, k = 3, 2
    pop, (centers, radii, angles, _, _, _, beta) = _population(rng, 40, n, k)
    out = np.empty((n, k))
    checked = 0
    for x_before, x in zip(rng.uniform(-0.5, 1.5, (40, n)), rng.uniform(-0.5, 1.5, (40, n))):
        d2 = ref_sqdists(centers, radii, angles, x)
        if d2.min() <= 1.0:
            continue                                   # matched: threshold matching applies
        mixed_model(pop, x_before, 0, True, out)        # leaves the last query's box ratios
        assert mixed_model(pop, x, 10_000, True, out, *rule) == 1
        np.testing.assert_array_equal(out, beta[int(np.argmin(d2))])
        checked += 1
    assert checked > 10
