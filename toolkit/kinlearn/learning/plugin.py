"""The object a plugin distribution exposes through the ``kinlearn.learners`` entry point."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from kinlearn.errors import PluginLoadError
from kinlearn.learning.types import JacobianLearner, LearnerSpec, RegressionSpec, Regressor


@dataclass(frozen=True, kw_only=True)
class LearnerPlugin:
    """Description of one learner.

    Attributes:
        name: entry-point name, e.g. ``"xcsf"``.
        summary: one line shown by ``kinlearn learners``.
        params: a dataclass type; every field has a default.
        create: ``(spec: LearnerSpec, params) -> JacobianLearner``.
        create_regressor: optional ``(spec: RegressionSpec, params) -> Regressor``.
        local: True for local learners (RBFs, classifiers); False for global models.
        state_version: bumped when ``get_state`` changes its layout; saved with every model,
            and a model saved with another layout is refused on load (``ModelFileError``).
    """

    name: str
    summary: str
    params: type
    create: Callable[[LearnerSpec, Any], JacobianLearner]
    create_regressor: Callable[[RegressionSpec, Any], Regressor] | None = None
    local: bool = True
    state_version: int = 1

    def __post_init__(self) -> None:
        if not dataclasses.is_dataclass(self.params):
            raise PluginLoadError(
                f"plugin {self.name!r}: params must be a dataclass type, got {self.params!r}"
            )
        for f in dataclasses.fields(self.params):
            if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
                raise PluginLoadError(
                    f"plugin {self.name!r}: params field {f.name!r} has no default"
                )
