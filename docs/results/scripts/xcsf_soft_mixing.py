"""Replay XCSF test paths with the RFs' borders softened at query time (do J jumps cost PE?).

python docs/results/scripts/xcsf_soft_mixing.py RESULTS_DIR OUT.json

Along a test path XCSF's Jacobian is piecewise constant: it jumps when an RF enters or leaves
the match set (docs/results/xcsf.md, "How the learned Jacobian changes along the test paths").
This replays every saved model's test tasks (learning off, the run's test controller) three
times: with the plugin's own query (the fitness-weighted mean over the matching RFs with at
least 2n samples; the replay must give the recorded metrics, and is checked, as is that p = 0 gives
that query), and with the weight of each such RF multiplied by (1 - d^2)^p, d^2 its ellipsoidal
distance to the query, p = 1 and 2. That weight falls to 0 at the RF's border, so J is
continuous along the path; the RFs, their fitness and their local models are unchanged. Where no
RF qualifies the plugin's own query (closest-classifier fallback) is used. Reads the population
through the plugin's object (``model.impl.core.pop``): a diagnosis of this plugin, not public
API.
"""

from __future__ import annotations

import glob
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
from kinlearn.experiment.results import write_json
from kinlearn.learning import load
from replay_common import check_replay, folder_parts, replay_metrics

POWERS = (None, 1.0, 2.0)   # None: the plugin's own query


def rf_distances(model) -> tuple[Callable[[np.ndarray], np.ndarray], np.ndarray]:  # noqa: ANN001
    """(q -> every RF's ellipsoidal distance d^2 to q, mask of RFs with the control experience)."""
    impl = model.impl
    core = impl.core
    size, n = core.n_rfs, core.n
    pop = core.pop
    tri = np.asarray(pop.tri[:size])
    center = np.asarray(pop.center[:size])
    rows = np.zeros((size, n, n))       # the packed upper triangle, unpacked
    p = 0
    for r in range(n):
        for col in range(r, n):
            rows[:, r, col] = tri[:, p]
            p += 1
    lo, scale = impl._lo, impl._scale

    def d2(q: np.ndarray) -> np.ndarray:
        z = np.einsum("jrc,jc->jr", rows, (np.asarray(q) - lo) * scale - center)
        return np.einsum("jr,jr->j", z, z)

    return d2, np.asarray(pop.exp[:size]) >= impl._min_exp


def soft_query(model, power: float) -> Callable[[np.ndarray], np.ndarray]:  # noqa: ANN001
    """J(q) with each qualifying RF's fitness weight times (1 - d^2)^power."""
    distances, qualifies = rf_distances(model)
    size = model.impl.core.n_rfs
    fit = np.asarray(model.impl.core.pop.fit[:size])
    beta = np.asarray(model.impl.core.pop.beta[:size])   # (size, n, k): dx ~= beta^T dq

    def jacobian(q: np.ndarray) -> np.ndarray:
        d2 = distances(q)
        w = np.where(qualifies & (d2 <= 1.0), fit * np.clip(1.0 - d2, 0.0, None) ** power, 0.0)
        total = w.sum()
        if total <= 0.0:
            return model.jacobian(q)
        return np.einsum("j,jdk->kd", w, beta) / total

    return jacobian


def replay(folder: str) -> list[dict[str, list[float]]]:
    """Per model and query: [GR %, PE %, AE deg] on the run's test set."""
    sc, parts = folder_parts(folder)
    per_model = []
    for path in sorted(glob.glob(f"{folder}/runs/*/model.npz")):
        model = load(path)
        own = soft_query(model, 0.0)
        for task in parts.test_tasks[:20]:   # p = 0 must be the plugin's own query
            q = task.q_start
            if not np.allclose(own(q), model.jacobian(q), rtol=0, atol=1e-12):
                raise SystemExit(f"{path}: soft_query with p = 0 differs from the plugin's query")
        row = {}
        for power in POWERS:
            jac = model.jacobian if power is None else soft_query(model, power)
            metrics = replay_metrics(sc, parts, jac)
            if power is None:
                check_replay(path, metrics)
            row[str(power)] = metrics[:3]
        print(path, row, flush=True)
        per_model.append(row)
    return per_model


if __name__ == "__main__":
    folder, out = sys.argv[1], sys.argv[2]
    per_model = replay(folder)
    base = np.array([m["None"] for m in per_model])
    summary = {}
    for power in POWERS:
        a = np.array([m[str(power)] for m in per_model])
        summary[str(power)] = {"median_pe": float(np.median(a[:, 1])),
                               "median_ae_deg": float(np.median(a[:, 2])),
                               "higher_pe": int(np.sum(a[:, 1] > base[:, 1])),
                               "lower_ae": int(np.sum(a[:, 2] < base[:, 2]))}
        print(f"p = {power}: median PE {summary[str(power)]['median_pe']:.2f} %, AE "
              f"{summary[str(power)]['median_ae_deg']:.2f} deg; higher PE in "
              f"{summary[str(power)]['higher_pe']}, lower AE in {summary[str(power)]['lower_ae']}"
              f" of {len(per_model)}")
    write_json(Path(out), {"folder": folder, "summary": summary, "per_model": per_model})
