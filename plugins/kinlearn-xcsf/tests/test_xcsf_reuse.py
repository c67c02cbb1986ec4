"""A query at the input of the last update reuses its match set: pinned to the full match."""

import numpy as np
import pytest
from kinlearn.learning import LearnerSpec, Sample, create
from kinlearn_xcsf.population import WIDE


def _stream(count, n, m, seed):
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(m, n))
    for _ in range(count):
        q = rng.uniform(-1, 1, n)
        dq = rng.normal(size=n)
        J = A * (1.0 + 0.5 * np.sin(2.0 * q))  # a Jacobian that varies with q
        yield Sample(q=q, dq=dq, x=np.zeros(m), dx=J @ dq)


def _pair(n=5, m=2, **params):
    spec = LearnerSpec(n, m, (-1.0,) * n, (1.0,) * n, seed=4)
    kw = {"n_max": 400, "theta_ga": 5, "cover_radius_min": 0.2, "cover_radius_max": 0.6,
          **params}
    return create("xcsf", spec, **kw), create("xcsf", spec, **kw)


def _lockstep(a, b, samples, other):
    """a reuses the recorded match set, b is forced to match afresh every time."""
    reused = tracked = wide = 0
    for i, s in enumerate(samples):
        a.learn(s)
        b.learn(s)
        reused += int(a.impl.core.pop.reuse[0] >= 0)
        tracked += int(a.impl.core.pop.reuse[1] >= 0)  # recorded through a GA
        b.impl.core.pop.reuse[0] = -1
        assert np.array_equal(a.jacobian(s.q), b.jacobian(s.q))
        b.impl.core.pop.reuse[0] = -1
        assert np.array_equal(a.jacobian(s.q), b.jacobian(s.q))  # recorded by the query
        if i % 7 == 0:  # a query elsewhere replaces the recorded match set
            b.impl.core.pop.reuse[0] = -1
            assert np.array_equal(a.jacobian(other[i]), b.jacobian(other[i]))
        wide += int(a.impl.core.pop.meta[WIDE])
    return reused, tracked, wide


@pytest.mark.parametrize("n", [5, 3])
def test_reused_match_set_gives_the_same_model_and_state(n):
    a, b = _pair(n=n)
    samples = list(_stream(2500, n, 2, 1))
    other = np.random.default_rng(9).uniform(-1, 1, (len(samples), n))
    reused, tracked, _ = _lockstep(a, b, samples, other)
    assert reused == len(samples)  # every update records its match set, GA or not
    assert tracked > 0  # match sets carried through GA invocations
    sa, sb = a.get_state(), b.get_state()
    assert sa.keys() == sb.keys()
    for k in sa:
        assert np.array_equal(sa[k], sb[k]), k


def test_reuse_with_wide_matching_and_condensation():
    # big RFs: most of them match, so the WIDE matching hint is set and cleared
    a, b = _pair(n=4, cover_radius_min=0.8, cover_radius_max=1.5, condense_after=1500,
                 compact_at=1800)
    samples = list(_stream(2000, 4, 2, 2))
    other = np.random.default_rng(10).uniform(-1, 1, (len(samples), 4))
    reused, _, wide = _lockstep(a, b, samples, other)
    assert reused == len(samples) - 1  # the compaction at 1800 drops the record
    assert wide > 0
    sa, sb = a.get_state(), b.get_state()
    for k in sa:
        assert np.array_equal(sa[k], sb[k]), k


def test_set_state_and_compaction_drop_the_record():
    a, _ = _pair()
    samples = list(_stream(300, 5, 2, 3))
    for s in samples:
        a.learn(s)
    a.jacobian(samples[-1].q)
    assert a.impl.core.pop.reuse[0] >= 0
    a.set_state(a.get_state())
    assert a.impl.core.pop.reuse[0] == -1
    assert not a.impl.core.pop.inm.any()  # the GA's marks are cleared after every use
    a.jacobian(samples[-1].q)
    if a.impl.compact() > 0:
        assert a.impl.core.pop.reuse[0] == -1
