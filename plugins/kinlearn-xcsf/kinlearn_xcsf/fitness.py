"""Updates of the match set: prediction error, match-set size, accuracy and shared fitness.

Thesis eqs. 4.2-4.6, spec ALGORITHMS.md 4 steps 2-3. Error and match-set size follow
the moyenne adaptive modifiee rule: rate max(1/exp, beta), i.e. a running mean for
the first 1/beta samples and the delta rule afterwards.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from kinlearn_xcsf import params as P
from kinlearn_xcsf.history import store_row
from kinlearn_xcsf.models import abs_error, rls_step
from kinlearn_xcsf.population import Population


@njit(cache=True)
def update_match_set(pop: Population, midx: np.ndarray, nm: int, x: np.ndarray,
                     u: np.ndarray, y: np.ndarray, prm: np.ndarray) -> None:
    """Exp += 1; error e = mean|y - beta^T u|; epsilon, psi by MAM; RLS; history.

    e is taken before the RLS update (a-priori, default) or after it (a-posteriori).
    """
    beta = prm[P.BETA]
    lam = prm[P.RLS_LAMBDA]
    posterior = prm[P.POSTERIOR] > 0
    # the arrays, not the population tuple, go into the per-RF calls (see models.rls_step)
    num, exp, err, msize = pop.num, pop.exp, pop.err, pop.msize
    gain, coef = pop.gain, pop.beta
    hist, hcount, hhead = pop.hist, pop.hcount, pop.hhead
    set_num = 0
    for q in range(nm):
        set_num += num[midx[q]]
    pu = np.empty(gain.shape[1])
    for q in range(nm):
        j = midx[q]
        exp[j] += 1
        rate = max(1.0 / exp[j], beta)
        if posterior:
            rls_step(gain[j], coef[j], u, y, lam, pu)
        e = abs_error(coef[j], u, y)
        err[j] += rate * (e - err[j])
        msize[j] += rate * (set_num - msize[j])
        if not posterior:
            rls_step(gain[j], coef[j], u, y, lam, pu)
        store_row(hist, hcount, hhead, j, x, u, y)


@njit(cache=True)
def accuracy(err: float, prm: np.ndarray) -> float:
    """Kappa = 1 if err < eps0 else alpha (err / eps0)^-nu."""
    eps0 = prm[P.EPS0]
    if err < eps0:
        return 1.0
    return prm[P.ALPHA] * (err / eps0) ** (-prm[P.NU])


@njit(cache=True)
def update_fitness(pop: Population, midx: np.ndarray, nm: int, prm: np.ndarray) -> None:
    """Fitness sharing: F += beta (kappa num / sum_M kappa num - F)."""
    beta = prm[P.BETA]
    total = 0.0
    kap = np.empty(nm)
    for q in range(nm):
        j = midx[q]
        kap[q] = accuracy(pop.err[j], prm) * pop.num[j]
        total += kap[q]
    if total <= 0.0:
        return
    for q in range(nm):
        j = midx[q]
        pop.fit[j] += beta * (kap[q] / total - pop.fit[j])
