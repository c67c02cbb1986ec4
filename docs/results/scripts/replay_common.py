"""Replay a folder's test set with any Jacobian: the loop the result scripts share."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from kinlearn.control import reach
from kinlearn.experiment.setup import parts_of
from kinlearn.metrics import METRICS, task_metrics
from kinlearn.scenario import Scenario, load_scenario


def folder_parts(folder: str):  # noqa: ANN201 - kinlearn's setup parts
    """The folder's scenario and its run-0 parts (test set, controller, task kinematics)."""
    sc = load_scenario(f"{folder}/scenario.yaml")
    return sc, parts_of(sc, 0)


def replay_metrics(sc: Scenario, parts, jacobian: Callable[[np.ndarray], np.ndarray] | None,  # noqa: ANN001
                   ) -> list[float]:
    """Mean [GR %, PE %, AE deg, steps] over the test set, learning off, the test controller."""
    controller = parts.test_controller or parts.controller
    periodic = parts.tk.task_map.periodic
    ms = []
    for task in parts.test_tasks:
        r = reach(parts.tk, jacobian, controller, task.q_start, task, dt=sc.plant.dt,
                  step_limit=sc.protocol.step_limit, goal_threshold=sc.protocol.goal_threshold)
        ms.append(task_metrics(r.x, r.reached, r.steps, np.asarray(task.x_target), periodic))
    return [float(np.mean([m[k] for m in ms])) for k in METRICS]
