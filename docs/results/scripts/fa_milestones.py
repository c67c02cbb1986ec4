"""Milestones of `kinlearn bench fa` curves.

The error at given iterations and the first iteration below a level.

usage: python docs/results/scripts/fa_milestones.py RESULT.json
           [--at 200000,400000,600000] [--below 0.15]

Prints, per variant, the median (min - max) training error at each --at iteration over the runs,
and per run the first evaluation point whose training error is below --below.
"""
import argparse
import json

import numpy as np


def main() -> None:
    """Print the milestones of each variant in the result file."""
    ap = argparse.ArgumentParser()
    ap.add_argument("json")
    ap.add_argument("--at", default="200000,400000,600000")
    ap.add_argument("--below", type=float, default=0.15)
    a = ap.parse_args()
    at = [int(x) for x in a.at.split(",")]
    d = json.load(open(a.json))
    for name, v in d["variants"].items():
        runs = v["per_run"]
        print(f"{name}: {len(runs)} runs, seeds {[r['seed'] for r in runs]}")
        for it in at:
            e = [next(p["train_error"] for p in r["curve"] if p["iteration"] == it) for r in runs]
            print(f"  train error at {it}: median {np.median(e):.3f} ({min(e):.3f} - {max(e):.3f})")
        first = []
        for r in runs:
            hit = [p["iteration"] for p in r["curve"] if p["train_error"] < a.below]
            first.append(hit[0] if hit else None)
        got = [f for f in first if f is not None]
        print(f"  first below {a.below}: {len(got)}/{len(runs)} runs; "
              + (f"median {np.median(got) / 1000:.0f} k, "
                 f"{min(got) / 1000:.0f} - {max(got) / 1000:.0f} k; " if got else "")
              + "per seed " + ", ".join(f"{r['seed']}: {'-' if f is None else f'{f // 1000} k'}"
                                         for r, f in zip(runs, first)))


if __name__ == "__main__":
    main()
