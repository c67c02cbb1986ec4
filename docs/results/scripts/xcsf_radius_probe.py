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

import glob
import sys
from pathlib import Path

from kinlearn.experiment.results import write_json
from kinlearn.learning import load
from kinlearn.scenario import load_scenario
from replay_common import check_replay, factor_summary, folder_parts, replay_metrics


def replay(folder: str, test_seed: int, factors: list[float]) -> list[dict[str, list[float]]]:
    """Per model and factor: the mean test metrics (kinlearn.metrics.METRICS order)."""
    own_set = test_seed == load_scenario(f"{folder}/scenario.yaml").protocol.test_seed
    sc, parts = folder_parts(folder, test_seed)
    per_model = []
    for path in sorted(glob.glob(f"{folder}/runs/*/model.npz")):
        row = {}
        for r in factors:
            model = load(path)
            state = model.impl.get_state()
            state["radii"] = state["radii"] * r
            model.impl.set_state(state)
            row[str(r)] = replay_metrics(sc, parts, model.jacobian)
        if own_set:
            check_replay(path, row[str(1.0)])
        print(path, {r: [round(v, 2) for v in m] for r, m in row.items()}, flush=True)
        per_model.append(row)
    return per_model


if __name__ == "__main__":
    if len(sys.argv) != 5:
        raise SystemExit(__doc__)
    folder, test_seed, out = sys.argv[1], int(sys.argv[2]), sys.argv[4]
    factors = sorted({1.0, *(float(a) for a in sys.argv[3].split(","))})
    per_model = replay(folder, test_seed, factors)
    summary = factor_summary(per_model, factors, "radii x")
    write_json(Path(out), {"folder": folder, "test_seed": test_seed, "factors": factors,
                           "summary": summary, "per_model": per_model})
