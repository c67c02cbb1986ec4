"""Shared fixtures of the LWPR plugin tests."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from kinlearn.kinematics import Kinematics
from kinlearn.learning import Sample
from kinlearn.robots import load_robot
from kinlearn.testing import keep_on_one_worker


@pytest.fixture(scope="session")
def planar2_samples() -> tuple[object, list[Sample]]:
    """planar2 and 3000 uniform samples of its true kinematics (q, dq, x, dx = J dq)."""
    robot = load_robot("planar2")
    kin = Kinematics(robot)
    rng = np.random.default_rng(3)
    samples = []
    for q in rng.uniform(robot.lower * 0.5, robot.upper * 0.5, size=(3000, 2)):
        x, J = kin.position_jacobian(q)
        dq = rng.normal(scale=0.5, size=2)
        samples.append(Sample(q=q, dq=dq, x=x, dx=J @ dq))
    return robot, samples


def _central_differences(f, q, h=1e-6):
    """Central finite differences of f at q, one column per input."""
    cols = []
    for i in range(q.shape[0]):
        e = np.zeros_like(q)
        e[i] = h
        cols.append((f(q + e) - f(q - e)) / (2 * h))
    return np.stack(cols, axis=1)


@pytest.fixture(scope="session")
def fd_jacobian():
    """``fd_jacobian(f, q, h=1e-6)``: the central finite-difference Jacobian of f at q."""
    return _central_differences


def pytest_collection_modifyitems(config, items):
    # Numba compiles this plugin's kernels for minutes on a fresh machine: once, on one worker.
    keep_on_one_worker(config, items, Path(__file__).parent, "lwpr")
