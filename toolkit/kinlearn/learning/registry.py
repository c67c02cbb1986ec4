"""Discovery of learner plugins through the ``kinlearn.learners`` entry-point group."""

from __future__ import annotations

import difflib
import functools
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from importlib import metadata
from types import MappingProxyType
from typing import Any

from kinlearn.errors import KinlearnError, PluginLoadError, UnknownNameError
from kinlearn.learning.model import Learner, plugin_failed
from kinlearn.learning.params import build_params
from kinlearn.learning.plugin import LearnerPlugin
from kinlearn.learning.types import LearnerSpec, RegressionSpec, Regressor

GROUP = "kinlearn.learners"


@dataclass(frozen=True)
class PluginInfo:
    """A loaded plugin with the distribution that provides it."""

    plugin: LearnerPlugin
    distribution: str
    version: str
    entry_point: str


@dataclass(frozen=True)
class Catalog:
    """Result of plugin discovery: the plugins that loaded and the ones that failed."""

    plugins: Mapping[str, PluginInfo] = field(default_factory=dict)
    failures: Mapping[str, str] = field(default_factory=dict)

    def get(self, name: str) -> PluginInfo:
        """The plugin called ``name``, or a clear error (with "did you mean ...?")."""
        if name in self.plugins:
            return self.plugins[name]
        if name in self.failures:
            raise PluginLoadError(f"learner plugin {name!r} failed to load: {self.failures[name]}")
        close = difflib.get_close_matches(name, list(self.plugins), n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        known = ", ".join(sorted(self.plugins)) or "none"
        raise UnknownNameError(f"unknown learner {name!r}{hint} (installed: {known})")


def load_entry_points(entry_points: Iterable[metadata.EntryPoint]) -> Catalog:
    """Load plugins from entry points; a failing one is recorded, never fatal."""
    plugins: dict[str, PluginInfo] = {}
    failures: dict[str, str] = {}
    for ep in entry_points:
        try:
            obj = ep.load()
            if not isinstance(obj, LearnerPlugin):
                raise PluginLoadError(
                    f"{ep.value} is a {type(obj).__name__}, not a kinlearn.learning.LearnerPlugin"
                )
            if obj.name != ep.name:
                raise PluginLoadError(
                    f"entry point {ep.name!r} holds a plugin named {obj.name!r}"
                )
        except Exception as exc:  # noqa: BLE001 - a broken plugin must not break the others
            failures[ep.name] = f"{type(exc).__name__}: {exc}"
            continue
        dist = ep.dist
        plugins[ep.name] = PluginInfo(
            plugin=obj,
            distribution=dist.metadata["Name"] if dist is not None else "?",
            version=dist.version if dist is not None else "?",
            entry_point=ep.value,
        )
    return Catalog(MappingProxyType(plugins), MappingProxyType(failures))


@functools.lru_cache(maxsize=1)
def _installed() -> Catalog:
    return load_entry_points(metadata.entry_points(group=GROUP))


def discover(*, refresh: bool = False) -> Catalog:
    """The installed plugins (cached per process; ``refresh=True`` rescans)."""
    if refresh:
        _installed.cache_clear()
    return _installed()


def compile_notice(name: str) -> str | None:
    """A notice that learner ``name``'s compiled kernels are not cached yet, or None.

    See :func:`kinlearn.numba_cache.cold_note`; None as well for a name no plugin holds.
    """
    from kinlearn.numba_cache import cold_note

    info = discover().plugins.get(name)
    return cold_note(info.entry_point) if info is not None else None


def create(name: str, spec: LearnerSpec, /, **params: Any) -> Learner:
    """Build the Jacobian learner ``name`` for ``spec`` with validated ``params``.

    Raises:
        UnknownNameError: no plugin of that name (the message suggests the closest).
        ConfigError: an unknown or ill-typed parameter (the message lists the valid ones).
    """
    info = discover().get(name)
    p = build_params(info.plugin.params, params, owner=f"learner {name!r}")
    try:
        impl = info.plugin.create(spec, p)
    except (KinlearnError, ValueError):
        raise
    except Exception as exc:  # noqa: BLE001 - a plugin's bug, reported with its name
        raise plugin_failed(f"learner {name!r} ({info.distribution} {info.version})", "create()",
                            exc) from exc
    return Learner(impl=impl, name=name, version=info.version, spec=spec, params=p,
                   local=info.plugin.local, state_version=info.plugin.state_version)


def create_regressor(name: str, spec: RegressionSpec, /, **params: Any) -> Regressor:
    """Build the regressor of plugin ``name`` (for the function-approximation benchmarks)."""
    info = discover().get(name)
    if info.plugin.create_regressor is None:
        raise UnknownNameError(f"learner {name!r} has no regressor mode")
    p = build_params(info.plugin.params, params, owner=f"learner {name!r}")
    return info.plugin.create_regressor(spec, p)
