"""Makes the helper module importable and provides a seeded generator."""

import sys
from pathlib import Path

import numpy as np
import pytest
from kinlearn.testing import keep_on_one_worker

sys.path.insert(0, str(Path(__file__).parent))


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(1234)


def pytest_collection_modifyitems(config, items):
    # Numba compiles this plugin's kernels for minutes on a fresh machine: once, on one worker.
    keep_on_one_worker(config, items, Path(__file__).parent, "xcsf")
