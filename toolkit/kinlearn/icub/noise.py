"""How noisy the learning samples are under each perception mode (docs/icub.md).

``python -m kinlearn.icub.noise --mode stereo --steps 300 [--quantum 1.0] [--seed 0]`` drives
the ball through goal-babbling targets with the analytic Jacobian and reports, over the
samples (q, dq, x, dx) a learner would get, the relative residual |dx - J(q) dq| / |dx| with
Pinocchio's J: 0 for perfect perception and a kinematic plant; physics alone (finite
differences over a 0.05 s step) gives ~2 %.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from kinlearn.experiment.samples import SampleBuilder


def sample_residuals(mode: str, quantum: float, steps: int, seed: int = 0) -> dict:
    """Median and 90 % quantile of the relative sample residual; JSON-able."""
    from kinlearn.icub.config import load_icub_scenario
    from kinlearn.icub.session import ServoSession
    from kinlearn.icub.tasks import TrainingTargets

    sc = load_icub_scenario("icub-visual-servoing-analytic",
                            {"task_space.perception": mode, "task_space.quantum": quantum,
                             "task_space.target_quantum": quantum})
    s = ServoSession(sc, seed)
    p = sc.protocol
    targets = TrainingTargets(kin_world=s.kin_world, kin_head=s.kin, rig=s.rig, radius=s.radius,
                              q_home=s.q_home, walk_box=p.walk_box, delta_min=p.task_distance,
                              min_distance=p.min_distance, neck_margin=p.neck_margin, seed=seed)
    builder = SampleBuilder(s.robot.lower, s.robot.upper, s.dt)
    res: list[float] = []

    def record(q: np.ndarray, x: np.ndarray, learn: bool) -> None:
        smp = builder.push(q, x)
        if smp is not None and np.linalg.norm(smp.dx) > 0:
            J = s.kin.jacobian(smp.q)
            res.append(float(np.linalg.norm(smp.dx - J @ smp.dq) / np.linalg.norm(smp.dx)))

    s.source.observe = record  # type: ignore[method-assign]
    s.source.reset = builder.reset  # type: ignore[method-assign]
    while s.ticks < steps:
        r = s.reach(next(targets).p_W, learn=True, budget=steps - s.ticks)
        if r.lost:
            s.go_home()
    v = np.array(res)
    return {"mode": mode, "quantum": quantum, "steps": s.ticks, "samples": int(v.size),
            "seed": seed, "median": float(np.median(v)), "q90": float(np.quantile(v, 0.9))}


def main(argv: list[str] | None = None) -> None:
    """Command line."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--mode", default="ideal", choices=("ideal", "stereo", "pointcloud"))
    ap.add_argument("--quantum", type=float, default=0.1)
    ap.add_argument("--steps", type=int, default=600)
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args(argv)
    print(json.dumps(sample_residuals(a.mode, a.quantum, a.steps, a.seed)))


if __name__ == "__main__":
    main()
