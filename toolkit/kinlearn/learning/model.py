"""The toolkit-side handle around a plugin's learner: validation and metadata."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from kinlearn.errors import KinlearnError, PluginError, SampleError, ShapeError
from kinlearn.learning.types import (
    FloatArray,
    JacobianLearner,
    LearnerSpec,
    Sample,
    check_query,
    check_sample,
)


def plugin_failed(owner: str, call: str, exc: Exception) -> PluginError:
    """The error for a plugin's own failure inside ``call``, naming it (``owner``)."""
    return PluginError(f"{owner}: {call} raised {type(exc).__name__}: {exc}")


@dataclass(eq=False)
class Learner:
    """A plugin's :class:`JacobianLearner` with its name, version, spec and params.

    Every sample is checked before it reaches the plugin: wrong sizes, a non-finite entry,
    an entry beyond any physical magnitude or a joint angle far outside the limits
    (:func:`kinlearn.learning.check_sample`) raise :class:`~kinlearn.errors.SampleError` (a
    ``ValueError``) and the model stays unchanged.

    Attributes:
        impl: the plugin's learner object.
        name: plugin name.
        version: version of the distribution that provides the plugin.
        spec: the learning problem.
        params: the validated params dataclass instance.
        local: whether the plugin declared itself a local learner.
        state_version: the plugin's ``state_version`` (saved with a model, checked on load).
    """

    impl: JacobianLearner
    name: str
    version: str
    spec: LearnerSpec
    params: Any
    local: bool = True
    state_version: int = 1

    def check(self, sample: Sample) -> None:
        """Raise SampleError unless the sample fits the spec (sizes, values)."""
        n, m = self.spec.n_joints, self.spec.n_task
        if sample.q.shape[0] != n or sample.x.shape[0] != m:
            raise SampleError(
                f"sample has q of size {sample.q.shape[0]} and x of size {sample.x.shape[0]}; "
                f"learner {self.name!r} expects {n} joints and {m} task dimensions"
            )
        check_sample(sample, self.spec, f"learner {self.name!r}")

    def learn(self, sample: Sample) -> None:
        """Validate, then update the model with one sample.

        Raises:
            ValueError: the sample is rejected (by the check or by the plugin).
            PluginError: the plugin failed otherwise (its name and the error in the message).
        """
        self.check(sample)
        try:
            self.impl.learn(sample)
        except (KinlearnError, ValueError):
            raise
        except Exception as exc:  # noqa: BLE001 - a plugin's bug, reported with its name
            raise self._failed("learn()", exc) from exc

    def _failed(self, call: str, exc: Exception) -> PluginError:
        return plugin_failed(f"learner {self.name!r} (version {self.version})", call, exc)

    def learn_many(self, samples: Sequence[Sample]) -> None:
        """Validate all samples first, then learn them in order (batched if supported)."""
        for s in samples:
            self.check(s)
        batch = getattr(self.impl, "learn_many", None)
        try:
            if batch is not None:
                batch(samples)
            else:
                for s in samples:
                    self.impl.learn(s)
        except (KinlearnError, ValueError):
            raise
        except Exception as exc:  # noqa: BLE001 - a plugin's bug, reported with its name
            raise self._failed("learn_many()" if batch is not None else "learn()", exc) from exc

    def jacobian(self, q: FloatArray) -> FloatArray:
        """Predicted Jacobian at q, shape (n_task, n_joints).

        Raises:
            ShapeError: q of another size than the spec's joints (a ``ValueError``).
            NotWithinLimitsError: a non-finite q, or a joint further than one joint range
                outside the spec's limits (the rule samples follow; a ``ValueError``).
            PluginError: the plugin returned another shape, or failed.

        A non-finite entry of the plugin's J is passed on: the controllers answer it with
        dq = 0 and count it (``stats["nonfinite"]``).
        """
        q = np.asarray(q, dtype=np.float64).reshape(-1)
        if q.shape[0] != self.spec.n_joints:
            raise ShapeError(f"learner {self.name!r}: q has {q.shape[0]} entries, expected "
                             f"{self.spec.n_joints} (the spec's n_joints)")
        check_query(q, self.spec, f"learner {self.name!r}")
        try:
            J = self.impl.jacobian(q)
        except (KinlearnError, ValueError):
            raise
        except Exception as exc:  # noqa: BLE001 - a plugin's bug, reported with its name
            raise self._failed("jacobian(q)", exc) from exc
        shape = (self.spec.n_task, self.spec.n_joints)
        if getattr(J, "shape", None) != shape:
            raise PluginError(f"learner {self.name!r}: jacobian(q) returned shape "
                              f"{getattr(J, 'shape', type(J).__name__)}, expected {shape} "
                              "(n_task, n_joints)")
        return J

    @property
    def n_rfs(self) -> int:
        """Receptive fields in use.

        Raises:
            PluginError: the plugin's count is not a non-negative whole number.
        """
        raw = self.impl.n_rfs
        try:
            count = int(raw)
        except (TypeError, ValueError, OverflowError) as exc:
            raise self._failed("n_rfs", exc) from exc
        if count < 0 or count != raw:
            raise PluginError(f"learner {self.name!r} (version {self.version}): n_rfs is "
                              f"{raw!r}, expected a non-negative whole number")
        return count

    def get_state(self) -> dict[str, FloatArray]:
        """The learned state as a dict of arrays."""
        return self.impl.get_state()

    def set_state(self, state: dict[str, FloatArray]) -> None:
        """Restore a state from :meth:`get_state`."""
        self.impl.set_state(state)
