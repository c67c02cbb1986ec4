"""LWPR as a function approximator y = f(x) (regressor mode of the plugin, thesis Parts I-II).

The inputs are used as the LWPR library uses them: divided by ``norm_in``
(not mapped to a unit box), so init_D = 50 on [-1, 1]^2 means what it means
in the library's cross example.
"""

from __future__ import annotations

import numpy as np
from kinlearn.learning import FloatArray, RegressionSpec

from kinlearn_lwpr.model import LwprModel
from kinlearn_lwpr.normalization import Normalization
from kinlearn_lwpr.params import LwprParams


class LwprRegressor:
    """LWPR regressor (a ``kinlearn.learning.Regressor``); ``params.mode`` is not used.

    Args:
        spec: input and output dimensions; its bounds only scale ``min_D``.
        params: LWPR parameters.
    """

    def __init__(self, spec: RegressionSpec, params: LwprParams) -> None:
        self.spec = spec
        self.params = params
        self.norm = Normalization.for_inputs(spec.n_in, spec.n_out, params.norm_in,
                                             params.norm_out)
        box = (self.norm.inputs(np.asarray(spec.upper, dtype=np.float64))
               - self.norm.inputs(np.asarray(spec.lower, dtype=np.float64)))
        self.model = LwprModel(spec.n_in, spec.n_out, params, centered=True, input_range=box)

    def learn_one(self, x: FloatArray, y: FloatArray) -> None:
        """Update with one input/output pair.

        Raises:
            ValueError: x or y of another size, or non-finite (the model is unchanged).
        """
        x, y = self.spec.check_sample(x, y, "the LWPR regressor")
        z = self.norm.inputs(x)
        yn = self.norm.outputs(y)
        self.model.update(z, z, yn)

    def learn_many(self, X: FloatArray, Y: FloatArray) -> None:
        """Update with the rows of X (N, n_in) and Y (N, n_out), in order.

        Raises:
            ValueError: other shapes or a non-finite value; checked before any row is learned.
        """
        X, Y = self.spec.check_batch(X, Y, "the LWPR regressor")
        Z = np.ascontiguousarray(self.norm.inputs(X))
        Yn = np.ascontiguousarray(self.norm.outputs(Y))
        self.model.update_many(Z, Z, Yn)

    def predict_one(self, x: FloatArray) -> FloatArray:
        """Prediction at x, shape (n_out,)."""
        z = self.norm.inputs(self.spec.check_input(x, "the LWPR regressor"))
        return self.norm.denormalize_outputs(self.model.predict(z, z)[:, 0].copy())

    def predict_conf(self, x: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Prediction and confidence bound at x (inf without support), each (n_out,)."""
        z = self.norm.inputs(self.spec.check_input(x, "the LWPR regressor"))
        out = self.model.predict(z, z, with_conf=True)
        return (self.norm.denormalize_outputs(out[:, 0].copy()),
                self.norm.denormalize_outputs(out[:, 1].copy()))

    def gradient(self, x: FloatArray) -> FloatArray:
        """D prediction / dx at x, shape (n_out, n_in)."""
        z = self.norm.inputs(self.spec.check_input(x, "the LWPR regressor"))
        return self.norm.denormalize_jacobian(self.model.jacobian(z)[1])

    @property
    def n_rfs(self) -> int:
        """RFs per output dimension, averaged over the outputs (rounded)."""
        counts = self.model.rfs_per_output
        return int(round(sum(counts) / len(counts))) if counts else 0

    @property
    def rfs_per_output(self) -> list[int]:
        """Number of RFs of each output's sub-model."""
        return self.model.rfs_per_output

    def get_state(self) -> dict[str, FloatArray]:
        """All RFs and statistics as arrays (the model's state, as the Jacobian learner's)."""
        return self.model.get_state()

    def set_state(self, state: dict[str, FloatArray]) -> None:
        """Restore :meth:`get_state` output."""
        self.model.set_state(state)
