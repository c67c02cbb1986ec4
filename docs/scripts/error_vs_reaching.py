"""Which Jacobian error predicts reaching: AE against jac_err and against dir_err_deg, run by run.

Usage:
    python docs/scripts/error_vs_reaching.py OUT.png LABEL=RESULTS_DIR LABEL=retest.json ...

A RESULTS_DIR is a folder of `kinlearn run` (its summary.json: one point per run); a .json file
is the output of `kinlearn retest --json` (one point per run on its first test seed). Runs
without `dir_err_deg` (results of kinlearn before it was recorded) are left out. Prints the
median of each metric per label, and draws two scatter panels, one point per run.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

KEYS = ("ae_deg", "jac_err", "dir_err_deg")


def points(path: str) -> list[dict[str, float]]:
    """Per-run final metrics of a results folder or a retest JSON."""
    p = Path(path)
    if p.is_dir():
        runs = [r["final"] for r in json.loads((p / "summary.json").read_text())["runs"]]
    else:
        rows = json.loads(p.read_text())["rows"]
        first = rows[0]["test_seed"] if rows else None
        runs = [r for r in rows if r["test_seed"] == first]
    return [{k: float(r[k]) for k in KEYS} for r in runs if all(k in r for k in KEYS)]


def main(argv: list[str] | None = None) -> None:
    """Print the medians and write the figure."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", help="figure file (.png)")
    ap.add_argument("inputs", nargs="+", metavar="LABEL=PATH")
    args = ap.parse_args(argv)
    data = {}
    for spec in args.inputs:
        if "=" not in spec:
            raise SystemExit(f"{spec!r}: expected LABEL=PATH")
        label, path = spec.split("=", 1)
        pts = points(path)
        if not pts:
            raise SystemExit(f"{path}: no run with {', '.join(KEYS)}")
        data[label] = pts
    print("| input | runs | AE deg | jac_err | dir_err_deg |")
    print("|---|---|---|---|---|")
    for label, pts in data.items():
        med = {k: np.median([p[k] for p in pts]) for k in KEYS}
        print(f"| {label} | {len(pts)} | {med['ae_deg']:.2f} | {med['jac_err']:.3f} | "
              f"{med['dir_err_deg']:.1f} |")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6), sharey=True)
    colors = plt.cm.tab20(np.linspace(0, 1, 20))
    markers = "o^sDv<>p"
    for i, (label, pts) in enumerate(data.items()):
        ae = [p["ae_deg"] for p in pts]
        for ax, key in zip(axes, ("jac_err", "dir_err_deg")):
            ax.scatter([p[key] for p in pts], ae, s=16, alpha=0.75, label=label,
                       color=colors[(2 * i) % 20 if i < 10 else (2 * i + 1) % 20],
                       marker=markers[i % len(markers)])
    axes[0].set_xlabel("jac_err (relative Frobenius error of J)")
    axes[1].set_xlabel("dir_err_deg (direction error of J's inverse) [deg]")
    axes[0].set_ylabel("AE [deg]")
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[1].legend(fontsize=7, ncol=2)
    fig.suptitle("one point per run: reaching against the two Jacobian errors", fontsize=10)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"figure: {args.out}")


if __name__ == "__main__":
    main()
