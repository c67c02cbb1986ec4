"""Figure of the session-22 LWPR study (docs/results/lwpr.md, "The weights' derivative").

python docs/results/scripts/lwpr_slopes_figure.py [OUT_PNG]

Per task space and test set: the median AE over 20 runs (bars) and its min-max (whiskers) of
LWPR with the library's full derivative (the scenarios until session 21), the same models queried
with the mean of the local slopes, the shipped scenarios since session 22 (trained with the slopes,
init_D 22 / 25), and RBFN. Reads the committed retest JSONs under docs/results/data.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DATA = Path(__file__).resolve().parents[1] / "data"
OUT = Path(__file__).resolve().parents[2] / "figures" / "results" / "lwpr_slopes.png"
SEEDS = (424242, 1, 2, 777)
SHIPPED = "LWPR shipped since s22 (slopes, init_D 22 / 25)"
SETS = {
    "Cartesian": [("LWPR, full derivative (until s21)", "s21/lwpr/rt-cart-lwpr20.json"),
                  ("the same models, slopes query", "s22/lwpr/rt-cart-lwpr20-slopes.json"),
                  (SHIPPED, "s22/lwpr/rt-cart-lwpr20-sl-D22.json"),
                  ("RBFN", "s17/rt-cart-rbfn-200k-ex0.json")],
    "egocentric": [("LWPR, full derivative (until s21)", "s15/rt-ego-lwpr-branch.json"),
                   ("the same models, slopes query", "s22/lwpr/rt-ego-lwpr20-slopes.json"),
                   (SHIPPED, "s22/lwpr/rt-ego-lwpr20-sl-D25.json"),
                   ("RBFN", "s17/rt-ego-rbfn-200k-ex0.json")],
}


def ae_by_seed(path: Path) -> dict[int, np.ndarray]:
    """Per test seed, the runs' AE [deg] of a ``kinlearn retest --json`` file."""
    rows = json.loads(path.read_text())["rows"]
    return {s: np.array([r["ae_deg"] for r in rows if r["test_seed"] == s]) for s in SEEDS}


def main(out: Path = OUT) -> Path:
    """Draw the figure into ``out`` (written atomically); return ``out``."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4), sharey=True)
    width = 0.2
    for ax, (space, entries) in zip(axes, SETS.items()):
        x = np.arange(len(SEEDS))
        for i, (label, rel) in enumerate(entries):
            ae = ae_by_seed(DATA / rel)
            med = np.array([np.median(ae[s]) for s in SEEDS])
            lo = med - np.array([ae[s].min() for s in SEEDS])
            hi = np.array([ae[s].max() for s in SEEDS]) - med
            ax.bar(x + (i - 1.5) * width, med, width, yerr=[lo, hi], capsize=2, label=label)
        ax.set_xticks(x, [f"test seed {s}" for s in SEEDS])
        ax.set_title(f"{space}: AE, median and min-max of 20 runs")
        ax.grid(axis="y", alpha=0.3)
    axes[0].set_ylabel("angular error [deg]")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".tmp.png")
    fig.savefig(tmp, dpi=110)
    tmp.replace(out)
    return out


if __name__ == "__main__":
    print(main(Path(sys.argv[1])) if len(sys.argv) > 1 else main())
