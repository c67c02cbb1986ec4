"""Where XCSF's test paths leave the population, and what those steps cost in PE and AE.

python docs/results/scripts/xcsf_holes.py RESULTS_DIR OUT.json

A posture is in a hole when no RF with the control experience (2n samples) matches it; the
plugin's query then falls back to the nearest RF (closest-classifier matching, spec section 4).
For every saved model this replays the test set (learning off, the run's test controller; the
replay must give the recorded metrics, and is checked) and reports the share of control steps
taken from a hole, their share of the path's excess length, sum |dx_k| (1 - cos theta_k)
over the steps, theta_k the angle between the step and the direction to the target, and how far
outside its ellipsoid a hole step's nearest experienced RF is (d, 1 on its border). Then it
replays the set twice more with Pinocchio's Jacobian in place of the model's: in the holes only,
and outside them only. Reads the population through the plugin's object (as
xcsf_soft_mixing.py): a diagnosis of this plugin, not public API.
"""

from __future__ import annotations

import glob
import json
import sys
from pathlib import Path

import numpy as np
from kinlearn.control import reach
from kinlearn.experiment.results import write_json
from kinlearn.learning import load
from kinlearn.metrics import METRICS
from replay_common import folder_parts, replay_metrics
from xcsf_soft_mixing import rf_distances

VARIANTS = ("own", "truth_in_holes", "truth_outside_holes")


def path_excess(sc, parts, jacobian, in_hole, nearest) -> tuple[float, ...]:  # noqa: ANN001
    """(steps in holes, excess / length, the holes' share of the excess, nearest RF's d).

    The last is the median ellipsoidal distance d (not d^2) of a hole step's nearest
    experienced RF.
    """
    tk = parts.tk
    controller = parts.test_controller or parts.controller
    hole, excess, length, gap = [], [], [], []
    for task in parts.test_tasks:
        x_t = np.asarray(task.x_target)
        r = reach(tk, jacobian, controller, task.q_start, task, dt=sc.plant.dt,
                  step_limit=sc.protocol.step_limit, goal_threshold=sc.protocol.goal_threshold)
        for k in range(r.steps):
            step, u = r.x[k + 1] - r.x[k], x_t - r.x[k]
            s, d = np.linalg.norm(step), np.linalg.norm(u)
            if s == 0.0 or d == 0.0:
                continue
            hole.append(in_hole(r.q[k]))
            length.append(s)
            excess.append(s - step @ u / d)
            if hole[-1]:
                gap.append(nearest(r.q[k]))
    hole, excess = np.asarray(hole), np.asarray(excess)
    return (float(hole.mean()), float(excess.sum() / np.sum(length)),
            float(excess[hole].sum() / excess.sum()), float(np.median(gap)) if gap else 0.0)


def main(folder: str) -> list[dict[str, object]]:
    """Per model: the hole statistics and the metrics of the three variants."""
    sc, parts = folder_parts(folder)
    truth = parts.tk.jacobian
    per_model = []
    for path in sorted(glob.glob(f"{folder}/runs/*/model.npz")):
        model = load(path)
        distances, qualifies = rf_distances(model)

        def in_hole(q: np.ndarray, distances=distances, qualifies=qualifies) -> bool:  # noqa: ANN001
            return not bool(np.any(qualifies & (distances(q) <= 1.0)))

        def nearest(q: np.ndarray, distances=distances, qualifies=qualifies) -> float:  # noqa: ANN001
            return float(np.sqrt(distances(q)[qualifies].min()))

        with open(path.replace("model.npz", "result.json"), encoding="utf-8") as f:
            recorded = json.load(f)["final"]
        jac = {"own": model.jacobian,
               "truth_in_holes": lambda q, m=model, h=in_hole: truth(q) if h(q) else m.jacobian(q),
               "truth_outside_holes": lambda q, m=model, h=in_hole: m.jacobian(q) if h(q)
               else truth(q)}
        row: dict[str, object] = {v: replay_metrics(sc, parts, jac[v]) for v in VARIANTS}
        if not all(np.isclose(row["own"][i], recorded[k], rtol=0, atol=1e-9)
                   for i, k in enumerate(METRICS)):
            raise SystemExit(f"{path}: replay gives {row['own']}, recorded {recorded}")
        (row["steps_in_holes"], row["excess"], row["holes_share_of_excess"],
         row["hole_nearest_d"]) = path_excess(sc, parts, model.jacobian, in_hole, nearest)
        print(path, {k: np.round(v, 3).tolist() for k, v in row.items()}, flush=True)
        per_model.append(row)
    return per_model


if __name__ == "__main__":
    folder, out = sys.argv[1], sys.argv[2]
    per_model = main(folder)
    summary = {v: {f"median_{k}": float(np.median([m[v][i] for m in per_model]))
                   for i, k in enumerate(METRICS)} for v in VARIANTS}
    for key in ("steps_in_holes", "excess", "holes_share_of_excess", "hole_nearest_d"):
        summary[key] = float(np.median([m[key] for m in per_model]))
    print(json.dumps(summary, indent=1))
    write_json(Path(out), {"folder": folder, "summary": summary, "per_model": per_model})
