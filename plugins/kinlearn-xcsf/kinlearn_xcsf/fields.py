"""Receptive fields: rotating hyperellipsoids, binary matching, distance and containment.

An RF is the ellipsoid {x : |S^-1 V^T (x - c)| <= 1} in normalized input
coordinates, S = diag(sigma), V orthogonal. V is the product of Givens rotations
G(i, j, theta_ij) over the pairs i < j in lexicographic order (thesis eq. 4.7), so
the n(n-1)/2 angles are the genotype and V a function of them.

For matching, the quadratic form V S^-2 V^T is factored as R^T R with R upper
triangular (Cholesky), so d^2 = |R (x - c)|^2 costs n(n+1)/2 multiply-adds.
Matching the whole population is one compiled pass in two stages: a branchless,
SIMD-vectorized float32 test of the RF's projections onto windows of four consecutive
coordinates (ellipsoids, much tighter than bounding boxes for rotated RFs) over
structure-of-arrays rows rejects most RFs; the candidates then get the exact test.
When the prefilter rejects little (very large RFs) a vectorized exact pass over all
RFs runs instead. Both exact tests use the same arithmetic in the same order, so the
result never depends on the path.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from kinlearn_xcsf.population import SIZE, WIDE, Population, T, window_count, window_start


@njit(cache=True)
def rotation_from_angles(angles: np.ndarray, n: int, out: np.ndarray) -> None:
    """V = G(0,1,a_01) G(0,2,a_02) ... G(n-2,n-1,a) written into ``out`` (n, n)."""
    for a in range(n):
        for b in range(n):
            out[a, b] = 1.0 if a == b else 0.0
    p = 0
    for i in range(n):
        for j in range(i + 1, n):
            a = angles[p]
            p += 1
            if a == 0.0:
                continue
            c, s = np.cos(a), np.sin(a)
            for r in range(n):
                vi, vj = out[r, i], out[r, j]
                out[r, i] = c * vi + s * vj
                out[r, j] = -s * vi + c * vj


@njit(cache=True)
def angles_from_rotation(V: np.ndarray, out: np.ndarray) -> None:
    """Inverse of :func:`rotation_from_angles` for a rotation (det V = +1).

    Left-multiplies a copy of V by G^T for each pair in order, choosing the angle that
    zeroes entry (j, i); the product of those rotations is then the identity.
    """
    n = V.shape[0]
    A = V.copy()
    p = 0
    for i in range(n):
        for j in range(i + 1, n):
            a = np.arctan2(A[j, i], A[i, i])
            out[p] = a
            p += 1
            c, s = np.cos(a), np.sin(a)
            for col in range(n):
                ai, aj = A[i, col], A[j, col]
                A[i, col] = c * ai + s * aj
                A[j, col] = -s * ai + c * aj


@njit(cache=True)
def _well_conditioned(S: np.ndarray, Si: np.ndarray) -> bool:
    """np.linalg.cond(S) < 1e7 for a finite computed inverse Si of S, mostly without the SVD.

    |S|_F |S^-1|_F bounds the 2-norm condition number from above. When the bound from the
    computed inverse is below 1e6, the SVD's ratio is below 1e7 for certain: the relative
    errors of the computed inverse and singular values are of order cond * 1e-16 <= 1e-9
    here, far inside the factor 10. Otherwise the SVD decides, as before.
    """
    g = S.shape[0]
    fs = 0.0
    fi = 0.0
    for u in range(g):
        for v in range(g):
            fs += S[u, v] * S[u, v]
            fi += Si[u, v] * Si[u, v]
    if fs * fi < 1e12:
        return True
    return np.linalg.cond(S) < 1e7


@njit(cache=True)
def refresh_shape(pop: Population, j: int) -> None:
    """Recompute rot, tri, trit, centert, logvol, ct32, iht32 of slot ``j`` (from its genotype)."""
    n = pop.center.shape[1]
    pop.reuse[0] = -1  # a recorded match set no longer describes the population
    V = pop.rot[j]
    rotation_from_angles(pop.angles[j], n, V)
    r = pop.radii[j]
    M = np.zeros((n, n))
    for a in range(n):
        for b in range(a, n):
            s = 0.0
            for i in range(n):
                s += V[a, i] * V[b, i] / (r[i] * r[i])
            M[a, b] = s
            M[b, a] = s
    L = np.linalg.cholesky(M)
    p = 0
    for a in range(n):
        for b in range(a, n):
            pop.tri[j, p] = L[b, a]  # R = L^T
            pop.trit[p, j] = L[b, a]
            p += 1
        pop.centert[a, j] = pop.center[j, a]
        h = 0.0
        for i in range(n):
            h += V[a, i] * V[a, i] * r[i] * r[i]
        h = np.sqrt(h)  # half-width of the axis-aligned bounding box along axis a
        # float32 prefilter: the box is widened so that the ratio never exceeds the true one
        pop.ct32[a, j] = np.float32(pop.center[j, a])
        pop.iht32[a, j] = np.float32(1.0 / (h * (1.0 + 1e-5) + 1e-5))
    lv = 0.0
    for i in range(n):
        lv += np.log(r[i])
    pop.logvol[j] = lv
    # projections onto windows of g consecutive coordinates: the marginal covariance
    # S_w of the shape V diag(r^2) V^T; every point of the ellipsoid projects into
    # {z : z^T S_w^-1 z <= 1}
    g = min(4, n)
    S = np.empty((g, g))
    p = 0
    for w in range(window_count(n)):
        s0 = window_start(w, n)
        dmin, dmax = np.inf, 0.0
        for u in range(g):
            for v in range(g):
                acc = 0.0
                for i in range(n):
                    acc += V[s0 + u, i] * V[s0 + v, i] * r[i] * r[i]
                S[u, v] = acc
            dmin = min(dmin, S[u, u])
            dmax = max(dmax, S[u, u])
        Si = np.linalg.inv(S)
        ok = np.isfinite(Si).all()
        # a nearly singular projection: use the weaker mean of the box conditions instead
        ok = ok and _well_conditioned(S, Si)
        # an absolute margin as well: x and c rounded to float32 move x - c by up to ~1e-7,
        # which matters against a window only a few thousandths wide. The window ellipsoid is
        # scaled by 1 + m / (its smallest semi-axis, bounded from below), which adds at least m
        # all round (m = 4e-7 (1 + |c|): a few float32 steps at the centre's magnitude)
        cmax = 0.0
        for u in range(g):
            cmax = max(cmax, abs(pop.center[j, s0 + u]))
        m = 4e-7 * (1.0 + cmax)
        if ok:
            fro = 0.0
            for u in range(g):
                for v in range(g):
                    fro += Si[u, v] * Si[u, v]
            semi = 1.0 / np.sqrt(np.sqrt(fro))   # <= sqrt(lambda_min(S))
        else:
            semi = np.sqrt(g * dmin)
        widen = 1.0 / (1.0 + m / semi) ** 2
        for u in range(g):
            for v in range(u, g):
                if ok:
                    val = Si[u, v] if u == v else 2.0 * Si[u, v]
                else:
                    val = 1.0 / (g * S[u, u]) if u == v else 0.0
                pop.pq[p, j] = np.float32(val * widen)
                p += 1


@njit(cache=True)
def sqdist(pop: Population, j: int, x: np.ndarray) -> float:
    """Squared ellipsoidal distance d^2 of x to RF j (<= 1: inside)."""
    return sqdist_rows(pop.tri[j], pop.center[j], x)


@njit(cache=True)
def sqdist_rows(R: np.ndarray, c: np.ndarray, x: np.ndarray) -> float:
    """:func:`sqdist` from one RF's packed triangle R (n(n+1)/2,) and center c (n,).

    Loops call the array forms: passing the population tuple (thirty-odd arrays) to a
    separately compiled function costs about half a microsecond per call.
    """
    n = x.shape[0]
    s = 0.0
    p = 0
    for r in range(n):
        acc = R[p] * (x[r] - c[r])
        p += 1
        for col in range(r + 1, n):
            acc += R[p] * (x[col] - c[col])
            p += 1
        s += acc * acc
    return s


@njit(cache=True)
def inside(pop: Population, j: int, x: np.ndarray) -> bool:
    """sqdist(pop, j, x) <= 1, stopping as soon as the partial sum exceeds 1.

    The rows are summed in the same order as in sqdist and every term is non-negative,
    so the decision is exactly that of the full sum.
    """
    return inside_rows(pop.tri[j], pop.center[j], x)


@njit(cache=True)
def inside_rows(R: np.ndarray, c: np.ndarray, x: np.ndarray) -> bool:
    """:func:`inside` from one RF's packed triangle R and center c (see sqdist_rows)."""
    n = x.shape[0]
    s = 0.0
    p = 0
    for r in range(n):
        acc = R[p] * (x[r] - c[r])
        p += 1
        for col in range(r + 1, n):
            acc += R[p] * (x[col] - c[col])
            p += 1
        s += acc * acc
        if s > 1.0:
            return False
    return True


