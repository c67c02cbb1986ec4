"""Replay a test set with LWPR's slopes weighted by a scaled kernel (``slopes_D_scale``).

python docs/results/scripts/lwpr_slopes_width.py RESULTS_DIR TEST_SEED SCALES OUT.json

RESULTS_DIR holds saved LWPR models trained with ``zeroth_jacobian: slopes`` (or the first-order
mode); SCALES is a comma-separated list of factors on the RFs' D in the slopes' weights, 1 included
(1: the RFs' own kernel, 0.5: widths sqrt(2) wider). Every model's test tasks of the test set
TEST_SEED are replayed (learning off, the run's test controller) at each factor; at the folder's
own test seed, factor 1 must give the recorded metrics, and is checked. Session 23 chose the
factor on test seed 5, which is none of the four report sets (docs/results/lwpr.md, "A wider
kernel for the slopes").
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np
from kinlearn.learning import load
from replay_common import factor_main


def jacobian_at(path: str, scale: float) -> Callable[[np.ndarray], np.ndarray]:
    """The saved model's J with ``slopes_D_scale`` set to ``scale``."""
    model = load(path)
    model.impl.params = dataclasses.replace(model.impl.params, slopes_D_scale=scale)
    return model.jacobian


if __name__ == "__main__":
    factor_main(__doc__, "slopes_D_scale", "scales", jacobian_at, descending=True)
