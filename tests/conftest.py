"""Shared fixtures of the core tests."""

import importlib.util
from pathlib import Path

import numpy as np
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


def central_differences(f, q, h=1e-6):
    """The central finite-difference Jacobian of f at q (columns: the entries of q)."""
    q = np.asarray(q, dtype=float)
    cols = []
    for i in range(q.size):
        e = np.zeros_like(q)
        e[i] = h
        cols.append((np.asarray(f(q + e)) - np.asarray(f(q - e))) / (2 * h))
    return np.stack(cols, axis=-1)


@pytest.fixture
def fd_jacobian():
    """``fd_jacobian(f, q, h=1e-6)``: the central finite-difference Jacobian of f at q."""
    return central_differences
