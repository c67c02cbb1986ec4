"""Condensation and greedy compaction (thesis 4.5.2): purge the evolutionary overhead.

Condensation switches crossover and mutation off (the GA only reproduces, so
subsumption and deletion concentrate numerosity on the fit RFs). Greedy compaction
goes through the experienced RFs (exp > theta_sub) from the most accurate on; each
absorbs the numerosity of every other RF that matches its center.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from kinlearn_xcsf import params as P
from kinlearn_xcsf.fields import sqdist_rows
from kinlearn_xcsf.models import reset_gain_at
from kinlearn_xcsf.population import SIZE, Population, remove_slot


@njit(cache=True)
def _centered_intercept(prm: np.ndarray) -> int:
    return int(prm[P.INTERCEPT]) if prm[P.CENTERED] > 0 else -1


@njit(cache=True)
def start_condensation(pop: Population, prm: np.ndarray, reset_gains: bool) -> None:
    """Turn the GA into pure reproduction; optionally reset every RLS gain to P0."""
    prm[P.CONDENSING] = 1.0
    if reset_gains:
        for j in range(pop.meta[SIZE]):
            reset_gain_at(pop, j, prm[P.RLS_DELTA], _centered_intercept(prm))


@njit(cache=True)
def greedy_compaction(pop: Population, prm: np.ndarray) -> int:
    """Greedy compaction; returns the number of RFs removed (numerosity is conserved)."""
    size = pop.meta[SIZE]
    theta_sub = prm[P.THETA_SUB]
    cand = np.empty(size, np.int64)
    nc = 0
    for j in range(size):
        if pop.exp[j] > theta_sub:
            cand[nc] = j
            nc += 1
    cand = cand[:nc]
    order = cand[np.argsort(pop.err[cand], kind="mergesort")]
    dead = pop.mark
    tri, center = pop.tri, pop.center
    for j in range(size):
        dead[j] = 0  # 0 alive and not yet processed, 1 absorbed, 2 processed subsumer
    for a in order:
        if dead[a] != 0:
            continue
        dead[a] = 2
        ca = pop.center[a]
        for b in range(size):
            if dead[b] != 0:
                continue
            if sqdist_rows(tri[b], center[b], ca) <= 1.0:
                pop.num[a] += pop.num[b]
                pop.num[b] = 0
                dead[b] = 1
    removed = 0
    for j in range(size - 1, -1, -1):
        if dead[j] == 1:
            remove_slot(pop, j)
            removed += 1
    return removed
