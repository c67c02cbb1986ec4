"""The iCub visual-servoing experiment (thesis 9.3): goal babbling, then asterisk tests.

Each run: ``protocol.train_steps`` control steps of goal-babbling training with learning on
(:class:`~kinlearn.icub.tasks.TrainingTargets`; after reaching a target or running out of
steps the next target is given from where the arm is; if the ball leaves an image the
scripted reset brings arm and head home and the event is counted). Every
``protocol.test_every`` training steps, learning off, the robot is put at home and draws the
asterisk: out to each ray's end and back to the centre, every leg a task.

Metrics per test (means over its 2 x rays legs): ``gr`` [%] legs whose perceived distance fell
below ``goal_threshold``; ``pe`` [%] path efficiency and ``ae_deg`` [deg] angular error of the
true ball path in the *world* frame (the head frame, the controller's task space, turns with
the neck during a leg; the thesis draws the asterisk in world coordinates); ``pe_head`` and
``ae_head_deg`` the same for the perceived path in the head frame; ``steps``; ``resets`` (of
this test); ``n_rfs``; ``jac_err`` (mean relative Frobenius error of the J used, against
Pinocchio's). Training counters: ``train_resets``, ``train_tasks``, ``train_gr``.

Results folder: ``scenario.yaml``, ``summary.json``, ``runs/NNN/{curve.csv, asterisk.npz,
result.json, model.npz}``, ``figures/{asterisk.png, curve.png}``.
"""

from __future__ import annotations

import csv
import io
import json
import sys
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from kinlearn.errors import KinlearnError
from kinlearn.icub.config import IcubScenario, load_icub_scenario, load_recorded_scenario, scenario_dict
from kinlearn.icub.description import SERVO_ROBOT
from kinlearn.icub.session import ServoSession, TaskResult
from kinlearn.icub.tasks import TrainingTargets, asterisk_targets
from kinlearn.learning.persistence import atomic_write_bytes
from kinlearn.learning.registry import compile_notice
from kinlearn.metrics import task_metrics

CURVE = ("train_step", "gr", "pe", "ae_deg", "pe_head", "ae_head_deg", "steps", "resets",
         "n_rfs", "jac_err", "train_resets", "train_tasks", "train_gr", "seconds")
"""Columns of ``curve.csv``."""

FINAL = ("gr", "pe", "ae_deg", "pe_head", "ae_head_deg", "steps", "resets", "n_rfs", "jac_err",
         "train_resets")
"""Metrics of ``summary.json`` (the last test of each run)."""


def leg_metrics(res: TaskResult) -> dict[str, float]:
    """World- and head-frame metrics of one asterisk leg."""
    world = task_metrics(res.ball_W, res.reached, res.steps, res.target_W)
    x = res.x[np.all(np.isfinite(res.x), axis=1)]
    head = task_metrics(x if len(x) else res.target[-1:], res.reached, res.steps,
                        res.target[-1])
    return {"gr": world["gr"], "pe": world["pe"], "ae_deg": world["ae_deg"],
            "steps": world["steps"], "pe_head": head["pe"], "ae_head_deg": head["ae_deg"]}


def asterisk_test(session: ServoSession) -> tuple[dict[str, float], list[TaskResult]]:
    """Draw the asterisk from home with learning off; metrics and the legs that ran.

    A leg that loses the ball triggers the scripted reset; if it was a ray's way out, the way
    back is not run (the reset already brought the ball home) and counts as a failed leg:
    ``gr`` is over all 2 x rays legs, ``pe``, ``ae_deg``, ``steps`` over the legs that ran.
    """
    a = session.sc.asterisk
    session.teleport(session.q_home)
    resets0 = session.resets
    targets = asterisk_targets(a.center, a.radius, a.rays)
    legs, rows = [], []
    skip = False
    for i, target in enumerate(targets):
        if skip:
            skip = False
            continue
        res = session.reach(target, learn=False)
        legs.append(res)
        rows.append(leg_metrics(res))
        if res.lost:
            session.go_home()
            skip = i % 2 == 0
    metrics = {k: float(np.mean([r[k] for r in rows])) for k in rows[0]}
    metrics["gr"] = 100.0 * sum(leg.reached for leg in legs) / len(targets)
    metrics["resets"] = float(session.resets - resets0)
    errs = [e for leg in legs for e in leg.jac_err]
    metrics["jac_err"] = float(np.mean(errs)) if errs else float("nan")
    return metrics, legs


def _write_curve(path: Path, rows: list[dict[str, Any]]) -> None:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(CURVE), extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for row in rows:
        w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in row.items()})
    atomic_write_bytes(path, buf.getvalue().encode())


def _write_json(path: Path, data: Any) -> None:
    atomic_write_bytes(path, (json.dumps(data, indent=2, default=float) + "\n").encode())


