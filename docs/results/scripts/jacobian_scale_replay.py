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

import glob
import sys
from pathlib import Path

import numpy as np
from kinlearn.experiment.results import write_json
from kinlearn.learning import load
from kinlearn.metrics import METRICS
from replay_common import check_replay, folder_parts, replay_metrics


def replay(folder: str, factors: list[float]) -> list[dict[str, list[float]]]:
    """Per model and factor: the mean test metrics (kinlearn.metrics.METRICS order)."""
    sc, parts = folder_parts(folder)
    per_model = []
    for path in sorted(glob.glob(f"{folder}/runs/*/model.npz")):
        model = load(path)
        row = {}
        for c in factors:
            row[str(c)] = replay_metrics(sc, parts, lambda q, c=c, m=model: c * m.jacobian(q))
        check_replay(path, row[str(1.0)])
        print(path, {c: [round(v, 3) for v in m] for c, m in row.items()}, flush=True)
        per_model.append(row)
    return per_model


if __name__ == "__main__":
    folder, out = sys.argv[1], sys.argv[2]
    factors = sorted({1.0, *(float(a) for a in sys.argv[3:])} if sys.argv[3:] else {0.8, 1.0, 1.25})
    per_model = replay(folder, factors)
    summary = {}
    for c in factors:
        a = np.array([m[str(c)] for m in per_model])
        base = np.array([m[str(1.0)] for m in per_model])
        summary[str(c)] = {**{f"median_{k}": float(np.median(a[:, i])) for i, k in enumerate(METRICS)},
                           "higher_pe": int(np.sum(a[:, 1] > base[:, 1])),
                           "lower_ae": int(np.sum(a[:, 2] < base[:, 2]))}
        print(f"C = {c}: " + ", ".join(f"{k} {v:.2f}" if isinstance(v, float) else f"{k} {v}"
                                      for k, v in summary[str(c)].items()), flush=True)
    write_json(Path(out), {"folder": folder, "factors": factors, "summary": summary,
                           "per_model": per_model})
