"""Per task coordinate: the learned Jacobian's row error at the test tasks' start postures.

python docs/results/scripts/ego_row_errors.py RESULTS_DIR [RESULTS_DIR ...]

For the first six saved models of each folder and every start posture q of the scenario's test
set: |row_i(J_hat - J)| / |row_i(J)| with J Pinocchio's task Jacobian; the median over the
postures per model, then over the models. Used in docs/results.md, "The thesis' skip rule, and
the unit of the egocentric distance (session 18)".
"""

from __future__ import annotations

import glob
import sys

import numpy as np
from kinlearn.experiment.setup import parts_of
from kinlearn.learning import load
from kinlearn.scenario import load_scenario


def row_errors(folder: str, n_models: int = 6) -> np.ndarray:
    """Median relative row errors, shape (models, task dims)."""
    parts = parts_of(load_scenario(f"{folder}/scenario.yaml"), 0)
    per_model = []
    for path in sorted(glob.glob(f"{folder}/runs/*/model.npz"))[:n_models]:
        model, errs = load(path), []
        for task in parts.test_tasks:
            _, _, J = parts.tk.task_jacobian(task.q_start)
            Jh = model.jacobian(task.q_start)
            errs.append(np.linalg.norm(Jh - J, axis=1) / np.linalg.norm(J, axis=1))
        per_model.append(np.median(np.array(errs), axis=0))
    return np.array(per_model)


if __name__ == "__main__":
    for folder in sys.argv[1:]:
        r = row_errors(folder)
        print(folder, f"{len(r)} models; median row errors:", np.round(np.median(r, axis=0), 3))
