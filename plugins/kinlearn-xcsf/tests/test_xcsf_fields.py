"""Receptive fields: rotations, matching (both compiled paths), nearest RF, containment."""

import numpy as np
from kinlearn_xcsf.fields import (
    angles_from_rotation,
    contains,
    match,
    nearest,
    rotation_from_angles,
    sqdist,
)
from xcsf_helpers import build, givens_rotation, ref_sqdist, ref_sqdists


def test_rotation_is_the_givens_product_and_orthogonal(rng):
    for n in (2, 3, 5):
        a = rng.uniform(-np.pi, np.pi, n * (n - 1) // 2)
        V = np.empty((n, n))
        rotation_from_angles(a, n, V)
        np.testing.assert_allclose(V, givens_rotation(a, n), atol=1e-12)
        np.testing.assert_allclose(V.T @ V, np.eye(n), atol=1e-12)
        assert np.linalg.det(V) > 0


def test_angles_from_rotation_inverts_any_rotation(rng):
    for n in (2, 4, 7):
        Q, R = np.linalg.qr(rng.normal(size=(n, n)))
        Q *= np.sign(np.diag(R))
        if np.linalg.det(Q) < 0:
            Q[:, 0] *= -1
        a = np.empty(n * (n - 1) // 2)
        angles_from_rotation(np.ascontiguousarray(Q), a)
        V = np.empty((n, n))
        rotation_from_angles(a, n, V)
        np.testing.assert_allclose(V, Q, atol=1e-10)


def _random_pop(rng, m, n, lo, hi):
    centers = rng.uniform(0, 1, (m, n))
    radii = rng.uniform(lo, hi, (m, n))
    angles = rng.uniform(-np.pi, np.pi, (m, n * (n - 1) // 2))
    return centers, radii, angles


def test_sqdist_matches_reference(rng):
    c, r, a = _random_pop(rng, 20, 4, 0.05, 0.6)
    pop, _, _ = build(c, r, a)
    for _ in range(50):
        x = rng.uniform(0, 1, 4)
        j = int(rng.integers(20))
        assert abs(sqdist(pop, j, x) - ref_sqdist(c[j], r[j], a[j], x)) < 1e-9 * (
            1 + ref_sqdist(c[j], r[j], a[j], x))


def test_match_equals_brute_force_on_both_paths(rng):
    n, m = 5, 300
    # small RFs: the bounding-box prefilter path; large RFs: the full vectorized pass
    for lo, hi in ((0.05, 0.25), (0.6, 1.5)):
        c, r, a = _random_pop(rng, m, n, lo, hi)
        pop, _, _ = build(c, r, a)
        out = np.empty(m + 2, np.int64)
        hits = 0
        Vs = np.stack([givens_rotation(ang, n) for ang in a])
        for _ in range(60):
            x = rng.uniform(0, 1, n)
            k = match(pop, x, out)
            got = set(out[:k].tolist())
            z = np.einsum("mij,mi->mj", Vs, x - c) / r
            want = set(np.flatnonzero((z * z).sum(axis=1) <= 1.0).tolist())
            assert got == want
            hits += k
        assert hits > 0


def test_nearest_is_the_argmin_among_experienced(rng):
    n, m = 3, 80
    c, r, a = _random_pop(rng, m, n, 0.02, 0.1)
    pop, _, _ = build(c, r, a)
    pop.exp[:m] = rng.integers(0, 10, m)
    for _ in range(40):
        x = rng.uniform(0, 1, n)
        d = ref_sqdists(c, r, a, x)
        for min_exp in (0, 5):
            ok = pop.exp[:m] >= min_exp
            want = int(np.flatnonzero(ok)[np.argmin(d[ok])])
            assert nearest(pop, x, min_exp) == want
    assert nearest(pop, x, 100) == -1


def test_containment_of_concentric_and_shifted_balls():
    pop, _, _ = build([[0.5, 0.5, 0.5], [0.5, 0.5, 0.5], [0.9, 0.5, 0.5]],
                      [[0.4] * 3, [0.2] * 3, [0.2] * 3])
    assert contains(pop, 0, 1)
    assert not contains(pop, 1, 0)
    assert not contains(pop, 0, 2)  # sticks out on the right
    assert contains(pop, 1, 1)  # every RF contains itself


def test_containment_is_sound_for_rotated_ellipsoids(rng):
    n = 3
    c, r, a = _random_pop(rng, 60, n, 0.05, 0.5)
    c[30:] = c[:30] + rng.normal(0, 0.03, (30, n))  # near pairs, so that some contain
    r[30:] = r[:30] * rng.uniform(0.2, 0.9, (30, n))
    pop, _, _ = build(c, r, a)
    found = 0
    for b in range(30):
        A = b + 30
        if not contains(pop, b, A):
            continue
        found += 1
        V = givens_rotation(a[A], n)
        z = rng.normal(size=(400, n))
        z /= np.linalg.norm(z, axis=1, keepdims=True)
        pts = c[A] + (z * r[A]) @ V.T  # points on A's surface
        assert max(ref_sqdist(c[b], r[b], a[b], p) for p in pts) <= 1 + 1e-9
    assert found > 0


def test_the_prefilter_keeps_points_just_inside_tiny_rfs():
    """RFs a few thousandths wide: float32 rounding of x and c is not far from their size, and
    the prefilter must still pass every point the exact test puts inside (a review found 12 %
    of such points missed before the window got an absolute margin)."""
    from kinlearn_xcsf.fields import match, sqdist
    from kinlearn_xcsf.population import WIDE
    from xcsf_helpers import build, givens_rotation

    rng = np.random.default_rng(0)
    for n in (3, 4, 5):
        m = 100
        c = rng.uniform(0.2, 0.99, (m, n))
        r = rng.uniform(0.001, 0.002, (m, n))
        a = rng.uniform(-np.pi, np.pi, (m, n * (n - 1) // 2))
        pop, _, _ = build(c, r, a)
        out = np.empty(m + 2, np.int64)
        inside = missed = 0
        for _ in range(600):
            j = int(rng.integers(m))
            z = rng.normal(size=n)
            z /= np.linalg.norm(z)
            x = c[j] + givens_rotation(a[j], n) @ (z * r[j]) * (1 - 10 ** rng.uniform(-9, -3))
            if sqdist(pop, j, x) > 1.0:
                continue
            pop.meta[WIDE] = 0          # the prefiltered path
            inside += 1
            missed += j not in set(out[:match(pop, x, out)].tolist())
        assert inside > 500 and missed == 0, (n, inside, missed)
