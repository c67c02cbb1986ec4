"""Egocentric test tasks near the phi = +-pi cut: per-task AE of two retests, and row errors.

python docs/results/scripts/ego_cut_tasks.py ae SCENARIO_YAML TEST_SEED A.json B.json
python docs/results/scripts/ego_cut_tasks.py rows TEST_SEED FOLDER [FOLDER ...]

A task is "near the cut" when its start or its target has |phi| > 150 deg (results.md, "How
much the test set decides").

``ae``: A.json and B.json are `kinlearn retest DIR --test-seed TEST_SEED --per-task --json FILE`
outputs of two folders (paired by run). Prints, for each file, the median over runs of the mean
AE over the cut tasks and over the others, and on how many of the cut tasks / other tasks B has
the lower AE (mean over runs per task).

``rows``: for every saved model of each results folder, the relative error of each row of its
Jacobian (|J_i - J*_i| / |J*_i|, J* Pinocchio's) at the start postures of the test set's tasks;
prints the median over the models of the median over the cut tasks and over the others.
"""

from __future__ import annotations

import glob
import json
import sys

import numpy as np
from kinlearn.learning import load
from replay_common import scenario_parts


def near_cut(parts) -> np.ndarray:  # noqa: ANN001
    """Per test task: whether its start or target has |phi| > 150 deg."""
    tk = parts.tk
    flags = []
    for task in parts.test_tasks:
        phi0 = tk.task_map.map(tk.position(np.asarray(task.q_start)))[0]
        phi1 = np.asarray(task.x_target)[0]
        flags.append(max(abs(phi0), abs(phi1)) > np.radians(150.0))
    return np.asarray(flags)


def per_task_ae(path: str, ts: int) -> np.ndarray:
    """(runs, tasks) AE of a per-task retest file on test set ts."""
    rows = [r for r in json.load(open(path))["rows"] if r["test_seed"] == ts]
    return np.array([[t["ae_deg"] for t in r["tasks"]]
                     for r in sorted(rows, key=lambda r: r["run"])])


def compare_ae(scenario: str, ts: int, a_path: str, b_path: str) -> None:
    """The ``ae`` report."""
    cut = near_cut(scenario_parts(scenario, ts)[1])
    a, b = per_task_ae(a_path, ts), per_task_ae(b_path, ts)
    print(f"test set {ts}: {int(cut.sum())} of {cut.size} tasks near the cut")
    for name, ae in (("A", a), ("B", b)):
        print(f"{name}: median over runs of the mean AE, near the cut "
              f"{np.median(ae[:, cut].mean(axis=1)):.2f}, elsewhere "
              f"{np.median(ae[:, ~cut].mean(axis=1)):.2f} deg")
    better = b.mean(axis=0) < a.mean(axis=0)
    print(f"B lower (mean over runs) on {int(better[cut].sum())} of {int(cut.sum())} cut tasks "
          f"and {int(better[~cut].sum())} of {int((~cut).sum())} others")


def row_errors(ts: int, folder: str) -> None:
    """The ``rows`` report for one folder."""
    parts = scenario_parts(f"{folder}/scenario.yaml", ts)[1]
    cut, truth = near_cut(parts), parts.tk.jacobian
    per_model = []
    for path in sorted(glob.glob(f"{folder}/runs/*/model.npz")):
        model = load(path)
        errors = []
        for task in parts.test_tasks:
            q = np.asarray(task.q_start)
            J, T = model.jacobian(q), truth(q)
            errors.append(np.linalg.norm(J - T, axis=1) / np.linalg.norm(T, axis=1))
        errors = np.asarray(errors)
        per_model.append((np.median(errors[cut], axis=0), np.median(errors[~cut], axis=0)))
    print(f"{folder}: row errors (task rows in order), near the cut "
          f"{np.round(np.median([m[0] for m in per_model], axis=0), 3).tolist()}, elsewhere "
          f"{np.round(np.median([m[1] for m in per_model], axis=0), 3).tolist()}")


if __name__ == "__main__":
    if sys.argv[1] == "ae":
        compare_ae(sys.argv[2], int(sys.argv[3]), sys.argv[4], sys.argv[5])
    elif sys.argv[1] == "rows":
        for name in sys.argv[3:]:
            row_errors(int(sys.argv[2]), name)
    else:
        raise SystemExit(__doc__)
