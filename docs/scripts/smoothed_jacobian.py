"""How far the true Jacobian, averaged over a Gaussian kernel, is from the Jacobian itself.

The smoothing error bounds what a first-order local model of that width can reach: its slope is
at best the kernel-weighted mean of J over the RF. For each kernel: the median over postures
(uniform in the joint box shrunk by 10 % per side) of |E[J(q + e)] - J(q)| / |J(q)|, e ~ N(0,
diag(sigma^2)), by Monte Carlo (offsets clipped to the joint limits), J from Pinocchio.

    python docs/scripts/smoothed_jacobian.py [--postures 150] [--offsets 300] [--seed 0]
"""

from __future__ import annotations

import argparse

import numpy as np
from kinlearn.kinematics import TaskKinematics
from kinlearn.robots import load_robot


def smoothing_error(tk: TaskKinematics, lo: np.ndarray, hi: np.ndarray, sigma: np.ndarray,
                    postures: int, offsets: int, rng: np.random.Generator) -> float:
    """Median relative error of the Gaussian-smoothed J at random inner postures.

    The Monte-Carlo offsets come in antithetic pairs (d, -d), so the odd-order terms of
    J(q + d) cancel exactly and the estimate carries no first-order sampling noise, which
    would otherwise add about sigma |J'| / sqrt(offsets) to the smoothing error itself.
    """
    m = 0.1 * (hi - lo)
    errs = []
    half = max(1, offsets // 2)
    for q in rng.uniform(lo + m, hi - m, (postures, lo.size)):
        J = tk.jacobian(q)
        e = rng.normal(size=(half, lo.size)) * sigma
        e = np.concatenate([e, -e])
        Js = np.mean([tk.jacobian(np.clip(q + d, lo, hi)) for d in e], axis=0)
        errs.append(np.linalg.norm(Js - J) / np.linalg.norm(J))
    return float(np.median(errs))


def main(argv: list[str] | None = None) -> None:
    """Print the median smoothing error of each kernel, for both task spaces."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--postures", type=int, default=150)
    ap.add_argument("--offsets", type=int, default=300)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    robot = load_robot("arm7")
    lo, hi = robot.lower, robot.upper
    kernels = {  # w = exp(-1/2 d^T D d) has sigma^2 = 1/D; RBFN's exp(-d^2/s^2) has s^2/2
        "LWPR init_D 20, radians": np.full(lo.size, 1 / np.sqrt(20)),
        "LWPR init_D 27, [0, 1]-normalized": (hi - lo) / np.sqrt(27),
        "RBFN sigma 0.25, [0, 1]-normalized": (hi - lo) * 0.25 / np.sqrt(2),
    }
    rng = np.random.default_rng(args.seed)
    for kind in ("egocentric", "cartesian"):   # egocentric: the thesis' default viewpoint
        tk = TaskKinematics.of(robot, kind)
        for label, sigma in kernels.items():
            err = smoothing_error(tk, lo, hi, sigma, args.postures, args.offsets, rng)
            print(f"{kind:>10}  {label:<36} median relative error {err:.3f}")


if __name__ == "__main__":
    main()