@njit(cache=True)
def all_sqdist(pop: Population, x: np.ndarray) -> np.ndarray:
    """d^2 of x to every live RF in one vectorized pass (same arithmetic as sqdist)."""
    size = pop.meta[SIZE]
    n = x.shape[0]
    tri, ct, delta, acc, dist = pop.trit, pop.centert, pop.delta, pop.acc, pop.dist
    for c in range(n):
        xc = x[c]
        for j in range(size):
            delta[c, j] = xc - ct[c, j]
    for j in range(size):
        dist[j] = 0.0
    p = 0
    for r in range(n):
        for j in range(size):
            acc[j] = tri[p, j] * delta[r, j]
        p += 1
        for c in range(r + 1, n):
            for j in range(size):
                acc[j] += tri[p, j] * delta[c, j]
            p += 1
        for j in range(size):
            dist[j] += acc[j] * acc[j]
    return dist[:size]


@njit(cache=True)
def box_ratios(pop: Population, x: np.ndarray) -> None:
    """rho_j = max_c |x_c - c_jc| / h_jc for every RF into pop.rho (vectorized passes).

    The s-scaled ellipsoid lies in its s-scaled bounding box, so rho_j <= d_j: rho is a
    lower bound of the ellipsoidal distance. The maximum runs on the int32 bit patterns
    of the non-negative float32 values (same order, and it vectorizes where a float
    select does not).
    """
    size = pop.meta[SIZE]
    ct, iht, rho, tmp = pop.ct32, pop.iht32, pop.rho, pop.rtmp
    ri, ti = rho.view(np.int32), tmp.view(np.int32)
    for j in range(size):
        ri[j] = 0
    for c in range(x.shape[0]):
        xc = np.float32(x[c])
        for j in range(size):
            tmp[j] = abs(xc - ct[c, j]) * iht[c, j]
        for j in range(size):
            a, b = ri[j], ti[j]
            ri[j] = a if a > b else b


