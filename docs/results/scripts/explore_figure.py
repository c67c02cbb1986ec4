"""Figure of the exploration-noise study (docs/results.md, "Exploration noise in training").

python docs/results/scripts/explore_figure.py [DATA_JSON] [OUT_PNG]

Reads the per-run curves of docs/results/data/s17/rbfn-20k-explore-curves.json (20 runs per
noise level, a test every 1000 steps) and draws, per level, the number of runs at GR 100 % and
the median AE over the first 20 k training steps.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = Path(__file__).resolve().parent
DATA = HERE.parent / "data" / "s17" / "rbfn-20k-explore-curves.json"
OUT = HERE.parents[1] / "figures" / "rbfn_explore_first20k.png"


def main(data: Path = DATA, out: Path = OUT) -> Path:
    """Draw the figure from ``data`` into ``out``; return ``out``."""
    curves = json.loads(data.read_text())["curves"]
    fig, (ax_gr, ax_ae) = plt.subplots(1, 2, figsize=(10, 3.8))
    for label, c in curves.items():
        if label.startswith("egocentric"):
            continue
        k = np.array(c["train_step"]) / 1000
        gr, ae = np.array(c["gr"]), np.array(c["ae_deg"])
        name = "no noise (thesis)" if float(label) == 0 else f"explore {label} rad/s"
        ax_gr.plot(k, (gr == 100).sum(axis=0), marker="o", ms=3, label=name)
        ax_ae.plot(k, np.median(ae, axis=0), marker="o", ms=3, label=name)
    ax_gr.set(xlabel="training steps [k]", ylabel="runs at GR 100 % (of 20)", ylim=(0, 20.5),
              title="arm7 Cartesian RBFN: runs reaching every test goal")
    ax_ae.set(xlabel="training steps [k]", ylabel="median AE [deg]",
              title="median angular error")
    for ax in (ax_gr, ax_ae):
        ax.grid(alpha=0.3)
    ax_gr.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


if __name__ == "__main__":
    args = [Path(a) for a in sys.argv[1:]]
    print(main(*args))
