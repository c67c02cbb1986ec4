"""Question 2: online tracking versus offline test of the forgetting RLS model (thesis Fig. 8.6).

Each variant is a set of scenario overrides (``;``-separated ``key=value``) on
arm7-cartesian-linear-forget; the special key ``dq_max`` sets the SVD controller's joint-speed
limit. Per run it reports the *online* metrics of every training task (GR, PE, AE, steps, and
the relative Jacobian error along the training trajectory), computed exactly as the offline
ones (kinlearn.metrics.task_metrics), the offline metrics of the last test phase, and trace(P).

Usage:
  python docs/results/scripts/linear_forget.py --seeds 0 --train 10000 \
      --variant "lam0.6=learner.params.forgetting=0.6" \
      --variant "lam0.6 tr10=learner.params.forgetting=0.6;learner.params.trace_max=10"
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from kinlearn.cli_util import parse_overrides
from linear_common import patch_symmetric, run_instrumented, save_json, say, scenario, stable_learn


def parse_variant(text: str) -> tuple[str, dict, float | None, dict]:
    """'name=k1=v1;k2=v2' -> (name, overrides, dq_max, stabilizer settings).

    Special keys: ``dq_max`` (SVD joint-speed limit [rad/s]); ``p_max``, ``p_min``,
    ``sym_only``, ``tr_max`` (replace the learner's update by linear_common.stable_learn);
    ``symdown`` (linear_common.patch_symmetric: the proposed one-line core fix).
    """
    name, _, rest = text.partition("=")
    items = [s for s in rest.split(";") if s.strip()]
    ov = parse_overrides(items)
    dq_max = ov.pop("dq_max", None)
    stab = {k: ov.pop(k) for k in ("p_max", "p_min", "sym_only", "tr_max", "symdown") if k in ov}
    return name, ov, dq_max, stab


def online_summary(online: list[dict]) -> dict[str, float]:
    """Means over the training tasks (GR as % reached)."""
    if not online:
        return {"gr": float("nan"), "pe": float("nan"), "ae_deg": float("nan"),
                "steps": float("nan"), "jac_err": float("nan"), "tasks": 0}
    keys = ("gr", "pe", "ae_deg", "steps", "jac_err")
    out = {k: float(np.nanmean([r[k] for r in online])) for k in keys}
    out["tasks"] = len(online)
    return out


def main() -> None:
    """Run the script (usage in the module docstring)."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--variant", action="append", required=True)
    ap.add_argument("--seeds", nargs="+", type=int, default=[0])
    ap.add_argument("--train", type=int, default=10000)
    ap.add_argument("--test-every", type=int, default=5000)
    ap.add_argument("--scenario", default="arm7-cartesian-linear-forget")
    ap.add_argument("--tag", default="forget")
    ap.add_argument("--keep-online", action="store_true", help="store every task's metrics")
    args = ap.parse_args()
    results: dict = {}
    for text in args.variant:
        name, ov, dq_max, stab = parse_variant(text)
        ov = {"protocol.train_steps": args.train, "protocol.test_every": args.test_every, **ov}
        sc = scenario(args.scenario, **ov)
        wrap = None
        if dq_max is not None:
            def wrap(ctrl, v=float(dq_max)):  # noqa: ANN001, ANN202
                ctrl.dq_max = v
                return ctrl
        runs = []
        for seed in args.seeds:
            t0 = time.perf_counter()
            def wrap_src(src, parts, stab=stab):  # noqa: ANN001, ANN202
                if stab.get("symdown"):
                    patch_symmetric(src.learner.impl)
                elif stab:
                    stable_learn(src.learner.impl, p_max=float(stab.get("p_max", 1e300)),
                                 p_min=float(stab.get("p_min", 0.0)),
                                 sym_only=bool(stab.get("sym_only", False)),
                                 tr_max=stab.get("tr_max"))
                return src

            out = run_instrumented(sc, seed, wrap_controller=wrap, wrap_source=wrap_src)
            log = out["log"]
            on = online_summary(log.online)
            off = out["curve"][-1]
            tr = np.array(log.trace_p)
            run = {"seed": seed, "online": on, "offline": off, "curve": out["curve"],
                   "trace_p_median": float(np.nanmedian(tr)), "trace_p_max": float(np.nanmax(tr)),
                   "learned_frac": float(np.mean(log.learned)),
                   "p_min_eig_min": float(np.nanmin(log.p_min_eig)) if log.p_min_eig else None,
                   "wall_s": time.perf_counter() - t0}
            if args.keep_online:
                run["online_tasks"] = log.online
                run["trace_p"] = tr[::10].tolist()
                run["p_min_eig"] = log.p_min_eig
            runs.append(run)
            say(f"{name:22s} seed {seed}: ONLINE GR {on['gr']:5.1f} PE {on['pe']:5.1f} "
                f"AE {on['ae_deg']:5.1f} steps {on['steps']:5.1f} jerr {on['jac_err']:.2f} "
                f"({on['tasks']} tasks) | OFFLINE GR {off['gr']:5.1f} PE {off['pe']:5.1f} "
                f"AE {off['ae_deg']:5.1f} | trP med {run['trace_p_median']:.3g} max "
                f"{run['trace_p_max']:.3g} min eig {run['p_min_eig_min']:.3g} | learned "
                f"{run['learned_frac']:.2f} "
                f"({run['wall_s']:.0f} s)")
        results[name] = {"overrides": ov, "dq_max": dq_max, "stabilizer": stab, "runs": runs}
        save_json(args.tag, results)


if __name__ == "__main__":
    main()
