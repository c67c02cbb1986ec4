"""``kinlearn compare DIR DIR ...``: results folders side by side (table, paired runs, curves).

Learners are compared on the same protocol: each folder's final metrics (median and
quartiles over the runs its summary.json covers), how many runs of the same seed beat the
first folder's (the reference), and one figure with every folder's median learning curve
and its q25-q75 band (thesis Figs. 8.7-8.9 on one set of axes).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from kinlearn.errors import ConfigError
from kinlearn.experiment.results import METRICS, STATS, read_summary, summarized_curves

#: metrics where a lower value is better (for the paired counts)
LOWER_IS_BETTER = ("ae_deg", "steps", "jac_err", "dir_err_deg", "ae_cart_deg")
CURVE_METRICS = ("gr", "pe", "ae_deg", "steps", "n_rfs", "jac_err")




def _summary(folder: Path) -> dict[str, Any]:
    summary = read_summary(folder)
    if not summary["runs"]:
        path = folder / "summary.json"
        raise ConfigError(f"{path}: no finished run to compare", source=str(path), field="runs")
    return summary


def compare(folders: Sequence[str | Path], labels: Sequence[str] | None = None
            ) -> dict[str, Any]:
    """Final metrics of each folder, and runs paired by seed against the first one.

    Args:
        folders: results folders of ``kinlearn run`` (two or more; the first is the reference).
        labels: a name per folder (default: the folder names).

    Returns:
        ``{"labels", "folders", "final": {label: {metric: spread}}, "runs": {label: n},
        "paired": {label: {"seeds": n, metric: runs better than the reference}},
        "protocol_differences", "setup_differences"}`` (the last two: notes on the folders
        whose protocol, robot or task space differ from the reference's); a metric is left out
        where a folder's runs do not all have it.

    Raises:
        ConfigError: fewer than two folders, labels of another count or repeated, a folder
            that is not a results folder, folders of different experiments (arm, iCub).
    """
    paths = [Path(f) for f in folders]
    if len(paths) < 2:
        raise ConfigError("compare needs two or more results folders", source="<command line>",
                          field="results", value=[str(p) for p in paths],
                          expected="DIR DIR [DIR ...]")
    names = list(labels) if labels else [p.name for p in paths]
    if len(names) != len(paths) or len(set(names)) != len(names):
        raise ConfigError(f"--label: {names} for {len(paths)} folders; expected one distinct "
                          "label per folder", source="<command line>", field="--label",
                          value=names, expected=f"{len(paths)} distinct labels")
    scenarios = _scenarios(names, paths)
    _refuse_other_experiments(names, paths, scenarios)
    summaries = {n: _summary(p) for n, p in zip(names, paths)}
    # summary.json holds these statistics over its runs (for the metrics all runs have)
    final = {name: {m: {stat: s[stat][m] for stat in STATS} for m in METRICS
                    if all(m in s.get(stat, {}) for stat in STATS)}
             for name, s in summaries.items()}
    ref = names[0]
    ref_by_seed = {r["seed"]: r["final"] for r in summaries[ref]["runs"]}
    paired: dict[str, dict[str, int]] = {}
    for name in names[1:]:
        pairs = [(ref_by_seed[r["seed"]], r["final"]) for r in summaries[name]["runs"]
                 if r["seed"] in ref_by_seed]
        counts = {"seeds": len(pairs)}
        for m in METRICS:
            if pairs and all(m in a and m in b for a, b in pairs):
                lower = m in LOWER_IS_BETTER
                counts[m] = sum(1 for a, b in pairs if (b[m] < a[m] if lower else b[m] > a[m]))
        paired[name] = counts
    return {"labels": names, "folders": [str(p) for p in paths], "reference": ref,
            "final": final, "runs": {n: len(s["runs"]) for n, s in summaries.items()},
            "paired": paired, "protocol_differences": _protocol_differences(names, scenarios),
            "setup_differences": _setup_differences(names, scenarios)}


#: protocol fields that make final metrics of two folders incomparable when they differ
PROTOCOL_FIELDS = ("test_seed", "test_tasks", "train_steps", "goal_threshold", "step_limit",
                   "task_distance")


def _scenarios(names: list[str], paths: list[Path]) -> dict[str, dict[str, Any]]:
    """Each folder's scenario.yaml as a mapping ({} where there is none or it is unreadable)."""
    from kinlearn.scenario import read_yaml

    out = {}
    for name, path in zip(names, paths):
        scenario = path / "scenario.yaml"
        try:
            data = read_yaml(scenario) if scenario.is_file() else {}
        except ConfigError:
            data = {}
        out[name] = data
    return out


def _section(data: dict[str, Any], key: str) -> dict[str, Any]:
    value = data.get(key)
    return value if isinstance(value, dict) else {}


ARM = "the arm protocol"
"""What a scenario without an ``experiment`` key runs (``kinlearn run`` of an arm scenario)."""


def _experiment(data: dict[str, Any]) -> str | None:
    """The experiment a folder ran: its ``experiment`` key, ARM, or None (no scenario.yaml)."""
    return str(data["experiment"]) if "experiment" in data else (ARM if data else None)


def _refuse_other_experiments(names: list[str], paths: list[Path],
                              scenarios: dict[str, dict[str, Any]]) -> None:
    """Refuse folders of different experiments (the arm protocol, iCub visual servoing).

    Their metrics share names but not meaning (other robots, tasks, tests and test phases), so
    neither the table nor the runs paired by seed would compare anything.

    Raises:
        ConfigError: naming both folders and their experiments.
    """
    ref = _experiment(scenarios[names[0]])
    for name, path in zip(names[1:], paths[1:]):
        theirs = _experiment(scenarios[name])
        if ref is not None and theirs is not None and theirs != ref:
            raise ConfigError(f"{path}: results of {theirs!r}, but {paths[0]} holds {ref!r}; "
                              "compare pairs folders of one experiment (their metrics measure "
                              "different tasks otherwise)", source=str(path / "scenario.yaml"),
                              field="experiment", value=theirs, expected=ref)


def _robot(data: dict[str, Any]) -> str | None:
    """The robot of a scenario as text: its URDF or catalog name, and its own chain if any."""
    robot = _section(data, "robot")
    urdf = robot.get("urdf")
    what = str(Path(urdf).resolve()) if urdf else robot.get("name")   # old folders: relative
    if what is None:
        return None
    chain = [f"{k} {robot[k]!r}" for k in ("joints", "ee_frame") if robot.get(k) is not None]
    return str(what) + (f" ({', '.join(chain)})" if chain and not robot.get("urdf") else "")


def _task_space(data: dict[str, Any]) -> str | None:
    """The task space of a scenario as text (with the viewpoint of an egocentric one)."""
    ts = _section(data, "task_space")
    kind = ts.get("kind")
    if kind == "egocentric" and ts.get("viewpoint") is not None:
        unit = ts.get("distance_unit", 1.0)
        return f"egocentric, viewpoint {ts['viewpoint']}" + (
            "" if unit in (None, 1.0) else f", distance in units of {unit} m")
    return None if kind is None else str(kind)


def _setup_differences(names: list[str], scenarios: dict[str, dict[str, Any]]) -> list[str]:
    """'label: robot X (reference L: Y)' where a folder's robot or task space differs.

    Such folders measure other tasks (another robot) or their metrics in other coordinates
    (ae_deg, pe of another task space): the paired runs are not like for like.
    """
    ref = scenarios[names[0]]
    out = []
    for name in names[1:]:
        for what, of in (("robot", _robot), ("task space", _task_space)):
            a, b = of(ref), of(scenarios[name])
            if a is not None and b is not None and a != b:
                out.append(f"{name}: {what} {b} (reference {names[0]}: {a})")
    return out


def _protocol_differences(names: list[str], scenarios: dict[str, dict[str, Any]]) -> list[str]:
    """'label: protocol.F = a (reference: b)' for every protocol field that differs."""
    protocols = {name: _section(data, "protocol") for name, data in scenarios.items()}
    ref = protocols[names[0]]
    out = []
    for name in names[1:]:
        for key in PROTOCOL_FIELDS:
            a, b = ref.get(key), protocols[name].get(key)
            if a is not None and b is not None and a != b:
                out.append(f"{name}: protocol.{key} = {b!r} (reference {names[0]}: {a!r})")
    return out


def table(report: dict[str, Any]) -> str:
    """The report as a Markdown table: median [q25-q75] per metric, paired counts below."""
    metrics = [m for m in METRICS if all(m in report["final"][n] for n in report["labels"])]
    lines = ["| folder | runs | " + " | ".join(metrics) + " |",
             "|---|---|" + "---|" * len(metrics)]
    for name in report["labels"]:
        cells = []
        for m in metrics:
            s = report["final"][name][m]
            cells.append(f"{s['median']:.4g} [{s['q25']:.4g}-{s['q75']:.4g}]")
        lines.append(f"| {name} | {report['runs'][name]} | " + " | ".join(cells) + " |")
    for name, counts in report["paired"].items():
        better = ", ".join(f"{m} {counts[m]}" for m in metrics if m in counts and m != "n_rfs")
        lines.append(f"\n{name} against {report['reference']}, runs of the same seed "
                     f"({counts['seeds']}): better in {better}")
    for line in report.get("setup_differences", []):
        lines.append(f"\nnote: the robots or task spaces differ, the metrics measure other "
                     f"tasks or coordinates and the paired runs are not like for like: {line}")
    for line in report.get("protocol_differences", []):
        lines.append(f"\nnote: the protocols differ, the figures are not like for like: {line}")
    return "\n".join(lines)


def plot_compare(report: dict[str, Any], path: str | Path) -> Path:
    """Median curves and q25-q75 bands of every folder, one panel per metric."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from kinlearn.experiment.report import LABELS, save_figure

    fig, axes = plt.subplots(2, 3, figsize=(13, 6.5))
    for k, (name, folder) in enumerate(zip(report["labels"], report["folders"])):
        curves = summarized_curves(Path(folder), _summary(Path(folder)))
        if not curves:
            continue
        n = min(len(c["train_step"]) for c in curves)
        x = curves[0]["train_step"][:n] / 1000.0
        for ax, m in zip(axes.ravel(), CURVE_METRICS):
            if not all(m in c for c in curves):
                continue
            Y = np.array([c[m][:n] for c in curves])
            med = np.median(Y, 0)
            style = {"marker": "o"} if n == 1 else {}
            ax.plot(x, med, color=f"C{k}", lw=1.5, label=f"{name} ({len(curves)})", **style)
            if n > 1:
                ax.fill_between(x, np.percentile(Y, 25, 0), np.percentile(Y, 75, 0),
                                color=f"C{k}", alpha=0.2)
    for ax, m in zip(axes.ravel(), CURVE_METRICS):
        ax.set_ylabel(LABELS[m], fontsize=9)
        ax.set_xlabel("training steps [k]", fontsize=9)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("median and q25-q75 over the runs of each folder (cf. thesis Figs. 8.7-8.9)",
                 fontsize=10)
    fig.tight_layout()
    out = Path(path)
    save_figure(fig, out)
    plt.close(fig)
    return out
