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
