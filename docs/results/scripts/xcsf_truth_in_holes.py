"""XCSF's test sets replayed with Pinocchio's Jacobian in the holes, on several test sets.

python docs/results/scripts/xcsf_truth_in_holes.py RESULTS_DIR OUT.json TEST_SEED [TEST_SEED ...]

A posture is in a hole when no RF with the control experience (2n samples) matches it
(xcsf_holes.py, which does this for the folder's own test set only). For every saved model
and test set this replays the test tasks (learning off, the run's test controller) as
learned and with the true Jacobian wherever the model has a hole: how far the best possible
answer in the holes would take the model. The replay of the folder's own test set must give
the run's recorded metrics, and is checked. Reads the population through the plugin's object
(as xcsf_soft_mixing.py): a diagnosis of this plugin, not public API.
"""

from __future__ import annotations

import glob
import json
import sys
from pathlib import Path

import numpy as np
from kinlearn.experiment.results import write_json
from kinlearn.learning import load
from kinlearn.metrics import METRICS
from kinlearn.scenario import load_scenario
from replay_common import check_replay, folder_parts, replay_metrics
from xcsf_soft_mixing import rf_distances


def main(folder: str, seeds: list[int]) -> dict[str, object]:
    """Per test set and model: [GR, PE, AE, steps] as learned and with the truth in the holes."""
    own_seed = load_scenario(f"{folder}/scenario.yaml").protocol.test_seed
    models = sorted(glob.glob(f"{folder}/runs/*/model.npz"))
    rows = []
    for ts in seeds:
        sc, parts = folder_parts(folder, ts)
        truth = parts.tk.jacobian
        for path in models:
            model = load(path)
            distances, qualifies = rf_distances(model)

            def jac(q: np.ndarray, m=model, dist=distances, ok=qualifies,  # noqa: ANN001
                    true_j=truth) -> np.ndarray:
                return m.jacobian(q) if np.any(ok & (dist(q) <= 1.0)) else true_j(q)

            own = replay_metrics(sc, parts, model.jacobian)
            if ts == own_seed:
                check_replay(path, own)
            rows.append({"test_seed": ts, "model": path, "own": own,
                         "truth_in_holes": replay_metrics(sc, parts, jac)})
            print(ts, path, np.round(own, 2).tolist(),
                  np.round(rows[-1]["truth_in_holes"], 2).tolist(), flush=True)
    summary = {str(ts): {v: {f"median_{k}": float(np.median([r[v][i] for r in rows
                                                             if r["test_seed"] == ts]))
                             for i, k in enumerate(METRICS)} for v in ("own", "truth_in_holes")}
               for ts in seeds}
    return {"folder": folder, "summary": summary, "rows": rows}


if __name__ == "__main__":
    out = main(sys.argv[1], [int(s) for s in sys.argv[3:]])
    print(json.dumps(out["summary"], indent=1))
    write_json(Path(sys.argv[2]), out)
