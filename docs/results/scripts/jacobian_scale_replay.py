"""Replay the test set with each saved model's Jacobian scaled (does J_hat's size decide PE?).

python docs/results/scripts/jacobian_scale_replay.py RESULTS_DIR OUT.json [C ...]

RBFN's learned Jacobian is too small along the test paths (the arm makes steps about 1.28 times
as long as commanded) and XCSF's has about the true size (docs/results/xcsf.md, "Where the
extra steps come from"). This replays every saved model's test tasks (learning off, the run's
test controller) with J_hat multiplied by each factor C (default 0.8, 1, 1.25); C = 1 must give
the recorded metrics, and is checked. C < 1 makes the arm move further per commanded step,
C > 1 less far; the direction of the step is unchanged except through the damping, which acts
on the singular values.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
from kinlearn.experiment.results import write_json
from kinlearn.learning import load
from kinlearn.scenario import load_scenario
from replay_common import factor_summary, replay_factors


def jacobian_at(path: str, c: float) -> Callable[[np.ndarray], np.ndarray]:
    """The saved model's J times ``c``."""
    model = load(path)
    return lambda q: c * model.jacobian(q)


if __name__ == "__main__":
    folder, out = sys.argv[1], sys.argv[2]
    factors = sorted({1.0, *(float(a) for a in sys.argv[3:])} if sys.argv[3:] else {0.8, 1.0, 1.25})
    test_seed = load_scenario(f"{folder}/scenario.yaml").protocol.test_seed
    per_model = replay_factors(folder, test_seed, factors, jacobian_at)
    summary = factor_summary(per_model, factors, "C =")
    write_json(Path(out), {"folder": folder, "factors": factors, "summary": summary,
                           "per_model": per_model})
