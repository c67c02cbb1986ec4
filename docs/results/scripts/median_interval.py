"""Bootstrap interval of the median of a final metric over the runs of results summaries.

python docs/results/scripts/median_interval.py [--key ae_deg] [--level 90] [--draws 20000]
    [--seed 0] [--seeds N] SUMMARY.json [SUMMARY.json ...]

SUMMARY.json is a results folder's ``summary.json`` (or a copy under docs/results/data). The runs
are resampled with replacement ``--draws`` times (NumPy's default generator, ``--seed``); the
interval is the central ``--level`` percent of the resampled medians: a rough guide to the
sampling spread of a median over 20 runs, not an exact interval (docs/results/lwpr.md, session
23). With ``--seeds N`` only the runs with seed < N count, as in summary_medians.py.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--key", default="ae_deg", help="a key of each run's 'final' block")
parser.add_argument("--level", type=float, default=90.0, help="interval, percent (0-100)")
parser.add_argument("--draws", type=int, default=20000)
parser.add_argument("--seed", type=int, default=0)
parser.add_argument("--seeds", type=int, default=None, help="only the runs with seed < N")
parser.add_argument("summaries", nargs="+")
args = parser.parse_args()
if not 0.0 < args.level < 100.0:
    parser.error(f"--level {args.level}: expected a percentage between 0 and 100")
if args.draws < 1:
    parser.error(f"--draws {args.draws}: expected at least 1")
for path in args.summaries:
    with open(path, encoding="utf-8") as f:
        summary = json.load(f)
    if not isinstance(summary, dict) or not isinstance(summary.get("runs"), list):
        raise SystemExit(f"{path}: no 'runs' list; expected a results folder's summary.json")
    runs = [r for r in summary["runs"] if args.seeds is None or r["seed"] < args.seeds]
    try:
        values = np.array([r["final"][args.key] for r in runs], dtype=float)
    except (KeyError, TypeError, ValueError):
        raise SystemExit(f"{path}: a run has no numeric final '{args.key}'") from None
    if values.size < 2 or not np.all(np.isfinite(values)):
        raise SystemExit(f"{path}: '{args.key}' needs at least 2 finite values, got "
                         f"{values.tolist()}")
    rng = np.random.default_rng(args.seed)
    medians = np.median(rng.choice(values, size=(args.draws, values.size)), axis=1)
    tail = (100.0 - args.level) / 2.0
    lo, hi = np.percentile(medians, [tail, 100.0 - tail])
    print(f"{path}: {values.size} runs; median {args.key} {np.median(values):.2f}, "
          f"{args.level:g} % bootstrap interval [{lo:.2f}, {hi:.2f}]")
