"""`kinlearn bench diagram` runs both engines and reports per-step costs (a very short timing)."""

from __future__ import annotations

import argparse
import math
import os

import pytest

pytest.importorskip("pydrake")


def test_bench_diagram_reports_engines_framework_cost_and_overhead():
    from kinlearn.bench import diagram

    parser = argparse.ArgumentParser()
    diagram.add_arguments(parser)
    args = parser.parse_args(["--train-steps", "300", "--repeats", "1", "--ticks", "200"])
    affinity = os.sched_getaffinity(0)
    try:
        out = diagram.run(args)
    finally:
        os.sched_setaffinity(0, affinity)
    for name in ("arm7-cartesian-analytic", "arm7-cartesian-linear"):
        drake, direct = out["engines"][f"{name}/drake"], out["engines"][f"{name}/direct"]
        assert drake["final"] == direct["final"]          # same protocol, same numbers
        # timings: present and finite (their size belongs to the benchmark's report)
        for key in ("cpu_us_per_step", "overhead_vs_direct_cpu_us_per_step"):
            assert math.isfinite(drake[key]), key
        assert drake["cpu_us_per_step"] > 0 and direct["cpu_us_per_step"] > 0
        # the framework's share is measured in a separate run: a timing, so only its presence is
        # checked here (how large it is belongs to the benchmark's report, not to a test)
        assert math.isfinite(out[f"drake_framework_cpu_us_per_step/{name}"])
    assert out["drake_overhead_cpu_us_per_step_4_trivial_systems"] > 0
    costs = out["call_costs_cpu_us_per_step/arm7-cartesian-linear"]
    assert set(costs["diagram_cores"]) == {"sensor", "jacobian", "controller", "supervisor"}
    assert set(costs["direct_calls"]) == {"task_jacobian", "machine_observe"}
    assert all(v > 0 for part in costs.values() for v in part.values())
    assert out["steps_per_s"] == out["engines"]["arm7-cartesian-linear/drake"]["steps_per_s"]


def test_bench_diagram_times_the_physics_plant_on_both_engines():
    from kinlearn.bench import diagram

    parser = argparse.ArgumentParser()
    diagram.add_arguments(parser)
    args = parser.parse_args(["--plant", "physics", "--train-steps", "100", "--repeats", "1",
                              "--ticks", "50"])
    affinity = os.sched_getaffinity(0)
    try:
        out = diagram.run(args)
    finally:
        os.sched_setaffinity(0, affinity)
    assert out["plant"] == "physics"
    d = out["engines"]["arm7-cartesian-analytic/drake"]
    p = out["engines"]["arm7-cartesian-analytic/direct"]
    assert d["final"] == p["final"] and d["cpu_us_per_step"] > 0
