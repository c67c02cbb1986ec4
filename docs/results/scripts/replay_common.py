"""Replay a folder's test set with any Jacobian: the loop the result scripts share."""

from __future__ import annotations

import dataclasses
import glob
import json
import sys
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
from kinlearn.control import reach
from kinlearn.experiment.results import write_json
from kinlearn.experiment.setup import parts_of
from kinlearn.metrics import METRICS, task_metrics
from kinlearn.scenario import Scenario, load_scenario


def scenario_parts(path: str, test_seed: int | None = None):  # noqa: ANN201 - setup parts
    """A scenario file's scenario and its run-0 parts (test set, controller, task kinematics).

    With ``test_seed``, the scenario's protocol test set is that seed's instead.
    """
    sc = load_scenario(path)
    if test_seed is not None:
        sc = dataclasses.replace(sc, protocol=dataclasses.replace(sc.protocol,
                                                                  test_seed=test_seed))
    return sc, parts_of(sc, 0)


def folder_parts(folder: str, test_seed: int | None = None):  # noqa: ANN201 - setup parts
    """:func:`scenario_parts` of a results folder's ``scenario.yaml``."""
    return scenario_parts(f"{folder}/scenario.yaml", test_seed)


def run_record(model_path: str) -> dict:
    """The ``result.json`` beside a run's ``model.npz`` (its ``seed``, its ``final`` metrics)."""
    with open(model_path.replace("model.npz", "result.json"), encoding="utf-8") as f:
        return json.load(f)


def replay_paths(sc: Scenario, parts, jacobian: Callable[[np.ndarray], np.ndarray] | None,  # noqa: ANN001
                 ) -> Iterator:
    """(task, reach result) for every test task, learning off, the run's test controller."""
    controller = parts.test_controller or parts.controller
    for task in parts.test_tasks:
        yield task, reach(parts.tk, jacobian, controller, task.q_start, task, dt=sc.plant.dt,
                          step_limit=sc.protocol.step_limit,
                          goal_threshold=sc.protocol.goal_threshold)


def replay_metrics(sc: Scenario, parts, jacobian: Callable[[np.ndarray], np.ndarray] | None,  # noqa: ANN001
                   ) -> list[float]:
    """Mean [GR %, PE %, AE deg, steps] over the test set (:func:`replay_paths`)."""
    periodic = parts.tk.task_map.periodic
    ms = [task_metrics(r.x, r.reached, r.steps, np.asarray(task.x_target), periodic)
          for task, r in replay_paths(sc, parts, jacobian)]
    return [float(np.mean([m[k] for m in ms])) for k in METRICS]


def check_replay(model_path: str, metrics: list[float]) -> None:
    """Stop unless ``metrics`` (:data:`kinlearn.metrics.METRICS` order) are the run's recorded."""
    recorded = run_record(model_path)["final"]
    if not all(np.isclose(metrics[i], recorded[k], rtol=0, atol=1e-9)
               for i, k in enumerate(METRICS)):
        raise SystemExit(f"{model_path}: replay gives {metrics}, recorded {recorded}")


def factor_summary(per_model: list[dict[str, list[float]]], factors: list[float],
                   label: str) -> dict[str, dict[str, float | int]]:
    """Per factor: the median metrics over the models and the paired counts against factor 1.

    ``per_model`` holds, per model, the :func:`replay_metrics` of each factor under ``str(f)``;
    factor 1 must be among them. Prints one line per factor, ``label`` first.
    """
    base = np.array([m[str(1.0)] for m in per_model])
    summary: dict[str, dict[str, float | int]] = {}
    for f in factors:
        x = np.array([m[str(f)] for m in per_model])
        summary[str(f)] = {**{f"median_{k}": float(np.median(x[:, i]))
                              for i, k in enumerate(METRICS)},
                           "higher_pe": int(np.sum(x[:, 1] > base[:, 1])),
                           "lower_ae": int(np.sum(x[:, 2] < base[:, 2]))}
        print(f"{label} {f}: " + ", ".join(
            f"{k} {v:.2f}" if isinstance(v, float) else f"{k} {v}"
            for k, v in summary[str(f)].items()), flush=True)
    return summary


def replay_factors(folder: str, test_seed: int, factors: list[float],
                   jacobian_at: Callable[[str, float], Callable[[np.ndarray], np.ndarray]],
                   ) -> list[dict[str, list[float]]]:
    """Per saved model and factor: :func:`replay_metrics` of ``jacobian_at(model_path, f)``.

    The folder's models replay test set ``test_seed``; at the folder's own test seed, factor 1
    must give the recorded metrics (:func:`check_replay`).
    """
    own_set = test_seed == load_scenario(f"{folder}/scenario.yaml").protocol.test_seed
    sc, parts = folder_parts(folder, test_seed)
    per_model = []
    for path in sorted(glob.glob(f"{folder}/runs/*/model.npz")):
        row = {str(f): replay_metrics(sc, parts, jacobian_at(path, f)) for f in factors}
        if own_set:
            check_replay(path, row[str(1.0)])
        print(path, {f: [round(v, 2) for v in m] for f, m in row.items()}, flush=True)
        per_model.append(row)
    return per_model


def factor_main(doc: str, label: str, list_key: str,
                jacobian_at: Callable[[str, float], Callable[[np.ndarray], np.ndarray]],
                descending: bool = False) -> None:
    """``SCRIPT RESULTS_DIR TEST_SEED FACTORS OUT.json``: replay, summarize, write the JSON."""
    if len(sys.argv) != 5:
        raise SystemExit(doc)
    folder, test_seed, out = sys.argv[1], int(sys.argv[2]), sys.argv[4]
    factors = sorted({1.0, *(float(a) for a in sys.argv[3].split(","))}, reverse=descending)
    per_model = replay_factors(folder, test_seed, factors, jacobian_at)
    summary = factor_summary(per_model, factors, label)
    write_json(Path(out), {"folder": folder, "test_seed": test_seed, list_key: factors,
                           "summary": summary, "per_model": per_model})
