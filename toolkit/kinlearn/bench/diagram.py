"""``kinlearn bench diagram``: control steps per second of the reaching loop, Drake vs direct.

Every timing is taken twice: wall clock (``perf_counter``) and the process' CPU time
(``process_time``). The machine this was written on is shared; CPU time is the fair measure of
the per-core targets under contention (docs/results/performance.md). The load average before
and after is part of the result.
"""

from __future__ import annotations

import argparse
import os
import time
from typing import Any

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
from kinlearn.errors import ConfigError

ENGINES = ("direct", "drake")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the diagram benchmark."""
    parser.add_argument("--scenario", default=None,
                        help="an iCub scenario is handed to `kinlearn bench icub`; default: "
                             "the arm7 analytic and linear scenarios")
    parser.add_argument("--train-steps", type=int, default=3000,
                        help="training steps of the shortened protocol timed per repeat")
    parser.add_argument("--repeats", type=int, default=3)
    add_quiet(parser)
    parser.add_argument("--ticks", type=int, default=5000,
                        help="ticks of the trivial-systems diagram (Drake's own overhead)")
    parser.add_argument("--full-protocol", action="store_true",
                        help="also time one full linear run (200 k training steps, direct)")
    parser.add_argument("--engines", default=",".join(ENGINES),
                        help=f"comma-separated engines to time ({', '.join(ENGINES)})")
    parser.add_argument("--plant", choices=("kinematic", "physics"), default="kinematic",
                        help="the plant of the timed scenarios (physics: the Drake "
                             "MultibodyPlant, plant.kind: physics); the framework-overhead "
                             "timings stay kinematic")


class _PassThrough:
    """Factory of trivial Python systems (vector in -> same vector out)."""

    @staticmethod
    def make(n: int):  # noqa: ANN205 - a LeafSystem
        from pydrake.systems.framework import LeafSystem

        class PassThrough(LeafSystem):
            def __init__(self) -> None:
                super().__init__()
                self.u = self.DeclareVectorInputPort("u", n)
                self.DeclareVectorOutputPort("y", n, self._calc)

            def _calc(self, context, out) -> None:  # noqa: ANN001
                out.SetFromVector(self.u.Eval(context))

        return PassThrough()


def drake_overhead(ticks: int, dt: float = 0.05, n: int = 7) -> tuple[float, float]:
    """Wall and CPU seconds per tick of four trivial Python systems (plant + 3 pass-through)."""
    from pydrake.systems.framework import DiagramBuilder

    from kinlearn.systems import KinematicPlant

    b = DiagramBuilder()
    plant = b.AddSystem(KinematicPlant(lower=-np.ones(n) * 10, upper=np.ones(n) * 10, dt=dt,
                                       q0=np.zeros(n)))
    chain = [b.AddSystem(_PassThrough.make(n)) for _ in range(3)]
    prev = plant.GetOutputPort("q")
    for s in chain:
        b.Connect(prev, s.get_input_port())
        prev = s.get_output_port()
    b.Connect(prev, plant.GetInputPort("dq"))
    return _seconds_per_tick(b.Build(), ticks, dt)


def _seconds_per_tick(diagram: Any, ticks: int, dt: float) -> tuple[float, float]:
    """Wall and CPU seconds per tick of simulating ``diagram`` for ``ticks`` periods ``dt``."""
    from pydrake.systems.analysis import Simulator

    sim = Simulator(diagram)
    sim.Initialize()
    t0, c0 = time.perf_counter(), time.process_time()
    sim.AdvanceTo(ticks * dt)
    return (time.perf_counter() - t0) / ticks, (time.process_time() - c0) / ticks


def reaching_framework_cost(name: str, ticks: int) -> tuple[float, float]:
    """Wall and CPU seconds per tick of the reaching diagram of ``name`` doing no work.

    The diagram of ``build_reaching`` with every Python computation replaced by a constant
    output (zeros: the plant integrates dq = 0, nothing resets): the same systems, ports,
    events and Python callbacks, so what remains is Drake's own cost of this topology.
    """
    from types import SimpleNamespace

    from kinlearn.diagrams import build_reaching
    from kinlearn.scenario import load_scenario

    rd = build_reaching(load_scenario(name), 0)
    for key in ("sensor", "jacobian", "controller", "supervisor"):
        core = getattr(rd.systems[key], "core", None)
        if core is not None:
            y0 = np.zeros(core.get_output_port(0).size())
            core._calc_fn = lambda t, u, y=y0: y
    truth = rd.systems["truth"]
    truth._memo = SimpleNamespace(J_flat=np.zeros(truth.J_port.size()))
    truth._memo.at = lambda q, m=truth._memo: m
    return _seconds_per_tick(rd.diagram, ticks, rd.systems["supervisor"].dt)


def _timed(acc: dict[str, float], key: str, fn: Any) -> Any:
    clock = time.process_time

    def wrapped(*a: Any) -> Any:
        t0 = clock()
        out = fn(*a)
        acc[key] = acc.get(key, 0.0) + clock() - t0
        return out

    return wrapped


def call_costs(name: str, train_steps: int) -> dict[str, dict[str, float]]:
    """CPU us per control step inside the same computations, in the diagram and in the loop.

    In the diagram: each Python core's own computation (its ``calc``; no Drake evaluation
    happens inside it). In the direct loop: Pinocchio's ``task_jacobian`` and the protocol
    machine's ``observe``, the two calls that are also the bulk of the sensor's and the
    supervisor's cores. The same code on the same arrays; a difference is the cost of running
    between Drake's C++ steps (cold caches).
    """
    from kinlearn.diagrams import build_reaching, simulate, ticks_of
    from kinlearn.experiment.engine import run_direct
    from kinlearn.experiment.protocol import ProtocolMachine
    from kinlearn.kinematics import TaskKinematics
    from kinlearn.scenario import load_scenario

    sc = load_scenario(name, {"protocol.train_steps": train_steps, "protocol.test_every": 1000})
    rd = build_reaching(sc, 0)
    inside: dict[str, float] = {}
    for key in ("sensor", "jacobian", "controller", "supervisor"):
        core = getattr(rd.systems[key], "core", None)
        if core is not None and rd.systems[key] is not rd.systems["truth"]:
            core._calc_fn = _timed(inside, key, core._calc_fn)
    ticks = ticks_of(rd, simulate(rd))
    loop: dict[str, float] = {}
    saved = TaskKinematics.task_jacobian, ProtocolMachine.observe
    TaskKinematics.task_jacobian = _timed(loop, "task_jacobian", saved[0])
    ProtocolMachine.observe = _timed(loop, "machine_observe", saved[1])
    try:
        steps = run_direct(sc, 0).control_steps
    finally:
        TaskKinematics.task_jacobian, ProtocolMachine.observe = saved
    return {"diagram_cores": {k: 1e6 * v / ticks for k, v in inside.items()},
            "direct_calls": {k: 1e6 * v / steps for k, v in loop.items()}}


def _time_engine(name: str, engine: str, train_steps: int, plant: str = "kinematic"
                 ) -> tuple[float, float, int, dict[str, Any]]:
    from kinlearn.diagrams import run_drake
    from kinlearn.experiment.engine import run_direct
    from kinlearn.scenario import load_scenario

    sc = load_scenario(name, {"protocol.train_steps": train_steps, "protocol.test_every": 1000,
                              "plant.kind": plant})
    run = run_drake if engine == "drake" else run_direct
    t0, c0 = time.perf_counter(), time.process_time()
    res = run(sc, 0)
    return (time.perf_counter() - t0, time.process_time() - c0, res.control_steps, res.final)


def engines_of(text: str) -> list[str]:
    """The engines of ``--engines`` (comma-separated, each once, in order).

    Raises:
        ConfigError: no engine, or one that is not one of :data:`ENGINES`.
    """
    return choices_of(text, "--engines", ENGINES, "engine")


def icub_scenario(name: str) -> bool:
    """Whether ``--scenario`` names an iCub scenario (which `kinlearn bench icub` times).

    Raises:
        ConfigError: no such scenario, one that cannot be read, or an arm scenario (this
            benchmark times the arm7 analytic and linear scenarios of its own; --scenario is
            for an iCub one).
    """
    from kinlearn.errors import UnknownNameError
    from kinlearn.scenario import find_scenario, read_yaml

    expected = "an iCub visual-servoing scenario (`kinlearn scenarios` lists them)"
    try:
        path = find_scenario(name)
        experiment = read_yaml(path).get("experiment")
    except (UnknownNameError, ConfigError) as exc:
        raise ConfigError(f"--scenario {name!r}: {exc}", source="<command line>",
                          field="--scenario", value=name, expected=expected) from exc
    if experiment == "icub-visual-servoing":
        return True
    what = "an arm scenario" if experiment is None else f"experiment {experiment!r}"
    raise ConfigError(f"--scenario {name!r}: {what} ({path}); bench diagram times the arm7 "
                      "analytic and linear scenarios itself, --scenario takes an iCub "
                      "visual-servoing scenario (handed to `kinlearn bench icub`)",
                      source=str(path), field="--scenario", value=name, expected=expected)


def _load() -> list[float]:
    try:
        return [round(v, 2) for v in os.getloadavg()]
    except OSError:  # pragma: no cover
        return []


@restores_affinity
def run(args: argparse.Namespace) -> dict[str, Any]:
    """Time the engines on the analytic and linear scenarios and Drake's bare overhead."""
    if args.scenario is not None and icub_scenario(args.scenario):
        from kinlearn.bench import icub

        return icub.run(args)
    engines = engines_of(args.engines)
    pin_one_core()
    say = progress(args)
    plant = getattr(args, "plant", "kinematic")
    out: dict[str, Any] = {"benchmark": "diagram", "plant": plant, "load_before": _load(),
                           "engines": {}}
    for engine in engines:
        _time_engine("arm7-cartesian-linear", engine, 1000, plant)   # warm up (Numba, imports)
    for name in ("arm7-cartesian-analytic", "arm7-cartesian-linear"):
        for engine in engines:
            walls, cpus, finals, steps = [], [], None, 0
            for _ in range(args.repeats):
                wall, cpu, steps, finals = _time_engine(name, engine, args.train_steps, plant)
                walls.append(1e6 * wall / steps)
                cpus.append(1e6 * cpu / steps)
            w, c = summarize(walls), summarize(cpus)
            out["engines"][f"{name}/{engine}"] = {
                "control_steps": steps, "steps_per_s": 1e6 / w["median"],
                "us_per_step": w["median"], "us_per_step_repeats": w,
                "steps_per_cpu_s": 1e6 / c["median"], "cpu_us_per_step": c["median"],
                "cpu_us_per_step_repeats": c, "final": finals}
            say(f"bench diagram {name} {engine}: {w['median']:.1f} us/step")
    over = [drake_overhead(args.ticks) for _ in range(args.repeats)]
    out["drake_overhead_us_per_step_4_trivial_systems"] = \
        1e6 * summarize([w for w, _ in over])["median"]
    out["drake_overhead_cpu_us_per_step_4_trivial_systems"] = \
        1e6 * summarize([c for _, c in over])["median"]
    for name in ("arm7-cartesian-analytic", "arm7-cartesian-linear"):
        cost = [reaching_framework_cost(name, args.ticks) for _ in range(args.repeats)]
        out[f"drake_framework_cpu_us_per_step/{name}"] = \
            1e6 * summarize([c for _, c in cost])["median"]
        out[f"drake_framework_us_per_step/{name}"] = 1e6 * summarize([w for w, _ in cost])["median"]
    if {"direct", "drake"} <= set(engines):
        out["call_costs_cpu_us_per_step/arm7-cartesian-linear"] = call_costs(
            "arm7-cartesian-linear", args.train_steps)
        for name in ("arm7-cartesian-analytic", "arm7-cartesian-linear"):
            d, p = out["engines"][f"{name}/drake"], out["engines"][f"{name}/direct"]
            d["overhead_vs_direct_us_per_step"] = d["us_per_step"] - p["us_per_step"]
            d["overhead_vs_direct_cpu_us_per_step"] = d["cpu_us_per_step"] - p["cpu_us_per_step"]
    key = "arm7-cartesian-linear/" + ("drake" if "drake" in engines else engines[0])
    out["steps_per_s"] = out["engines"][key]["steps_per_s"]
    if args.full_protocol:
        wall, cpu, steps, final = _time_engine("arm7-cartesian-linear", "direct", 200_000)
        out["full_linear_run"] = {"wall_s": wall, "cpu_s": cpu, "control_steps": steps,
                                  "final": final, "engine": "direct"}
    out["load_after"] = _load()
    out["memory"] = memory_info()
    out.update(machine_info())
    return out
