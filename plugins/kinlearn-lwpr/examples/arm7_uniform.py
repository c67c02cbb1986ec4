r"""LWPR on arm7 from uniformly drawn samples: RFs, Jacobian error vs Pinocchio, throughput.

Learns x = f(q) (zeroth order, or dq -> dx with ``--mode first``) from samples
with q uniform in the joint box and dq ~ N(0, 0.5^2) rad/s, dx = J(q) dq from
Pinocchio. At checkpoints it reports the RFs per output and the relative
Frobenius error |J_hat - J|_F / |J|_F at 500 uniform test configurations
(mean and median). At the end it times learn(sample) + jacobian(q) through the
kinlearn Learner (the path ``kinlearn bench learner`` times): ``--repeats``
blocks of ``--block`` fresh samples (learned on top of the ``--samples``), median
rate, by CPU time of the thread and by wall clock.

Example (the figures in docs/results/lwpr.md):

    python plugins/kinlearn-lwpr/examples/arm7_uniform.py --samples 200000 --seed 0 \\
        --json docs/results/lwpr_arm7_seed0.json --figure docs/figures/lwpr_arm7_uniform.png
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from typing import Any

import numpy as np
from kinlearn.kinematics import TaskKinematics
from kinlearn.learning import Sample, create
from kinlearn.robots import load_robot
from kinlearn.testing import relative_error


def _samples(tk: TaskKinematics, lower: np.ndarray, upper: np.ndarray, n: int,
             rng: np.random.Generator) -> list[Sample]:
    out = []
    for q in rng.uniform(lower, upper, size=(n, lower.shape[0])):
        _, x, J = tk.task_jacobian(q)
        dq = rng.normal(scale=0.5, size=q.shape[0])
        out.append(Sample(q=q, dq=dq, x=x, dx=J @ dq))
    return out


def _errors(learner: Any, tk: TaskKinematics, qs: np.ndarray) -> tuple[float, float]:
    errs = [relative_error(learner.jacobian(q), tk.jacobian(q)) for q in qs]
    return float(np.mean(errs)), float(np.median(errs))


def main(argv: list[str] | None = None) -> dict[str, Any]:
    """Run the experiment; print and optionally save a JSON summary and a figure."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=200000)
    ap.add_argument("--checkpoints", type=int, default=20, help="evaluation points")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--task-space", default="cartesian", choices=["cartesian", "egocentric"])
    ap.add_argument("--mode", default="zeroth", choices=["zeroth", "first"])
    ap.add_argument("--init-D", type=float, default=27.0)
    ap.add_argument("--block", type=int, default=2000, help="samples per timing block")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--json", default=None)
    ap.add_argument("--figure", default=None)
    args = ap.parse_args(argv)

    robot = load_robot("arm7")
    tk = TaskKinematics.of(robot, args.task_space)
    rng = np.random.default_rng(args.seed)
    learner = create("lwpr", robot.spec(n_task=tk.dim, seed=args.seed,
                                        periodic=tk.task_map.periodic),
                     init_D=args.init_D, mode=args.mode)
    test_q = np.random.default_rng(10_000 + args.seed).uniform(
        robot.lower, robot.upper, size=(500, robot.n_joints))
    curve = []
    per = args.samples // args.checkpoints
    t0 = time.perf_counter()
    for c in range(args.checkpoints):
        learner.learn_many(_samples(tk, robot.lower, robot.upper, per, rng))
        mean, median = _errors(learner, tk, test_q)
        curve.append({"samples": (c + 1) * per, "rfs_per_output": learner.impl.rfs_per_output,
                      "jac_err": mean, "jac_err_median": median})
        print(f"{(c + 1) * per:7d} samples  RFs {learner.impl.rfs_per_output}  "
              f"jac_err mean {mean:.3f} median {median:.3f}  ({time.perf_counter() - t0:.0f} s)",
              flush=True)

    timing = _samples(tk, robot.lower, robot.upper, args.block * args.repeats, rng)
    cpu_rates, wall_rates = [], []
    for r in range(args.repeats):
        block = timing[r * args.block:(r + 1) * args.block]
        c0, w0 = time.thread_time(), time.perf_counter()
        for s in block:
            learner.learn(s)
            learner.jacobian(s.q)
        cpu_rates.append(len(block) / (time.thread_time() - c0))
        wall_rates.append(len(block) / (time.perf_counter() - w0))
    result = {
        "robot": "arm7", "task_space": args.task_space, "mode": args.mode,
        "init_D": args.init_D, "seed": args.seed, "samples": args.samples,
        "rfs_per_output": curve[-1]["rfs_per_output"],
        "n_rfs": round(float(np.mean(curve[-1]["rfs_per_output"]))),
        "rfs_per_output_after_timing": learner.impl.rfs_per_output,
        "jac_err": curve[-1]["jac_err"], "jac_err_median": curve[-1]["jac_err_median"],
        "learn_jacobian_per_s_cpu": statistics.median(cpu_rates),
        "learn_jacobian_per_s_wall": statistics.median(wall_rates),
        "cpu_rates": cpu_rates, "wall_rates": wall_rates, "curve": curve,
    }
    print(json.dumps({k: v for k, v in result.items() if k != "curve"}, indent=1))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(result, fh, indent=1)
    if args.figure:
        _figure(args.figure, curve, args)
    return result


def _figure(path: str, curve: list[dict[str, Any]], args: argparse.Namespace) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = [row["samples"] / 1000 for row in curve]
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.6))
    ax[0].plot(n, [row["jac_err"] for row in curve], label="mean")
    ax[0].plot(n, [row["jac_err_median"] for row in curve], label="median")
    ax[0].set_xlabel("samples (1000s)")
    ax[0].set_ylabel("relative Jacobian error")
    ax[0].legend()
    rfs = np.array([row["rfs_per_output"] for row in curve])
    for d in range(rfs.shape[1]):
        ax[1].plot(n, rfs[:, d], label=f"output {d}")
    ax[1].set_xlabel("samples (1000s)")
    ax[1].set_ylabel("RFs")
    ax[1].legend()
    fig.suptitle(f"LWPR ({args.mode} order) on arm7, {args.task_space}, uniform samples, "
                 f"init_D {args.init_D:g}, seed {args.seed}")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


if __name__ == "__main__":
    main()
