"""QP controller: limits never crossed, the right QP solved, backends, fallback, errors."""

from __future__ import annotations

import numpy as np
import pytest
from kinlearn.control import (
    JointCenter,
    PreferredPosture,
    QpController,
    available_solvers,
    make_controller,
    step_bounds,
    svd_solve,
)
from kinlearn.control.box_qp import solve_box_qp
from kinlearn.errors import ConfigError, UnknownNameError
from kinlearn.kinematics import TaskKinematics
from kinlearn.robots import load_robot
from scipy.optimize import lsq_linear

DT = 0.05


@pytest.fixture(scope="module")
def arm7():
    robot = load_robot("arm7")
    return robot, TaskKinematics.of(robot)


def near_limit_postures(robot, n, rng):
    """Postures with each joint, with probability 1/2, at or within 0.05 rad of a limit."""
    lo, hi = robot.lower, robot.upper
    q = rng.uniform(lo, hi, size=(n, lo.size))
    near = rng.random(q.shape) < 0.5
    at_lower = rng.random(q.shape) < 0.5
    off = rng.uniform(0.0, 0.05, size=q.shape) * (rng.random(q.shape) < 0.8)  # 20 %: exactly at
    q = np.where(near & at_lower, lo + off, q)
    q = np.where(near & ~at_lower, hi - off, q)
    return q


def exact_qp(ctrl, J, dx, q, dq0, dt=DT):
    """Independent reference: the QP as bounded least squares, the better of scipy's BVLS and
    TRF (BVLS alone misses the optimum now and then)."""
    n = J.shape[1]
    A = np.vstack([J, np.sqrt(ctrl.rho) * np.eye(n), np.sqrt(ctrl.w0) * np.eye(n)])
    b = np.concatenate([dx, np.zeros(n), np.sqrt(ctrl.w0) * dq0])
    lb, ub = step_bounds(q, ctrl.lower, ctrl.upper, dt, ctrl.margin, ctrl.dq_max)
    cands = [np.clip(lsq_linear(A, b, bounds=(lb, ub), method=m, tol=1e-14).x, lb, ub)
             for m in ("bvls", "trf")]
    return min(cands, key=lambda x: float(np.sum((A @ x - b) ** 2)))


def test_10000_random_steps_near_limits_never_end_beyond_a_limit(arm7):
    robot, kin = arm7
    rng = np.random.default_rng(7)
    Q = near_limit_postures(robot, 10_000, rng)
    ctrl = make_controller("qp", robot, dt=DT)
    secondaries = [JointCenter(robot.lower, robot.upper),
                   PreferredPosture(1, 3.0, speed=2.0),     # pulls joint 2 past its upper limit
                   PreferredPosture(3, -1.0, speed=2.0)]    # pulls the elbow past its lower one
    d = rng.normal(size=(len(Q), 3))
    DX = d / np.linalg.norm(d, axis=1, keepdims=True) * rng.choice([0.03, 0.3, 3.0], (len(Q), 1))
    DQ = np.empty_like(Q)
    worst = 0.0
    for i, (q, dx) in enumerate(zip(Q, DX, strict=True)):
        J = kin.jacobian(q)
        ctrl.secondary = secondaries[i % 3]
        DQ[i] = ctrl.step(J, dx, q, DT)
        if i % 50 == 0:
            ref = exact_qp(ctrl, J, dx, q, ctrl.secondary.dq0(q))
            worst = max(worst, np.abs(DQ[i] - ref).max())
    assert np.all(np.isfinite(DQ))
    Q_next = Q + DQ * DT
    assert np.all(Q_next >= robot.lower) and np.all(Q_next <= robot.upper)
    # never further into the margin band than it already was
    assert np.all(Q_next >= np.minimum(Q, robot.lower + ctrl.margin) - 1e-12)
    assert np.all(Q_next <= np.maximum(Q, robot.upper - ctrl.margin) + 1e-12)
    assert np.abs(DQ).max() <= ctrl.dq_max + 1e-12
    assert ctrl.stats["steps"] == 10_000
    assert ctrl.stats["fallbacks"] == 0, ctrl.stats
    assert worst < 1e-8             # the default solver is exact


def test_unconstrained_solution_is_the_damped_least_squares_formula(arm7):
    robot, kin = arm7
    q = robot.default
    J = kin.jacobian(q)
    dx = np.array([0.05, 0.02, -0.04])
    ctrl = make_controller("qp", robot, secondary="center")
    dq0 = ctrl.secondary.dq0(q)
    mu = ctrl.rho + ctrl.w0
    ref = np.linalg.solve(J.T @ J + mu * np.eye(7), J.T @ dx + ctrl.w0 * dq0)
    np.testing.assert_allclose(ctrl.step(J, dx, q, DT), ref, atol=1e-8)


