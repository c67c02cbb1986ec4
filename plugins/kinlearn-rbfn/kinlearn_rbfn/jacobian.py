"""The RBFN Jacobian learner (thesis 8.1, 8.5.2; spec ALGORITHMS.md section 3).

k^n neurons on a grid over the normalized joint box; neuron r owns a linear model
dx ~= beta_r^T dq (beta_r: n x m, no intercept) trained by RLS with weight phi_r(q)
(neurons below the activity threshold are skipped), and

    J(q) = sum_r phi_r(q) beta_r^T / sum_r phi_r(q)        (thesis eq. 8.3)

over the active neurons (optionally only those with ``min_experience`` updates). One sample
costs one compiled call (or one vectorized NumPy pass) over the active neurons only; there is
no Python loop over neurons.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from kinlearn.errors import ConfigError
from kinlearn.learning import FloatArray, LearnerSpec, Sample, check_sample

from kinlearn_rbfn import kernels, updates
from kinlearn_rbfn.compiled import jit
from kinlearn_rbfn.grid import Grid
from kinlearn_rbfn.params import RbfnParams
from kinlearn_rbfn.state import checked

#: Samples whose |dq|^2 is below this [rad^2/s^2] carry no information on J and are skipped.
MIN_EXCITATION_SQ = 1e-18

# Layout of the packed float configuration passed to the compiled kernels.
_INV_S2, _THRESHOLD, _FORGETTING, _TRACE_MAX, _ETA = range(5)


@jit
def _learn_one(q: FloatArray, u: FloatArray, y: FloatArray, lower: FloatArray,
               inv_range: FloatArray, axis: FloatArray, fcfg: FloatArray, normalized_weight: bool,
               trainer: int, beta: FloatArray, P: FloatArray, counts: np.ndarray,
               idx_buf: np.ndarray, val_buf: FloatArray) -> int:
    """Learn one sample; return the number of neurons updated (0: sample skipped)."""
    uu = 0.0
    for i in range(u.shape[0]):
        uu += u[i] * u[i]
    if uu < MIN_EXCITATION_SQ:
        return 0
    qn = (q - lower) * inv_range
    m, row = kernels.active_set(qn, axis, fcfg[_INV_S2], fcfg[_THRESHOLD], idx_buf, val_buf)
    if m == 0:
        return 0
    idx = idx_buf[row]
    phi = val_buf[row]
    w = phi
    if normalized_weight:
        w = val_buf[1 - row]
        s = 0.0
        for a in range(m):
            s += phi[a]
        for a in range(m):
            w[a] = phi[a] / s
    if trainer == updates.RLS:
        updates.rls_active(beta, P, idx, w, m, u, y, fcfg[_FORGETTING], fcfg[_TRACE_MAX])
    elif trainer == updates.GRADIENT_LOCAL:
        updates.gradient_local_active(beta, idx, w, m, u, y, fcfg[_ETA])
    else:
        updates.gradient_global_active(beta, idx, w, m, u, y, fcfg[_ETA])
    for a in range(m):
        counts[idx[a]] += 1
    return m


@jit
def _learn_batch(Q: FloatArray, U: FloatArray, Y: FloatArray, lower: FloatArray,
                 inv_range: FloatArray, axis: FloatArray, fcfg: FloatArray,
                 normalized_weight: bool, trainer: int, beta: FloatArray, P: FloatArray,
                 counts: np.ndarray, idx_buf: np.ndarray, val_buf: FloatArray,
                 used: np.ndarray) -> None:
    """Learn the samples (rows of Q, U, Y) in order; used[s] = neurons updated by sample s."""
    for s in range(Q.shape[0]):
        used[s] = _learn_one(Q[s], U[s], Y[s], lower, inv_range, axis, fcfg, normalized_weight,
                             trainer, beta, P, counts, idx_buf, val_buf)


@jit
def _predict(q: FloatArray, lower: FloatArray, inv_range: FloatArray, axis: FloatArray,
             fcfg: FloatArray, normalized: bool, beta: FloatArray, counts: np.ndarray,
             min_exp: int, idx_buf: np.ndarray, val_buf: FloatArray) -> FloatArray:
    """Sum phi_r beta_r (/ sum phi_r), shape (n, m); the nearest neuron if none is active.

    Active neurons with fewer than ``min_exp`` updates are left out, unless none has that many.
    """
    qn = (q - lower) * inv_range
    d, ko = beta.shape[1], beta.shape[2]
    out = np.zeros((d, ko))
    m, row = kernels.active_set(qn, axis, fcfg[_INV_S2], fcfg[_THRESHOLD], idx_buf, val_buf)
    if m == 0:
        r, v = kernels.nearest(qn, axis, fcfg[_INV_S2])
        f = 1.0 if normalized else v
        for i in range(d):
            for c in range(ko):
                out[i, c] = f * beta[r, i, c]
        return out
    floor = 0
    if min_exp > 0:
        for a in range(m):
            if counts[idx_buf[row, a]] >= min_exp:
                floor = min_exp
                break
    s = 0.0
    for a in range(m):
        r = idx_buf[row, a]
        if counts[r] < floor:
            continue
        p = val_buf[row, a]
        s += p
        for i in range(d):
            for c in range(ko):
                out[i, c] += p * beta[r, i, c]
    if normalized:
        for i in range(d):
            for c in range(ko):
                out[i, c] /= s
    return out


def trainer_code(params: RbfnParams) -> int:
    """Return the compiled kernels' code of the params' trainer."""
    if params.trainer == "rls":
        return updates.RLS
    return updates.GRADIENT_LOCAL if params.error == "local" else updates.GRADIENT_GLOBAL


def normalized_weights(params: RbfnParams) -> bool:
    """Whether updates use phi_r / sum phi_s (else phi_r) as the neuron's weight or share."""
    if params.error == "global":
        return params.normalized
    return params.weighting == "normalized"


