"""How the learned Jacobian changes from one control step to the next along the test paths.

python docs/results/scripts/jacobian_steps.py RESULTS_DIR [RESULTS_DIR ...]

For the first six saved models of each folder, every test task is replayed with
``kinlearn.control.reach`` and the run's test controller (the recorded test of the run). At
each step t: c_t = |J_hat(q_t) - J_hat(q_{t-1})| / |J(q_{t-1})| (Frobenius), and the same for
Pinocchio's J. Per model: the share of steps at which J_hat changes at all (> 1e-12), the mean of
c over the steps that change, the mean over all steps (learned and true), the mean PE, and the
rank correlation over the tasks between a task's PE and its summed learned change. Medians over
the models. Used in docs/results/xcsf.md, "How the learned Jacobian changes along the test
paths (session 18)".
"""

from __future__ import annotations

import glob
import sys

import numpy as np
from kinlearn.control import reach
from kinlearn.experiment.setup import parts_of
from kinlearn.learning import load
from kinlearn.scenario import load_scenario

KEYS = ("share_changing", "mean_change_when_changing", "mean_change", "mean_true_change",
        "pe", "rank_corr_pe_vs_change")


def _ranks(v: np.ndarray) -> np.ndarray:
    return np.argsort(np.argsort(v)).astype(float)


def measure(folder: str, n_models: int = 6) -> dict[str, float]:
    """The medians over the models of the quantities in KEYS."""
    sc = load_scenario(f"{folder}/scenario.yaml")
    parts = parts_of(sc, 0)
    controller = parts.test_controller or parts.controller
    rows = []
    for path in sorted(glob.glob(f"{folder}/runs/*/model.npz"))[:n_models]:
        model = load(path)
        learned, true, pe, per_task = [], [], [], []
        for task in parts.test_tasks:
            r = reach(parts.tk, model.jacobian, controller, task.q_start, task, dt=sc.plant.dt,
                      step_limit=sc.protocol.step_limit,
                      goal_threshold=sc.protocol.goal_threshold)
            Jh = [model.jacobian(q) for q in r.q]
            Jt = [parts.tk.task_jacobian(q)[2] for q in r.q]
            c = [np.linalg.norm(b - a) / np.linalg.norm(t0)
                 for a, b, t0 in zip(Jh[:-1], Jh[1:], Jt[:-1], strict=True)]
            learned += c
            true += [np.linalg.norm(b - a) / np.linalg.norm(a)
                     for a, b in zip(Jt[:-1], Jt[1:], strict=True)]
            pe.append(r.metrics["pe"])
            per_task.append(sum(c))
        c = np.array(learned)
        moving = c > 1e-12
        corr = np.corrcoef(_ranks(np.array(pe)), _ranks(np.array(per_task)))[0, 1]
        rows.append((moving.mean(), c[moving].mean() if moving.any() else 0.0, c.mean(),
                     float(np.mean(true)), float(np.mean(pe)), corr))
    med = np.median(np.array(rows), axis=0)
    return {"models": len(rows), **{k: float(v) for k, v in zip(KEYS, med, strict=True)}}


if __name__ == "__main__":
    for folder in sys.argv[1:]:
        print(folder, {k: round(v, 4) for k, v in measure(folder).items()}, flush=True)
