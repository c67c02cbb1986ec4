"""Question 1, part C: one change at a time on the lambda = 1 protocol, a few seeds each.

Each variant changes one thing locally (scenario override, controller wrapper or a protocol
machine subclass) — nothing under toolkit/ is edited. Prints the final offline metrics and the
online goal rate of every run and the median over seeds.

Variants:
  base              the shipped arm7-cartesian-linear scenario
  limits            protocol.learn_at_limits = true (also learn from steps that end at a limit)
  dqmax1            SvdController.dq_max = 1 rad/s (whole-vector scaling; already in the core,
                    not exposed in ControllerConfig for svd)
  dqmax1_limits     both of the above
  nosec             controller.secondary = none
  gain02            controller.secondary_gain = 0.2
  qp                controller.kind = qp (joint-limit aware, dq_max 3 rad/s)
  reset             training: every task starts from its own start posture (no chaining
                    after a reached goal; ProtocolMachine subclass)

Usage: python docs/results/scripts/linear_variants.py --variants base limits --seeds 0 1 2
       [--train 20000] [--test-every 5000] [--set k=v ...] [--tag NAME]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from kinlearn.cli_util import parse_overrides
from kinlearn.experiment.protocol import Command, ProtocolMachine
from linear_common import run_instrumented, save_json, say, scenario


class ResetEveryTask(ProtocolMachine):
    """Training tasks always start from their own start posture (also after a reached goal)."""

    def _observe_train(self, q, p, x):  # noqa: ANN001, ANN202
        reached = self._train_reached
        cmd = super()._observe_train(q, p, x)
        if self.mode == "train" and self._train_reached > reached:
            # a goal was just reached: start the next task from its posture
            self._fresh = True
            return Command(self._train_task.x_target, 0.0, False, self._train_task.q_start)
        return cmd


def set_dq_max(value: float):  # noqa: ANN201
    """Controller wrapper: the SVD controller's optional joint-speed limit."""
    def wrap(ctrl):  # noqa: ANN001, ANN202
        ctrl.dq_max = value
        return ctrl
    return wrap


VARIANTS = {
    "base": ({}, {}),
    "limits": ({"protocol.learn_at_limits": True}, {}),
    "dqmax1": ({}, {"wrap_controller": set_dq_max(1.0)}),
    "dqmax05": ({}, {"wrap_controller": set_dq_max(0.5)}),
    "dqmax1_limits": ({"protocol.learn_at_limits": True}, {"wrap_controller": set_dq_max(1.0)}),
    "nosec": ({"controller.secondary": "none"}, {}),
    "gain02": ({"controller.secondary_gain": 0.2}, {}),
    "qp": ({"controller.kind": "qp"}, {}),
    "reset": ({}, {"machine_cls": ResetEveryTask}),
    "reset_limits": ({"protocol.learn_at_limits": True}, {"machine_cls": ResetEveryTask}),
}


def main() -> None:
    """Run the script (usage in the module docstring)."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--variants", nargs="+", default=["base"])
    ap.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2])
    ap.add_argument("--train", type=int, default=20000)
    ap.add_argument("--test-every", type=int, default=5000)
    ap.add_argument("--scenario", default="arm7-cartesian-linear")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--tag", default="variants")
    args = ap.parse_args()
    results: dict = {}
    for v in args.variants:
        ov, kw = VARIANTS[v]
        ov = {"protocol.train_steps": args.train, "protocol.test_every": args.test_every,
              **parse_overrides(args.set), **ov}
        sc = scenario(args.scenario, **ov)
        runs = []
        for seed in args.seeds:
            t0 = time.perf_counter()
            out = run_instrumented(sc, seed, **kw)
            lim = np.array(out["log"].learned)
            f = out["curve"][-1]
            runs.append({"seed": seed, "curve": out["curve"],
                         "learned_frac": float(lim.mean()), "wall_s": time.perf_counter() - t0})
            say(f"{v:14s} seed {seed}: GR {f['gr']:5.1f} PE {f['pe']:5.1f} AE {f['ae_deg']:5.1f} "
                f"steps {f['steps']:5.1f} | online GR last phase {f['train_gr']:5.1f} | "
                f"learned {lim.mean():.2f} | curve GR "
                f"{[round(r['gr']) for r in out['curve']]} ({time.perf_counter() - t0:.0f} s)")
        med = {k: float(np.median([r["curve"][-1][k] for r in runs]))
               for k in ("gr", "pe", "ae_deg", "steps", "train_gr")}
        say(f"{v:14s} MEDIAN: {med}")
        results[v] = {"overrides": ov, "runs": runs, "median": med}
        save_json(args.tag, results)


if __name__ == "__main__":
    main()
