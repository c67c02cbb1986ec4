"""The object a plugin distribution exposes through the ``kinlearn.learners`` entry point."""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from kinlearn.errors import PluginLoadError
from kinlearn.learning.types import JacobianLearner, LearnerSpec, RegressionSpec, Regressor

NAME_PATTERN = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]*")
"""A plugin name: the entry-point names packaging recommends (letters, digits, ``_``, ``.``,
``-``), starting with a letter or digit, so that it can be written as ``learner.name`` in a
scenario and on the command line (``--set learner.name=...``)."""

RESERVED = ("analytic",)
"""Names a plugin cannot take: ``learner.name: analytic`` is Pinocchio's Jacobian."""


@dataclass(frozen=True, kw_only=True)
class LearnerPlugin:
    """Description of one learner.

    Attributes:
        name: entry-point name, e.g. ``"xcsf"`` (:data:`NAME_PATTERN`; not ``analytic``).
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
        if not isinstance(self.name, str) or not NAME_PATTERN.fullmatch(self.name):
            raise PluginLoadError(
                f"LearnerPlugin name = {self.name!r}: expected an entry-point name: letters, "
                "digits, '_', '.' and '-', starting with a letter or digit (e.g. 'xcsf')"
            )
        if self.name in RESERVED:
            raise PluginLoadError(
                f"LearnerPlugin name = {self.name!r} is reserved: learner.name {self.name!r} "
                "is Pinocchio's Jacobian; choose another name"
            )
        if not dataclasses.is_dataclass(self.params):
            raise PluginLoadError(
                f"plugin {self.name!r}: params must be a dataclass type, got {self.params!r}"
            )
        for f in dataclasses.fields(self.params):
            if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
                raise PluginLoadError(
                    f"plugin {self.name!r}: params field {f.name!r} has no default"
                )
