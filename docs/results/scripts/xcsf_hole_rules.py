"""Jacobian error in XCSF's holes for several answers there, against RBFN's at the same postures.

python docs/results/scripts/xcsf_hole_rules.py XCSF_DIR RBFN_DIR TEST_SEED OUT.json

Replays every saved XCSF model's tasks of the test set TEST_SEED as learned (learning off, the
run's test controller), keeps the postures in its holes (no RF with the control experience
matches: xcsf_holes.py) and there compares with Pinocchio's Jacobian (relative Frobenius error
and the direction error of the inverse, kinlearn.jacobian_metrics; medians per model, then over
the models) the answers of these rules, each over the experienced RFs:
- ``nearest``: the single nearest RF by ellipsoidal distance d^2 (the spec; the shipped query);
- ``hole_k K``: the nearest up to K micro-classifiers, fitness-weighted (plugin ``hole_k``);
- ``centre kernel s``: fitness * exp(-|x - c|^2 / s^2) on the centres c (plugin ``hole_sigma``);
- ``d2 kernel s``: fitness * exp(-d^2 / s) on the ellipsoidal distance;
and the paired RBFN model (same seed) at the same postures. Reads the population through the
plugin's object (as xcsf_soft_mixing.py): a diagnosis of this plugin, not public API.
"""

from __future__ import annotations

import glob
import json
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
from kinlearn.experiment.results import write_json
from kinlearn.jacobian_metrics import direction_error_deg, relative_error
from kinlearn.learning import load
from replay_common import folder_parts, replay_paths, run_record
from xcsf_soft_mixing import rf_distances

Rule = Callable[[np.ndarray, np.ndarray], np.ndarray]


Distances = Callable[[np.ndarray], np.ndarray]


def rules(model) -> tuple[Distances, np.ndarray, dict[str, Rule]]:  # noqa: ANN001
    """(q -> d^2 to every RF, experienced mask, {name: (q, d2) -> J})."""
    distances, ok = rf_distances(model)
    core = model.impl.core
    size = core.n_rfs
    fit, num = np.asarray(core.pop.fit[:size]), np.asarray(core.pop.num[:size])
    beta, centre = np.asarray(core.pop.beta[:size]), np.asarray(core.pop.center[:size])
    lo, scale = model.impl._lo, model.impl._scale

    def mix(w: np.ndarray) -> np.ndarray:
        return np.einsum("j,jdk->kd", w, beta) / w.sum()

    def hole_k(k: int) -> Rule:
        def rule(q: np.ndarray, d2: np.ndarray) -> np.ndarray:
            idx = np.flatnonzero(ok)
            order = idx[np.argsort(d2[idx], kind="mergesort")]
            m = int(np.searchsorted(np.cumsum(num[order]), k) + 1)
            w = np.zeros(size)
            w[order[:m]] = fit[order[:m]]
            return mix(w)
        return rule

    def centre_kernel(s: float) -> Rule:
        def rule(q: np.ndarray, d2: np.ndarray) -> np.ndarray:
            e2 = (((q - lo) * scale - centre) ** 2).sum(axis=1)
            return mix(np.where(ok, fit * np.exp(-(e2 - e2[ok].min()) / s**2), 0.0))
        return rule

    def d2_kernel(s: float) -> Rule:
        def rule(q: np.ndarray, d2: np.ndarray) -> np.ndarray:
            return mix(np.where(ok, fit * np.exp(-(d2 - d2[ok].min()) / s), 0.0))
        return rule

    named: dict[str, Rule] = {"nearest": hole_k(1)}
    named.update({f"hole_k {k}": hole_k(k) for k in (20, 50, 100)})
    named.update({f"centre kernel {s}": centre_kernel(s) for s in (0.1, 0.2, 0.25)})
    named.update({f"d2 kernel {s}": d2_kernel(s) for s in (0.5, 1.0)})
    return distances, ok, named


def errors(pairs: list[tuple[np.ndarray, np.ndarray]]) -> list[float]:
    """[median relative error, median direction error of the inverse in deg]."""
    return [float(np.median([relative_error(a, b) for a, b in pairs])),
            float(np.median([direction_error_deg(a, b) for a, b in pairs]))]


def main(folder: str, other: str, ts: int) -> dict[str, object]:
    """Per model the errors of every rule and of the paired RBFN model in XCSF's holes."""
    sc, parts = folder_parts(folder, ts)
    truth = parts.tk.jacobian
    models = sorted(glob.glob(f"{folder}/runs/*/model.npz"))
    per_model = []
    for path in models:
        mate_path = path.replace(folder, other)
        if run_record(mate_path)["seed"] != run_record(path)["seed"]:
            raise SystemExit(f"{mate_path} and {path}: different seeds")
        model, mate = load(path), load(mate_path)
        distances, ok, named = rules(model)
        holes = []
        for _, r in replay_paths(sc, parts, model.jacobian):
            for q in r.q[:r.steps]:
                d2 = distances(q)
                if not np.any(ok & (d2 <= 1.0)):
                    holes.append((q, d2))
        row = {"model": path, "hole_postures": len(holes),
               "rbfn": errors([(mate.jacobian(q), truth(q)) for q, _ in holes])}
        row.update({name: errors([(rule(q, d2), truth(q)) for q, d2 in holes])
                    for name, rule in named.items()})
        print(path, {k: np.round(v, 3).tolist() if isinstance(v, list) else v
                     for k, v in row.items() if k != "model"}, flush=True)
        per_model.append(row)
    keys = [k for k in per_model[0] if k not in ("model", "hole_postures")]
    summary = {k: {"rel_err": float(np.median([m[k][0] for m in per_model])),
                   "dir_err_deg": float(np.median([m[k][1] for m in per_model]))} for k in keys}
    return {"folder": folder, "other": other, "test_seed": ts, "summary": summary,
            "per_model": per_model}


if __name__ == "__main__":
    out = main(sys.argv[1], sys.argv[2], int(sys.argv[3]))
    print(json.dumps(out["summary"], indent=1))
    write_json(Path(sys.argv[4]), out)
