"""LWPR zeroth order: the full derivative against the mean of the local slopes, vs Pinocchio.

python docs/results/scripts/lwpr_jacobian_terms.py RESULTS_DIR [N_MODELS] [OUT.json]

For the first N_MODELS (default 6) saved models of a folder of an LWPR zeroth-order scenario, at
the start postures of the folder's test set and at 300 postures drawn uniformly from the
protocol's inner joint box (seed 0, independent of every test set): J_full (the derivative of the
weighted prediction, the shipped rule), J_slopes (``zeroth_jacobian="slopes"``: the weights'
derivative left out) and their difference, the weights' derivative term J_wd = J_full - J_slopes.
Per model the median over the postures of |J_hat - J| / |J| (Frobenius; J Pinocchio's task
Jacobian), of the same per task row, of |J_wd| / |J|, and the cosine between J_wd and J - J_slopes
(what the slopes miss: > 0 where the weights' term corrects them); medians over the models.
Used in docs/results/lwpr.md, "The weights' derivative (session 22)".
"""

from __future__ import annotations

import dataclasses
import glob
import sys
from pathlib import Path

import numpy as np
from kinlearn.experiment.results import write_json
from kinlearn.learning import load
from replay_common import folder_parts


def errors(learner, tk, postures: np.ndarray) -> dict[str, np.ndarray]:  # noqa: ANN001
    """Median relative errors over ``postures``: total and per row, for both rules."""
    model = learner.impl  # the plugin's LwprJacobian: its params are read at every query
    full_params = model.params
    slope_params = dataclasses.replace(full_params, zeroth_jacobian="slopes")
    out: dict[str, list] = {k: [] for k in ("full", "slopes", "full_rows", "slopes_rows", "wd",
                                            "wd_cos")}
    for q in postures:
        _, _, J = tk.task_jacobian(q)
        model.params = full_params
        Jf = model.jacobian(q)
        model.params = slope_params
        Js = model.jacobian(q)
        for name, Jh in (("full", Jf), ("slopes", Js)):
            out[name].append(np.linalg.norm(Jh - J) / np.linalg.norm(J))
            out[f"{name}_rows"].append(np.linalg.norm(Jh - J, axis=1) / np.linalg.norm(J, axis=1))
        out["wd"].append(np.linalg.norm(Jf - Js) / np.linalg.norm(J))
        need = (J - Js).ravel()  # what the slopes lack; does the weights' term point there?
        out["wd_cos"].append(float((Jf - Js).ravel() @ need)
                             / (np.linalg.norm(Jf - Js) * np.linalg.norm(need)))
    model.params = full_params
    return {k: np.median(np.array(v), axis=0) for k, v in out.items()}


def main(folder: str, n_models: int = 6, out_path: str | None = None) -> None:
    """Print (and with ``out_path`` write as JSON) both posture sets' medians."""
    _, parts = folder_parts(folder)
    lo, hi = parts.tk.robot.lower, parts.tk.robot.upper
    margin = 0.1 * (hi - lo)
    uniform = np.random.default_rng(0).uniform(lo + margin, hi - margin, size=(300, len(lo)))
    sets = {"test_starts": np.array([t.q_start for t in parts.test_tasks]), "uniform": uniform}
    models = [load(p) for p in sorted(glob.glob(f"{folder}/runs/*/model.npz"))[:n_models]]
    report: dict[str, dict] = {}
    for set_name, postures in sets.items():
        per_model = [errors(m, parts.tk, postures) for m in models]
        med = {k: np.median(np.array([m[k] for m in per_model]), axis=0).tolist()
               for k in per_model[0]}
        med["models"] = len(per_model)
        report[set_name] = med
        print(f"{set_name} ({len(postures)} postures, {len(per_model)} models): "
              f"rel err full {med['full']:.3f}, slopes {med['slopes']:.3f}; rows full "
              f"{np.round(med['full_rows'], 3)}, slopes {np.round(med['slopes_rows'], 3)}; "
              f"|J_wd|/|J| {med['wd']:.3f}, cos(J_wd, J - J_slopes) {med['wd_cos']:.3f}")
    if out_path:
        write_json(Path(out_path), {"folder": folder, **report})


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 6,
         sys.argv[3] if len(sys.argv) > 3 else None)
