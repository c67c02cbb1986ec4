"""Shared fixtures of the core tests."""

import importlib.util
from pathlib import Path

import pytest

DOC_SCRIPTS = Path(__file__).parents[1] / "docs" / "scripts"


@pytest.fixture
def doc_script():
    """Load a script of docs/scripts as a module: ``doc_script("smoothed_jacobian")``."""
    def load(name):
        spec = importlib.util.spec_from_file_location(name, DOC_SCRIPTS / f"{name}.py")
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        return mod

    return load


# The suite runs on two workers (pytest-xdist, `-n 2 --dist loadgroup` in pyproject.toml). On a
# fresh machine most of its time is Numba compiling the XCSF and LWPR kernels into their on-disk
# caches; a worker that starts a plugin's tests before the other has written that cache compiles
# them again. Keeping each of those two plugins' tests on one worker compiles each once, and the
# two in parallel.
_ONE_WORKER = {"kinlearn-xcsf": "xcsf", "kinlearn-lwpr": "lwpr"}


def pytest_collection_modifyitems(config, items):
    for item in items:
        for part, group in _ONE_WORKER.items():
            if part in item.path.parts:
                item.add_marker(pytest.mark.xdist_group(group))