def test_nullspace_share_of_the_secondary(arm7):
    robot, kin = arm7
    q = robot.default
    J = kin.jacobian(q)
    ctrl = make_controller("qp", robot, secondary=PreferredPosture(5, 1.4, speed=0.5))
    dq = ctrl.step(J, np.zeros(3), q, DT)
    # with dx* = 0 the QP's answer is w0/(rho+w0) of the SVD nullspace projection, up to
    # the damping's small mixing of the range space
    ref = svd_solve(J, np.zeros(3), ctrl.secondary.dq0(q)) * ctrl.w0 / (ctrl.rho + ctrl.w0)
    np.testing.assert_allclose(dq, ref, atol=5e-3 * np.linalg.norm(ref))
    assert np.linalg.norm(J @ dq) < 1e-2 * np.linalg.norm(dq)


def kkt_violation(H, g, lb, ub, x):
    """Largest violation of the box QP's optimality conditions at x, relative to the data's scale.

    For min 1/2 x^T H x + g^T x on lb <= x <= ub with H positive definite, x is the unique optimum
    iff the gradient r = H x + g vanishes on the free coordinates, r_i >= 0 at a lower bound and
    r_i <= 0 at an upper bound (a fixed coordinate, lb_i = ub_i, takes any r_i).
    """
    r = H @ x + g
    at_lb, at_ub = x <= lb, x >= ub
    viol = np.where(at_lb & at_ub, 0.0,
                    np.where(at_lb, np.maximum(0.0, -r), np.where(at_ub, np.maximum(0.0, r), np.abs(r))))
    return float(viol.max()) / (1.0 + np.abs(g).max() + np.abs(H).max() * np.abs(x).max())


def enumerated_box_qp(H, g, lb, ub):
    """The box QP's optimum by trying every assignment free / at lb / at ub (3^n, small n only)."""
    import itertools

    n = g.size
    best, best_obj = None, np.inf
    for code in itertools.product(range(3), repeat=n):
        c = np.array(code)
        x = np.where(c == 1, lb, np.where(c == 2, ub, 0.0))
        free = c == 0
        if free.any():
            rhs = -(g[free] + H[np.ix_(free, ~free)] @ x[~free])
            x[free] = np.linalg.solve(H[np.ix_(free, free)], rhs)
        if np.any(x < lb - 1e-12) or np.any(x > ub + 1e-12):
            continue
        v = 0.5 * x @ H @ x + g @ x
        if v < best_obj:
            best, best_obj = x, v
    return best


def test_box_solver_on_random_box_qps():
    rng = np.random.default_rng(5)
    for trial in range(600):
        n = int(rng.integers(1, 13))
        M = rng.normal(size=(n, n))
        H = M @ M.T + 10.0 ** rng.uniform(-6, 0) * np.eye(n)   # condition numbers up to ~1e7
        g = rng.normal(size=n) * 10.0 ** rng.uniform(-2, 2)
        lb = -rng.uniform(0, 2, size=n)
        ub = rng.uniform(0, 2, size=n)
        if trial % 4 == 0:
            lb = lb + 1.5                                       # boxes that exclude 0
            ub = lb + rng.uniform(0, 1, size=n) * (rng.random(n) < 0.8)   # some lb == ub

        def obj(v, H=H, g=g):
            return 0.5 * v @ H @ v + g @ v

        x, state = solve_box_qp(H, g, lb, ub)
        assert x is not None
        assert np.all(x >= lb) and np.all(x <= ub)
        # the optimality certificate: H is positive definite, so KKT at x means x is the optimum
        assert kkt_violation(H, g, lb, ub, x) <= 1e-10, trial
        # and no worse than SciPy's BVLS (which, in SciPy 1.17, misses the optimum now and then)
        L = np.linalg.cholesky(H)
        ref = lsq_linear(L.T, -np.linalg.solve(L, g), bounds=(lb, np.maximum(ub, lb + 1e-12)),
                         method="bvls", tol=1e-15).x
        ref = np.clip(ref, lb, ub)
        assert obj(x) <= obj(ref) + 1e-9 * (1.0 + abs(obj(ref))), trial
        if n <= 6:      # an independent exact reference: every active set tried
            exact = enumerated_box_qp(H, g, lb, ub)
            tol = 1e-9 * (1.0 + abs(obj(exact)))
            d = x - exact   # strong convexity: 1/2 d^T H d <= obj(x) - obj(exact)
            assert d @ H @ d <= 4 * tol, trial
        # the working set warm-starts an identical solve: no further iteration changes x
        x2, _ = solve_box_qp(H, g, lb, ub, state=state)
        np.testing.assert_allclose(x2, x, atol=1e-12 * max(1.0, np.abs(x).max()))


