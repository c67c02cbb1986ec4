"""Question 1, part A: how well does a *fixed* Jacobian reach, what in the controller hurts.

Evaluates constant Jacobians on the protocol's fixed test set (100 tasks, test_seed 424242,
threshold 0.03 m, step limit 100, dt 0.05 s) with kinlearn.control.reach:

- ``mean``: the mean true Jacobian over the shrunk joint box (3000 uniform postures, seed 0);
  this is the least-squares linear model for uniformly random joint velocities;
- ``rls@N``: the J of one lambda = 1 protocol run (seed 0) after N training steps;

each under controller variants: secondary constraint (centre, eq. 8.7, gain 1 / 0.2 / none) and
a joint-speed limit dq_max (SvdController's optional whole-vector scaling).

Usage: python docs/results/scripts/linear_fixedj.py [--train 20000]
"""

from __future__ import annotations

import argparse

import numpy as np
from kinlearn.control import make_controller, reach
from kinlearn.kinematics import TaskKinematics
from kinlearn.metrics import aggregate
from kinlearn.robots import load_robot
from kinlearn.tasks import test_set
from linear_common import inner, run_instrumented, save_json, say, scenario


def evaluate(tk, tasks, J, secondary, dq_max=None):  # noqa: ANN001, ANN201
    """Aggregate test metrics of the constant Jacobian J."""
    r = tk.robot
    c = make_controller("svd", r, secondary=secondary, dq_max=dq_max)
    res = [reach(tk, lambda q: J, c, t.q_start, t).metrics for t in tasks]
    return aggregate(res)


def main() -> None:
    """Run the script (usage in the module docstring)."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--train", type=int, default=20000)
    args = ap.parse_args()
    r = load_robot("arm7")
    tk = TaskKinematics.of(r)
    tasks = test_set(tk, 100, seed=424242, delta_min=0.10)
    rng = np.random.default_rng(0)
    span = r.upper - r.lower
    lo, hi = r.lower + 0.1 * span, r.upper - 0.1 * span
    Js = np.array([tk.jacobian(q) for q in rng.uniform(lo, hi, size=(3000, 7))])
    Jm = Js.mean(0)
    cands = {"mean": Jm}
    # one lambda = 1 protocol run, J kept after every 5000 steps
    sc = scenario(**{"protocol.train_steps": args.train, "protocol.test_every": 5000})
    snaps: dict[str, np.ndarray] = {}
    holder: dict = {}

    def on_phase(row):  # noqa: ANN001, ANN202
        snaps[f"rls@{row['train_step']}"] = holder["impl"].beta.T.copy()
        say("protocol", row)

    def grab(source, parts):  # noqa: ANN001, ANN202
        holder["impl"] = inner(source.learner.impl)
        return source

    run_instrumented(sc, 0, wrap_source=grab, on_phase=on_phase)
    cands.update(snaps)
    for name, J in cands.items():
        err = np.mean([np.linalg.norm(J - Jt) / np.linalg.norm(Jt) for Jt in Js[:500]])
        say(f"{name}: mean relative error vs true J over the box {err:.3f}")
    variants = [("center g1", {"kind": "center", "gain": 1.0}, None),
                ("center g0.2", {"kind": "center", "gain": 0.2}, None),
                ("none", "none", None),
                ("center g1 dq_max 1", {"kind": "center", "gain": 1.0}, 1.0),
                ("none dq_max 1", "none", 1.0)]
    out = {}
    for name, J in cands.items():
        for vname, sec, dqm in variants:
            m = evaluate(tk, tasks, J, sec, dqm)
            out[f"{name} | {vname}"] = m
            say(f"{name:10s} | {vname:20s} GR {m['gr']:5.1f}  PE {m['pe']:5.1f}  "
                f"AE {m['ae_deg']:5.1f}  steps {m['steps']:5.1f}")
    save_json("fixedj", {"results": out, "J": {k: v.tolist() for k, v in cands.items()}})


if __name__ == "__main__":
    main()
