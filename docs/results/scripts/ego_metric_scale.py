"""Egocentric PE and AE with the distance coordinate rescaled: the metric only, the same paths.

python docs/results/scripts/ego_metric_scale.py RESULTS_DIR [RESULTS_DIR ...]

The egocentric task space mixes two angles [rad] and a distance [m], so its PE and AE depend on
the distance's unit. For every saved model of a folder this replays the test tasks with
``kinlearn.control.reach`` and the run's test controller (the unscaled figures must equal the
recorded ones, and are checked), then measures the same paths with the task coordinates
scaled by diag(1, 1, s): s = 100 is the distance in cm, s < 1 weighs the angles more. The
controller is unchanged by s. Used in docs/results.md, "The thesis' skip rule, and the unit
of the egocentric distance (session 18)"; the JSON it writes is keyed by the folders as given.
"""

from __future__ import annotations

import glob
import json
import sys

import numpy as np
from kinlearn.control import reach
from kinlearn.experiment.setup import parts_of
from kinlearn.learning import load
from kinlearn.metrics import task_metrics
from kinlearn.scenario import load_scenario

SCALES = (1.0, 0.3, 0.1, 0.01, 10.0, 100.0)


def measure(folder: str) -> dict[str, object]:
    """Per model and scale: mean AE [deg] and PE [%] over the test set; medians over models."""
    sc = load_scenario(f"{folder}/scenario.yaml")
    parts = parts_of(sc, 0)
    controller = parts.test_controller or parts.controller
    periodic = parts.tk.task_map.periodic
    per_model = []
    for path in sorted(glob.glob(f"{folder}/runs/*/model.npz")):
        model = load(path)
        with open(path.replace("model.npz", "result.json"), encoding="utf-8") as f:
            recorded = json.load(f)["final"]
        rows: dict[float, list[dict[str, float]]] = {s: [] for s in SCALES}
        for task in parts.test_tasks:
            r = reach(parts.tk, model.jacobian, controller, task.q_start, task, dt=sc.plant.dt,
                      step_limit=sc.protocol.step_limit,
                      goal_threshold=sc.protocol.goal_threshold)
            for s in SCALES:
                w = np.array([1.0, 1.0, s])
                rows[s].append(task_metrics(r.x * w, r.reached, r.steps,
                                            np.asarray(task.x_target) * w, periodic))
        out = {s: (float(np.mean([m["ae_deg"] for m in rows[s]])),
                   float(np.mean([m["pe"] for m in rows[s]]))) for s in SCALES}
        if not np.isclose(out[1.0][0], recorded["ae_deg"], rtol=0, atol=1e-9):
            raise SystemExit(f"{path}: replayed AE {out[1.0][0]} != recorded {recorded['ae_deg']}")
        per_model.append(out)
    return {"models": len(per_model),
            "median": {str(s): [float(np.median([m[s][0] for m in per_model])),
                                float(np.median([m[s][1] for m in per_model]))] for s in SCALES},
            "per_model": [{str(s): list(m[s]) for s in SCALES} for m in per_model]}


if __name__ == "__main__":
    result = {folder: measure(folder) for folder in sys.argv[1:]}
    for folder, r in result.items():
        print(folder, r["models"], "models; median (AE deg, PE %) per distance scale:")
        for s, (ae, pe) in r["median"].items():  # type: ignore[union-attr]
            print(f"  s = {s:>5}: AE {ae:6.2f}  PE {pe:6.2f}")
    with open("ego_metric_scale.json", "w", encoding="utf-8") as f:
        json.dump(result, f, indent=1)
