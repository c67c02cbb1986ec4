"""Probe: replay a test set with every XCSF RF's radii multiplied by a factor at query time.

python docs/results/scripts/xcsf_radius_probe.py RESULTS_DIR TEST_SEED FACTORS OUT.json

FACTORS is a comma-separated list (1 is added). Each saved model's state is copied with its
``radii`` times the factor, so that more RFs match a query and fewer queries fall in a hole;
learning is off and the run's test controller acts.
At the folder's own test seed, factor 1 must give the recorded metrics, and is checked. A probe
of LWPR's wider slope kernel carried over to XCSF (docs/results/xcsf.md, session 23); it is not
a plugin parameter.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from kinlearn.learning import load
from replay_common import factor_main


def jacobian_at(path: str, factor: float) -> Callable[[np.ndarray], np.ndarray]:
    """The saved model's J with every RF's radii multiplied by ``factor``."""
    model = load(path)
    state = model.impl.get_state()
    state["radii"] = state["radii"] * factor
    model.impl.set_state(state)
    return model.jacobian


if __name__ == "__main__":
    factor_main(__doc__, "radii x", "factors", jacobian_at)
