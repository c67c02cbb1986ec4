"""``kinlearn bench control``: controller solves per second (svd, qp with every solver), one core.

Two problem sets per robot, both with the analytic (Pinocchio) Jacobian, computed before the
clock starts so that only ``controller.step`` is timed:

- ``trajectory``: the (J, dx*, q) of every step of reaching the protocol's test tasks with the
  SVD controller (consecutive, similar problems: what the reaching loop feeds a controller);
- ``near_limit``: random postures with each joint, with probability 1/2, within 0.05 rad of a
  limit, random dx* of 0.03 to 3 m/s (log-uniform; many active bounds: the QP's hard case).

For the QP controllers it also reports the error of dq on the first ``--check`` near-limit
problems against an independent solution of the same QP (bounded least squares with scipy:
the better of BVLS and TRF).
It also times the whole reaching loop (:func:`kinlearn.control.reach`, Pinocchio included) in
steps per second. Targets (issue 3): svd >= 20,000 and the default qp >= 10,000 solves/s.
"""

from __future__ import annotations

import argparse
import time
from typing import Any, cast

import numpy as np

from kinlearn.bench.common import (
    add_quiet,
    choices_of,
    machine_info,
    memory_info,
    pin_one_core,
    progress,
    restores_affinity,
    summarize,
)
from kinlearn.control import (
    DEFAULT_SOLVER,
    available_solvers,
    make_controller,
    reach,
)
from kinlearn.errors import ConfigError, UnknownNameError
from kinlearn.kinematics import TaskKinematics
from kinlearn.robots import catalog_names, load_robot
from kinlearn.tasks import test_set

TARGETS = {"svd": 20_000.0, f"qp:{DEFAULT_SOLVER}": 10_000.0}
"""Solves per second required on one core (trajectory problems)."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the control benchmark."""
    parser.add_argument("--robots", default="arm7,icub-left-arm-neck",
                        help="comma-separated catalog robots")
    parser.add_argument("--controllers", default="",
                        help=f"comma-separated: svd, qp:<solver> (qp alone: qp:{DEFAULT_SOLVER})"
                             "; default svd and qp with every installed solver")
    parser.add_argument("--solves", type=int, default=20_000,
                        help="solves per repeat (fewer for slow solvers: about 1 s per repeat)")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--tasks", type=int, default=100,
                        help="test tasks reached for the trajectory set and the loop timing")
    parser.add_argument("--seed", type=int, default=0)
    add_quiet(parser)
    parser.add_argument("--check", type=int, default=2000,
                        help="near-limit problems checked against scipy's solution (qp accuracy)")


class _Recorder:
    """Wraps a controller; keeps the inputs of every step."""

    def __init__(self, ctrl: Any) -> None:
        self.ctrl, self.kind = ctrl, ctrl.kind
        self.secondary, self.stats = ctrl.secondary, ctrl.stats
        self.inputs: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []

    def step(self, J: np.ndarray, dx: np.ndarray, q: np.ndarray, dt: float) -> np.ndarray:
        self.inputs.append((J, dx.copy(), q.copy()))
        return self.ctrl.step(J, dx, q, dt)


def _problem_sets(robot_name: str, n_solves: int, n_tasks: int, seed: int
                  ) -> tuple[TaskKinematics, list[Any], dict[str, list[tuple[Any, ...]]]]:
    robot = load_robot(robot_name)
    tk = TaskKinematics.of(robot)
    tasks = test_set(tk, n=n_tasks, seed=seed)
    rec = _Recorder(make_controller("svd", robot))
    for t in tasks:
        reach(tk, None, rec, t.q_start, t)
    traj = rec.inputs
    traj = [traj[i % len(traj)] for i in range(n_solves)]
    rng = np.random.default_rng(seed + 1)
    lo, hi = robot.lower, robot.upper
    near = []
    for _ in range(n_solves):
        q = rng.uniform(lo, hi)
        pick = rng.random(lo.size) < 0.5
        side = rng.random(lo.size) < 0.5
        off = rng.uniform(0.0, 0.05, lo.size)
        q = np.where(pick & side, lo + off, np.where(pick & ~side, hi - off, q))
        d = rng.normal(size=tk.dim)
        speed = 10.0 ** rng.uniform(-1.5, 0.5)          # 0.03 .. 3 m/s, log-uniform
        near.append((tk.jacobian(q), d / np.linalg.norm(d) * speed, q))
    return tk, tasks, {"trajectory": traj, "near_limit": near}