@njit(cache=True)
def _window4(pop: Population, x: np.ndarray, s0: int, p0: int, size: int, lim: np.float32,
             tol: np.float32) -> None:
    """Clear the flags of RFs whose projection on coordinates s0..s0+3 misses x (SIMD).

    (Running a later window only on the 8-byte words of flags that still hold a candidate
    gives the same flags but measured 68 us per match against 40 us: it no longer vectorizes.)
    """
    ct, pq, flags = pop.ct32, pop.pq, pop.flags
    z0, z1 = np.float32(x[s0]), np.float32(x[s0 + 1])
    z2, z3 = np.float32(x[s0 + 2]), np.float32(x[s0 + 3])
    k0, k1, k2, k3 = ct[s0], ct[s0 + 1], ct[s0 + 2], ct[s0 + 3]
    a00, a01, a02, a03 = pq[p0], pq[p0 + 1], pq[p0 + 2], pq[p0 + 3]
    a11, a12, a13 = pq[p0 + 4], pq[p0 + 5], pq[p0 + 6]
    a22, a23, a33 = pq[p0 + 7], pq[p0 + 8], pq[p0 + 9]
    for j in range(size):
        d0 = z0 - k0[j]
        d1 = z1 - k1[j]
        d2 = z2 - k2[j]
        d3 = z3 - k3[j]
        t01 = a01[j] * d0 * d1
        t02 = a02[j] * d0 * d2
        t03 = a03[j] * d0 * d3
        t12 = a12[j] * d1 * d2
        t13 = a13[j] * d1 * d3
        t23 = a23[j] * d2 * d3
        diag = a00[j] * d0 * d0 + a11[j] * d1 * d1 + a22[j] * d2 * d2 + a33[j] * d3 * d3
        off = t01 + t02 + t03 + t12 + t13 + t23
        mag = diag + abs(t01) + abs(t02) + abs(t03) + abs(t12) + abs(t13) + abs(t23)
        # float32 with a margin proportional to the terms' magnitude: a superset
        flags[j] &= np.uint8(diag + off <= lim + tol * mag)


