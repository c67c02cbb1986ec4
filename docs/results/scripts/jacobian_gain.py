"""How far the arm moves along the commanded direction with a learned Jacobian, per step.

python docs/results/scripts/jacobian_gain.py RESULTS_DIR [OUT.json]

Replays the test tasks of every saved model of the folder (learning off, the run's test
controller; the replay must give the recorded steps per task, and is checked) or, in a folder of
the analytic Jacobian, of its runs. At every posture the arm visits, with u the unit direction
from x to the target, it takes the gain g = u . J J_hat^+ u, J Pinocchio's Jacobian and J_hat
the model's: the part of a commanded unit task step along u that the arm makes along u (the
analytic Jacobian has g = 1). g < 1: the arm makes less of the step than commanded, g > 1: more;
the length |J J_hat^+ u| of the whole step (``length``) tells a J_hat too large (length < 1)
or too small (> 1) from one that turns the step aside (g < length). Also the median
distance to the target after each control step. The same g at ten postures of each task's
joint segment from q_start towards q_goal (fractions 0, 0.1, ..., 0.9), where the arm would
be without the model's errors, is printed as ``g_segment``. Used in docs/results/xcsf.md,
"Along the training curve" (session 20).
"""

from __future__ import annotations

import glob
import sys
from pathlib import Path

import numpy as np
from kinlearn.experiment.results import write_json
from kinlearn.learning import load
from replay_common import folder_parts, replay_paths, run_record

FRACTIONS = np.linspace(0.0, 0.9, 10)
STEPS_SHOWN = 14


def _gain(tk, model, q: np.ndarray, x_target: np.ndarray) -> tuple[float, float]:  # noqa: ANN001
    """(g, |J J_hat^+ u|): the step along u, and the whole step's length."""
    u = x_target - tk.task(q)
    u /= np.linalg.norm(u)
    v = tk.jacobian(q) @ np.linalg.pinv(model.jacobian(q)) @ u
    return float(u @ v), float(np.linalg.norm(v))


def replay(folder: str) -> dict[str, dict[str, object]]:
    """Per model (or ``analytic``): steps, g on the visited postures and the segments, distances."""
    sc, parts = folder_parts(folder)
    tk, tasks = parts.tk, parts.test_tasks
    models = sorted(glob.glob(f"{folder}/runs/*/model.npz"))
    if not models and sc.learner.name != "analytic":
        raise SystemExit(f"{folder}: no runs/*/model.npz and not the analytic Jacobian")
    out: dict[str, dict[str, object]] = {}
    for path in models or [f"{folder}/runs/000/model.npz"]:
        model = load(path) if models else None
        recorded = run_record(path)["final"]
        steps, g_path, g_segment = [], [], []
        dist = np.zeros((len(tasks), STEPS_SHOWN + 1))
        paths = replay_paths(sc, parts, model.jacobian if model else None)
        for i, (task, r) in enumerate(paths):
            x_t = np.asarray(task.x_target)
            steps.append(r.steps)
            d = np.linalg.norm(r.x[:STEPS_SHOWN + 1] - x_t, axis=1)
            dist[i, :len(d)] = d    # after reaching: 0
            if model is not None:
                g_path += [_gain(tk, model, q, x_t) for q in r.q[:r.steps]]
                g_segment += [_gain(tk, model, (1 - s) * task.q_start + s * task.q_goal, x_t)[0]
                              for s in FRACTIONS]
        if not np.isclose(np.mean(steps), recorded["steps"], rtol=0, atol=1e-9):
            raise SystemExit(f"{path}: replayed steps {np.mean(steps)} != recorded "
                             f"{recorded['steps']}")
        row = {"steps": float(np.mean(steps)),
               "g_path_median": float(np.median([g for g, _ in g_path])) if g_path else 1.0,
               "length_path_median": float(np.median([n for _, n in g_path])) if g_path else 1.0,
               "g_segment_median": float(np.median(g_segment)) if g_segment else 1.0,
               "reached_by_step": {k: float(np.mean([s <= k for s in steps])) for k in (10, 11)},
               "median_distance_by_step": np.median(dist, axis=0).round(4).tolist()}
        print(f"{path if model else 'analytic'}: steps {row['steps']:.2f}, g on the path "
              f"{row['g_path_median']:.3f} (step length {row['length_path_median']:.3f}), on the "
              f"segments {row['g_segment_median']:.3f}, "
              f"reached by step 10 / 11: {row['reached_by_step']}", flush=True)
        out[path if model else "analytic"] = row
    return out


if __name__ == "__main__":
    result = replay(sys.argv[1])
    for name, row in result.items():
        print(name, "median distance after each step:", row["median_distance_by_step"])
    if len(sys.argv) > 2:
        write_json(Path(sys.argv[2]), {"folder": sys.argv[1], "per_model": result})
