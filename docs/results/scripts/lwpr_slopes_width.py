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
import glob
import sys
from pathlib import Path

from kinlearn.experiment.results import write_json
from kinlearn.learning import load
from kinlearn.scenario import load_scenario
from replay_common import check_replay, factor_summary, folder_parts, replay_metrics


def replay(folder: str, test_seed: int, scales: list[float]) -> list[dict[str, list[float]]]:
    """Per model and factor: the mean test metrics (kinlearn.metrics.METRICS order)."""
    own_set = test_seed == load_scenario(f"{folder}/scenario.yaml").protocol.test_seed
    sc, parts = folder_parts(folder, test_seed)
    per_model = []
    for path in sorted(glob.glob(f"{folder}/runs/*/model.npz")):
        model = load(path)
        base = model.impl.params
        row = {}
        for a in scales:
            model.impl.params = dataclasses.replace(base, slopes_D_scale=a)
            row[str(a)] = replay_metrics(sc, parts, model.jacobian)
        if own_set:
            check_replay(path, row[str(1.0)])
        print(path, {a: [round(v, 2) for v in m] for a, m in row.items()}, flush=True)
        per_model.append(row)
    return per_model


if __name__ == "__main__":
    if len(sys.argv) != 5:
        raise SystemExit(__doc__)
    folder, test_seed, out = sys.argv[1], int(sys.argv[2]), sys.argv[4]
    scales = sorted({1.0, *(float(a) for a in sys.argv[3].split(","))}, reverse=True)
    per_model = replay(folder, test_seed, scales)
    summary = factor_summary(per_model, scales, "slopes_D_scale")
    write_json(Path(out), {"folder": folder, "test_seed": test_seed, "scales": scales,
                           "summary": summary, "per_model": per_model})
