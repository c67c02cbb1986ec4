"""Figures (thesis Fig. 8.5 box plots, Fig. 8.7 learning curves) and report.html."""

from __future__ import annotations

import argparse
import html
import io
import json
from pathlib import Path
from typing import Any

import numpy as np

from kinlearn.errors import ConfigError
from kinlearn.experiment.results import STATS, read_summary, summarized_curves
from kinlearn.learning.persistence import atomic_write_bytes

LABELS = {"gr": "goals reached [%]", "pe": "path efficiency [%]", "ae_deg": "angular error [deg]",
          "steps": "steps per task", "n_rfs": "receptive fields", "jac_err": "Jacobian error",
          "dir_err_deg": "direction error of J's inverse [deg]",
          "train_gr": "online GR (training) [%]",
          "pe_cart": "path efficiency, hand's path [%]",
          "ae_cart_deg": "angular error, hand's path [deg]"}


BOX_METRICS = ("gr", "pe", "ae_deg", "steps")
"""The metrics of final_boxplots.png, which every run of summary.json must have."""


def curve_panels(curves: list[dict[str, np.ndarray]]) -> list[str]:
    """The columns learning_curves.png draws.

    Those every curve has (older folders lack some), and the hand-path pair only where it
    differs from the task space's own (not in a Cartesian run, where the two are equal).
    """
    keys = [k for k in ("gr", "pe", "ae_deg", "steps", "jac_err", "dir_err_deg", "n_rfs",
                        "train_gr") if all(k in c for c in curves)]
    keys += [k for k, own in (("pe_cart", "pe"), ("ae_cart_deg", "ae_deg"))
             if all(k in c for c in curves)
             and any(not np.array_equal(c[k], c[own]) for c in curves)]
    return keys


def save_figure(fig, path: Path, dpi: int = 110,  # noqa: ANN001 - a matplotlib Figure
                bbox: str | None = "tight") -> None:
    """Write ``fig`` as a PNG atomically (rendered in memory, then written and renamed)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches=bbox)
    atomic_write_bytes(path, buf.getvalue())



def make_figures(out: Path) -> list[Path]:
    """Write figures/final_boxplots.png and figures/learning_curves.png for a results folder."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    summary = read_summary(out)
    name = summary["scenario"]
    figs = out / "figures"
    figs.mkdir(exist_ok=True)
    written = []
    runs = summary["runs"]
    fig, axes = plt.subplots(1, 4, figsize=(11, 3.4))
    for ax, m in zip(axes, BOX_METRICS):
        vals = [r["final"][m] for r in runs]
        ax.boxplot(vals, whis=(0, 100))
        ax.set_title(LABELS[m], fontsize=9)
        ax.set_xticks([])
        ax.tick_params(labelsize=8)
    plural = "run" if len(runs) == 1 else "runs"
    fig.suptitle(f"{name}: final offline performance over {len(runs)} {plural} "
                 "(cf. thesis Fig. 8.5)", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    save_figure(fig, figs / "final_boxplots.png")
    plt.close(fig)
    written.append(figs / "final_boxplots.png")

    curves = summarized_curves(out, summary)  # the summary's runs (--runs N can cover fewer)
    if curves:
        n = min(len(c["train_step"]) for c in curves)
        x = curves[0]["train_step"][:n] / 1000.0
        keys = curve_panels(curves)
        cols = -(-len(keys) // 2)
        fig, axes = plt.subplots(2, cols, figsize=(4 * cols, 6), squeeze=False)
        for ax in axes.ravel()[len(keys):]:
            ax.set_visible(False)
        for ax, m in zip(axes.ravel(), keys):
            Y = np.array([c[m][:n] for c in curves])
            ax.fill_between(x, Y.min(0), Y.max(0), alpha=0.25, label="min-max")
            ax.plot(x, np.median(Y, 0), lw=1.5, label="median")
            ax.set_ylabel(LABELS[m], fontsize=9)
            ax.set_xlabel("training steps [k]", fontsize=9)
            ax.grid(alpha=0.3)
        axes[0, 0].legend(fontsize=8)
        fig.suptitle(f"{name}: offline test every phase, {len(curves)} "
                     f"{'run' if len(curves) == 1 else 'runs'} (cf. thesis Fig. 8.7-8.9)",
                     fontsize=10)
        fig.tight_layout()
        save_figure(fig, figs / "learning_curves.png")
        plt.close(fig)
        written.append(figs / "learning_curves.png")
    return written


def write_report(out: Path) -> Path:
    """report.html: the summary table and the figures."""
    summary = read_summary(out)
    rows = "".join(
        f"<tr><td>{m}</td>" + "".join(f"<td>{summary[s][m]:.4g}</td>"
                                      for s in STATS) + "</tr>"
        for m in summary["median"])
    imgs = "".join(f'<p><img src="figures/{p.name}"></p>'
                   for p in sorted((out / "figures").glob("*.png")))
    page = (f"<html><head><meta charset='utf-8'><title>{html.escape(summary['scenario'])}</title>"
            f"</head><body><h1>{html.escape(summary['scenario'])}</h1><table border=1>"
            "<tr><th>metric</th><th>median</th><th>q25</th><th>q75</th><th>min</th><th>max</th>"
            f"</tr>{rows}</table><p>{len(summary['runs'])} runs</p>{imgs}</body></html>")
    atomic_write_bytes(out / "report.html", page.encode())
    return out / "report.html"


def check_report_fields(path: Path, summary: dict[str, Any]) -> None:
    """Check that summary.json (read by ``read_summary``) has what the report draws.

    Raises:
        ConfigError: naming ``path``, the missing or malformed field and what was expected.
    """
    def bad(message: str, field: str, value: Any, expected: str) -> ConfigError:
        return ConfigError(f"{path}: {message}", source=str(path), field=field, value=value,
                           expected=expected)

    if not isinstance(summary.get("scenario"), str):
        raise bad(f"scenario = {json.dumps(summary.get('scenario'))}; expected the scenario's "
                  "name",
                  "scenario", summary.get("scenario"), "a string")
    for i, run in enumerate(summary["runs"]):
        missing = [m for m in BOX_METRICS if m not in run["final"]]
        if missing:
            raise bad(f"runs[{i}].final has no {missing[0]!r}", f"runs[{i}].final.{missing[0]}",
                      None, f"the final metrics {', '.join(BOX_METRICS)}")
    for stat in STATS:
        if stat not in summary:
            raise bad(f"no {stat!r} statistics", stat, None, "a mapping of metric to number")
        missing = sorted(set(summary["median"]) - set(summary[stat]))
        if missing:
            raise bad(f"{stat} has no {missing[0]!r} (median has it)", f"{stat}.{missing[0]}",
                      None, "a number")


def report_command(args: argparse.Namespace) -> int:
    """``kinlearn report RESULTS_DIR``."""
    out = Path(args.results)
    if not (out / "summary.json").is_file():
        raise ConfigError(f"{out}: not a results folder (no summary.json)", source=str(out),
                          field="results", value=str(out), expected="a `kinlearn run` folder")
    try:
        check_report_fields(out / "summary.json", read_summary(out))
        make_figures(out)   # reads summary.json and the runs' curve.csv, naming a corrupt one
        path = write_report(out)
    except ConfigError as exc:
        raise ConfigError(f"{out}: a corrupt results file: {exc}", source=exc.source,
                          field=exc.field, value=exc.value, expected=exc.expected) from exc
    print(path)
    return 0
