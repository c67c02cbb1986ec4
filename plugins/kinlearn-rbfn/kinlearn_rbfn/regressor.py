"""RBFN function approximator y = f(x) (thesis section 2.4, eq. 2.23-2.28, Fig. 2.8).

Neurons on a grid over the normalized input box; neuron r holds a local model
h_r(x) = theta_r^T u_r with u_r = [1] (``model="constant"``, thesis eq. 2.25) or
u_r = [x~ - c_r; 1] (``model="linear"``, centred on the neuron), trained per sample by
weighted RLS or by the gradient rule (thesis eq. 2.28), vectorized over the active
neurons. Prediction: h(x) = sum phi_r h_r / sum phi_r (or the unnormalized sum).
"""

from __future__ import annotations

import numpy as np
from kinlearn.learning import FloatArray, RegressionSpec

from kinlearn_rbfn import kernels
from kinlearn_rbfn.grid import Grid
from kinlearn_rbfn.params import RbfnParams
from kinlearn_rbfn.state import checked


class RbfnRegressor:
    """Radial basis function network for online regression.

    Attributes:
        spec: the regression problem (input box, output size).
        params: the network's parameters.
        grid: neuron centres on the normalized input box.
        theta: local models, shape (k^n, d, n_out), d = 1 (constant) or n_in + 1 (linear).
        P: RLS gain matrices, shape (k^n, d, d).

    """

    def __init__(self, spec: RegressionSpec, params: RbfnParams) -> None:
        self.spec = spec
        self.params = params
        self.grid = Grid.make(spec.n_in, params.grid, params.placement)
        self._linear = params.model == "linear"
        d = spec.n_in + 1 if self._linear else 1
        self.grid.check_memory(d * d + d * spec.n_out)
        R = self.grid.size
        self._lower = np.array(spec.lower)
        self._inv_range = 1.0 / (np.array(spec.upper) - self._lower)
        self.theta = np.zeros((R, d, spec.n_out))
        self.P = np.broadcast_to(np.eye(d) * params.delta, (R, d, d)).copy()
        self._trace_max = params.trace_max * d
        self._inv_s2 = 1.0 / params.sigma**2
        self._idx_buf = np.zeros((2, R), dtype=np.int64)
        self._val_buf = np.zeros((2, R))

    def _normalized(self, x: FloatArray) -> FloatArray:
        return (self.spec.check_input(x, "the RBFN regressor") - self._lower) * self._inv_range

    def _regressors(self, xn: FloatArray, idx: np.ndarray) -> FloatArray:
        """u_r of the neurons idx, shape (len(idx), d)."""
        ones = np.ones((idx.size, 1))
        if not self._linear:
            return ones
        return np.hstack([xn[None, :] - self.grid.centers(idx), ones])

    def _active_set(self, xn: FloatArray) -> tuple[np.ndarray, FloatArray]:
        """Indices and activities of the active neurons (copies; possibly empty)."""
        m, row = kernels.active_set(xn, self.grid.axis, self._inv_s2, self.params.threshold,
                                    self._idx_buf, self._val_buf)
        return self._idx_buf[row, :m].copy(), self._val_buf[row, :m].copy()

    def _active(self, xn: FloatArray) -> tuple[np.ndarray, FloatArray]:
        idx, phi = self._active_set(xn)
        if idx.size == 0:
            r, v = kernels.nearest(xn, self.grid.axis, self._inv_s2)
            return np.array([r]), np.array([v if v > 0 else 1.0])
        return idx, phi

    def learn_one(self, x: FloatArray, y: FloatArray) -> None:
        """Update the active neurons with one pair (x, y).

        Raises:
            ValueError: x or y of another size, or non-finite (the model is unchanged).
        """
        p = self.params
        x, y = self.spec.check_sample(x, y, "the RBFN regressor")
        xn = self._normalized(x)
        idx, phi = self._active_set(xn)
        if idx.size == 0:
            return
        U = self._regressors(xn, idx)                      # (m, d)
        th = self.theta[idx]                               # (m, d, k)
        local = np.einsum("rd,rdk->rk", U, th)             # (m, k) local predictions
        uu = np.einsum("rd,rd->r", U, U)                   # (m,)
        w = phi / phi.sum() if p.weighting == "normalized" else phi
        if p.trainer == "rls":
            Pm = self.P[idx]
            Pu = np.einsum("rij,rj->ri", Pm, U)
            g = Pu / (p.forgetting / w + np.einsum("rd,rd->r", U, Pu))[:, None]
            th += g[:, :, None] * (y[None, :] - local)[:, None, :]
            Pm -= g[:, :, None] * Pu[:, None, :]
            if p.forgetting != 1.0:
                Pm /= p.forgetting
                tr = np.trace(Pm, axis1=1, axis2=2)
                Pm *= np.where(tr > self._trace_max, self._trace_max / tr, 1.0)[:, None, None]
            self.P[idx] = Pm
        elif p.error == "local":
            th += (p.learning_rate * w / uu)[:, None, None] * U[:, :, None] \
                * (y[None, :] - local)[:, None, :]
        else:
            share = phi / phi.sum() if p.normalized else phi
            err = y - share @ local
            f = p.learning_rate * share / (uu * float(share @ share))
            th += f[:, None, None] * U[:, :, None] * err[None, None, :]
        self.theta[idx] = th

    def predict_one(self, x: FloatArray) -> FloatArray:
        """h(x), shape (n_out,)."""
        xn = self._normalized(x)
        idx, phi = self._active(xn)
        local = np.einsum("rd,rdk->rk", self._regressors(xn, idx), self.theta[idx])
        out = phi @ local
        return out / phi.sum() if self.params.normalized else out

    def normalized_activity(self, x: FloatArray) -> FloatArray:
        """phi_r(x) / sum_s phi_s(x) of every neuron, shape (k^n,) (thesis Fig. 2.8b)."""
        phi = kernels.activities_numpy(self._normalized(x), self.grid.axis, self.params.sigma)
        return phi / phi.sum()

    @property
    def n_rfs(self) -> int:
        """Number of neurons k^n."""
        return self.grid.size

    def get_state(self) -> dict[str, FloatArray]:
        """The local models and their RLS gain matrices as arrays."""
        return {"theta": self.theta.copy(), "P": self.P.copy()}

    def set_state(self, state: dict[str, FloatArray]) -> None:
        """Restore :meth:`get_state` output (checked against this network's shapes)."""
        arrays = checked(state, {"theta": self.theta.shape, "P": self.P.shape},
                         "rbfn regressor state", f"{self.params.grid}^{self.spec.n_in}")
        self.theta, self.P = arrays["theta"], arrays["P"]
