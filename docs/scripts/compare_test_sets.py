"""Compare learners on several test sets from `kinlearn retest --json` files; table and figure.

Usage:
    kinlearn retest RESULTS_A --test-seed 424242 --test-seed 1 --test-seed 2 --json a.json
    (the same for every learner's results folder, with the same test seeds)
    python docs/scripts/compare_test_sets.py OUT.png LABEL=a.json LABEL=b.json ... \
        [--metric ae_deg] [--reference LABEL]

Prints, per test seed, the median of every metric over the runs of each file as a Markdown
table, and, against the reference file (default: the first), in how many runs (paired by run
index, i.e. by training seed) the metric is lower. Draws box plots of one metric per test seed,
one box per file.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

METRICS = ("gr", "pe", "ae_deg", "steps", "jac_err")


def load(spec: str) -> tuple[str, dict[int, dict[int, dict[str, float]]]]:
    """``LABEL=file.json`` -> (label, {test_seed: {run: row}})."""
    if "=" not in spec:
        raise SystemExit(f"{spec!r}: expected LABEL=FILE.json")
    label, path = spec.split("=", 1)
    rows = json.loads(Path(path).read_text())["rows"]
    by_seed: dict[int, dict[int, dict[str, float]]] = {}
    for r in rows:
        by_seed.setdefault(int(r["test_seed"]), {})[int(r["run"])] = r
    return label, by_seed


def main() -> None:
    """Print the tables and write the figure."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("figure")
    ap.add_argument("files", nargs="+", help="LABEL=retest.json")
    ap.add_argument("--metric", default="ae_deg", choices=METRICS)
    ap.add_argument("--reference", default=None, help="label to compare against")
    ap.add_argument("--title", default="")
    args = ap.parse_args()
    data = dict(load(s) for s in args.files)
    labels = list(data)
    ref = args.reference or labels[0]
    if ref not in data:
        raise SystemExit(f"--reference {ref!r}: not one of {labels}")
    seeds = sorted(set.intersection(*(set(d) for d in data.values())), key=lambda s: (s != 424242, s))
    print("| test seed | learner | runs | GR % | PE % | AE deg | steps | jac_err | "
          f"{args.metric} lower than {ref} |")
    print("|---|---|---|---|---|---|---|---|---|")
    for ts in seeds:
        for lab in labels:
            runs = data[lab][ts]
            med = {k: float(np.median([r[k] for r in runs.values()])) for k in METRICS}
            if lab == ref:
                paired = "—"
            else:
                common = sorted(set(runs) & set(data[ref][ts]))
                lower = sum(runs[i][args.metric] < data[ref][ts][i][args.metric] for i in common)
                diff = np.median([runs[i][args.metric] - data[ref][ts][i][args.metric] for i in common])
                paired = f"{lower}/{len(common)} runs (median diff {diff:+.2f})"
            print(f"| {ts} | {lab} | {len(runs)} | {med['gr']:.1f} | {med['pe']:.1f} | "
                  f"{med['ae_deg']:.1f} | {med['steps']:.1f} | {med['jac_err']:.2f} | {paired} |")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(1.6 + 1.3 * len(seeds) * len(labels) / 2, 3.6))
    width = 0.8 / len(labels)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for j, lab in enumerate(labels):
        pos = [i + (j - (len(labels) - 1) / 2) * width for i in range(len(seeds))]
        vals = [[r[args.metric] for r in data[lab][ts].values()] for ts in seeds]
        bp = ax.boxplot(vals, positions=pos, widths=width * 0.85, patch_artist=True,
                        manage_ticks=False, medianprops={"color": "k"})
        for b in bp["boxes"]:
            b.set_facecolor(colours[j % len(colours)])
            b.set_alpha(0.7)
        ax.plot([], [], "s", color=colours[j % len(colours)], label=lab)
    ax.set_xticks(range(len(seeds)))
    ax.set_xticklabels([f"test seed {s}" + (" (shipped)" if s == 424242 else "") for s in seeds])
    ax.set_ylabel(args.metric.replace("_deg", " [deg]"))
    ax.set_title(args.title or f"{args.metric} of the final models on {len(seeds)} test sets")
    ax.legend(frameon=False, ncol=len(labels), fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    Path(args.figure).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.figure, dpi=110)
    print(f"figure: {args.figure}")


if __name__ == "__main__":
    main()