class RbfnJacobian:
    """Radial basis function network learning J(q) from (q, dq, dx).

    Attributes:
        spec: the learning problem.
        params: the network's parameters.
        grid: neuron centres on the normalized joint box.
        beta: local models, shape (k^n, n_joints, n_task): J_r = beta[r].T.
        P: RLS gain matrices, shape (k^n, n_joints, n_joints).
        counts: updates received per neuron, shape (k^n,).
        n_samples: samples learned (not skipped).
        active_sum: sum over learned samples of the number of neurons updated.

    """

    def __init__(self, spec: LearnerSpec, params: RbfnParams) -> None:
        if params.model != "linear":
            raise ConfigError(
                f"rbfn Jacobian learner: model {params.model!r} is not supported; the local "
                "models map dq to dx and must be 'linear' ('constant' is for the regressor)",
                field="model", value=params.model, expected="'linear'",
            )
        self.spec = spec
        self.params = params
        n, m = spec.n_joints, spec.n_task
        self.grid = Grid.make(n, params.grid, params.placement)
        self.grid.check_memory(n * n + n * m)
        R = self.grid.size
        self._lower = spec.lower
        self._inv_range = 1.0 / (spec.upper - spec.lower)
        self._axis = self.grid.axis
        self._fcfg = np.zeros(5)
        self._fcfg[_INV_S2] = 1.0 / params.sigma**2
        self._fcfg[_THRESHOLD] = params.threshold
        self._fcfg[_FORGETTING] = params.forgetting
        self._fcfg[_TRACE_MAX] = params.trace_max * n
        self._fcfg[_ETA] = params.learning_rate
        self._trainer = trainer_code(params)
        self._normalized_weight = normalized_weights(params)
        self._idx_buf = np.zeros((2, R), dtype=np.int64)
        self._val_buf = np.zeros((2, R))
        self._numba = params.backend == "numba"
        self._min_exp = params.experience_for(n)
        self.beta = np.zeros((R, n, m))
        self.P = np.broadcast_to(np.eye(n) * params.delta, (R, n, n)).copy()
        self.counts = np.zeros(R, dtype=np.int64)
        self.n_samples = 0
        self.active_sum = 0

    # -- learning -------------------------------------------------------------------------

    def learn(self, sample: Sample) -> None:
        """Update every active neuron's local model with (dq, dx) at q.

        Raises:
            kinlearn.errors.SampleError: a sample no model should learn
                (:func:`kinlearn.learning.check_sample`: its squares would overflow the RLS
                statistics); nothing changes.
        """
        check_sample(sample, self.spec, "rbfn")
        if self._numba:
            used = _learn_one(sample.q, sample.dq, sample.dx, self._lower, self._inv_range,
                              self._axis, self._fcfg, self._normalized_weight, self._trainer,
                              self.beta, self.P, self.counts, self._idx_buf, self._val_buf)
        else:
            used = self._learn_numpy(sample.q, sample.dq, sample.dx)
        if used:
            self.n_samples += 1
            self.active_sum += used

    def learn_many(self, samples: Sequence[Sample]) -> None:
        """Learn the samples in order (one compiled call for the whole batch)."""
        if not samples:
            return
        for s in samples:
            check_sample(s, self.spec, "rbfn")
        if not self._numba:
            for s in samples:
                self.learn(s)
            return
        Q = np.array([s.q for s in samples])
        U = np.array([s.dq for s in samples])
        Y = np.array([s.dx for s in samples])
        used = np.zeros(len(samples), dtype=np.int64)
        _learn_batch(Q, U, Y, self._lower, self._inv_range, self._axis, self._fcfg,
                     self._normalized_weight, self._trainer, self.beta, self.P, self.counts,
                     self._idx_buf, self._val_buf, used)
        self.n_samples += int(np.count_nonzero(used))
        self.active_sum += int(used.sum())

    def _learn_numpy(self, q: FloatArray, u: FloatArray, y: FloatArray) -> int:
        if float(u @ u) < MIN_EXCITATION_SQ:
            return 0
        p = self.params
        qn = (q - self._lower) * self._inv_range
        idx, phi = kernels.active_set_numpy(qn, self._axis, p.sigma, p.threshold)
        if idx.size == 0:
            return 0
        w = phi / phi.sum() if self._normalized_weight else phi
        if self._trainer == updates.RLS:
            updates.rls_active_numpy(self.beta, self.P, idx, w, u, y, p.forgetting,
                                     self._fcfg[_TRACE_MAX])
        elif self._trainer == updates.GRADIENT_LOCAL:
            updates.gradient_local_numpy(self.beta, idx, w, u, y, p.learning_rate)
        else:
            updates.gradient_global_numpy(self.beta, idx, w, u, y, p.learning_rate)
        self.counts[idx] += 1
        return int(idx.size)

    # -- prediction -----------------------------------------------------------------------

    def jacobian(self, q: FloatArray) -> FloatArray:
        """J(q) = sum phi_r beta_r^T / sum phi_r, shape (n_task, n_joints)."""
        if self._numba:
            out = _predict(np.asarray(q, dtype=np.float64), self._lower, self._inv_range,
                           self._axis, self._fcfg, self.params.normalized, self.beta,
                           self.counts, self._min_exp, self._idx_buf, self._val_buf)
            return out.T.copy()
        return self._predict_numpy(np.asarray(q, dtype=np.float64)).T.copy()

    def _predict_numpy(self, q: FloatArray) -> FloatArray:
        p = self.params
        qn = (q - self._lower) * self._inv_range
        idx, phi = kernels.active_set_numpy(qn, self._axis, p.sigma, p.threshold)
        if idx.size == 0:
            r, v = kernels.nearest_numpy(qn, self._axis, p.sigma)
            return self.beta[r] * (1.0 if p.normalized else v)
        if self._min_exp > 0:
            keep = self.counts[idx] >= self._min_exp
            if keep.any():
                idx, phi = idx[keep], phi[keep]
        out = np.einsum("r,rdk->dk", phi, self.beta[idx])
        return out / phi.sum() if p.normalized else out

    def activity(self, q: FloatArray) -> tuple[np.ndarray, FloatArray]:
        """Return indices and activities of the neurons active at q (for diagnostics)."""
        qn = (np.asarray(q, dtype=np.float64) - self._lower) * self._inv_range
        return kernels.active_set_numpy(qn, self._axis, self.params.sigma, self.params.threshold)

    @property
    def n_rfs(self) -> int:
        """Number of neurons k^n (a fixed population)."""
        return self.grid.size

    @property
    def mean_active(self) -> float:
        """Mean number of neurons updated per learned sample."""
        return self.active_sum / self.n_samples if self.n_samples else 0.0

    # -- state ----------------------------------------------------------------------------

    def get_state(self) -> dict[str, np.ndarray]:
        """beta, P, counts and the sample counters, as plain arrays."""
        return {"beta": self.beta.copy(), "P": self.P.copy(), "counts": self.counts.copy(),
                "n_samples": np.array(self.n_samples, dtype=np.int64),
                "active_sum": np.array(self.active_sum, dtype=np.int64)}

    def set_state(self, state: dict[str, FloatArray]) -> None:
        """Restore a state from :meth:`get_state` (checked against this network's shapes)."""
        arrays = checked(state, {"beta": self.beta.shape, "P": self.P.shape,
                                 "counts": self.counts.shape},
                         "rbfn state", f"{self.params.grid}^{self.spec.n_joints}")
        counts = np.array(state["counts"], dtype=np.int64)
        n_samples = _count(state, "n_samples")
        active_sum = _count(state, "active_sum")
        # everything checked: only now does the model change
        self.beta, self.P, self.counts = arrays["beta"], arrays["P"], counts
        self.n_samples, self.active_sum = n_samples, active_sum


def _count(state: dict[str, FloatArray], key: str) -> int:
    """A non-negative integer counter of a state (0 if absent)."""
    value = np.asarray(state.get(key, 0))
    if value.shape != () or value.dtype.kind not in "iuf" or not np.isfinite(value) \
            or value < 0 or value != np.floor(value):
        raise ValueError(f"rbfn state: {key} must be one non-negative integer, got "
                         f"{value!r}")
    return int(value)
