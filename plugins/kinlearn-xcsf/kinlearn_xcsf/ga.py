"""The steady-state niche GA (thesis 4.4, spec step 4-6).

Runs in a match set M when the numerosity-weighted mean time since its RFs last took
part in a GA exceeds theta_GA. Two parents by tournament; clones (numerosity 1,
experience 0, fitness reduced, error copied, local coefficients copied, RLS gain
reset to P0 as in the thesis implementation); uniform crossover
with probability chi; per child guided mutation with probability p_guided, else
regular mutation; insertion with subsumption; deletion down to N. Under
condensation the children are unchanged clones: each reinforces its parent (or a
subsumer) by one numerosity.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from kinlearn_xcsf import params as P
from kinlearn_xcsf.deletion import delete_excess
from kinlearn_xcsf.fields import refresh_shape, rotation_from_angles
from kinlearn_xcsf.guided import guided_mutate
from kinlearn_xcsf.history import keep_inside
from kinlearn_xcsf.models import reset_gain_at, shift_intercept
from kinlearn_xcsf.operators import crossover, mutate, select_tournament
from kinlearn_xcsf.population import (
    NUMSUM,
    SIZE,
    Population,
    clone_slot,
    new_slot,
    remove_slot,
)
from kinlearn_xcsf.rng import uniform
from kinlearn_xcsf.subsumption import find_subsumer


@njit(cache=True)
def ga_due(pop: Population, midx: np.ndarray, nm: int, t: int, prm: np.ndarray) -> bool:
    """sum_M num (t - ts) / sum_M num > theta_GA."""
    s, w = 0.0, 0.0
    for q in range(nm):
        j = midx[q]
        s += pop.num[j] * (t - pop.ts[j])
        w += pop.num[j]
    return w > 0 and s / w > prm[P.THETA_GA]


@njit(cache=True)
def _clone(pop: Population, parent: int, t: int, prm: np.ndarray) -> int:
    c = new_slot(pop)
    clone_slot(pop, parent, c)
    pop.num[c] = 1
    pop.exp[c] = 0
    pop.ts[c] = t
    pop.fit[c] = prm[P.F_REDUCTION] * pop.fit[parent] / pop.num[parent]
    pop.err[c] = prm[P.E_REDUCTION] * pop.err[parent]
    if prm[P.CHILD_GAIN_RESET] > 0:
        reset_gain_at(pop, c, prm[P.RLS_DELTA], _centered_intercept(prm))
    return c


@njit(cache=True)
def _centered_intercept(prm: np.ndarray) -> int:
    return int(prm[P.INTERCEPT]) if prm[P.CENTERED] > 0 else -1


@njit(cache=True)
def run_ga(pop: Population, midx: np.ndarray, nm: int, t: int, prm: np.ndarray,
           rng: np.ndarray) -> None:
    """One GA invocation in the match set ``midx[:nm]``."""
    breed(pop, midx, nm, t, prm, rng)
    delete_excess(pop, prm, rng)


@njit(cache=True)
def breed(pop: Population, midx: np.ndarray, nm: int, t: int, prm: np.ndarray,
          rng: np.ndarray) -> int:
    """:func:`run_ga` up to the deletion; returns the first slot of the inserted children.

    The children that were neither identical copies nor subsumed occupy the slots from
    the returned one to the end of the live prefix.
    """
    first = pop.meta[SIZE]
    for q in range(nm):
        pop.ts[midx[q]] = t
    p1 = select_tournament(pop, midx, nm, prm, rng)
    p2 = select_tournament(pop, midx, nm, prm, rng)
    a = _clone(pop, p1, t, prm)
    b = _clone(pop, p2, t, prm)
    changed_a = False
    changed_b = False
    condensing = prm[P.CONDENSING] > 0
    if not condensing:
        ic = _centered_intercept(prm)
        if ic >= 0:  # operate on the models relative to the children's own centers
            shift_intercept(pop, a, ic, 1.0)
            shift_intercept(pop, b, ic, 1.0)
        if uniform(rng) < prm[P.CHI]:
            if crossover(pop, a, b, prm, rng):
                changed_a = True
                changed_b = True
                # mutation reads the rotation V only; the other derived arrays are
                # recomputed below (changed) before anything reads them
                n = pop.center.shape[1]
                rotation_from_angles(pop.angles[a], n, pop.rot[a])
                rotation_from_angles(pop.angles[b], n, pop.rot[b])
        p_guided = prm[P.P_GUIDED]
        for child, parent in ((a, p1), (b, p2)):
            done = False
            if p_guided > 0 and uniform(rng) < p_guided:
                done = guided_mutate(pop, child, parent, prm)
            if not done:
                done = mutate(pop, child, prm, rng)
            if done:
                if child == a:
                    changed_a = True
                else:
                    changed_b = True
        if changed_a:
            refresh_shape(pop, a)
            keep_inside(pop, a)
        if changed_b:
            refresh_shape(pop, b)
            keep_inside(pop, b)
        if ic >= 0:  # back to the stored form at the (possibly moved) centers
            shift_intercept(pop, a, ic, -1.0)
            shift_intercept(pop, b, ic, -1.0)
            if prm[P.CHILD_GAIN_RESET] > 0:
                reset_gain_at(pop, a, prm[P.RLS_DELTA], ic)
                reset_gain_at(pop, b, prm[P.RLS_DELTA], ic)
    # insert b first: it is the last slot, so removing it never moves a
    subsume = prm[P.GA_SUBSUME] > 0
    for child, parent, other, changed in ((b, p2, p1, changed_b), (a, p1, p2, changed_a)):
        if not changed:
            pop.num[parent] += 1  # an identical copy: the macro-classifier grows
            remove_slot(pop, child)
        else:
            s = find_subsumer(pop, child, parent, other, midx, nm, prm) if subsume else -1
            if s >= 0:
                pop.num[s] += 1
                remove_slot(pop, child)
        pop.meta[NUMSUM] += 1
    return first
