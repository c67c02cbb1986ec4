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

python docs/results/scripts/xcsf_holes.py RESULTS_DIR OUT.json OTHER_DIR

also replays the models of another learner's folder (the same seeds, paired by run), as learned
and with Pinocchio's Jacobian where the paired XCSF model has its holes: the same control for
both learners. And it takes both models' Jacobian errors (relative Frobenius, and the direction
error of the inverse, kinlearn.jacobian_metrics) at the postures of XCSF's own replay, in the
holes and outside them.
"""

from __future__ import annotations

import glob
import json
import sys
from pathlib import Path

import numpy as np
from kinlearn.experiment.results import write_json
from kinlearn.jacobian_metrics import direction_error_deg, relative_error
from kinlearn.learning import load
from kinlearn.metrics import METRICS
from replay_common import check_replay, folder_parts, replay_metrics, replay_paths, run_record
from xcsf_soft_mixing import rf_distances

VARIANTS = ("own", "truth_in_holes", "truth_outside_holes")


def path_excess(sc, parts, jacobian, in_hole, nearest) -> tuple:  # noqa: ANN001
    """(steps in holes, excess / length, the holes' share of the excess, nearest RF's d, steps).

    The fourth is the median ellipsoidal distance d (not d^2) of a hole step's nearest
    experienced RF; the last the (posture, in a hole) of every step.
    """
    hole, excess, length, gap, postures = [], [], [], [], []
    for task, r in replay_paths(sc, parts, jacobian):
        x_t = np.asarray(task.x_target)
        for k in range(r.steps):
            step, u = r.x[k + 1] - r.x[k], x_t - r.x[k]
            s, d = np.linalg.norm(step), np.linalg.norm(u)
            if s == 0.0 or d == 0.0:
                continue
            hole.append(in_hole(r.q[k]))
            postures.append((r.q[k], hole[-1]))
            length.append(s)
            excess.append(s - step @ u / d)
            if hole[-1]:
                gap.append(nearest(r.q[k]))
    hole, excess = np.asarray(hole), np.asarray(excess)
    return (float(hole.mean()), float(excess.sum() / np.sum(length)),
            float(excess[hole].sum() / excess.sum()), float(np.median(gap)) if gap else 0.0,
            postures)


def jacobian_errors(jacobian, truth, postures) -> dict[str, dict[str, float]]:  # noqa: ANN001
    """Median relative error and direction error [deg] in the holes and outside them."""
    out = {}
    for name, want in (("holes", True), ("covered", False)):
        pairs = [(jacobian(q), truth(q)) for q, h in postures if h == want]
        out[name] = {"rel_err": float(np.median([relative_error(a, b) for a, b in pairs])),
                     "dir_err_deg": float(np.median([direction_error_deg(a, b)
                                                     for a, b in pairs]))} if pairs else {}
    return out


def main(folder: str, other: str | None = None) -> list[dict[str, object]]:
    """Per model: the hole statistics and the metrics of the variants."""
    sc, parts = folder_parts(folder)
    truth = parts.tk.jacobian
    models = sorted(glob.glob(f"{folder}/runs/*/model.npz"))
    others = sorted(glob.glob(f"{other}/runs/*/model.npz")) if other else []
    if other and [p.split("/")[-2] for p in others] != [p.split("/")[-2] for p in models]:
        raise SystemExit(f"{other}: its runs {len(others)} do not pair with {folder}'s")
    per_model = []
    for i, path in enumerate(models):
        model = load(path)
        distances, qualifies = rf_distances(model)

        def in_hole(q: np.ndarray, distances=distances, qualifies=qualifies) -> bool:  # noqa: ANN001
            return not bool(np.any(qualifies & (distances(q) <= 1.0)))

        def nearest(q: np.ndarray, distances=distances, qualifies=qualifies) -> float:  # noqa: ANN001
            return float(np.sqrt(distances(q)[qualifies].min()))

        jac = {"own": model.jacobian,
               "truth_in_holes": lambda q, m=model, h=in_hole: truth(q) if h(q) else m.jacobian(q),
               "truth_outside_holes": lambda q, m=model, h=in_hole: m.jacobian(q) if h(q)
               else truth(q)}
        row: dict[str, object] = {v: replay_metrics(sc, parts, jac[v]) for v in VARIANTS}
        check_replay(path, row["own"])
        (row["steps_in_holes"], row["excess"], row["holes_share_of_excess"],
         row["hole_nearest_d"], postures) = path_excess(sc, parts, model.jacobian, in_hole,
                                                        nearest)
        row["errors"] = jacobian_errors(model.jacobian, truth, postures)
        if other:
            seeds = run_record(others[i])["seed"], run_record(path)["seed"]
            if seeds[0] != seeds[1]:
                raise SystemExit(f"{others[i]}: seed {seeds[0]}, {path}: {seeds[1]}")
            mate = load(others[i])
            row["other_own"] = replay_metrics(sc, parts, mate.jacobian)
            check_replay(others[i], row["other_own"])
            row["other_truth_in_holes"] = replay_metrics(
                sc, parts, lambda q, m=mate, h=in_hole: truth(q) if h(q) else m.jacobian(q))
            row["other_errors"] = jacobian_errors(mate.jacobian, truth, postures)
        print(path, {k: v if isinstance(v, dict) else np.round(v, 3).tolist()
                     for k, v in row.items()}, flush=True)
        per_model.append(row)
    return per_model


if __name__ == "__main__":
    folder, out = sys.argv[1], sys.argv[2]
    other = sys.argv[3] if len(sys.argv) > 3 else None
    per_model = main(folder, other)
    variants = VARIANTS + (("other_own", "other_truth_in_holes") if other else ())
    summary: dict[str, object] = {
        v: {f"median_{k}": float(np.median([m[v][i] for m in per_model]))
            for i, k in enumerate(METRICS)} for v in variants}
    for key in ("steps_in_holes", "excess", "holes_share_of_excess", "hole_nearest_d"):
        summary[key] = float(np.median([m[key] for m in per_model]))
    for key in ("errors", "other_errors") if other else ("errors",):
        summary[key] = {w: {e: float(np.median([m[key][w][e] for m in per_model]))
                            for e in ("rel_err", "dir_err_deg")} for w in ("holes", "covered")}
    print(json.dumps(summary, indent=1))
    write_json(Path(out), {"folder": folder, "other": other, "summary": summary,
                           "per_model": per_model})
