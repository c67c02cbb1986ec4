"""Checking a state dict before a network takes it (``set_state``): keys, shapes, finiteness."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from kinlearn.learning import FloatArray


def checked(state: Mapping[str, FloatArray], expected: Mapping[str, tuple[int, ...]],
            what: str, grid: str) -> dict[str, np.ndarray]:
    """Copies of ``state[key]`` as float64 for every key of ``expected``, after the checks.

    Args:
        state: the dict given to ``set_state``.
        expected: key -> the shape this network needs.
        what: the state's name in messages (``"rbfn state"``).
        grid: the network's grid, for messages (``"3^7"``).

    Raises:
        ValueError: a key is missing, has another shape, or holds a non-finite value;
            nothing is returned then, so the caller's network is unchanged.
    """
    for key, shape in expected.items():
        if key not in state:
            raise ValueError(f"{what} lacks {key!r}; it has {sorted(state)}")
        got = np.shape(state[key])
        if got != shape:
            raise ValueError(f"{what} {key!r} has shape {got}, this network needs {shape} "
                             f"(grid {grid})")
    out = {key: np.array(state[key], dtype=np.float64) for key in expected}
    bad = [key for key, arr in out.items() if not np.isfinite(arr).all()]
    if bad:
        raise ValueError(f"{what} holds non-finite {' or '.join(bad)}")
    return out
