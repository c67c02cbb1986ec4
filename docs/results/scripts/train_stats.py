"""Training-stream statistics of results folders, from each run's last ``curve.csv`` row.

python docs/results/scripts/train_stats.py RESULTS_DIR [RESULTS_DIR ...]

Per folder, medians over its runs of ``train_gr`` (goals reached in training, %),
``train_tasks`` (training tasks in the whole run) and ``n_rfs``; and the median number of failed
training tasks, each of which resets the arm to the walk's next start posture. Used in
docs/results/lwpr.md, "The weights' derivative (session 22)".
"""

from __future__ import annotations

import csv
import glob
import statistics
import sys


def rank_corr(a: list[float], b: list[float]) -> float:
    """Spearman's rank correlation (ties by order, enough for a diagnosis)."""
    ra = {i: r for r, i in enumerate(sorted(range(len(a)), key=a.__getitem__))}
    rb = {i: r for r, i in enumerate(sorted(range(len(b)), key=b.__getitem__))}
    return statistics.correlation([ra[i] for i in range(len(a))], [rb[i] for i in range(len(b))])


for folder in sys.argv[1:]:
    last = [list(csv.DictReader(open(f, encoding="utf-8")))[-1]
            for f in sorted(glob.glob(f"{folder}/runs/*/curve.csv"))]
    gr = [float(r["train_gr"]) for r in last]
    tasks = [int(r["train_tasks"]) for r in last]
    failed = [round((1 - g / 100) * t) for g, t in zip(gr, tasks)]
    print(f"{folder}: {len(last)} runs; median train_gr {statistics.median(gr):.2f} %, "
          f"train_tasks {statistics.median(tasks):.0f}, failed {statistics.median(failed):.0f}, "
          f"RFs {statistics.median(int(r['n_rfs']) for r in last):.0f}; across runs, Spearman "
          f"rho(failed, RFs) {rank_corr(failed, [int(r['n_rfs']) for r in last]):+.2f}")