def _save_legs(path: Path, phases: dict[int, list[TaskResult]], center: list[float]) -> None:
    arrays: dict[str, np.ndarray] = {"center": np.asarray(center, float)}
    for step, legs in phases.items():
        arrays[f"t{step}_ball_W"] = np.concatenate([leg.ball_W for leg in legs])
        arrays[f"t{step}_leg"] = np.concatenate([np.full(len(leg.ball_W), i)
                                                 for i, leg in enumerate(legs)])
        arrays[f"t{step}_targets"] = np.array([leg.target_W for leg in legs])
        arrays[f"t{step}_reached"] = np.array([leg.reached for leg in legs])
    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    atomic_write_bytes(path, buf.getvalue())


def run_one(sc: IcubScenario, index: int, out: Path, progress: bool = True,
            on_phase: Callable[[dict[str, Any]], None] | None = None) -> dict[str, Any]:
    """One run (seed = sc.seed + index); writes ``runs/NNN`` and returns its result.

    ``progress``: a bar over its training steps; ``on_phase``: called with each test's
    ``curve.csv`` row.
    """
    seed = sc.seed + index
    run_dir = out / "runs" / f"{index:03d}"
    t0 = time.perf_counter()
    session = ServoSession(sc, seed)
    p = sc.protocol
    targets = TrainingTargets(kin_world=session.kin_world, kin_head=session.kin, rig=session.rig,
                              radius=session.radius, q_home=session.q_home,
                              walk_box=p.walk_box, delta_min=p.task_distance,
                              step_fraction=p.step_fraction, view_margin=p.view_margin,
                              min_distance=p.min_distance, neck_margin=p.neck_margin,
                              seed=seed)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=p.train_steps, desc=f"{sc.name} run {index}", unit="step",
                   leave=False)
    curve: list[dict[str, Any]] = []
    phases: dict[int, list[TaskResult]] = {}
    done = train_resets = tasks = reached = stalled = 0
    reset_cut = False   # the last reset was stopped by the phase's end before it got home
    current = next(targets)
    while done < p.train_steps:
        phase_end = min(done + p.test_every, p.train_steps)
        while done < phase_end:
            before = done
            res = session.reach(current.p_W, learn=True, budget=phase_end - done)
            done += res.steps
            reset_cut = False
            if res.lost:
                budget = max(phase_end - done, 1)
                steps = session.go_home(budget=budget, learn=p.learn_during_reset)
                done += steps
                reset_cut = steps == budget < p.reset_steps and not session.at_home()
                train_resets += 1
                tasks += 1
                current = next(targets)
            elif res.reached or res.steps >= p.step_limit:
                tasks += 1
                reached += int(res.reached)
                current = next(targets)
            stalled = stalled + 1 if done == before else 0
            if stalled > 100:
                raise KinlearnError(f"{sc.name}: training makes no progress (100 tasks without "
                                    "a control step: the ball is not visible at home?)")
            if bar is not None:
                bar.update(done - before)
        # after the test, training goes on where it stopped; a reset the phase's end cut short
        # is finished at once (it would have brought the arm home), so that the next target is
        # not lost at its first step and counted as another reset
        q_train = session.q_home if reset_cut else session.observe().q
        metrics, legs = asterisk_test(session)
        session.teleport(q_train)
        phases[done] = legs
        row = {"train_step": done, **metrics, "n_rfs": session.n_rfs,
               "train_resets": train_resets, "train_tasks": tasks,
               "train_gr": 100.0 * reached / tasks if tasks else 0.0,
               "seconds": time.perf_counter() - t0}
        curve.append(row)
        _write_curve(run_dir / "curve.csv", curve)
        if on_phase is not None:
            on_phase(row)
    if bar is not None:
        bar.close()
    _save_legs(run_dir / "asterisk.npz", phases, sc.asterisk.center)
    if session.learner is not None:
        from kinlearn.learning import save

        # the robot name `kinlearn validate` maps to the servo chain (ball centre, head frame)
        save(session.learner, run_dir / "model.npz",
             extra={"robot": SERVO_ROBOT, "task_space": "cartesian"})
    final = {k: float(curve[-1][k]) for k in FINAL}
    result = {"seed": seed, "index": index, "final": final, "ticks": session.ticks,
              "seconds": time.perf_counter() - t0,
              "ticks_per_s": session.ticks / (time.perf_counter() - t0)}
    _write_json(run_dir / "result.json", result)
    return result


def run_worker(sc: IcubScenario, index: int, out: str, queue: Any = None) -> dict[str, Any]:
    """:func:`run_one` in a worker process or a Ray task (a ``RunFn`` of the runner).

    Each test's row goes to ``queue`` as ``(index, row)``, for one bar over all runs' tests.
    """
    report = None if queue is None else lambda row: queue.put((index, row))
    return run_one(sc, index, Path(out), progress=False, on_phase=report)


def _run_here(sc: IcubScenario, progress: bool, index: int, out: str, queue: Any = None,
              ) -> dict[str, Any]:
    """:func:`run_one` in this process, with its bar over training steps."""
    return run_one(sc, index, Path(out), progress=progress)


