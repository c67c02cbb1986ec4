"""Medians of the final metrics in results summaries, optionally over the first seeds only.

python docs/results/scripts/summary_medians.py [--seeds N] SUMMARY.json [SUMMARY.json ...]

SUMMARY.json is a results folder's ``summary.json`` (or a copy under docs/results/data). With
``--seeds N`` only the runs with seed < N count, e.g. to set a 20-run set beside 6-run probes
(docs/results/lwpr.md, "The weights' derivative (session 22)").
"""

from __future__ import annotations

import argparse
import json
import statistics

KEYS = ("gr", "pe", "ae_deg", "n_rfs", "jac_err")

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--seeds", type=int, default=None, help="only the runs with seed < N")
parser.add_argument("summaries", nargs="+")
args = parser.parse_args()
for path in args.summaries:
    with open(path, encoding="utf-8") as f:
        runs = [r["final"] for r in json.load(f)["runs"]
                if args.seeds is None or r["seed"] < args.seeds]
    med = {k: round(statistics.median(r[k] for r in runs), 2) for k in KEYS}
    print(f"{path}: {len(runs)} runs; medians {med}")
