"""Question 1, part D: how the lambda = 1 Jacobian moves during training.

And how sensitive the offline test is to it.

One protocol run (seed 0, no test phases until the end); the learned J is copied every
``--every`` training steps. Each copy is then tested offline on the fixed test set with
kinlearn.control.reach (the protocol's own test: same controller, threshold, step limit);
also reported: the relative change of J against the final J, and the test GR of the final J
under small random relative perturbations (sensitivity of the metric itself).

Usage: python docs/results/scripts/linear_snapshots.py [--seed 0] [--train 20000]
       [--every 1000] [--set k=v ...] [--tag snapshots]
"""

from __future__ import annotations

import argparse

import numpy as np
from kinlearn.cli_util import parse_overrides
from kinlearn.control import reach
from kinlearn.experiment.setup import controller_of
from kinlearn.metrics import aggregate
from linear_common import run_instrumented, save_json, say, scenario


def test_J(sc, parts, J, wrap=None):  # noqa: ANN001, ANN201
    """Offline metrics of a constant J on the protocol's test set."""
    ctrl = controller_of(sc, parts.robot)
    if wrap is not None:
        ctrl = wrap(ctrl)
    p = sc.protocol
    res = [reach(parts.tk, lambda q: J, ctrl, t.q_start, t, dt=sc.plant.dt,
                 step_limit=p.step_limit, goal_threshold=p.goal_threshold).metrics
           for t in parts.test_tasks]
    return aggregate(res)


def main() -> None:
    """Run the script (usage in the module docstring)."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--train", type=int, default=20000)
    ap.add_argument("--every", type=int, default=1000)
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--tag", default="snapshots")
    ap.add_argument("--perturb", type=int, default=10)
    args = ap.parse_args()
    ov = {"protocol.train_steps": args.train, "protocol.test_every": args.train,
          **parse_overrides(args.set)}
    sc = scenario(**ov)
    snaps: list[tuple[int, np.ndarray]] = []
    holder: dict = {}

    class Snap:
        """Source wrapper copying J every ``every`` learned samples' worth of steps."""

        def __init__(self, src) -> None:  # noqa: ANN001
            self.src, self.k = src, 0

        def __getattr__(self, name):  # noqa: ANN001, ANN204
            return getattr(self.src, name)

        def observe(self, q, x, learn):  # noqa: ANN001, ANN201
            self.src.observe(q, x, learn)
            if learn:
                self.k += 1
                if self.k % args.every == 0:
                    snaps.append((self.k, self.src.learner.impl.beta.T.copy()))

        def jacobian(self, q, J_true):  # noqa: ANN001, ANN201
            return self.src.jacobian(q, J_true)

        def reset(self) -> None:
            self.src.reset()

    def wrap(src, parts):  # noqa: ANN001, ANN202
        holder["parts"] = parts
        return Snap(src)

    out = run_instrumented(sc, args.seed, wrap_source=wrap)
    parts = holder["parts"]
    J_final = out["source"].src.learner.impl.beta.T.copy()
    say("protocol final", out["curve"][-1])
    rows = []
    for k, J in snaps:
        m = test_J(sc, parts, J)
        ch = float(np.linalg.norm(J - J_final) / np.linalg.norm(J_final))
        rows.append({"step": k, "rel_change_vs_final": ch, **m})
        say(f"learning step {k:6d}: |J - J_final|/|J_final| {ch:.3f}  GR {m['gr']:5.1f} "
            f"PE {m['pe']:5.1f} AE {m['ae_deg']:5.1f}")
    rng = np.random.default_rng(1)
    pert = []
    for eps in (0.01, 0.03, 0.1):
        grs = []
        for _ in range(args.perturb):
            E = rng.standard_normal(J_final.shape)
            Jp = J_final + eps * np.linalg.norm(J_final) * E / np.linalg.norm(E)
            grs.append(test_J(sc, parts, Jp)["gr"])
        pert.append({"eps": eps, "gr": grs})
        say(f"final J perturbed by {eps:.0%} (relative Frobenius): GR min {min(grs)} median "
            f"{np.median(grs)} max {max(grs)}")
    save_json(f"{args.tag}_seed{args.seed}", {"rows": rows, "perturb": pert,
                                               "overrides": ov})


if __name__ == "__main__":
    main()