def controllers_of(text: str) -> list[str]:
    """The controllers of ``--controllers`` (default: svd and qp with every installed solver).

    ``qp`` alone is the QP with the default solver.

    Raises:
        ConfigError: an item that is neither ``svd`` nor ``qp:<an installed solver>``.
    """
    from kinlearn.control.qp_backends import make_backend

    if not text:
        return ["svd"] + [f"qp:{s}" for s in available_solvers()]
    specs = list(dict.fromkeys(s.strip() for s in text.split(",") if s.strip()))
    expected = f"comma-separated svd, qp:<solver> (solvers: {', '.join(available_solvers())})"

    def bad(what: str, value: str) -> ConfigError:
        return ConfigError(f"--controllers {text!r}: {what}; expected {expected}",
                           source="<command line>", field="--controllers", value=value,
                           expected=expected)

    if not specs:
        raise bad("no controller", text)
    for spec in specs:
        if spec in ("svd", "qp"):
            continue
        kind, _, solver = spec.partition(":")
        if kind != "qp" or not solver.strip():
            raise bad(f"{spec!r} is not a controller", spec)
        try:
            make_backend(solver, 1)   # the solver is known and installed
        except UnknownNameError as exc:
            raise bad(str(exc), spec) from exc
    return list(dict.fromkeys(f"qp:{DEFAULT_SOLVER}" if s == "qp" else s for s in specs))


def robots_of(text: str) -> list[str]:
    """The catalog robots of ``--robots``.

    Raises:
        ConfigError: no robot, or one that is not in the catalog.
    """
    return choices_of(text, "--robots", catalog_names(), "catalog robot")


def _make(spec: str, robot: Any) -> Any:
    if spec == "svd":
        return make_controller("svd", robot)
    kind, _, solver = spec.partition(":")
    return make_controller(kind, robot, solver=solver or DEFAULT_SOLVER)


def _time_solves(spec: str, robot: Any, problems: list[tuple[Any, ...]], repeats: int,
                 n_max: int) -> dict[str, Any]:
    ctrl = _make(spec, robot)
    for J, dx, q in problems[:50]:                      # compile / set up outside the clock
        ctrl.step(J, dx, q, 0.05)
    t0 = time.perf_counter()
    for J, dx, q in problems[50:250]:
        ctrl.step(J, dx, q, 0.05)
    pilot = 200 / max(time.perf_counter() - t0, 1e-9)
    n = int(min(n_max, max(200, pilot)))                # about 1 s per repeat at most
    ctrl = _make(spec, robot)
    rates = []
    for r in range(repeats):
        chunk = [problems[(r * n + i) % len(problems)] for i in range(n)]
        step = ctrl.step
        t0 = time.perf_counter()
        for J, dx, q in chunk:
            step(J, dx, q, 0.05)
        rates.append(n / (time.perf_counter() - t0))
    s = summarize(rates)
    return {"solves_per_s": s["median"], "solves_per_s_repeats": s,
            "us_per_solve": 1e6 / s["median"], "solves_per_repeat": n,
            "stats": dict(ctrl.stats)}


