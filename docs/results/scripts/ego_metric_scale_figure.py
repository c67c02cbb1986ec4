"""Figure: egocentric AE and PE against the distance's weight s, from ego_metric_scale.py's JSON.

python docs/results/scripts/ego_metric_scale_figure.py OUT.png LABEL=JSON:FOLDER [...]

Each LABEL=JSON:FOLDER draws the medians (line) and the range over the models (band) of one
folder of that JSON. Used in docs/results.md, "The thesis' skip rule, and the unit of the
egocentric distance (session 18)".
"""

from __future__ import annotations

import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(out: str, specs: list[str]) -> None:
    """Draw AE and PE per scale for each ``LABEL=JSON:FOLDER``."""
    fig, (ax_ae, ax_pe) = plt.subplots(1, 2, figsize=(10, 4))
    for spec in specs:
        label, rest = spec.split("=", 1)
        path, folder = rest.split(":", 1)
        with open(path, encoding="utf-8") as f:
            data = json.load(f)[folder]
        scales = sorted(float(s) for s in data["median"])
        for ax, i in ((ax_ae, 0), (ax_pe, 1)):
            per = np.array([[m[str(s)][i] for s in scales] for m in data["per_model"]])
            line, = ax.plot(scales, np.median(per, axis=0), marker="o",
                            label=f"{label} ({len(per)})")
            ax.fill_between(scales, per.min(axis=0), per.max(axis=0), alpha=0.15,
                            color=line.get_color())
    for ax, what in ((ax_ae, "AE [deg]"), (ax_pe, "PE [%]")):
        ax.set_xscale("log")
        ax.axvline(1.0, color="grey", lw=0.8, ls=":")
        ax.axvline(100.0, color="grey", lw=0.8, ls=":")
        ax.set_xlabel("weight s of the distance (1: m, 100: cm)")
        ax.set_ylabel(what)
        ax.grid(alpha=0.3)
    ax_ae.legend(fontsize=8)
    fig.suptitle("egocentric test paths (seed 424242) measured with the distance scaled by s")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
