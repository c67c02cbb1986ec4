"""Question 1, part B: what the lambda = 1 training phase looks like over time.

One protocol run (seed given), logging every training step: the joint posture, whether a
joint sits at a limit, whether the step became a sample, |dq| and the online goal rate.
Prints one line per window of 1000 training steps.

Usage: python docs/results/scripts/linear_drift.py [--seed 0] [--train 20000] [--set k=v ...]
"""

from __future__ import annotations

import argparse

import numpy as np
from kinlearn.cli_util import parse_overrides
from linear_common import run_instrumented, save_json, say, scenario


def window_stats(log, lower, upper, w: int = 1000):  # noqa: ANN001, ANN201
    """Per-window statistics of a training log."""
    Q = np.array(log.q)
    at_lim = ((Q <= lower + 1e-9) | (Q >= upper - 1e-9))
    rows = []
    for s in range(0, len(Q), w):
        sl = slice(s, s + w)
        qn = (Q[sl] - lower) / (upper - lower)
        rows.append({
            "step": s + w,
            "at_limit": float(at_lim[sl].any(1).mean()),
            "limit_joints": at_lim[sl].mean(0).round(3).tolist(),
            "learned": float(np.mean(log.learned[sl])),
            "dq_med": float(np.median(log.dq_norm[sl])),
            "dq_p95": float(np.percentile(log.dq_norm[sl], 95)),
            "q_norm_mean": qn.mean(0).round(2).tolist(),
            "trace_p": float(np.median(log.trace_p[sl])),
        })
    return rows


def main() -> None:
    """Run the script (usage in the module docstring)."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--train", type=int, default=20000)
    ap.add_argument("--test-every", type=int, default=5000)
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--tag", default="drift")
    args = ap.parse_args()
    ov = {"protocol.train_steps": args.train, "protocol.test_every": args.test_every}
    ov.update(parse_overrides(args.set))
    sc = scenario(**ov)
    out = run_instrumented(sc, args.seed, on_phase=lambda r: say("test", {
        k: round(v, 2) if isinstance(v, float) else v for k, v in r.items()}))
    r = out["parts"].robot
    rows = window_stats(out["log"], r.lower, r.upper)
    for row in rows:
        say(f"{row['step']:6d} at_limit {row['at_limit']:.2f} learned {row['learned']:.2f} "
            f"|dq| med {row['dq_med']:.2f} p95 {row['dq_p95']:.2f} trP {row['trace_p']:.3g} "
            f"lim/joint {row['limit_joints']} qn {row['q_norm_mean']}")
    save_json(f"{args.tag}_seed{args.seed}", {"windows": rows, "curve": out["curve"],
                                                "overrides": ov})


if __name__ == "__main__":
    main()
