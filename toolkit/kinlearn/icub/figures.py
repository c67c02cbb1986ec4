"""Figures of an iCub results folder: the drawn asterisks (thesis Fig. 9.6), the curves (9.5).

``python -m kinlearn.icub.figures RESULTS_DIR`` redraws them from ``runs/000``.
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

import numpy as np

from kinlearn.experiment.report import save_figure
from kinlearn.icub.renamed import upgrade


def read_curve(path: Path) -> dict[str, np.ndarray]:
    """curve.csv as float columns."""
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]} if rows else {}


def pick_phases(steps: list[int], ae: dict[int, float]) -> list[int]:
    """Up to four test phases to draw: the first, the second, the best AE, the last."""
    if not steps:
        return []
    best = min(steps, key=lambda s: ae.get(s, np.inf))
    picked = []
    for s in (steps[0], steps[1] if len(steps) > 1 else steps[0], best, steps[-1]):
        if s not in picked:
            picked.append(s)
    return picked


def plot_asterisk(ax, data: dict[str, np.ndarray], step: int, radius: float,  # noqa: ANN001
                  rays: int, title: str) -> None:
    """One panel: the true ball path (world y, z) against the ideal asterisk."""
    c = data["center"]
    for k in range(rays):
        a = 2 * np.pi * k / rays
        ax.plot([c[1], c[1] + radius * np.cos(a)], [c[2], c[2] + radius * np.sin(a)],
                color="0.75", lw=4, solid_capstyle="round", zorder=1,
                label="ideal" if k == 0 else None)
    xyz, leg = data[f"t{step}_ball_W"], data[f"t{step}_leg"]
    for i in np.unique(leg):
        seg = xyz[leg == i]
        ax.plot(seg[:, 1], seg[:, 2], color="C0", lw=1.2, zorder=2,
                label="trajectory" if i == 0 else None)
    tg = data[f"t{step}_targets"]
    ax.plot(tg[:, 1], tg[:, 2], "o", color="C3", ms=4, zorder=3, label="targets")
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("horizontal: world y [m] (robot's right)")
    ax.set_ylabel("vertical: world z [m]")


def make_figures(out: Path, run: int = 0) -> list[Path]:
    """``figures/asterisk.png`` and ``figures/curve.png`` of run ``run``; returns the paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import yaml

    run_dir = Path(out) / "runs" / f"{run:03d}"
    if not (run_dir / "curve.csv").is_file() or not (run_dir / "result.json").is_file():
        return []   # no run, or one that did not finish (interrupted): nothing to draw
    # a folder written before the DESIGN.md sections (perception.mode) draws the same
    sc = upgrade(yaml.safe_load((Path(out) / "scenario.yaml").read_text()))
    seen = sc["task_space"]["perception"]
    curve = read_curve(run_dir / "curve.csv")
    fig_dir = Path(out) / "figures"
    paths = []
    steps = [int(s) for s in curve["train_step"]]
    ae = dict(zip(steps, curve["ae_deg"], strict=True))
    if (run_dir / "asterisk.npz").is_file():
        data = dict(np.load(run_dir / "asterisk.npz"))
        picked = [s for s in pick_phases(steps, ae) if f"t{s}_ball_W" in data]
        fig, axes = plt.subplots(1, len(picked), figsize=(3.6 * len(picked), 3.8),
                                 squeeze=False)
        for ax, s in zip(axes[0], picked, strict=True):
            i = steps.index(s)
            plot_asterisk(ax, data, s, sc["asterisk"]["radius"], sc["asterisk"]["rays"],
                          f"t = {s} steps: GR {curve['gr'][i]:.0f}%, PE {curve['pe'][i]:.0f}%,"
                          f"\nAE {curve['ae_deg'][i]:.1f} deg, {int(curve['n_rfs'][i])} RFs")
        axes[0][0].legend(fontsize=7, loc="lower left")
        fig.suptitle(f"{sc['name']} ({seen} perception): asterisk, "
                     "learning off (thesis Fig. 9.6)", fontsize=10, y=1.06)
        path = fig_dir / "asterisk.png"
        save_figure(fig, path)
        plt.close(fig)
        paths.append(path)
    fig, ax = plt.subplots(figsize=(6.5, 3.8))
    x = curve["train_step"] / 1000.0
    for key, label in (("gr", "GR %"), ("pe", "PE %"), ("ae_deg", "AE deg"),
                       ("steps", "steps")):
        ax.plot(x, curve[key], marker="o", ms=3, label=label)
    ax.set_xlabel("training steps (1000s)")
    ax.set_ylim(0, max(105.0, float(np.nanmax(curve["steps"])) + 5))
    ax2 = ax.twinx()
    ax2.plot(x, curve["n_rfs"], color="0.4", ls="--", label="RFs")
    ax2.set_ylabel("RFs")
    lines = ax.get_legend_handles_labels()
    lines2 = ax2.get_legend_handles_labels()
    ax.legend(lines[0] + lines2[0], lines[1] + lines2[1], fontsize=8, loc="center right")
    ax.set_title(f"{sc['name']} ({seen} perception): asterisk tests "
                 "(thesis Fig. 9.5)", fontsize=10)
    path = fig_dir / "curve.png"
    save_figure(fig, path)
    plt.close(fig)
    paths.append(path)
    return paths


def main(argv: list[str] | None = None) -> None:
    """Command line."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("results", type=Path)
    ap.add_argument("--run", type=int, default=0)
    args = ap.parse_args(argv)
    for path in make_figures(args.results, args.run):
        print(path)


if __name__ == "__main__":
    main()
