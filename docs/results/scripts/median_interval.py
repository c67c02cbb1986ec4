"""Bootstrap interval of the median of a final metric over the runs of results summaries.

python docs/results/scripts/median_interval.py [--key ae_deg] [--level 90] [--draws 20000]
    [--seed 0] SUMMARY.json [SUMMARY.json ...]

SUMMARY.json is a results folder's ``summary.json`` (or a copy under docs/results/data). The runs
are resampled with replacement ``--draws`` times (NumPy's default generator, ``--seed``); the
interval is the central ``--level`` percent of the resampled medians. It says how far a 20-run
median could move with other seeds (docs/results/lwpr.md, session 23).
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
parser.add_argument("summaries", nargs="+")
args = parser.parse_args()
if not 0.0 < args.level < 100.0:
    parser.error(f"--level {args.level}: expected a percentage between 0 and 100")
for path in args.summaries:
    with open(path, encoding="utf-8") as f:
        runs = json.load(f)["runs"]
    try:
        values = np.array([r["final"][args.key] for r in runs], dtype=float)
    except KeyError:
        raise SystemExit(f"{path}: a run has no final '{args.key}'") from None
    rng = np.random.default_rng(args.seed)
    medians = np.median(rng.choice(values, size=(args.draws, values.size)), axis=1)
    tail = (100.0 - args.level) / 2.0
    lo, hi = np.percentile(medians, [tail, 100.0 - tail])
    print(f"{path}: {values.size} runs; median {args.key} {np.median(values):.2f}, "
          f"{args.level:g} % bootstrap interval [{lo:.2f}, {hi:.2f}]")