def summarize(name: str, results: list[dict[str, Any]]) -> dict[str, Any]:
    """summary.json: per run seed + final metrics; median, q25, q75, min, max over runs."""
    runs = [{"seed": r["seed"], **({"index": r["index"]} if "index" in r else {}),
             "final": r["final"]} for r in results]
    out: dict[str, Any] = {"scenario": name, "runs": runs}
    for stat, fn in (("median", np.median), ("q25", lambda a: np.percentile(a, 25)),
                     ("q75", lambda a: np.percentile(a, 75)), ("min", np.min),
                     ("max", np.max)):
        out[stat] = {m: float(fn([r["final"][m] for r in runs])) for m in FINAL}
    return out


def run(scenario: str | Path | dict[str, Any], out_dir: str | Path,
        overrides: dict[str, Any] | None = None, *, progress: bool = True, workers: int = 1,
        backend: str = "local") -> dict[str, Any]:
    """Run an ``experiment: icub-visual-servoing`` scenario; returns ``summary.json``'s data.

    Args:
        scenario: a YAML path, a shipped scenario name, or the scenario as a mapping.
        out_dir: the results folder (created; finished runs of the same scenario are kept, more
            runs are added to them; a folder with finished runs of another scenario, or without
            its ``scenario.yaml``, is refused and left as it is).
        overrides: dotted-key overrides, e.g. ``{"protocol.train_steps": 2000}``.
        progress: show a progress bar on stderr.
        workers: run up to this many runs at once in worker processes (each builds its own
            Drake diagram; the numbers are those of runs one after another).
        backend: ``local`` (this process, or ``workers`` worker processes) or ``ray`` (Ray
            tasks, as for the arm scenarios: :func:`kinlearn.experiment.runner.run_scenario`).

    Raises:
        ConfigError: ``out_dir`` holds finished runs of a different or an unknown scenario
            (no ``scenario.yaml``); ``backend`` is neither ``local`` nor ``ray``.
        KeyboardInterrupt: (also on SIGTERM) after the summary and figures of the runs finished
            so far are written.
    """
    from kinlearn.experiment.results import completed_runs
    from kinlearn.experiment.runner import (
        Progress,
        check_backend,
        dict_differences,
        in_process,
        raise_stop,
        refuse_other_scenario,
        refuse_unknown_runs,
        run_all,
    )

    check_backend(backend)
    sc = load_icub_scenario(scenario, overrides)
    out = Path(out_dir)
    resolved = scenario_dict(sc)
    previous = out / "scenario.yaml"
    # finished runs are kept only where the folder says which scenario they ran
    done = completed_runs(out) if previous.is_file() else {}
    if done:
        old = scenario_dict(load_recorded_scenario(previous))
        refuse_other_scenario(out, previous, dict_differences(
            {k: v for k, v in old.items() if k != "runs"},
            {k: v for k, v in resolved.items() if k != "runs"}))
    else:
        refuse_unknown_runs(out)
    # (a result.json written before runs recorded their index gets it from its folder)
    finished = {i: {**r, "index": i} for i, r in done.items() if i < sc.runs}
    atomic_write_bytes(previous, yaml.safe_dump(resolved, sort_keys=False).encode())
    if progress:
        notice = compile_notice(sc.learner.name)
        if notice:
            print(notice, file=sys.stderr)
    todo = [i for i in range(sc.runs) if i not in finished]
    here = in_process(todo, workers, backend)   # here: each run's bar over its training steps
    phases = -(-sc.protocol.train_steps // sc.protocol.test_every)
    bar = Progress(len(todo) * phases, progress and bool(todo) and not here, sc.name)
    runner = partial(_run_here, sc, progress) if here else partial(run_worker, sc)
    results, stop = run_all(runner, todo, finished, out, sc.runs, workers=workers,
                            backend=backend, bar=bar, phases=phases)
    ordered = [results[i] for i in sorted(results)]
    if stop is not None and ordered:   # every finished run, in run order; a failing figure
        try:                           # must not hide the interrupt or the failure
            _summarize_into(out, sc.name, ordered)
        except Exception as exc:  # noqa: BLE001 - reported, the interrupt or failure goes on
            print(f"{out}: the summary of the finished runs failed: {exc}", file=sys.stderr)
    raise_stop(stop, out, len(ordered))
    return _summarize_into(out, sc.name, ordered)


def _summarize_into(out: Path, name: str, results: list[dict[str, Any]]) -> dict[str, Any]:
    """summary.json and the figures of ``results``; returns the summary."""
    summary = summarize(name, results)
    _write_json(out / "summary.json", summary)
    from kinlearn.experiment.report import make_figures as report_figures
    from kinlearn.icub.figures import make_figures

    # the asterisk and curve (thesis Fig. 9.5, 9.6) of the first finished run, never of an
    # unfinished one
    make_figures(out, results[0].get("index", 0) if results else 0)
    try:                       # the final box plots and mean curves, as every results folder
        report_figures(out)
    except Exception as exc:  # noqa: BLE001 - figures must not lose the numbers
        print(f"kinlearn: box plots not written: {exc}", file=sys.stderr)
    return summary
