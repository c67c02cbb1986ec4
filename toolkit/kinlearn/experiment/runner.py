"""``kinlearn run``: runs in worker processes, resumable, with progress.

``kinlearn demo`` is :mod:`kinlearn.experiment.demo`.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import sys
import threading
import time
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from functools import partial
from pathlib import Path
from typing import Any

from kinlearn.cli_util import parse_overrides
from kinlearn.errors import ConfigError, KinlearnError
from kinlearn.experiment.results import (
    completed_runs,
    run_dir,
    summarize,
    write_curve,
    write_json,
)
from kinlearn.interrupt import sigterm_as_interrupt, stop_pool
from kinlearn.learning.persistence import atomic_write_bytes, save
from kinlearn.scenario import (
    Scenario,
    find_scenario,
    given_by,
    installed_learner,
    learner_params,
    load_scenario,
    model_robot_fields,
    scenario_from_dict,
)


def execute_run(sc_dict: dict[str, Any], index: int, out: str, queue: Any = None,
                ) -> dict[str, Any]:
    """Run one seed of a scenario and write its folder (result.json last). Worker entry point."""
    sc = scenario_from_dict(sc_dict, source=f"{out}/scenario.yaml")
    seed = sc.seed + index
    folder = run_dir(Path(out), index)
    folder.mkdir(parents=True, exist_ok=True)

    def on_phase(row: dict[str, Any]) -> None:
        if queue is not None:
            queue.put((index, row))

    t0 = time.perf_counter()
    if sc.engine == "drake":
        from kinlearn.diagrams import run_drake

        res = run_drake(sc, seed, on_phase)
    else:
        from kinlearn.experiment.engine import run_direct

        res = run_direct(sc, seed, on_phase)
    wall = time.perf_counter() - t0
    write_curve(folder / "curve.csv", res.curve)
    learner = getattr(res.parts.source, "learner", None)
    if learner is not None:
        save(learner, folder / "model.npz", extra={
            **model_robot_fields(sc), "task_space": sc.task_space.kind,
            "viewpoint": list(sc.task_space.viewpoint),
            "distance_unit": sc.task_space.distance_unit, "scenario": sc.name, "seed": seed})
    result = {"seed": seed, "index": index, "final": res.final, "wall_s": wall,
              "control_steps": res.control_steps, "controller_stats": res.stats}
    write_json(folder / "result.json", result)
    return result


class Progress:
    """A tqdm bar over all test phases of all runs, fed from a queue."""

    def __init__(self, total: int, enabled: bool, desc: str) -> None:
        self.enabled = enabled
        self.bar = None
        if enabled:
            from tqdm import tqdm

            self.bar = tqdm(total=total, desc=desc, unit="phase", file=sys.stderr,
                            dynamic_ncols=True)

    def update(self, index: int, row: dict[str, Any]) -> None:
        if self.bar is not None:
            self.bar.set_postfix(run=index, step=row["train_step"], gr=f"{row['gr']:.0f}",
                                 ae=f"{row['ae_deg']:.1f}", refresh=False)
            self.bar.update(1)

    def run_done(self, index: int, phases: int, final: dict[str, Any]) -> None:
        """A whole run finished without per-phase reports (the Ray backend)."""
        if self.bar is not None:
            self.bar.set_postfix(run=index, step=final.get("train_step"),
                                 gr=f"{final.get('gr', 0):.0f}",
                                 ae=f"{final.get('ae_deg', 0):.1f}", refresh=False)
            self.bar.update(phases)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def refuse_unknown_runs(out: Path) -> None:
    """Refuse a folder with finished runs but no scenario.yaml (nothing in it is touched).

    Runs of an unknown scenario must not pass for this one's, nor be overwritten.
    """
    n = len(completed_runs(out))
    if n:
        raise ConfigError(f"--out {out}: holds {n} finished run(s) but no scenario.yaml, so "
                          "which scenario they ran is unknown; pass another --out, or move its "
                          "runs/ away", source="<command line>", field="--out", value=str(out),
                          expected="a new folder or a results folder with its scenario.yaml")


def run_scenario(sc: Scenario, out: Path, *, workers: int = 1, progress: bool = True,
                 backend: str = "local") -> dict[str, Any]:
    """Run every not yet completed run of ``sc`` into ``out``; return the summary.

    Completed runs (``runs/NNN/result.json``) are skipped, so running again resumes. On Ctrl-C
    the finished runs stay on disk and the summary covers them. ``backend``: ``local`` (this
    process, or ``workers`` worker processes) or ``ray`` (Ray tasks, one CPU each; a local Ray
    instance with ``workers`` CPUs is started unless one is running or ``RAY_ADDRESS`` names a
    cluster).
    """
    check_backend(backend)
    if out.exists() and not out.is_dir():
        raise ConfigError(f"--out {out}: exists and is not a folder", source="<command line>",
                          field="--out", value=str(out), expected="a folder (new or a results folder)")
    require_plugin(sc)
    out.mkdir(parents=True, exist_ok=True)
    scenario_text = yaml_text(resolved(sc))
    previous = out / "scenario.yaml"
    if previous.is_file() and completed_runs(out):
        refuse_other_scenario(out, previous, _differences(previous, sc))
    else:
        refuse_unknown_runs(out)
    atomic_write_bytes(previous, scenario_text.encode())
    done = {i: r for i, r in completed_runs(out).items() if i < sc.runs}
    extra = sorted(set(completed_runs(out)) - set(done))
    if extra:
        print(f"{out}: {len(extra)} completed run(s) beyond --runs {sc.runs} kept on disk, not "
              "in this summary", file=sys.stderr)
    todo = [i for i in range(sc.runs) if i not in done]
    n_phases = -(-sc.protocol.train_steps // sc.protocol.test_every)
    if progress and todo:
        from kinlearn.learning.registry import compile_notice

        notice = compile_notice(sc.learner.name)
        if notice:
            print(notice, file=sys.stderr)
    bar = Progress(len(todo) * n_phases, progress and bool(todo), sc.name)
    if done:
        print(f"{out}: {len(done)} completed run(s) kept, {len(todo)} to run", file=sys.stderr)
    results, stop = run_all(partial(execute_run, _as_dict(sc)), todo, done, out, sc.runs,
                            workers=workers, backend=backend, bar=bar, phases=n_phases)
    ordered = [results[i] for i in sorted(results)]
    summary = summarize(sc.name, ordered)
    write_json(out / "summary.json", summary)
    if ordered:
        try:
            from kinlearn.experiment.report import make_figures

            make_figures(out)
        except Exception as exc:  # noqa: BLE001 - figures must not lose the numbers
            print(f"kinlearn: figures not written: {exc}", file=sys.stderr)
    raise_stop(stop, out, len(ordered))
    return summary


def check_backend(backend: str) -> None:
    """Refuse a ``--backend`` other than ``local`` and ``ray``.

    Raises:
        ConfigError: naming the option and its choices.
    """
    if backend not in ("local", "ray"):
        raise ConfigError(f"--backend {backend!r}: expected 'local' or 'ray'",
                          source="<command line>", field="--backend", value=backend,
                          expected="local | ray")


RunFn = Callable[[int, str, Any], dict[str, Any]]
"""One run of an experiment: ``run(index, out, queue)`` writes ``out/runs/NNN`` (result.json
last) and returns its result; it puts ``(index, row)`` on ``queue`` (if not None) after each
test phase, ``row`` holding at least ``train_step``, ``gr`` and ``ae_deg``. Picklable (a
module-level function, or a ``functools.partial`` of one binding the scenario), so that worker
processes and Ray tasks can run it."""


def in_process(todo: list[int], workers: int, backend: str) -> bool:
    """Whether :func:`run_pending` runs ``todo`` here, one after another."""
    return backend != "ray" and (workers <= 1 or len(todo) <= 1)


def run_pending(run: RunFn, todo: list[int], out: Path, *, workers: int, backend: str,
                bar: Progress, phases: int) -> dict[int, dict[str, Any]]:
    """The results of ``run`` for each index of ``todo``.

    As Ray tasks (``backend`` ray), in ``workers`` worker processes, or here one after another
    (see :func:`in_process`).
    """
    if not todo:
        return {}
    if backend == "ray":
        return _ray(run, todo, out, workers, bar, phases)
    if in_process(todo, workers, backend):
        return {i: run(i, str(out), _Direct(bar, i)) for i in todo}
    return _parallel(run, todo, out, workers, bar)


def run_all(run: RunFn, todo: list[int], done: dict[int, dict[str, Any]], out: Path,
            runs: int, *, workers: int, backend: str, bar: Progress, phases: int,
            ) -> tuple[dict[int, dict[str, Any]], BaseException | None]:
    """Run ``todo`` (:func:`run_pending`); the results, with ``done``'s, and what stopped it.

    The stop is a KeyboardInterrupt (also for SIGTERM), a run's exception, or None if all ran.
    On a stop, the runs that finished are read from ``out`` (result.json is written last),
    whichever worker or backend ran them; the caller summarizes them, then calls
    :func:`raise_stop`. ``bar`` is closed.
    """
    results = dict(done)
    stop: BaseException | None = None
    try:
        with sigterm_as_interrupt():   # a terminated run summarizes what finished, as Ctrl-C
            results.update(run_pending(run, todo, out, workers=workers, backend=backend,
                                       bar=bar, phases=phases))
    except KeyboardInterrupt as exc:
        stop = exc
    except Exception as exc:  # noqa: BLE001 - re-raised by raise_stop, after the summary
        stop = exc
    finally:
        bar.close()
    if stop is not None:
        results.update({i: r for i, r in completed_runs(out).items()
                        if i < runs and i not in results})
    return results, stop


def raise_stop(stop: BaseException | None, out: Path, finished: int) -> None:
    """Say how many finished runs ``out`` keeps and re-raise ``stop`` (nothing if None)."""
    if stop is None:
        return
    if isinstance(stop, KeyboardInterrupt):
        print(f"kinlearn: interrupted; {finished} finished run(s) kept in {out}",
              file=sys.stderr)
        raise KeyboardInterrupt
    print(f"kinlearn: a run failed; {finished} finished run(s) kept in {out}", file=sys.stderr)
    raise stop


def require_plugin(sc: Scenario, source: str | None = None) -> None:
    """Refuse a scenario whose learner plugin is not installed, before anything is written.

    ``source``: where ``learner.name`` came from (the file, or ``--set learner.name``);
    default: the scenario's name.

    Raises:
        ConfigError: naming the source, ``learner.name``, the value and the installed ones.
    """
    if sc.learner.name != "analytic" and not sc.learner.init_from:
        installed_learner(sc.learner.name, source or f"scenario {sc.name!r}")


def _differences(path: Path, sc: Scenario) -> list[tuple[str, Any, Any]]:
    """(dotted key, value in the folder, value in ``sc``) where the two experiments differ.

    The number of runs and the engine do not make a different experiment (the direct loop and
    the Drake diagram give the same numbers). The old file is read through the schema, so a
    field added to kinlearn since (with its default) does not either.
    """
    from kinlearn.scenario import read_yaml

    old = resolved(scenario_from_dict(read_yaml(path), source=str(path)))
    new = resolved(sc)
    urdf = old["robot"].get("urdf")
    if urdf:   # a folder's relative URDF (written before they were absolute): the current dir's
        old["robot"]["urdf"] = str(Path(urdf).resolve())
    for key in ("runs", "engine"):
        old.pop(key, None)
        new.pop(key, None)
    return dict_differences(old, new)


def refuse_other_scenario(out: Path, previous: Path, differ: list[tuple[str, Any, Any]]) -> None:
    """Raise if ``out``, holding completed runs of ``previous``, differs as ``differ`` says.

    Raises:
        ConfigError: naming the first five differing fields (none if ``differ`` is empty).
    """
    if not differ:
        return
    shown = "; ".join(f"{k}: {a!r} in the folder, {b!r} now" for k, a, b in differ[:5])
    more = f" (and {len(differ) - 5} more)" if len(differ) > 5 else ""
    raise ConfigError(
        f"{out}: holds completed runs of a different scenario ({shown}{more}); choose "
        "another --out or delete the folder", source=str(previous), field=differ[0][0])


def dict_differences(a: Any, b: Any, prefix: str = "") -> list[tuple[str, Any, Any]]:
    """(dotted key, value in ``a``, value in ``b``) wherever two nested mappings differ."""
    if isinstance(a, dict) and isinstance(b, dict):
        out: list[tuple[str, Any, Any]] = []
        for k in sorted(set(a) | set(b), key=str):
            out += dict_differences(a.get(k), b.get(k),
                                    f"{prefix}{k}" if not prefix else f"{prefix}.{k}")
        return out
    return [] if a == b else [(prefix or "scenario", a, b)]


class _Direct:
    """Queue stand-in for in-process runs: updates the bar directly."""

    def __init__(self, bar: Progress, index: int) -> None:
        self.bar, self.index = bar, index

    def put(self, item: tuple[int, dict[str, Any]]) -> None:
        self.bar.update(*item)


def _parallel(run: RunFn, todo: list[int], out: Path, workers: int,
              bar: Progress) -> dict[int, dict[str, Any]]:
    """The runs in ``workers`` spawned worker processes, their phases fed to ``bar``."""
    ctx = mp.get_context("spawn")
    manager = ctx.Manager()
    queue = manager.Queue()
    stop = threading.Event()

    def pump() -> None:
        while not stop.is_set():
            try:
                item = queue.get(timeout=0.2)
            except Exception:  # noqa: BLE001 - queue.Empty or a closed manager
                continue
            bar.update(*item)

    thread = threading.Thread(target=pump, daemon=True)
    thread.start()
    results: dict[int, dict[str, Any]] = {}
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=ctx)
    try:
        with sigterm_as_interrupt():  # a terminated run stops its workers, as Ctrl-C does
            futures = {pool.submit(run, i, str(out), queue): i for i in todo}
            pending = set(futures)
            while pending:
                finished, pending = wait(pending, return_when=FIRST_COMPLETED)
                for f in finished:
                    results[futures[f]] = f.result()
    except KeyboardInterrupt:
        stop_pool(pool)
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
        stop.set()
        thread.join(timeout=1)
        manager.shutdown()
    return results


def _ray(run: RunFn, todo: list[int], out: Path, workers: int,
         bar: Progress, phases: int) -> dict[int, dict[str, Any]]:
    """The runs as Ray tasks (each writes its own folder, as a worker process does)."""
    try:
        import ray
    except ImportError as exc:
        raise KinlearnError("--backend ray needs Ray: `python -m pip install ray` (or use "
                            "--backend local --workers N)") from exc
    if not ray.is_initialized():
        if os.environ.get("RAY_ADDRESS"):
            ray.init(log_to_driver=False)
        else:
            ray.init(num_cpus=max(1, workers), include_dashboard=False, log_to_driver=False)
    task = ray.remote(num_cpus=1)(_ray_task)
    refs = {task.remote(run, i, str(out.resolve())): i for i in todo}
    results: dict[int, dict[str, Any]] = {}
    pending = list(refs)
    try:
        while pending:
            ready, pending = ray.wait(pending, num_returns=1)
            for ref in ready:
                index = refs[ref]
                results[index] = ray.get(ref)
                bar.run_done(index, phases, results[index]["final"])
    except KeyboardInterrupt:
        for ref in pending:
            ray.cancel(ref, force=True)
        raise
    return results


def _ray_task(run: RunFn, index: int, out: str) -> dict[str, Any]:
    """A Ray task's body (Ray wraps functions, not partials): one run, without phase reports."""
    return run(index, out, None)


