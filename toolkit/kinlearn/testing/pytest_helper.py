"""Pytest helpers: one test id per conformance check; one xdist worker per compiled plugin."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any, TypeVar

from kinlearn.learning.plugin import LearnerPlugin
from kinlearn.testing.checks import KitConfig, iter_checks

F = TypeVar("F", bound=Callable[..., Any])


def learner_checks(plugin: LearnerPlugin, config: KitConfig | None = None,
                   **overrides: Any) -> Callable[[F], F]:
    """Decorator parametrizing a test over the plugin's checks (argument name ``check``)."""
    import pytest

    cfg = config or KitConfig()
    if overrides:
        cfg = KitConfig(**{**cfg.__dict__, **overrides})
    checks = list(iter_checks(plugin, cfg))
    return pytest.mark.parametrize("check", checks, ids=[c.name for c in checks])


def keep_on_one_worker(config: Any, items: Iterable[Any], folder: str | Path, group: str) -> None:
    """Mark the collected tests under ``folder`` to run on one pytest-xdist worker.

    For a plugin whose kernels take long to compile (Numba): on a fresh machine a second worker
    that starts its tests before the first has written the on-disk cache compiles them again.
    Call it from the tests folder's ``conftest.py`` (it does nothing without pytest-xdist, and
    groups only take effect with ``--dist loadgroup``)::

        def pytest_collection_modifyitems(config, items):
            keep_on_one_worker(config, items, Path(__file__).parent, "myplugin")
    """
    import pytest

    if not config.pluginmanager.hasplugin("xdist"):
        return
    root = Path(folder).resolve()
    for item in items:
        if Path(item.path).resolve().is_relative_to(root):
            item.add_marker(pytest.mark.xdist_group(group))
