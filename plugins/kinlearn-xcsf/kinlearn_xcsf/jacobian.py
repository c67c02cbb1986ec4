"""XCSF as a Jacobian learner: RFs on normalized joints, local models dq -> dx (thesis 8.5.3)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from kinlearn.learning import FloatArray, LearnerSpec, Sample, check_sample

from kinlearn_xcsf.core import XcsfCore
from kinlearn_xcsf.params import XcsfParams


class XcsfJacobian:
    """Learns J(q) from samples (q, dq, dx): each RF holds dx ~= beta^T dq (no intercept).

    J(q) is the fitness-weighted mean of beta^T over the RFs matching the normalized q
    that have seen at least 2n samples (thesis 8.5.3), with closest-classifier fallback.
    """

    def __init__(self, spec: LearnerSpec, params: XcsfParams) -> None:
        self.spec = spec
        self.params = params
        n, m = spec.n_joints, spec.n_task
        self.core = XcsfCore(n, n, m, params, spec.seed)
        self._lo = spec.lower
        self._scale = 1.0 / (spec.upper - spec.lower)
        self._min_exp = params.min_control_experience(n)

    def _normalize(self, q: FloatArray) -> FloatArray:
        return (np.asarray(q, dtype=np.float64) - self._lo) * self._scale

    def learn(self, sample: Sample) -> None:
        """One XCSF iteration on (normalized q, dq, dx).

        Raises:
            kinlearn.errors.SampleError: a sample no model should learn
                (:func:`kinlearn.learning.check_sample`); nothing changes. Without that check
                a q far outside the box overflows the matching and covering never matches.
        """
        check_sample(sample, self.spec, "xcsf")
        self.core.learn_joints(sample.q, self._lo, self._scale, sample.dq, sample.dx)

    def learn_many(self, samples: Sequence[Sample]) -> None:
        """Learn the samples in order."""
        for s in samples:
            self.learn(s)

    def jacobian(self, q: FloatArray) -> FloatArray:
        """Predicted J(q), shape (n_task, n_joints)."""
        q = np.asarray(q, dtype=np.float64)
        return self.core.jacobian_joints(q, self._lo, self._scale, self._min_exp)

    @property
    def n_rfs(self) -> int:
        """Distinct receptive fields (macro-classifiers)."""
        return self.core.n_rfs

    def condense(self) -> None:
        """Start condensation now (see XcsfParams.condense_after)."""
        self.core.condense()

    def compact(self) -> int:
        """Greedy compaction now; returns the number of RFs merged away."""
        return self.core.compact()

    def get_state(self) -> dict[str, FloatArray]:
        """The population and the RNG as arrays."""
        return self.core.get_state()

    def set_state(self, state: dict[str, FloatArray]) -> None:
        """Restore :meth:`get_state`."""
        self.core.set_state(state)
