"""The results folder of DESIGN.md: scenario.yaml, summary.json, runs/NNN/{curve.csv, model.npz}."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path
from typing import Any

import numpy as np

from kinlearn.experiment.protocol import CURVE_FIELDS
from kinlearn.learning.persistence import atomic_write_bytes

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
    """curve.csv as columns of floats."""
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    return {k: np.array([float(r[k]) for r in rows]) for k in (rows[0] if rows else CURVE_FIELDS)}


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
    from kinlearn.errors import ConfigError

    path = folder / "summary.json"
    if not path.is_file():
        raise ConfigError(f"{folder}: not a results folder (no summary.json)", source=str(folder),
                          field="results", value=str(folder),
                          expected="a folder written by `kinlearn run`")
    try:
        summary = json.loads(path.read_text())
        summarized_runs(summary)  # checks the form of the run list
        if not all("seed" in r and isinstance(r.get("final"), dict) for r in summary["runs"]):
            raise ValueError("a run without its seed or final metrics")
    except (OSError, ValueError, KeyError) as exc:
        raise ConfigError(f"{path}: unreadable summary ({exc})", source=str(path),
                          field="summary.json") from exc
    return summary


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
