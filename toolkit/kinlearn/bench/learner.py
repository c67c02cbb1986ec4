"""``kinlearn bench learner NAME``: learn + jacobian samples per second on a robot, one core."""

from __future__ import annotations

import argparse
import time
from typing import Any

import numpy as np

from kinlearn.bench.common import (
    add_quiet,
    current_rss_mib,
    machine_info,
    memory_info,
    pin_one_core,
    progress,
    restores_affinity,
    state_bytes,
    summarize,
)
from kinlearn.cli_util import parse_overrides
from kinlearn.jacobian_metrics import errors_at
from kinlearn.kinematics import TaskKinematics
from kinlearn.learning import create, discover
from kinlearn.learning.registry import compile_notice
from kinlearn.robots import load_robot
from kinlearn.testing.streams import TaskPositions, kinematic_stream


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the learner benchmark."""
    parser.add_argument("name", help="learner plugin name")
    parser.add_argument("--robot", default=None, help="default: arm7 (or the scenario's)")
    parser.add_argument("--task-space", default=None, choices=["cartesian", "egocentric"],
                        help="default: cartesian (or the scenario's)")
    parser.add_argument("--scenario", default=None, metavar="SCENARIO",
                        help="take robot, task space and learner parameters from this "
                             "scenario (name or path; its learner must be NAME); --set "
                             "overrides its parameters, e.g. the thesis configuration: "
                             "kinlearn bench learner xcsf --scenario arm7-cartesian-xcsf")
    parser.add_argument("--samples", type=int, default=20000, help="samples per repeat")
    parser.add_argument("--warmup", type=int, default=20000,
                        help="samples learned before timing (fills the model)")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="learner parameter, e.g. --set sigma=0.25")
    add_quiet(parser)


@restores_affinity
def run(args: argparse.Namespace) -> dict[str, Any]:
    """Time learn(sample) + jacobian(q) per sample over repeats; report the median."""
    pin_one_core()
    params = parse_overrides(args.set)
    if args.scenario is not None:
        robot, tk, params = _from_scenario(args, params)
    else:
        robot = load_robot(args.robot or "arm7")
        tk = TaskKinematics.of(robot, args.task_space or "cartesian")

    spec = robot.spec(n_task=tk.dim, seed=args.seed, periodic=tk.task_map.periodic)
    learner = create(args.name, spec, **params)
    total = args.warmup + args.samples * args.repeats
    stream = kinematic_stream(TaskPositions(tk), spec, total, seed=args.seed + 1)
    samples = list(stream)
    say = progress(args)
    say(f"bench learner {args.name}: {args.warmup} warm-up samples, then {args.repeats} timed "
        f"repeats of {args.samples}")
    notice = compile_notice(args.name)
    if notice:
        say(notice + (" The warm-up absorbs most of it (kernels first needed later compile "
                      "then)." if args.warmup else " With --warmup 0 the first repeat includes it."))
    for s in samples[: args.warmup]:
        learner.learn(s)
        learner.jacobian(s.q)
    rss_warm = current_rss_mib()
    rates, cpu_rates = [], []
    for r in range(args.repeats):
        chunk = samples[args.warmup + r * args.samples: args.warmup + (r + 1) * args.samples]
        t0, c0 = time.perf_counter(), time.process_time()
        for s in chunk:
            learner.learn(s)
            learner.jacobian(s.q)
        rates.append(len(chunk) / (time.perf_counter() - t0))
        cpu_rates.append(len(chunk) / max(time.process_time() - c0, 1e-9))
        say(f"  repeat {r + 1}/{args.repeats}: {rates[-1]:,.0f} samples/s, "
            f"{int(learner.n_rfs)} RFs")
    rss_timed = current_rss_mib()
    rng = np.random.default_rng(args.seed + 2)
    qs = rng.uniform(robot.lower, robot.upper, size=(500, robot.n_joints))
    errs, dir_errs = errors_at(learner.jacobian, tk.jacobian, qs)
    info = discover().get(args.name)
    return {
        "benchmark": "learner",
        "learner": args.name,
        "params": params,
        "scenario": args.scenario,
        "robot": robot.name,
        "task_space": tk.task_map.name,
        "samples_trained": total,
        "samples_per_s": summarize(rates)["median"],
        "samples_per_s_repeats": summarize(rates),
        "samples_per_cpu_s": summarize(cpu_rates)["median"],
        "samples_per_cpu_s_note": "per second of this process' CPU time: less sensitive to "
                                  "other load on a shared machine",
        "n_rfs": learner.n_rfs,
        "jac_err": float(np.mean(errs)),
        "jac_err_median": float(np.median(errs)),
        "jac_err_note": "mean relative Frobenius error vs Pinocchio at 500 uniform random q",
        "dir_err_deg": float(np.mean(dir_errs)),
        "dir_err_deg_note": "mean direction error of the learned J's inverse, angle(J J_hat^+ e, "
                            "e), at the same q (kinlearn.jacobian_metrics)",
        "plugin_distribution": info.distribution,
        "memory": _memory(learner, rss_warm, rss_timed),
        **machine_info([info.distribution]),
    }


def _from_scenario(args: argparse.Namespace, overrides: dict[str, Any]
                   ) -> tuple[Any, TaskKinematics, dict[str, Any]]:
    """Robot, task kinematics and learner params of ``--scenario`` (``--set`` on top)."""
    from kinlearn.errors import ConfigError
    from kinlearn.experiment.setup import robot_of, task_kinematics_of
    from kinlearn.scenario import load_scenario

    sc = load_scenario(args.scenario)
    where = f"--scenario {args.scenario}"
    if sc.learner.name != args.name:
        raise ConfigError(f"{where}: its learner.name is {sc.learner.name!r}, but the benchmark "
                          f"was asked for {args.name!r}", source=where, field="learner.name",
                          value=sc.learner.name, expected=repr(args.name))
    for opt, given in (("--robot", args.robot), ("--task-space", args.task_space)):
        if given is not None:
            raise ConfigError(f"{opt} {given} and {where} both name the problem: give one",
                              source="<command line>", field=opt, value=given,
                              expected=f"no {opt} with --scenario")
    robot = robot_of(sc)
    return robot, task_kinematics_of(sc, robot), {**sc.learner.params, **overrides}


def _memory(learner: Any, rss_warm: float | None, rss_timed: float | None) -> dict[str, Any]:
    """The model's own size and the process' memory around the timed repeats."""
    model = state_bytes(learner.get_state())
    n_rfs = int(learner.n_rfs)
    growth = None if rss_warm is None or rss_timed is None else rss_timed - rss_warm
    return memory_info(
        model_bytes=model,
        model_bytes_per_rf=model / n_rfs if model is not None and n_rfs > 0 else None,
        rss_growth_mib_timed=growth,
        note="model_bytes: the arrays of get_state(), i.e. the learned model; "
             "rss_growth_mib_timed: resident-set change over the timed repeats (the model "
             "grows by its new RFs; a leak would show here); peak_rss_mib: the whole "
             "process, imports and the benchmark's sample stream included")
