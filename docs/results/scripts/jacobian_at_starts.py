"""The saved models' Jacobians at the test tasks' start postures, against Pinocchio's.

python docs/results/scripts/jacobian_at_starts.py SCENARIO RESULTS_DIR [RESULTS_DIR ...]

Per model and start posture q (the scenario's test set), with J the true and J_hat the learned
task Jacobian and dx the unit direction to the target:
- e_cmd: |(J_hat - J) u| / |J u| for the minimum-norm joint direction u = pinv(J) dx;
- e_rand: the same for random joint directions (20 per posture);
- the ratios of J_hat's smallest and largest singular values to J's;
- the inverse's direction error: the angle between J pinv(J_hat) dx and dx [deg].
Medians over the postures, then over the models. Used in docs/results.md, "Exploration noise
in training".
"""

from __future__ import annotations

import glob
import sys

import numpy as np
from kinlearn.experiment.setup import parts_of
from kinlearn.learning import load
from kinlearn.scenario import load_scenario


def measure(scenario: str, folder: str, seed: int = 0) -> dict[str, float]:
    """The medians above for the saved models of ``folder`` (random directions from ``seed``)."""
    parts = parts_of(load_scenario(scenario), 0)
    rng = np.random.default_rng(seed)
    per_model = []
    for path in sorted(glob.glob(f"{folder}/runs/*/model.npz")):
        model, rows = load(path), []
        for task in parts.test_tasks:
            q = task.q_start
            _, x, J = parts.tk.task_jacobian(q)
            Jh = model.jacobian(q)
            dx = (task.x_target - x) / np.linalg.norm(task.x_target - x)
            u = np.linalg.pinv(J) @ dx
            e_cmd = np.linalg.norm((Jh - J) @ u) / np.linalg.norm(J @ u)
            v = rng.normal(size=(20, q.size))
            e_rand = np.median(np.linalg.norm(v @ (Jh - J).T, axis=1)
                               / np.linalg.norm(v @ J.T, axis=1))
            s, sh = np.linalg.svd(J, compute_uv=False), np.linalg.svd(Jh, compute_uv=False)
            y = J @ (np.linalg.pinv(Jh) @ dx)
            angle = np.degrees(np.arccos(np.clip(y @ dx / np.linalg.norm(y), -1.0, 1.0)))
            rows.append((e_cmd, e_rand, sh[-1] / s[-1], sh[0] / s[0], angle))
        per_model.append(np.median(np.array(rows), axis=0))
    med = np.median(np.array(per_model), axis=0)
    keys = ("e_cmd", "e_rand", "s_min_ratio", "s_max_ratio", "inverse_dir_err_deg")
    return {"models": len(per_model), **{k: float(v) for k, v in zip(keys, med, strict=True)}}


if __name__ == "__main__":
    for folder in sys.argv[2:]:
        print(folder, {k: round(v, 3) for k, v in measure(sys.argv[1], folder).items()})
