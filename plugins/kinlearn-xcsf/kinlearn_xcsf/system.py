"""One XCSF learning iteration and the system prediction, compiled end to end.

learn_step: match set (cover if empty) -> update errors, set sizes and local models
-> shared fitness -> GA if due. predict: fitness-weighted mean of the local models of
the matching RFs, with closest-classifier fallback.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from kinlearn_xcsf.condensation import greedy_compaction, start_condensation
from kinlearn_xcsf.covering import cover
from kinlearn_xcsf.deletion import delete_excess
from kinlearn_xcsf.fields import (
    box_ratios,
    inside_rows,
    match,
    nearest_from_ratios,
    prefilter_one,
    record_match,
    recorded_match,
    refresh_shape,
    sqdist_rows,
)
from kinlearn_xcsf.fitness import update_fitness, update_match_set
from kinlearn_xcsf.ga import breed, ga_due
from kinlearn_xcsf.population import SIZE, WIDE, Population, T, unpack


@njit(cache=True)
def learn_step(pop: Population, x: np.ndarray, u: np.ndarray, y: np.ndarray,
               prm: np.ndarray, rng: np.ndarray, pred: np.ndarray) -> int:
    """Learn one sample: x normalized input (n,), u regressor (d,), y target (k,).

    ``pred`` (k,) receives the system prediction of this iteration's match set before
    the update (the thesis' training error is measured on it). Returns the size of the
    match set the sample updated.
    """
    t = pop.meta[T] + 1
    pop.meta[T] = t
    midx = pop.midx
    nm = match(pop, x, midx)
    while nm == 0:
        cover(pop, x, y, t, prm, rng)
        delete_excess(pop, prm, rng)
        nm = match(pop, x, midx)
    record_match(pop, x, nm)  # a query at x reuses it unless the GA changes the population
    _set_prediction(pop, midx, nm, u, pred)
    update_match_set(pop, midx, nm, x, u, y, prm)
    update_fitness(pop, midx, nm, prm)
    if ga_due(pop, midx, nm, t, prm):
        _ga_tracking_match(pop, x, nm, t, prm, rng)
    return nm


@njit(cache=True)
def _ga_tracking_match(pop: Population, x: np.ndarray, nm: int, t: int, prm: np.ndarray,
                       rng: np.ndarray) -> None:
    """run_ga, and the match set of x afterwards recorded without a new matching pass.

    The GA reshapes no existing RF; it adds children and deletion removes RFs, moving the
    last slot into the hole. The RFs of the match set are marked (pop.inm, which moves with
    its slot), surviving children get the exact test (the arithmetic of match()), and the
    marked live slots in slot order are then exactly what match(x) would return. The
    prefilter flags of this iteration's match move the same way, children get theirs
    from prefilter_one, so the WIDE hint a fresh match would write is known too.
    """
    midx, inm, flags = pop.midx, pop.inm, pop.flags
    for q in range(nm):
        inm[midx[q]] = 1
    first = breed(pop, midx, nm, t, prm, rng)
    tri, center = pop.tri, pop.center
    for c in range(first, pop.meta[SIZE]):
        inm[c] = np.uint8(1) if inside_rows(tri[c], center[c], x) else np.uint8(0)
        flags[c] = prefilter_one(pop, x, c)
    delete_excess(pop, prm, rng)
    size = pop.meta[SIZE]
    words = inm.view(np.uint64)
    m = 0
    for w in range(words.shape[0]):
        if words[w] != 0:
            for j in range(8 * w, 8 * w + 8):
                if inm[j] != 0:
                    if j < size:
                        midx[m] = j
                        m += 1
                    inm[j] = 0
    wide = -1
    if pop.meta[WIDE] == 0 or (pop.meta[T] & 63) == 0:
        # a fresh match runs the prefilter; this iteration's match did too, so every
        # live slot's flag is that of x (flags are 0 or 1)
        c = 0
        for j in range(size):
            c += flags[j]
        wide = 1 if 4 * c > size else 0
    record_match(pop, x, m, wide)


@njit(cache=True)
def _set_prediction(pop: Population, midx: np.ndarray, nm: int, u: np.ndarray,
                    pred: np.ndarray) -> None:
    """Pred = sum_M F beta^T u / sum_M F."""
    d, k = pop.beta.shape[1], pop.beta.shape[2]
    for o in range(k):
        pred[o] = 0.0
    wsum = 0.0
    for q in range(nm):
        j = midx[q]
        w = pop.fit[j]
        wsum += w
        for o in range(k):
            s = 0.0
            for i in range(d):
                s += pop.beta[j, i, o] * u[i]
            pred[o] += w * s
    if wsum > 0.0:
        for o in range(k):
            pred[o] /= wsum


@njit(cache=True)
def _accumulate(pop: Population, midx: np.ndarray, nm: int, min_exp: int,
                out: np.ndarray) -> float:
    wsum = 0.0
    for q in range(nm):
        j = midx[q]
        if pop.exp[j] < min_exp:
            continue
        w = pop.fit[j]
        _add_scaled(out, w, pop.beta[j])
        wsum += w
    return wsum


@njit(cache=True)
def _add_scaled(out: np.ndarray, w: float, B: np.ndarray) -> None:
    """Add w B to ``out`` in place (out += w B), elementwise over (d, k)."""
    d, k = out.shape
    for a in range(d):
        for o in range(k):
            out[a, o] += w * B[a, o]


@njit(cache=True)
def _zero(out: np.ndarray) -> None:
    d, k = out.shape
    for a in range(d):
        for o in range(k):
            out[a, o] = 0.0


@njit(cache=True)
def _scale(out: np.ndarray, f: float) -> None:
    d, k = out.shape
    for a in range(d):
        for o in range(k):
            out[a, o] *= f


@njit(cache=True)
def _copy_beta(pop: Population, j: int, out: np.ndarray) -> None:
    d, k = out.shape
    for a in range(d):
        for o in range(k):
            out[a, o] = pop.beta[j, a, o]


@njit(cache=True)
def mixed_model(pop: Population, x: np.ndarray, min_exp: int, closest: bool,
                out: np.ndarray, hole_micro: int = 0, hole_sigma: float = 0.0) -> int:
    """Fitness-weighted mean of the local coefficients beta (d, k) at x, into ``out``.

    Order of fallbacks: matching RFs with exp >= min_exp; the nearest such RF (closest
    classifier), or with ``hole_micro`` > 0 the nearest such RFs up to that many
    micro-classifiers (:func:`closest_model`), or with ``hole_sigma`` > 0 all such RFs
    under a Gaussian kernel of their centres (:func:`kernel_model`); matching RFs of any
    experience; the nearest RF; zeros. Returns the number of RFs that went into the mixture.
    """
    _zero(out)
    if pop.meta[SIZE] == 0:
        return 0
    midx = pop.midx
    nm = recorded_match(pop, x)
    if nm < 0:
        nm = match(pop, x, midx)
        record_match(pop, x, nm)
    wsum = _accumulate(pop, midx, nm, min_exp, out)
    if wsum > 0.0:
        _scale(out, 1.0 / wsum)
        return nm
    ratios = False
    if closest and hole_micro > 0:
        used = closest_model(pop, x, min_exp, hole_micro, out)
        if used > 0:
            return used
    elif closest and hole_sigma > 0.0:
        used = kernel_model(pop, x, min_exp, hole_sigma, out)
        if used > 0:
            return used
    elif closest:
        box_ratios(pop, x)
        ratios = True
        j = nearest_from_ratios(pop, x, min_exp)
        if j >= 0:
            _copy_beta(pop, j, out)
            return 1
    if min_exp > 0:
        _zero(out)
        wsum = _accumulate(pop, midx, nm, 0, out)
        if wsum > 0.0:
            _scale(out, 1.0 / wsum)
            return nm
        if closest:
            if not ratios:          # the hole rules found no experienced RF: ratios for x
                box_ratios(pop, x)
            j = nearest_from_ratios(pop, x, 0)
            if j >= 0:
                _copy_beta(pop, j, out)
                return 1
    _zero(out)
    return 0


@njit(cache=True)
def closest_model(pop: Population, x: np.ndarray, min_exp: int, k_micro: int,
                  out: np.ndarray) -> int:
    """Closest-classifier matching: the fitness-weighted mean of the nearest RFs, into ``out``.

    The RFs with exp >= min_exp are taken in order of their ellipsoidal distance d^2 to x
    until their numerosities add up to ``k_micro`` (the thesis' Java XCSF, compaction type 1,
    numClosestMatch 20); they need not contain x. Returns the number of RFs taken (0: no RF
    has that experience; ``out`` is then zero).
    """
    _zero(out)
    size = pop.meta[SIZE]
    d2 = np.empty(size)
    idx = np.empty(size, dtype=np.int64)
    m = 0
    for j in range(size):
        if pop.exp[j] >= min_exp:
            d2[m] = sqdist_rows(pop.tri[j], pop.center[j], x)
            idx[m] = j
            m += 1
    if m == 0:
        return 0
    order = np.argsort(d2[:m], kind="mergesort")   # stable: ties keep slot order
    wsum = 0.0
    micro = 0
    used = 0
    for q in range(m):
        j = idx[order[q]]
        w = pop.fit[j]
        _add_scaled(out, w, pop.beta[j])
        wsum += w
        micro += pop.num[j]
        used += 1
        if micro >= k_micro:
            break
    if wsum > 0.0:
        _scale(out, 1.0 / wsum)
        return used
    _zero(out)
    return 0


@njit(cache=True)
def kernel_model(pop: Population, x: np.ndarray, min_exp: int, sigma: float,
                 out: np.ndarray) -> int:
    """Every RF with exp >= min_exp weighted by fitness * exp(-|x - c|^2 / sigma^2), into ``out``.

    c is the RF's centre; the kernel is the RBFN's (thesis 2.4, with radius sigma in normalized
    input units), so that a query between RFs mixes its neighbours by distance.
    The exponent is taken relative to the nearest centre, which leaves the mean unchanged
    and keeps it finite. Returns the number of RFs with a positive weight (0: no RF has that
    experience; ``out`` is then zero).
    """
    _zero(out)
    size = pop.meta[SIZE]
    e2 = np.empty(size)
    nearest = np.inf
    for j in range(size):
        e2[j] = -1.0
        if pop.exp[j] >= min_exp:
            s = 0.0
            for i in range(x.shape[0]):
                t = x[i] - pop.center[j, i]
                s += t * t
            e2[j] = s
            nearest = min(nearest, s)
    if nearest == np.inf:
        return 0
    inv = 1.0 / (sigma * sigma)
    wsum = 0.0
    used = 0
    for j in range(size):
        if e2[j] >= 0.0:
            w = pop.fit[j] * np.exp(-(e2[j] - nearest) * inv)
            if w > 0.0:
                _add_scaled(out, w, pop.beta[j])
                wsum += w
                used += 1
    if wsum > 0.0:
        _scale(out, 1.0 / wsum)
        return used
    _zero(out)
    return 0


@njit(cache=True)
def query_model(pop: Population, x: np.ndarray, min_exp: int, closest: bool, ccm: int,
                out: np.ndarray, hole_sigma: float = 0.0) -> int:
    """The model a query uses.

    :func:`closest_model` if ``ccm`` > 0 (falling back to :func:`mixed_model` when no RF
    qualifies), else :func:`mixed_model`, with ``-ccm`` micro-classifiers of closest-classifier
    matching in the holes if ``ccm`` < 0 (``hole_k``), or the kernel of radius ``hole_sigma``
    in the holes if that is > 0 (:func:`kernel_model`).
    """
    if ccm > 0:
        used = closest_model(pop, x, min_exp, ccm, out)
        if used > 0:
            return used
    return mixed_model(pop, x, min_exp, closest, out, -ccm if ccm < 0 else 0, hole_sigma)


@njit(cache=True)
def predict(pop: Population, x: np.ndarray, u: np.ndarray, min_exp: int, closest: bool,
            work: np.ndarray, out: np.ndarray, ccm: int = 0, hole_sigma: float = 0.0) -> int:
    """System prediction y = beta_mix^T u into ``out`` (k,); ``work`` is a (d, k) buffer."""
    used = query_model(pop, x, min_exp, closest, ccm, work, hole_sigma)
    d, k = work.shape
    for o in range(k):
        s = 0.0
        for i in range(d):
            s += work[i, o] * u[i]
        out[o] = s
    return used


@njit(cache=True)
def predict_many(pop: Population, X: np.ndarray, U: np.ndarray, min_exp: int, closest: bool,
                 out: np.ndarray, ccm: int = 0, hole_sigma: float = 0.0) -> None:
    """Predict for every row of X (normalized inputs) and U (regressors) into out (N, k)."""
    work = np.empty((U.shape[1], out.shape[1]))
    for r in range(X.shape[0]):
        predict(pop, X[r], U[r], min_exp, closest, work, out[r], ccm, hole_sigma)


# ---------------------------------------------------------------------------
# Entry points called from Python: they take the flat buffers (see population.py).
@njit(cache=True)
def learn_packed(f8: np.ndarray, i8: np.ndarray, f4: np.ndarray, u1: np.ndarray,
                 lay: np.ndarray, x: np.ndarray, u: np.ndarray, y: np.ndarray,
                 prm: np.ndarray, rng: np.ndarray, pred: np.ndarray) -> int:
    """:func:`learn_step` on the packed population."""
    return learn_step(unpack(f8, i8, f4, u1, lay), x, u, y, prm, rng, pred)


@njit(cache=True)
def _normalized(q: np.ndarray, lo: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """(q - lo) * scale elementwise: the same two roundings as the NumPy expression."""
    x = np.empty(q.shape[0])
    for i in range(q.shape[0]):
        x[i] = (q[i] - lo[i]) * scale[i]
    return x


@njit(cache=True)
def learn_joints_packed(f8: np.ndarray, i8: np.ndarray, f4: np.ndarray, u1: np.ndarray,
                        lay: np.ndarray, q: np.ndarray, lo: np.ndarray, scale: np.ndarray,
                        u: np.ndarray, y: np.ndarray, prm: np.ndarray, rng: np.ndarray,
                        pred: np.ndarray) -> int:
    """:func:`learn_step` on the packed population at the normalized input (q - lo) * scale."""
    return learn_step(unpack(f8, i8, f4, u1, lay), _normalized(q, lo, scale), u, y, prm, rng,
                      pred)


@njit(cache=True)
def jacobian_joints_packed(f8: np.ndarray, i8: np.ndarray, f4: np.ndarray, u1: np.ndarray,
                           lay: np.ndarray, q: np.ndarray, lo: np.ndarray, scale: np.ndarray,
                           min_exp: int, closest: bool, work: np.ndarray,
                           out: np.ndarray, ccm: int = 0, hole_sigma: float = 0.0) -> int:
    """Out (k, d) = the transpose of :func:`query_model` at (q - lo) * scale; ``work`` (d, k)."""
    used = query_model(unpack(f8, i8, f4, u1, lay), _normalized(q, lo, scale), min_exp,
                       closest, ccm, work, hole_sigma)
    d, k = work.shape
    for o in range(k):
        for a in range(d):
            out[o, a] = work[a, o]
    return used


@njit(cache=True)
def mixed_model_packed(f8: np.ndarray, i8: np.ndarray, f4: np.ndarray, u1: np.ndarray,
                       lay: np.ndarray, x: np.ndarray, min_exp: int, closest: bool,
                       out: np.ndarray, ccm: int = 0, hole_sigma: float = 0.0) -> int:
    """:func:`query_model` on the packed population."""
    return query_model(unpack(f8, i8, f4, u1, lay), x, min_exp, closest, ccm, out,
                       hole_sigma)


@njit(cache=True)
def predict_packed(f8: np.ndarray, i8: np.ndarray, f4: np.ndarray, u1: np.ndarray,
                   lay: np.ndarray, x: np.ndarray, u: np.ndarray, min_exp: int,
                   closest: bool, work: np.ndarray, out: np.ndarray, ccm: int = 0,
                   hole_sigma: float = 0.0) -> int:
    """:func:`predict` on the packed population."""
    return predict(unpack(f8, i8, f4, u1, lay), x, u, min_exp, closest, work, out, ccm,
                   hole_sigma)


@njit(cache=True)
def predict_many_packed(f8: np.ndarray, i8: np.ndarray, f4: np.ndarray, u1: np.ndarray,
                        lay: np.ndarray, X: np.ndarray, U: np.ndarray, min_exp: int,
                        closest: bool, out: np.ndarray, ccm: int = 0,
                        hole_sigma: float = 0.0) -> None:
    """:func:`predict_many` on the packed population."""
    predict_many(unpack(f8, i8, f4, u1, lay), X, U, min_exp, closest, out, ccm,
                 hole_sigma)


@njit(cache=True)
def refresh_all_packed(f8: np.ndarray, i8: np.ndarray, f4: np.ndarray, u1: np.ndarray,
                       lay: np.ndarray) -> None:
    """Recompute the derived shape arrays of every live RF."""
    pop = unpack(f8, i8, f4, u1, lay)
    pop.reuse[0] = -1
    for j in range(pop.meta[SIZE]):
        refresh_shape(pop, j)


@njit(cache=True)
def compact_packed(f8: np.ndarray, i8: np.ndarray, f4: np.ndarray, u1: np.ndarray,
                   lay: np.ndarray, prm: np.ndarray) -> int:
    """:func:`greedy_compaction` on the packed population."""
    return greedy_compaction(unpack(f8, i8, f4, u1, lay), prm)


@njit(cache=True)
def condense_packed(f8: np.ndarray, i8: np.ndarray, f4: np.ndarray, u1: np.ndarray,
                    lay: np.ndarray, prm: np.ndarray, reset_gains: bool) -> None:
    """:func:`start_condensation` on the packed population."""
    start_condensation(unpack(f8, i8, f4, u1, lay), prm, reset_gains)