# exact active-set solvers agree with BVLS to rounding; the others to their tolerances
TOL = {"box": 1e-9, "daqp": 1e-9, "qpsolvers:daqp": 1e-9, "proxsuite": 1e-4}


@pytest.mark.parametrize("solver", [s for s in available_solvers() if s != "proxsuite-warm"])
def test_every_installed_backend_solves_the_qp(arm7, solver):
    robot, kin = arm7
    rng = np.random.default_rng(11)
    ctrl = make_controller("qp", robot, solver=solver)
    for q in near_limit_postures(robot, 40, rng):
        J = kin.jacobian(q)
        dx = rng.normal(size=3) * 0.3
        dq = ctrl.step(J, dx, q, DT)
        ref = exact_qp(ctrl, J, dx, q, ctrl.secondary.dq0(q))
        np.testing.assert_allclose(dq, ref, rtol=0, atol=TOL.get(solver, 3e-3), err_msg=solver)
    assert ctrl.stats["fallbacks"] == 0


def test_unknown_and_missing_solvers_name_the_installed_ones(arm7):
    robot, _ = arm7
    with pytest.raises(UnknownNameError, match="not a known QP solver; installed: box, proxsuite,"):
        make_controller("qp", robot, solver="simplex9000")
    missing = next(s for s in ("quadprog", "clarabel", "piqp", "qpoases", "gurobi")
                   if s not in available_solvers())
    with pytest.raises(UnknownNameError, match=f"'{missing}' is not installed; installed:"):
        make_controller("qp", robot, solver=missing)


class _FailingBackend:
    name = "failing"

    def solve(self, H, g, lb, ub):
        return None


def test_solver_failure_falls_back_to_the_clipped_svd_step(arm7):
    robot, kin = arm7
    ctrl = make_controller("qp", robot, secondary="none")
    ctrl._backend = _FailingBackend()
    q = robot.lower + 0.001          # every joint inside the margin band at its lower limit
    J = kin.jacobian(q)
    dx = np.array([0.3, -0.3, 0.3])
    dq = ctrl.step(J, dx, q, DT)
    lb, ub = step_bounds(q, robot.lower, robot.upper, DT, ctrl.margin, ctrl.dq_max)
    np.testing.assert_allclose(dq, np.clip(svd_solve(J, dx, None, ctrl.damping), lb, ub))
    assert ctrl.stats["fallbacks"] == 1
    assert np.all(q + dq * DT >= robot.lower)


def test_non_finite_jacobian_gives_zero(arm7):
    robot, _ = arm7
    ctrl = make_controller("qp", robot)
    J = np.full((3, 7), np.nan)
    assert np.all(ctrl.step(J, np.ones(3), robot.default, DT) == 0.0)
    assert ctrl.stats["nonfinite"] == 1


def test_exact_singularity_bounded(arm7):
    robot, kin = arm7
    ctrl = make_controller("qp", robot)
    q = np.zeros(7)
    J = kin.jacobian(q)
    for dx in (np.array([-0.3, 0.0, 0.0]), np.array([-0.3, 0.1, 0.1]), np.array([3.0, 0, 0])):
        dq = ctrl.step(J, dx, q, DT)
        assert np.all(np.isfinite(dq)) and np.abs(dq).max() <= ctrl.dq_max
        assert np.all(q + dq * DT >= robot.lower)


def test_bad_parameters(arm7):
    robot, _ = arm7
    with pytest.raises(ConfigError, match="margin"):
        QpController(lower=[0.0], upper=[0.1], margin=0.2)
    with pytest.raises(ConfigError, match="rho"):
        QpController(lower=[0.0], upper=[1.0], rho=0.0, w0=0.0)
    with pytest.raises(ConfigError, match="dq_max"):
        QpController(lower=[0.0], upper=[1.0], dq_max=-1.0)
    with pytest.raises(ConfigError, match="valid: dt, solver"):
        make_controller("qp", robot, solvr="osqp")