def resolved(sc: Scenario) -> dict[str, Any]:
    """The scenario as plain data with every default filled in, as OUT/scenario.yaml holds it.

    Beyond the schema's own defaults: every parameter of the learner plugin (its params
    dataclass; unless the model comes from ``learner.init_from``, whose saved params rule) and
    the QP solver a ``qp`` controller uses (also for ``svd``, which has none: the solver
    ``--set controller.kind=qp`` would use).
    """
    import dataclasses

    data = _as_dict(sc)
    params = learner_params(sc)
    if params is not None:
        data["learner"]["params"] = dataclasses.asdict(params)
    if not data["controller"].get("solver"):   # null: the QP controller's default backend
        from kinlearn.control.qp_backends import DEFAULT_SOLVER

        data["controller"]["solver"] = DEFAULT_SOLVER
    return data


def yaml_text(data: dict[str, Any]) -> str:
    """YAML text of a resolved scenario (keys in the schema's order)."""
    import yaml

    return yaml.safe_dump(data, sort_keys=False)


def _as_dict(sc: Scenario) -> dict[str, Any]:
    from kinlearn.scenario import scenario_to_dict

    return scenario_to_dict(sc)


def command_overrides(args: argparse.Namespace, base: dict[str, Any] | None = None, *,
                      engine: bool = True) -> dict[str, Any]:
    """The dotted overrides of a run command (later ones win).

    In order: ``base``, then ``--set``, ``--runs``, ``--seed`` and (if ``engine``) ``--engine``.
    """
    overrides = {**(base or {}), **parse_overrides(args.set)}
    if args.runs is not None:
        overrides["runs"] = args.runs
    if args.seed is not None:
        overrides["seed"] = args.seed
    if engine and getattr(args, "engine", None):
        overrides["engine"] = args.engine
    return overrides


