"""Results of ``kinlearn bench fa``'s curves protocol: summaries and joined runs."""

from __future__ import annotations

import json
import statistics
from collections.abc import Sequence
from typing import Any

from kinlearn.errors import ConfigError


def spread(values: Sequence[float]) -> dict[str, float] | None:
    """Median, min and max of the values (None for none)."""
    vals = [float(v) for v in values]
    if not vals:
        return None
    return {"median": statistics.median(vals), "min": min(vals), "max": max(vals)}


def reached_at(curve: Sequence[dict[str, Any]], key: str, target: float) -> int | None:
    """The first evaluation iteration whose ``key`` error is below ``target``."""
    for row in curve:
        if key in row and row[key] < target:
            return int(row["iteration"])
    return None


def summarize_variant(runs: Sequence[dict[str, Any]], target: float, measure: str,
                      checkpoints: Sequence[int]) -> dict[str, Any]:
    """Median/min/max curves, reach iterations and counts over the runs of one variant."""
    key = f"{measure}_error"
    iters = [row["iteration"] for row in runs[0]["curve"]]
    curves: dict[str, list[dict[str, float] | None]] = {}
    for field in ("train_error", "test_error", "n_rfs"):
        if field not in runs[0]["curve"][0]:
            continue
        curves[field] = [spread([r["curve"][i][field] for r in runs]) for i in range(len(iters))]
    reach = {m: [reached_at(r["curve"], f"{m}_error", target) for r in runs]
             for m in ("train", "test") if f"{m}_error" in runs[0]["curve"][0]}
    hits = reach.get(measure, [None] * len(runs))
    final = runs[0]["curve"][-1]
    return {
        "runs": len(runs),
        "measure": key,
        "reached_at": hits,
        "reached": {str(c): sum(1 for h in hits if h is not None and h <= c)
                    for c in checkpoints},
        "reached_at_stats": spread([h for h in hits if h is not None]),
        "reached_at_other_measure": {m: v for m, v in reach.items() if m != measure},
        "final": {f: spread([r["curve"][-1][f] for r in runs]) for f in final
                  if f != "iteration"},
        "samples_per_s": spread([r["samples_per_s"] for r in runs]),
        "samples_per_s_cpu": spread([r["samples_per_s_cpu"] for r in runs]),
        **({"model_bytes": spread([r["model_bytes"] for r in runs])}
           if all("model_bytes" in r for r in runs) else {}),
        "iterations": iters,
        "curves": curves,
    }


_JSON_TYPES = ((bool, "boolean"), (int, "number"), (float, "number"), (str, "string"),
               (list, "array"), (dict, "object"), (type(None), "null"))


def _json_type(value: Any) -> str:
    return next(name for t, name in _JSON_TYPES if isinstance(value, t))


def check_curves_result(name: str, result: Any) -> None:
    """Check that ``result`` (read from the file ``name``) is a curves result of ``bench fa``.

    Raises:
        ConfigError: naming the file, the field, its value and what was expected.
    """
    def bad(field: str, value: Any, expected: str) -> ConfigError:
        shown = json.dumps(value, default=repr)   # as the file spells it, shortened
        shown = shown if len(shown) <= 60 else shown[:57] + "..."
        return ConfigError(f"--from-json: {name}: {field} = {shown}; expected {expected}",
                           source=name, field=field, value=value, expected=expected)

    if not isinstance(result, dict):
        expected = "a JSON object written by `kinlearn bench fa --json` (protocol curves)"
        raise ConfigError(f"--from-json: {name}: a JSON {_json_type(result)}; expected "
                          f"{expected}", source=name, field="", value=result, expected=expected)
    if result.get("protocol") != "curves":
        raise bad("protocol", result.get("protocol"), "\"curves\" (only results of the curves "
                  "protocol can be merged)")
    checkpoints = result.get("reach_checkpoints")
    if not isinstance(checkpoints, list) or not all(
            isinstance(c, int) and not isinstance(c, bool) for c in checkpoints):
        raise bad("reach_checkpoints", checkpoints, "a list of iterations")
    variants = result.get("variants")
    if not isinstance(variants, dict) or not variants:
        raise bad("variants", variants, "a mapping of label to variant")
    for label, v in variants.items():
        if not isinstance(v, dict) or not isinstance(v.get("params"), dict):
            raise bad(f"variants.{label}", v, "a variant with its params")
        rows = v.get("per_run")
        if not isinstance(rows, list) or not rows or not all(
                isinstance(r, dict) and isinstance(r.get("seed"), int)
                and isinstance(r.get("curve"), list) and r["curve"] for r in rows):
            raise bad(f"variants.{label}.per_run", rows, "a list of runs, each with its seed "
                      "and curve")


