"""The results folder of DESIGN.md: scenario.yaml, summary.json, runs/NNN/{curve.csv, model.npz}."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path
from typing import Any

import numpy as np

from kinlearn.errors import ConfigError
from kinlearn.experiment.protocol import CURVE_FIELDS
from kinlearn.learning.persistence import atomic_write_bytes

STATS = ("median", "q25", "q75", "min", "max")
"""The statistics over the runs that summary.json holds, each ``{metric: value}``."""

METRICS = ("gr", "pe", "ae_deg", "steps", "n_rfs", "jac_err", "dir_err_deg", "pe_cart",
           "ae_cart_deg")


def run_dir(out: Path, index: int) -> Path:
    """Folder of run ``index``."""
    return out / "runs" / f"{index:03d}"


def write_curve(path: Path, curve: list[dict[str, Any]]) -> None:
    """curve.csv: one row per test phase."""
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(CURVE_FIELDS), extrasaction="ignore",
                       lineterminator="\n")
    w.writeheader()
    for row in curve:
        w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in row.items()})
    atomic_write_bytes(path, buf.getvalue().encode())


def read_curve(path: Path) -> dict[str, np.ndarray]:
    """curve.csv as columns of floats.

    Raises:
        ConfigError: a file that is not UTF-8 CSV, or a row with a missing, extra or
            non-numeric value (the message names the file, line, column and value).
    """
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            reader = csv.DictReader(fh)
            rows = [(reader.line_num, r) for r in reader]
            header = reader.fieldnames or CURVE_FIELDS   # (an empty file has no header)
    except (UnicodeDecodeError, csv.Error) as exc:
        raise ConfigError(f"{path}: unreadable curve ({exc})", source=str(path),
                          field="curve.csv", expected="a curve.csv written by `kinlearn run`"
                          ) from exc
    columns: dict[str, list[float]] = {k: [] for k in header}
    for line, row in rows:
        if None in row:   # DictReader keeps the values beyond the header under None
            raise ConfigError(f"{path}: line {line} has more values than the header's "
                              f"{len(columns)} columns", source=str(path), field=f"line {line}",
                              value=row[None], expected=f"{len(columns)} values")
        for k, text in row.items():
            if text is None:   # a row shorter than the header
                raise ConfigError(f"{path}: line {line} has no value for column {k!r}",
                                  source=str(path), field=k, value=None, expected="a number")
            try:
                columns[k].append(float(text))
            except ValueError:
                raise ConfigError(f"{path}: line {line}, column {k!r} = {text!r}; expected a "
                                  "number", source=str(path), field=k, value=text,
                                  expected="a number") from None
    return {k: np.array(v) for k, v in columns.items()}


def write_json(path: Path, data: Any) -> None:
    """Atomic JSON file."""
    atomic_write_bytes(path, (json.dumps(data, indent=2, default=float) + "\n").encode())


def completed_runs(out: Path) -> dict[int, dict[str, Any]]:
    """Runs whose result.json exists (written last, so the run is complete) and holds a run.

    A result.json that is not a run's record (unreadable, or without its seed and final
    metrics) does not count: that run is run again.
    """
    done = {}
    for res in sorted((out / "runs").glob("*/result.json")):
        try:
            index, data = int(res.parent.name), json.loads(res.read_text())
        except (ValueError, OSError):
            continue
        if isinstance(data, dict) and "seed" in data and isinstance(data.get("final"), dict):
            done[index] = data
    return done


def summarized_runs(summary: dict[str, Any]) -> list[int] | None:
    """Run indices a summary covers (None for a summary written before it recorded them).

    Raises:
        ValueError: ``summary`` is not of summary.json's form (a mapping whose ``runs`` is a
            list of mappings).
    """
    runs = summary.get("runs", []) if isinstance(summary, dict) else None
    if not isinstance(runs, list) or not all(isinstance(r, dict) for r in runs):
        raise ValueError("not a summary.json: expected a mapping with a list of runs")
    if not all("index" in r for r in runs):
        return None
    return [int(r["index"]) for r in runs]


def read_summary(folder: Path) -> dict[str, Any]:
    """A results folder's summary.json, checked to be of its form.

    Raises:
        ConfigError: no summary.json, or one that is unreadable or not of summary.json's form
            (a mapping whose ``runs`` are mappings with a seed and final metrics).
    """
    path = folder / "summary.json"
    if not path.is_file():
        raise ConfigError(f"{folder}: not a results folder (no summary.json)", source=str(folder),
                          field="results", value=str(folder),
                          expected="a folder written by `kinlearn run`")
    try:
        summary = json.loads(path.read_text())
        runs = summary.get("runs") if isinstance(summary, dict) else None
        if not isinstance(runs, list) or not all(isinstance(r, dict) for r in runs):
            raise ValueError("not a summary.json: expected a mapping with a list of runs")
        if not all("seed" in r and isinstance(r.get("final"), dict) for r in runs):
            raise ValueError("a run without its seed or final metrics")
    except (OSError, ValueError) as exc:
        raise ConfigError(f"{path}: unreadable summary ({exc})", source=str(path),
                          field="summary.json") from exc
    _check_summary_values(path, summary)
    return summary


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _check_summary_values(path: Path, summary: dict[str, Any]) -> None:
    """Raise ConfigError naming the first field of summary.json of the wrong type.

    The fields checked are those the commands read: each run's seed and index (integers) and
    final metrics, and the statistics over the runs (numbers; NaN is one).
    """
    def bad(field: str, value: Any, expected: str) -> ConfigError:
        shown = json.dumps(value)   # as the file spells it (null, "x", [1])
        return ConfigError(f"{path}: {field} = {shown}; expected {expected}", source=str(path),
                           field=field, value=value, expected=expected)

    for i, run in enumerate(summary["runs"]):
        for key in ("seed", "index"):
            if key in run and not (isinstance(run[key], int) and not isinstance(run[key], bool)):
                raise bad(f"runs[{i}].{key}", run[key], "an integer")
        for m in METRICS:
            if m in run["final"] and not _is_number(run["final"][m]):
                raise bad(f"runs[{i}].final.{m}", run["final"][m], "a number")
    for stat in STATS:
        if stat not in summary:
            continue
        if not isinstance(summary[stat], dict):
            raise bad(stat, summary[stat], "a mapping of metric to number")
        for m, value in summary[stat].items():
            if not _is_number(value):
                raise bad(f"{stat}.{m}", value, "a number")


def summarized_curves(folder: Path, summary: dict[str, Any]) -> list[dict[str, np.ndarray]]:
    """The non-empty curve.csv of the runs ``summary`` covers (all on disk for an older one)."""
    covered = summarized_runs(summary)
    paths = ([run_dir(folder, i) / "curve.csv" for i in covered] if covered is not None
             else sorted((folder / "runs").glob("*/curve.csv")))
    curves = [read_curve(p) for p in paths if p.is_file()]
    return [c for c in curves if len(c.get("train_step", [])) > 0]


def summarize(scenario_name: str, results: list[dict[str, Any]]) -> dict[str, Any]:
    """summary.json: per run seed (and run index) + final metrics; median, q25, q75, min, max."""
    runs = [{"seed": r["seed"], **({"index": r["index"]} if "index" in r else {}),
             "final": {m: r["final"][m] for m in METRICS if m in r["final"]}}
            for r in results]
    out: dict[str, Any] = {"scenario": scenario_name, "runs": runs}
    for stat, fn in (("median", np.median), ("q25", lambda a: np.percentile(a, 25)),
                     ("q75", lambda a: np.percentile(a, 75)), ("min", np.min), ("max", np.max)):
        out[stat] = {m: float(fn([r["final"][m] for r in runs])) for m in METRICS
                     if runs and all(m in r["final"] for r in runs)}
    return out