def _resolve(args: argparse.Namespace, name: str) -> tuple[Scenario, Path]:
    overrides = command_overrides(args)
    sc = load_scenario(name, overrides)
    setter = given_by(overrides, "learner.name")
    require_plugin(sc, f"--set {setter}" if setter else str(find_scenario(name)))
    out = Path(args.out) if args.out else Path("results") / (sc.name or "unnamed")
    return sc, out


def print_table(summary: dict[str, Any], title: str = "") -> None:
    """The final metrics: median [min, max] over runs."""
    med, lo, hi = summary["median"], summary["min"], summary["max"]
    units = {"gr": "%", "pe": "%", "ae_deg": "deg", "steps": "", "n_rfs": "", "jac_err": "",
             "dir_err_deg": "deg", "pe_cart": "%", "ae_cart_deg": "deg"}
    if title:
        print(title)
    print(f"{'metric':<11} {'median':>10} {'min':>10} {'max':>10}  unit")
    for m in units:
        if m in med:
            print(f"{m:<11} {med[m]:>10.4g} {lo[m]:>10.4g} {hi[m]:>10.4g}  {units[m]}")
    print(f"runs: {len(summary['runs'])}")


def run_command(args: argparse.Namespace) -> int:
    """``kinlearn run SCENARIO``."""
    from kinlearn.scenario import read_yaml

    raw = read_yaml(find_scenario(args.scenario))
    if raw.get("experiment") == "icub-visual-servoing":
        from kinlearn.icub.experiment import run as icub_run

        if getattr(args, "engine", None):   # said, not silently dropped
            print("kinlearn: --engine ignored: every iCub run is its Drake diagram (its "
                  "physics, cameras and servo loop)", file=sys.stderr)

        overrides = command_overrides(args, engine=False)
        out = Path(args.out) if args.out else Path("results") / Path(args.scenario).stem
        try:
            summary = icub_run(str(find_scenario(args.scenario)), out, overrides,
                               progress=not args.no_progress, workers=args.workers or 1,
                               backend=args.backend)
        except KeyboardInterrupt:
            return 130
        print_table(summary, f"{Path(args.scenario).stem}: asterisk test ({out})")
        return 0
    sc, out = _resolve(args, args.scenario)
    workers = args.workers if args.workers else 1
    try:
        summary = run_scenario(sc, out, workers=workers, progress=not args.no_progress,
                               backend=args.backend)
    except KeyboardInterrupt:
        return 130
    print_table(summary, f"{sc.name}: final offline metrics ({out})")
    return 0
