"""Per-task AE of two egocentric retests, split by whether a task goes near the phi = +-pi cut.

python docs/results/scripts/ego_cut_tasks.py SCENARIO_YAML TEST_SEED A.json B.json

A.json and B.json are `kinlearn retest DIR --test-seed TEST_SEED --per-task --json FILE`
outputs of two folders (paired by run). A task is "near the cut" when its start or its target
has |phi| > 150 deg (results.md, "How much the test set decides"). Prints, for each file, the
median over runs of the mean AE over the cut tasks and over the others, and how many of the
cut tasks / other tasks B has the lower AE on (mean over runs per task).
"""

from __future__ import annotations

import dataclasses
import json
import sys

import numpy as np
from kinlearn.experiment.setup import parts_of
from kinlearn.scenario import load_scenario


def near_cut(path: str, ts: int) -> np.ndarray:
    """Per test task: whether its start or target has |phi| > 150 deg."""
    sc = load_scenario(path)
    sc = dataclasses.replace(sc, protocol=dataclasses.replace(sc.protocol, test_seed=ts))
    parts = parts_of(sc, 0)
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
    return np.array([[t["ae_deg"] for t in r["tasks"]] for r in sorted(rows, key=lambda r: r["run"])])


if __name__ == "__main__":
    scenario, ts, a_path, b_path = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
    cut = near_cut(scenario, ts)
    a, b = per_task_ae(a_path, ts), per_task_ae(b_path, ts)
    print(f"test set {ts}: {int(cut.sum())} of {cut.size} tasks near the cut")
    for name, ae in (("A", a), ("B", b)):
        print(f"{name}: median over runs of the mean AE, near the cut "
              f"{np.median(ae[:, cut].mean(axis=1)):.2f}, elsewhere "
              f"{np.median(ae[:, ~cut].mean(axis=1)):.2f} deg")
    better = b.mean(axis=0) < a.mean(axis=0)
    print(f"B lower (mean over runs) on {int(better[cut].sum())} of {int(cut.sum())} cut tasks "
          f"and {int(better[~cut].sum())} of {int((~cut).sum())} others")
