"""GA subsumption (thesis 4.5.1): an accurate, experienced RF that contains an offspring absorbs it."""

from __future__ import annotations

import numpy as np
from numba import njit

from kinlearn_xcsf import params as P
from kinlearn_xcsf.fields import contains, contains_axes
from kinlearn_xcsf.population import Population


@njit(cache=True)
def could_subsume(pop: Population, j: int, prm: np.ndarray) -> bool:
    """Exp > theta_sub and epsilon < eps0."""
    return pop.exp[j] > prm[P.THETA_SUB] and pop.err[j] < prm[P.EPS0]


@njit(cache=True)
def _inside(pop: Population, b: int, a: int, prm: np.ndarray) -> bool:
    if prm[P.SUBSUME_AXES] > 0:
        return contains_axes(pop, b, a)
    return contains(pop, b, a)


@njit(cache=True)
def find_subsumer(pop: Population, child: int, p1: int, p2: int, midx: np.ndarray, nm: int,
                  prm: np.ndarray) -> int:
    """The RF that subsumes ``child``, or -1.

    The parents are tried first (own parent, then the other); then, if
    ``subsume_in_match_set``, the most general (largest) qualifying RF of the match set.
    """
    if could_subsume(pop, p1, prm) and _inside(pop, p1, child, prm):
        return p1
    if p2 != p1 and could_subsume(pop, p2, prm) and _inside(pop, p2, child, prm):
        return p2
    if prm[P.SUBSUME_IN_M] <= 0:
        return -1
    # candidates at least as large as the child, tried from the most general down
    logvol, exp, err = pop.logvol, pop.exp, pop.err
    theta_sub, eps0 = prm[P.THETA_SUB], prm[P.EPS0]
    v_child = logvol[child]
    cand = np.empty(nm, np.int64)
    vol = np.empty(nm)
    m = 0
    for q in range(nm):
        j = midx[q]
        # could_subsume and log_volume on the arrays (no per-RF call with the population)
        if j == p1 or j == p2 or not (exp[j] > theta_sub and err[j] < eps0):
            continue
        v = logvol[j]
        if v >= v_child:
            cand[m] = j
            vol[m] = v
            m += 1
    order = np.argsort(-vol[:m], kind="mergesort")
    for q in order:
        if _inside(pop, cand[q], child, prm):
            return cand[q]
    return -1