def _reference(robot: Any, problems: list[tuple[Any, ...]]) -> list[np.ndarray]:
    """Solve the default QP of every problem independently, as bounded least squares.

    scipy's BVLS alone misses the optimum now and then; the better (lower objective) of BVLS
    and TRF is the reference.
    """
    from scipy.optimize import lsq_linear

    from kinlearn.control import QpController, step_bounds

    ctrl = cast(QpController, make_controller("qp", robot))   # as _make builds it: centring
    n = robot.n_joints
    refs = []
    for J, dx, q in problems:
        A = np.vstack([J, np.sqrt(ctrl.rho) * np.eye(n), np.sqrt(ctrl.w0) * np.eye(n)])
        b = np.concatenate([dx, np.zeros(n), np.sqrt(ctrl.w0) * ctrl.secondary.dq0(q)])
        lb, ub = step_bounds(q, robot.lower, robot.upper, 0.05, ctrl.margin, ctrl.dq_max)
        cands = [np.clip(lsq_linear(A, b, bounds=(lb, ub), method=m, tol=1e-14).x, lb, ub)
                 for m in ("bvls", "trf")]
        refs.append(min(cands, key=lambda x: float(np.sum((A @ x - b) ** 2))))
    return refs


def _errors(spec: str, robot: Any, problems: list[tuple[Any, ...]], refs: list[np.ndarray]
            ) -> dict[str, float]:
    ctrl = _make(spec, robot)
    e = [float(np.abs(ctrl.step(J, dx, q, 0.05) - ref).max())
         for (J, dx, q), ref in zip(problems, refs, strict=True)]
    return {"err_vs_ref_max": max(e), "err_vs_ref_median": float(np.median(e)),
            "err_vs_ref_n": len(e), "err_vs_ref_over_1e-3": int(np.sum(np.array(e) > 1e-3))}


def _time_reach(kind: str, tk: TaskKinematics, tasks: list[Any], repeats: int
                ) -> dict[str, Any]:
    rates = []
    for _ in range(repeats + 1):
        ctrl = make_controller(kind, tk.robot)
        t0 = time.perf_counter()
        steps = sum(reach(tk, None, ctrl, t.q_start, t).steps for t in tasks)
        rates.append(steps / (time.perf_counter() - t0))
    s = summarize(rates[1:])                            # the first repeat warms up
    return {"steps_per_s": s["median"], "steps_per_s_repeats": s, "steps": steps}


@restores_affinity
def run(args: argparse.Namespace) -> dict[str, Any]:
    """Time every controller on every robot; report medians over repeats."""
    specs = controllers_of(args.controllers)
    robots = robots_of(args.robots)
    pin_one_core()
    results, headline, loop = [], {}, {}
    say = progress(args)
    for name in robots:
        tk, tasks, sets = _problem_sets(name, args.solves, args.tasks, args.seed)
        checked = sets["near_limit"][: args.check]
        refs = _reference(tk.robot, checked) if args.check > 0 else []
        for spec in specs:
            for set_name, problems in sets.items():
                res = _time_solves(spec, tk.robot, problems, args.repeats, args.solves)
                say(f"bench control {name} {spec} {set_name}: {res['solves_per_s']:,.0f} solves/s")
                if set_name == "near_limit" and spec.startswith("qp") and refs:
                    res.update(_errors(spec, tk.robot, checked, refs))
                results.append({"robot": name, "controller": spec, "problems": set_name,
                                "n_joints": tk.robot.n_joints, **res})
                if set_name == "trajectory":
                    headline[f"{name}/{spec}"] = res["solves_per_s"]
        for kind in ("svd", "qp"):
            loop[f"{name}/{kind}"] = _time_reach(kind, tk, tasks, args.repeats)
            say(f"bench control {name} reach loop {kind}: "
                f"{loop[f'{name}/{kind}']['steps_per_s']:,.0f} steps/s")
    met = {}
    for key, rate in headline.items():
        spec = key.split("/", 1)[1]
        if spec in TARGETS:
            met[key] = rate >= TARGETS[spec]
    return {
        "benchmark": "control",
        "default_solver": DEFAULT_SOLVER,
        "solves_per_s": headline,
        "targets": TARGETS,
        "targets_met": met,
        "reach_loop": loop,
        "results": results,
        "repeats": args.repeats,
        "seed": args.seed,
        "notes": "solves_per_s: median over repeats of controller.step on the trajectory "
                 "problems (one core); results also holds the near_limit set; reach_loop "
                 "times kinlearn.control.reach with the analytic Jacobian, Pinocchio included",
        "memory": memory_info(),
        **machine_info(),
    }
