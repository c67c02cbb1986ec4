"""The LWPR Jacobian learners: zeroth order (thesis 8.5.4) and first order (beyond the thesis).

* Zeroth order: learn the forward kinematics x = f(q) from (q, x); J(q) is the
  analytic derivative of the weighted prediction, the derivative of the
  weights included.
* First order: the RFs are activated by the configuration q, their local
  linear models map the joint velocity dq to the task velocity dx without
  intercept, and J(q) is the activation-weighted mean of the local slopes.

Inputs are normalized joints q~ = (q - lower) / (upper - lower) (then divided
by ``norm_in``), so init_D is in units of 1 / (joint range)^2; with
``joint_units="rad"`` they are q - lower in radians (the LWPR library's default).

A task coordinate that is an angle (``spec.periodic``, the egocentric phi) is learned by
each RF on its own branch in zeroth order (:mod:`kinlearn_lwpr.periodic`); the first-order
samples' dx are already the short way round.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from kinlearn.learning import FloatArray, LearnerSpec, Sample

from kinlearn_lwpr.model import LwprModel
from kinlearn_lwpr.normalization import Normalization
from kinlearn_lwpr.params import LwprParams


def output_periods(spec: LearnerSpec, norm: Normalization) -> FloatArray:
    """Per task coordinate, its period 2 pi in normalized output units (0: not periodic)."""
    flags = np.array([spec.is_periodic(i) for i in range(spec.n_task)], dtype=bool)
    return np.where(flags, 2.0 * np.pi / norm.scale_out, 0.0)


class LwprJacobian:
    """LWPR learner of J(q) (a ``kinlearn.learning.JacobianLearner``).

    Args:
        spec: the learning problem (joints, task dimension, limits).
        params: LWPR parameters; ``params.mode`` picks zeroth or first order.
    """

    def __init__(self, spec: LearnerSpec, params: LwprParams) -> None:
        self.spec = spec
        self.params = params
        self.first_order = params.mode == "first"
        self.norm = Normalization.for_joints(spec.lower, spec.upper, spec.n_task,
                                             params.norm_in, params.norm_out,
                                             params.joint_units)
        joint_range = self.norm.inputs(spec.upper) - self.norm.inputs(spec.lower)
        self.model = LwprModel(spec.n_joints, spec.n_task, params,
                               centered=not self.first_order, input_range=joint_range,
                               periods=output_periods(spec, self.norm))

    # learning -----------------------------------------------------------------------------
    def learn(self, sample: Sample) -> None:
        """Zeroth order: learn (q, x); first order: learn (q, dq, dx) unless |dq| is ~0."""
        z = self.norm.inputs(sample.q)
        if self.first_order:
            if np.linalg.norm(sample.dq) < self.params.min_excitation:
                return
            self.model.update(z, self.norm.velocities(sample.dq), self.norm.outputs(sample.dx))
        else:
            self.model.update(z, z, self.norm.outputs(sample.x))

    def learn_many(self, samples: Sequence[Sample]) -> None:
        """Learn samples in order, in one compiled loop."""
        if not samples:
            return
        Q = np.array([s.q for s in samples])
        Z = np.ascontiguousarray(self.norm.inputs(Q))
        if self.first_order:
            dQ = np.array([s.dq for s in samples])
            keep = np.linalg.norm(dQ, axis=1) >= self.params.min_excitation
            U = np.ascontiguousarray(self.norm.velocities(dQ[keep]))
            Y = np.ascontiguousarray(self.norm.outputs(np.array([s.dx for s in samples])[keep]))
            self.model.update_many(np.ascontiguousarray(Z[keep]), U, Y)
        else:
            Y = np.ascontiguousarray(self.norm.outputs(np.array([s.x for s in samples])))
            self.model.update_many(Z, Z, Y)

    # queries ------------------------------------------------------------------------------
    def jacobian(self, q: FloatArray) -> FloatArray:
        """Learned J(q), shape (n_task, n_joints) [task unit / rad]."""
        z = self.norm.inputs(q)
        slopes = self.first_order or self.params.zeroth_jacobian == "slopes"
        Jz = (self.model.slopes(z, self.params.slopes_D_scale) if slopes
              else self.model.jacobian(z)[1])
        return self.norm.denormalize_jacobian(Jz)

    def predict(self, q: FloatArray, dq: FloatArray | None = None) -> tuple[FloatArray, FloatArray]:
        """Prediction with its confidence bound (inf where no RF is trustworthy).

        Zeroth order: the task position x(q) [task unit]. First order: the task
        velocity for the joint velocity ``dq`` [rad/s] (required).

        Returns:
            (prediction, confidence bound), each (n_task,).
        """
        z = self.norm.inputs(q)
        if self.first_order:
            if dq is None:
                raise ValueError("a first-order LWPR model predicts velocities: pass dq")
            u = self.norm.velocities(np.asarray(dq, dtype=np.float64))
        else:
            u = z
        out = self.model.predict(z, u, with_conf=True)
        return (self.norm.denormalize_outputs(out[:, 0].copy()),
                self.norm.denormalize_outputs(out[:, 1].copy()))

    @property
    def n_rfs(self) -> int:
        """RFs per output dimension, averaged over the outputs (rounded).

        LWPR keeps one sub-model per output; see :attr:`rfs_per_output`.
        """
        counts = self.model.rfs_per_output
        return int(round(sum(counts) / len(counts))) if counts else 0

    @property
    def rfs_per_output(self) -> list[int]:
        """Number of RFs of each output's sub-model."""
        return self.model.rfs_per_output

    # state --------------------------------------------------------------------------------
    def get_state(self) -> dict[str, FloatArray]:
        """All RFs and statistics as arrays."""
        return self.model.get_state()

    def set_state(self, state: dict[str, FloatArray]) -> None:
        """Restore :meth:`get_state` output."""
        self.model.set_state(state)
