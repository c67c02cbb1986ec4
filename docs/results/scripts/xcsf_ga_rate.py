"""XCSF on the arm protocol: GA invocations, coverings, macro/micro counts.

Counted per 1000 learning iterations.

usage: python docs/results/scripts/xcsf_ga_rate.py SCENARIO TRAIN_STEPS [key=value ...] > out.txt
(seed 0; a test only at the end). Session 10 output: docs/results/data/s10/xcsf_ga_rate_*.txt.
A GA marks every RF of its match set and its children with ts = t; a covering marks one new RF.
"""
import sys
import time

import numpy as np
import yaml
from kinlearn.experiment import engine, sources
from kinlearn.scenario import load_scenario

name, steps = sys.argv[1], int(sys.argv[2])
ov = {"protocol.train_steps": steps, "protocol.test_every": steps}
for e in sys.argv[3:]:
    k, v = e.split("=", 1)
    ov[k] = yaml.safe_load(v)
sc = load_scenario(name, overrides=ov)


def find_core(obj, depth=0):
    """The XCSF core object under ``obj`` (searched through attributes, depth <= 4), or None."""
    if hasattr(obj, 'pop') and hasattr(obj, 'learn_joints'):
        return obj
    if depth > 4 or not hasattr(obj, '__dict__'):
        return None
    for _k, v in vars(obj).items():
        r = find_core(v, depth + 1)
        if r is not None:
            return r
    return None


st = dict(core=None, last=0, ga=0, cov=0, gasz=[], log=[])
orig = sources.LearnedSource.observe


def observe(self, q, x, learn):
    """``LearnedSource.observe``, counting GA invocations and coverings on each new iteration."""
    r = orig(self, q, x, learn)
    c = st['core'] = st['core'] or find_core(self.learner)
    T = c.iterations
    if T != st['last']:
        size = c.n_rfs
        marked = int(np.count_nonzero(c.pop.ts[:size] == T))
        if marked >= 3:
            st['ga'] += 1
            st['gasz'].append(marked)
        elif marked >= 1:
            st['cov'] += 1
        st['last'] = T
        if T % 1000 == 0:
            numsum = int(c.pop.num[:size].sum())
            st['log'].append((T, st['ga'], st['cov'], size, numsum,
                              float(np.mean(st['gasz'])) if st['gasz'] else 0, int(c.condensing)))
            st['ga'] = st['cov'] = 0
            st['gasz'] = []
    return r


sources.LearnedSource.observe = observe
t0 = time.time()
res = engine.run_direct(sc, int(ov.get('seed', 0)))
print('T ga cov macro micro marked_per_ga condensing')
for row in st['log']:
    print(*[round(v, 1) if isinstance(v, float) else v for v in row])
print('final', {k: (round(v, 3) if isinstance(v, float) else v) for k, v in res.final.items()},
      round(time.time() - t0), 's')
