"""How far a learned Jacobian's controller moves along the commanded direction, per step.

python docs/results/scripts/jacobian_gain.py RESULTS_DIR [OUT.json]

For every saved model of the folder: at ten postures on each test task's joint-space segment
from q_start towards q_goal (fractions 0, 0.1, ..., 0.9) with u the unit direction to the
target, the gain g = u . J J_hat^+ u, J Pinocchio's Jacobian and J_hat the model's. The
controller commands a task-space step along u; g is the part of it the arm makes along u. g < 1:
the learned Jacobian overstates the motion and the arm moves less than commanded (more steps);
g > 1: it understates it (fewer steps). The analytic Jacobian has g = 1. Used in
docs/results/xcsf.md, "Along the training curve" (session 20).
"""

from __future__ import annotations

import glob
import sys
from pathlib import Path

import numpy as np
from kinlearn.experiment.results import write_json
from kinlearn.experiment.setup import parts_of
from kinlearn.learning import load
from kinlearn.scenario import load_scenario

FRACTIONS = np.linspace(0.0, 0.9, 10)


def gains(folder: str) -> dict[str, list[float]]:
    """Per model: [median g, mean g, 25 %, 75 %] over the test paths' postures."""
    sc = load_scenario(f"{folder}/scenario.yaml")
    parts = parts_of(sc, 0)
    tk = parts.tk
    out = {}
    for path in sorted(glob.glob(f"{folder}/runs/*/model.npz")):
        model = load(path)
        g = []
        for task in parts.test_tasks:
            for s in FRACTIONS:
                q = (1.0 - s) * task.q_start + s * task.q_goal
                u = np.asarray(task.x_target) - tk.task(q)
                u /= np.linalg.norm(u)
                g.append(float(u @ tk.jacobian(q) @ np.linalg.pinv(model.jacobian(q)) @ u))
        a = np.asarray(g)
        out[path] = [float(np.median(a)), float(a.mean()), *map(float, np.percentile(a, [25, 75]))]
        print(f"{path}: g median {out[path][0]:.3f}, mean {out[path][1]:.3f}, 25-75 % "
              f"{out[path][2]:.3f}-{out[path][3]:.3f}", flush=True)
    return out


if __name__ == "__main__":
    result = gains(sys.argv[1])
    if len(sys.argv) > 2:
        write_json(Path(sys.argv[2]), {"folder": sys.argv[1], "per_model": result})
