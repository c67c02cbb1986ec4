"""Where LWPR's time per sample goes on arm7 (init_D 27, uniform samples, one core, CPU time).

Learns ``--samples`` samples of the benchmark's stream (``kinlearn bench learner``), then times
4,000 more samples from the same saved state in several ways: learn + jacobian through the
kinlearn Learner, learn only (with and without the Learner's sample check), the compiled update
alone, with the Jacobian query, with ``update_D`` off, and a Jacobian query at a fresh point.

    python plugins/kinlearn-lwpr/examples/profile_update.py --samples 60000
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np
from kinlearn.kinematics import TaskKinematics
from kinlearn.learning import create
from kinlearn.robots import load_robot
from kinlearn.testing import TaskPositions, kinematic_stream
from kinlearn_lwpr import layout as L


def main(argv: list[str] | None = None) -> None:
    """Print the CPU time per sample of each variant."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=60000)
    ap.add_argument("--block", type=int, default=4000)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    robot = load_robot("arm7")
    tk = TaskKinematics.of(robot, "cartesian")

    spec = robot.spec(n_task=3, seed=args.seed)
    learner = create("lwpr", spec, init_D=27.0)
    stream = list(kinematic_stream(TaskPositions(tk), spec, args.samples + args.block,
                                   seed=args.seed + 1))
    for s in stream[: args.samples]:
        learner.learn(s)
        learner.jacobian(s.q)
    inner, model = learner.impl, learner.impl.model
    state = learner.get_state()
    block = stream[args.samples:]
    Z = np.array([inner.norm.inputs(s.q) for s in block])
    Y = np.array([inner.norm.outputs(s.x) for s in block])
    print(f"RFs per output {model.rfs_per_output}")

    def timed(label: str, f: Callable[[], object]) -> None:
        learner.set_state(state)
        c = time.process_time()
        f()
        c = time.process_time() - c
        print(f"{label:42s} {1e6 * c / len(block):7.1f} us/sample (CPU)")

    timed("learn + jacobian (kinlearn Learner)",
          lambda: [(learner.learn(s), learner.jacobian(s.q)) for s in block])
    timed("learn (kinlearn Learner)", lambda: [learner.learn(s) for s in block])
    timed("learn (plugin, no sample check)", lambda: [inner.learn(s) for s in block])
    timed("model.update", lambda: [model.update(Z[i], Z[i], Y[i]) for i in range(len(block))])
    timed("model.update + model.jacobian",
          lambda: [(model.update(Z[i], Z[i], Y[i]), model.jacobian(Z[i]))
                   for i in range(len(block))])
    timed("model.jacobian at fresh points", lambda: [model.jacobian(z) for z in Z])
    model.cfg[L.C_UPDATE_D] = 0.0
    timed("model.update, update_D off",
          lambda: [model.update(Z[i], Z[i], Y[i]) for i in range(len(block))])
    model.cfg[L.C_UPDATE_D] = 1.0
    learner.set_state(state)
    st = model.store
    active = 0
    for z in Z[:300]:
        for d in range(3):
            c, D = st.kern[d, L.K_CENTER, :, : st.count[d]], st.kern[d, L.K_DDIAG, :, : st.count[d]]
            active += int(((D * (z[:, None] - c) ** 2).sum(0) < 2 * np.log(1000)).sum())
    print(f"RFs with w > 0.001 per sample (3 outputs): {active / 300:.1f}")


if __name__ == "__main__":
    main()
