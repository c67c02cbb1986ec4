"""``kinlearn demo``: short versions of the arm7 scenarios and one table of their results."""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

DEMO_SCENARIOS = ("arm7-cartesian-analytic", "arm7-cartesian-linear", "arm7-cartesian-rbfn")
"""The shipped scenarios the demo runs, in its table's order."""

DEMO_SETTINGS = {"protocol.train_steps": 6000, "protocol.test_every": 2000, "runs": 2}
"""What the demo changes in each of them (``--runs``, ``--set`` change it further)."""


def describe() -> str:
    """One paragraph on what ``kinlearn demo`` runs (its ``--help``)."""
    s = DEMO_SETTINGS
    return (f"Runs {', '.join(DEMO_SCENARIOS)} shortened to {s['protocol.train_steps']:,} "
            f"training steps with a test every {s['protocol.test_every']:,}, "
            f"{s['runs']} runs each from the scenario's seed (--runs, --seed and --set change "
            "that), then prints one table of their final medians.")


def demo_command(args: argparse.Namespace) -> int:
    """``kinlearn demo``: short versions of the main scenarios, one comparison table."""
    from kinlearn.experiment.runner import command_overrides, run_scenario
    from kinlearn.learning import discover
    from kinlearn.scenario import load_scenario

    rows = []
    base = Path(args.out) if args.out else Path("results") / "demo"
    installed = discover().plugins
    t0 = time.perf_counter()
    sc = None
    for name in DEMO_SCENARIOS:
        sc = load_scenario(name, command_overrides(args, DEMO_SETTINGS))
        if sc.learner.name != "analytic" and sc.learner.name not in installed:
            print(f"demo: skipping {name}: learner {sc.learner.name!r} is not installed",
                  file=sys.stderr)
            continue
        workers = args.workers if args.workers is not None else min(2, os.cpu_count() or 1)
        try:
            summary = run_scenario(sc, base / name, workers=workers,
                                   progress=not args.no_progress, backend=args.backend)
        except KeyboardInterrupt:
            return 130
        rows.append((name, summary))
    if sc is None:
        return 0
    p = sc.protocol
    print(f"\nkinlearn demo: arm7, {p.train_steps} training steps, test on {p.test_tasks} "
          f"fixed tasks every {p.test_every} steps, medians over {sc.runs} run(s) from seed "
          f"{sc.seed} ({time.perf_counter() - t0:.0f} s)")
    print(f"{'scenario':<28} {'GR %':>7} {'PE %':>7} {'AE deg':>7} {'steps':>7} {'RFs':>6} "
          f"{'jac_err':>8}")
    for name, s in rows:
        m = s["median"]
        print(f"{name:<28} {m['gr']:>7.1f} {m['pe']:>7.1f} {m['ae_deg']:>7.1f} "
              f"{m['steps']:>7.1f} {m['n_rfs']:>6.0f} {m['jac_err']:>8.3f}")
    print(f"results: {base}/<scenario>/ (summary.json, runs/, figures/)")
    return 0
