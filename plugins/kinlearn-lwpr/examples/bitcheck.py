"""Bit-identity check of the LWPR plugin: record reference models, compare later code against them.

``save`` learns fixed seeded streams with the current code and writes, per case, every
``get_state()`` array plus the outputs of the queries along the way and at fixed inputs to
``OUT/ref-<case>.npz``; ``compare`` repeats the same with the code now importable and
compares every array bit for bit (``np.array_equal``, NaN equal to NaN). A speed change
must not change a single bit of any model.

Cases (all seeds fixed):

* ``bench``: the stream of ``kinlearn bench learner lwpr --set init_D=27`` (arm7
  Cartesian, uniform q, stream seed 1), learn + jacobian at the learned q, 30 k samples.
* ``scenario``: the recorded protocol stream of ``arm7-cartesian-lwpr`` (seed 0; the
  scenario's params until session 21, init_D 20 on radians), learn + jacobian, 30 k samples.
* ``cross2d``: the regressor on the LWPR library's cross test (init_D 50, init_alpha 250,
  w_gen 0.2, uniform noise +-0.05), 20 k samples, learn_one, then predict_conf and gradient.
* ``first``: first-order mode on the bench stream, 8 k samples.
* ``full_meta``: full metric with meta learning, regressor on the cross, 4 k samples.
* ``bisquare``: bisquare kernel, bench stream through ``learn_many``, 6 k samples.

    python plugins/kinlearn-lwpr/examples/bitcheck.py save --out /work/results/lwpr-speed
    python plugins/kinlearn-lwpr/examples/bitcheck.py compare --out /work/results/lwpr-speed
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from kinlearn.kinematics import TaskKinematics
from kinlearn.learning import RegressionSpec, create, create_regressor
from kinlearn.robots import load_robot
from kinlearn.testing import TaskPositions, kinematic_stream

STREAM = "/work/results/lwpr-diag/stream-s0-200k.npz"


def _arm7() -> tuple[object, object, object]:
    robot = load_robot("arm7")
    tk = TaskKinematics.of(robot, "cartesian")

    return robot, tk, TaskPositions(tk)


def _fixed_q(robot: object, n: int = 60) -> np.ndarray:
    rng = np.random.default_rng(12345)
    return rng.uniform(robot.lower, robot.upper, size=(n, robot.n_joints))  # type: ignore[attr-defined]


def _learner_case(params: dict, samples: list, *, many: bool = False,
                  first: bool = False) -> dict[str, np.ndarray]:
    robot, _, _ = _arm7()
    spec = robot.spec(n_task=3, seed=0)  # type: ignore[attr-defined]
    learner = create("lwpr", spec, **params)
    out: dict[str, np.ndarray] = {}
    if many:
        learner.impl.learn_many(samples)
    else:
        jac = np.empty((len(samples), 3, robot.n_joints))  # type: ignore[attr-defined]
        for t, s in enumerate(samples):
            learner.learn(s)
            jac[t] = learner.jacobian(s.q)
        out["stream_jacobians"] = jac
    qs = _fixed_q(robot)
    out["fixed_jacobians"] = np.array([learner.jacobian(q) for q in qs])
    if first:
        dq = np.random.default_rng(7).normal(size=qs.shape)
        preds = [learner.impl.predict(q, v) for q, v in zip(qs, dq)]
    else:
        preds = [learner.impl.predict(q) for q in qs]
    out["fixed_pred"] = np.array([p[0] for p in preds])
    out["fixed_conf"] = np.array([p[1] for p in preds])
    # the queries again after the fixed-point queries (the slope cache must not matter)
    out["fixed_jacobians_again"] = np.array([learner.jacobian(q) for q in qs])
    for k, v in learner.get_state().items():
        out["state_" + k] = np.asarray(v)
    out["n_rfs"] = np.array(learner.impl.rfs_per_output)
    return out


def _bench_samples(n: int) -> list:
    robot, _, task = _arm7()
    spec = robot.spec(n_task=3, seed=0)  # type: ignore[attr-defined]
    return list(kinematic_stream(task, spec, n, seed=1))


def _scenario_samples(n: int) -> list:
    from kinlearn.learning import Sample

    with np.load(STREAM) as d:  # one read of each array (an NpzFile re-reads per access)
        Q, X = d["q"][:n].copy(), d["x"][:n].copy()
    return [Sample(q=Q[t], dq=np.zeros(7), x=X[t], dx=np.zeros(3)) for t in range(n)]


def _cross(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    X = rng.uniform(-1.0, 1.0, size=(n, 2))
    f = np.maximum.reduce([np.exp(-10 * X[:, 0] ** 2), np.exp(-50 * X[:, 1] ** 2),
                           1.25 * np.exp(-5 * (X[:, 0] ** 2 + X[:, 1] ** 2))])
    return X, f + rng.uniform(-0.05, 0.05, size=n)


def _regressor_case(params: dict, n: int, seed: int) -> dict[str, np.ndarray]:
    spec = RegressionSpec(2, 1, (-1.0, -1.0), (1.0, 1.0))
    reg = create_regressor("lwpr", spec, **params)
    X, Y = _cross(n, seed)
    pred_stream = np.empty(n)
    for t in range(n):
        reg.learn_one(X[t], Y[t:t + 1])
        pred_stream[t] = reg.predict_one(X[t])[0]
    g = np.linspace(-1, 1, 41)
    grid = np.array([(a, b) for a in g for b in g])
    impl = reg
    out = {"stream_pred": pred_stream,
           "grid_pred": np.array([reg.predict_one(x) for x in grid]),
           "grid_conf": np.array([impl.predict_conf(x)[1] for x in grid]),
           "grid_grad": np.array([impl.gradient(x) for x in grid]),
           "n_rfs": np.array(impl.rfs_per_output)}
    for k, v in impl.model.get_state().items():
        out["state_" + k] = np.asarray(v)
    return out


CASES: dict[str, Callable[[], dict[str, np.ndarray]]] = {
    "bench": lambda: _learner_case({"init_D": 27.0}, _bench_samples(30000)),
    "scenario": lambda: _learner_case({"init_D": 20.0, "joint_units": "rad"},
                                      _scenario_samples(30000)),
    "cross2d": lambda: _regressor_case({"init_D": 50.0, "init_alpha": 250.0, "w_gen": 0.2},
                                       20000, 0),
    "first": lambda: _learner_case({"init_D": 27.0, "mode": "first"}, _bench_samples(8000),
                                   first=True),
    "full_meta": lambda: _regressor_case({"init_D": 50.0, "init_alpha": 250.0, "w_gen": 0.2,
                                          "diag_only": False, "meta": True}, 4000, 1),
    "bisquare": lambda: _learner_case({"init_D": 27.0, "kernel": "bisquare"},
                                      _bench_samples(6000), many=True),
}


def _equal(a: np.ndarray, b: np.ndarray) -> bool:
    if a.shape != b.shape or a.dtype != b.dtype:
        return False
    if a.dtype.kind == "f":
        return bool(np.array_equal(a.view(np.uint64 if a.itemsize == 8 else np.uint32),
                                   b.view(np.uint64 if b.itemsize == 8 else np.uint32)))
    return bool(np.array_equal(a, b))


def main(argv: list[str] | None = None) -> int:
    """Save or compare; exit status 1 if any array differs."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("action", choices=["save", "compare"])
    ap.add_argument("--out", required=True)
    ap.add_argument("--case", action="append", default=[], choices=sorted(CASES))
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    bad = 0
    for name in args.case or list(CASES):
        c = time.process_time()
        arrays = CASES[name]()
        c = time.process_time() - c
        path = out / f"ref-{name}.npz"
        if args.action == "save":
            np.savez(path, **arrays)
            print(f"{name}: saved {len(arrays)} arrays to {path} ({c:.1f} s CPU)")
            continue
        ref = np.load(path)
        diff = [k for k in ref.files if k not in arrays or not _equal(ref[k], arrays[k])]
        extra = [k for k in arrays if k not in ref.files]
        status = "IDENTICAL" if not diff and not extra else f"DIFFERS in {diff + extra}"
        bad += bool(diff or extra)
        print(f"{name}: {len(ref.files)} arrays, {status} ({c:.1f} s CPU)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