_JOIN_KEYS = ("learner", "function", "dims", "iterations", "eval_every", "test_points",
              "target", "measure", "noise")


def merge_results(results: Sequence[dict[str, Any]], names: Sequence[str]) -> dict[str, Any]:
    """One curves result holding the variants of several; labels name what differs.

    Variants with the same learner parameters are one variant: their runs (other seeds,
    e.g. run by two invocations side by side, or the finished runs of an interrupted one)
    are joined and summarized again. The files must share the protocol (function,
    dimension, iterations, evaluation interval, test set, target, noise); a seed that
    occurs twice in one variant is an error, since the joined runs must be independent.
    """
    if not results:
        raise ConfigError("--from-json merges results of the curves protocol only",
                          field="from_json", expected="JSON written by the curves protocol")
    for name, r in zip(names, results, strict=True):
        check_curves_result(name, r)
    first = results[0]
    for name, r in zip(names, results):
        for key in _JOIN_KEYS:
            if r.get(key) != first.get(key):
                raise ConfigError(f"--from-json: {name} has {key} = {r.get(key)!r}, but "
                                  f"{names[0]} has {first.get(key)!r}; only runs of one "
                                  "protocol can be merged", source=name, field=key,
                                  value=r.get(key), expected=repr(first.get(key)))
    groups: dict[str, dict[str, Any]] = {}
    for name, r in zip(names, results):
        for label, v in r["variants"].items():
            g = groups.setdefault(repr(sorted(v["params"].items())),
                                  {"params": v["params"], "rows": [], "sources": [],
                                   "label": label})
            seen = {row["seed"] for row in g["rows"]}
            for row in v["per_run"]:
                if row["seed"] in seen:
                    raise ConfigError(f"--from-json: seed {row['seed']} of variant {label!r} "
                                      f"is in {name} and in {', '.join(g['sources'])}; "
                                      "joined runs must have distinct seeds", source=name,
                                      field="seeds", value=row["seed"],
                                      expected="each seed once per variant")
                seen.add(row["seed"])
            g["rows"].extend(v["per_run"])
            g["sources"].append(name)
    keys = sorted({k for g in groups.values() for k in g["params"]})
    differing = [k for k in keys
                 if len({repr(g["params"].get(k)) for g in groups.values()}) > 1]
    merged = {k: v for k, v in first.items() if k not in ("variants", "complete")}
    checkpoints = sorted({int(c) for r in results for c in r["reach_checkpoints"]})
    merged["reach_checkpoints"] = checkpoints
    merged["variants"] = {}
    for g in groups.values():
        rows = sorted(g["rows"], key=lambda row: row["seed"])
        label = ",".join(f"{k}={g['params'][k]}" for k in differing if k in g["params"])
        if not label:
            label = g["label"] if len(groups) == 1 else f"{g['sources'][0]}:{g['label']}"
        try:
            summary = summarize_variant(rows, first["target"], first["measure"], checkpoints)
        except (KeyError, TypeError, IndexError, ValueError) as exc:
            raise ConfigError(f"--from-json: the runs of variant {g['label']!r} in "
                              f"{', '.join(g['sources'])} are not those of `kinlearn bench fa "
                              f"--json` ({type(exc).__name__}: {exc})", source=g["sources"][0],
                              field=f"variants.{g['label']}.per_run",
                              expected="runs written by `kinlearn bench fa --json`") from exc
        merged["variants"][label] = {
            "params": g["params"], "seeds": [row["seed"] for row in rows],
            "joined_from": g["sources"], **summary, "per_run": rows}
    merged["runs"] = max(v["runs"] for v in merged["variants"].values())
    merged["seeds"] = sorted({s for v in merged["variants"].values() for s in v["seeds"]})
    merged["complete"] = all(r.get("complete", True) for r in results)
    merged["merged_from"] = list(names)
    return merged