@njit(cache=True, inline="always")
def _window_flag(pq: np.ndarray, ct: np.ndarray, x: np.ndarray, s0: int, p0: int, g: int,
                 j: int, lim: np.float32, tol: np.float32) -> np.uint8:
    """The prefilter flag of RF j in one window of g < 4 inputs (any g; float32, a superset)."""
    q = np.float32(0.0)
    mag = np.float32(0.0)
    p = p0
    for u in range(g):
        du = np.float32(x[s0 + u]) - ct[s0 + u, j]
        for v in range(u, g):
            t = pq[p, j] * du * (np.float32(x[s0 + v]) - ct[s0 + v, j])
            q += t
            mag += abs(t)
            p += 1
    return np.uint8(q <= lim + tol * mag)


@njit(cache=True)
def match(pop: Population, x: np.ndarray, out: np.ndarray) -> int:
    """Indices of all RFs whose ellipsoid contains x (d^2 <= 1) into ``out``; the count."""
    size = pop.meta[SIZE]
    if pop.meta[WIDE] > 0 and (pop.meta[T] & 63) != 0:
        # the boxes rejected little last time: go straight to the exact pass (the result
        # is the same either way; every 64th iteration re-checks the prefilter)
        m = size
    else:
        ct, pq, flags = pop.ct32, pop.pq, pop.flags
        n = x.shape[0]
        g = min(4, n)
        tol = np.float32(1e-5)
        lim = np.float32(1.0) + tol
        for j in range(size):
            flags[j] = 1
        for j in range(size, flags.shape[0]):
            flags[j] = 0
        for w in range(window_count(n)):
            s0 = window_start(w, n)
            p0 = w * (g * (g + 1) // 2)
            if g == 4:
                _window4(pop, x, s0, p0, size, lim, tol)
                continue
            for j in range(size):  # n < 4: small problems, a plain loop
                flags[j] &= _window_flag(pq, ct, x, s0, p0, g, j, lim, tol)
        # candidates in slot order; all-zero 8-byte words (most of them) are skipped
        words = flags.view(np.uint64)
        m = 0
        for w in range((size + 7) // 8):
            if words[w] != 0:
                for j in range(8 * w, min(8 * w + 8, size)):
                    out[m] = j
                    m += flags[j]
        pop.meta[WIDE] = 1 if 4 * m > size else 0
    if 4 * m > size:
        dist = all_sqdist(pop, x)
        m = 0
        for j in range(size):
            if dist[j] <= 1.0:
                out[m] = j
                m += 1
        return m
    k = 0
    tri, center = pop.tri, pop.center
    for q in range(m):
        j = out[q]
        if inside_rows(tri[j], center[j], x):
            out[k] = j
            k += 1
    return k


@njit(cache=True)
def record_match(pop: Population, x: np.ndarray, nm: int, wide: int = -1) -> None:
    """Note that pop.midx[:nm] is the match set of x for the population as it is now.

    ``wide``: the WIDE hint a fresh match at x would write now (-1: it leaves WIDE as it is).
    """
    for i in range(x.shape[0]):
        pop.reusex[i] = x[i]
    pop.reuse[0] = nm
    pop.reuse[1] = wide


@njit(cache=True)
def recorded_match(pop: Population, x: np.ndarray) -> int:
    """Size of the recorded match set in pop.midx if it is that of x, else -1.

    Valid because nothing that changes a shape or a slot happened since it was recorded
    (those reset pop.reuse), and equal inputs match the same RFs: match() is a function of
    x and the population, and its test and the WIDE hint it writes depend on x only
    through x - c (signed zeros give the same squares), for the same iteration count T.
    On a hit the WIDE hint is set as the skipped match would have set it.
    """
    nm = pop.reuse[0]
    if nm < 0:
        return -1
    r = pop.reusex
    for i in range(x.shape[0]):
        if x[i] != r[i]:
            return -1
    if pop.reuse[1] >= 0:
        pop.meta[WIDE] = pop.reuse[1]
    return nm


@njit(cache=True)
def prefilter_one(pop: Population, x: np.ndarray, j: int) -> np.uint8:
    """The prefilter flag match() computes for RF j at x (same float32 arithmetic, one RF)."""
    ct, pq = pop.ct32, pop.pq
    n = x.shape[0]
    g = min(4, n)
    tol = np.float32(1e-5)
    lim = np.float32(1.0) + tol
    flag = np.uint8(1)
    for w in range(window_count(n)):
        s0 = window_start(w, n)
        p0 = w * (g * (g + 1) // 2)
        if g == 4:
            z0, z1 = np.float32(x[s0]), np.float32(x[s0 + 1])
            z2, z3 = np.float32(x[s0 + 2]), np.float32(x[s0 + 3])
            d0 = z0 - ct[s0, j]
            d1 = z1 - ct[s0 + 1, j]
            d2 = z2 - ct[s0 + 2, j]
            d3 = z3 - ct[s0 + 3, j]
            t01 = pq[p0 + 1, j] * d0 * d1
            t02 = pq[p0 + 2, j] * d0 * d2
            t03 = pq[p0 + 3, j] * d0 * d3
            t12 = pq[p0 + 5, j] * d1 * d2
            t13 = pq[p0 + 6, j] * d1 * d3
            t23 = pq[p0 + 8, j] * d2 * d3
            diag = (pq[p0, j] * d0 * d0 + pq[p0 + 4, j] * d1 * d1 + pq[p0 + 7, j] * d2 * d2
                    + pq[p0 + 9, j] * d3 * d3)
            off = t01 + t02 + t03 + t12 + t13 + t23
            mag = diag + abs(t01) + abs(t02) + abs(t03) + abs(t12) + abs(t13) + abs(t23)
            flag &= np.uint8(diag + off <= lim + tol * mag)
            continue
        flag &= _window_flag(pq, ct, x, s0, p0, g, j, lim, tol)
    return flag


@njit(cache=True)
def nearest_from_ratios(pop: Population, x: np.ndarray, min_exp: int) -> int:
    """Nearest RF by d^2 among those with exp >= min_exp (-1: none), from pop.rho of x.

    Takes the RF with the smallest lower bound rho as a first guess, then checks exactly
    only the RFs whose bound undercuts the best distance found.
    """
    size = pop.meta[SIZE]
    rho = pop.rho
    first, first_r = -1, np.inf
    for j in range(size):
        if pop.exp[j] >= min_exp and rho[j] < first_r:
            first, first_r = j, rho[j]
    if first < 0:
        return -1
    tri, center, exp = pop.tri, pop.center, pop.exp
    best, best_d2 = first, sqdist_rows(tri[first], center[first], x)
    bound = np.float32(np.sqrt(best_d2))
    cand = pop.mark
    m = 0
    for j in range(size):
        cand[m] = j
        m += rho[j] < bound
    for q in range(m):
        j = cand[q]
        if j == first or exp[j] < min_exp:
            continue
        d2 = sqdist_rows(tri[j], center[j], x)
        if d2 < best_d2:
            best, best_d2 = j, d2
    return best


@njit(cache=True)
def nearest(pop: Population, x: np.ndarray, min_exp: int) -> int:
    """The RF with the smallest d^2 to x among those with experience >= min_exp (-1: none)."""
    box_ratios(pop, x)
    return nearest_from_ratios(pop, x, min_exp)


@njit(cache=True)
def log_volume(pop: Population, j: int) -> float:
    """Sum of log radii: the log volume up to a constant (cached by refresh_shape)."""
    return pop.logvol[j]


@njit(cache=True)
def contains_axes(pop: Population, b: int, a: int) -> bool:
    """The thesis implementation's test: every endpoint c_a +- sigma_i v_i lies in b."""
    n = pop.center.shape[1]
    p = np.empty(n)
    V = pop.rot[a]
    Rb, cb = pop.tri[b], pop.center[b]
    for i in range(n):
        for sgn in (1.0, -1.0):
            for r in range(n):
                p[r] = pop.center[a, r] + sgn * pop.radii[a, i] * V[r, i]
            if sqdist_rows(Rb, cb, p) > 1.0:
                return False
    return True


@njit(cache=True)
def contains(pop: Population, b: int, a: int) -> bool:
    """Sufficient test that ellipsoid b contains ellipsoid a (thesis 4.5.1, eq. 4.10).

    With L = V S mapping the unit ball onto an ellipsoid, T = L_b^-1 L_a maps a into b's
    unit-ball frame and d = L_b^-1 (c_a - c_b). a lies in b if |d| + sigma_max(T) <= 1.
    """
    n = pop.center.shape[1]
    ra, rb = pop.radii[a], pop.radii[b]
    if np.max(ra) > np.max(rb) * (1.0 + 1e-12):
        return False  # sigma_max(T) >= max(ra) / max(rb) > 1
    if sqdist_rows(pop.tri[b], pop.center[b], pop.center[a]) > 1.0 + 1e-12:
        return False
    Va, Vb = pop.rot[a], pop.rot[b]
    T = np.empty((n, n))
    d2 = 0.0
    for p in range(n):
        # row p of L_b^-1 = S_b^-1 V_b^T: (V_b[:, p])^T / rb[p]
        dp = 0.0
        for i in range(n):
            dp += Vb[i, p] * (pop.center[a, i] - pop.center[b, i])
        dp /= rb[p]
        d2 += dp * dp
        for q in range(n):
            s = 0.0
            for i in range(n):
                s += Vb[i, p] * Va[i, q]
            T[p, q] = s * ra[q] / rb[p]
    dn = np.sqrt(d2)
    if dn >= 1.0 + 1e-12:
        return False
    # sigma_max(T) lies between the largest column norm of T and the square root of the
    # largest Gershgorin row sum of T^T T; decide by the bounds when they suffice.
    TtT = T.T @ T
    lower = 0.0
    upper = 0.0
    for q in range(n):
        lower = max(lower, TtT[q, q])
        row = 0.0
        for p in range(n):
            row += abs(TtT[q, p])
        upper = max(upper, row)
    tol = 1.0 + 1e-9
    if dn + np.sqrt(lower) > tol:
        return False
    if dn + np.sqrt(upper) <= tol:
        return True
    smax = np.sqrt(max(np.linalg.eigvalsh(TtT)[-1], 0.0))
    return dn + smax <= tol
