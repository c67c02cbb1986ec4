"""SVD controller (thesis eq. 7.11-7.17), secondary constraints and the velocity profile."""

from __future__ import annotations

import math

import numpy as np
import pytest
from kinlearn.control import (
    JointCenter,
    NoSecondary,
    PreferredPosture,
    SvdController,
    VelocityProfile,
    desired_velocity,
    make_controller,
    make_secondary,
    profile_speed,
    smooth_damping,
    svd_solve,
)
from kinlearn.errors import ConfigError, UnknownNameError
from kinlearn.kinematics import TaskKinematics
from kinlearn.robots import load_robot

LAM = 0.005


def eq_7_17(J, dx, dq0, lam):
    """Direct transcription of eq. 7.17 with the FULL SVD (V is n x n)."""
    m, n = J.shape
    U, w, Vt = np.linalg.svd(J, full_matrices=True)
    V = Vt.T
    dq = np.zeros(n)
    for i in range(min(m, n)):
        h = lam**2 * (1 + math.cos(math.pi * w[i] / (2 * lam))) / 2 if w[i] < 2 * lam else 0.0
        den = w[i] ** 2 + h
        if den > 0:
            dq += V[:, i] * (w[i] / den) * (U[:, i] @ dx)
    for i in range(m, n):
        dq += V[:, i] * (V[:, i] @ dq0)
    return dq


# -- h(w) ------------------------------------------------------------------------------------

def test_damping_special_values():
    assert smooth_damping(0.0, LAM) == pytest.approx(LAM**2)
    assert smooth_damping(LAM, LAM) == pytest.approx(LAM**2 / 2)
    assert smooth_damping(2 * LAM, LAM) == 0.0
    assert np.all(smooth_damping(np.array([2.0001 * LAM, 0.1, 10.0]), LAM) == 0.0)


def test_damping_point_symmetry_about_lambda():
    # cos(pi/2 + a) = -cos(pi/2 - a): h(lam + t) + h(lam - t) = lam^2 on [0, lam]
    t = np.linspace(0.0, LAM, 101)
    np.testing.assert_allclose(smooth_damping(LAM + t, LAM) + smooth_damping(LAM - t, LAM),
                               LAM**2, rtol=0, atol=1e-18)


def test_damping_monotone_and_continuous_at_2_lambda():
    w = np.linspace(0.0, 3 * LAM, 3001)
    h = smooth_damping(w, LAM)
    assert np.all(np.diff(h) <= 1e-20)
    # near 2 lambda: 1 + cos(pi - d) = d^2 / 2 + O(d^4), so h ~ lambda^2 d^2 / 4 -> 0 smoothly
    d = math.pi * 1e-4
    assert smooth_damping(2 * LAM * (1 - 1e-4), LAM) == pytest.approx(LAM**2 * d**2 / 4, rel=1e-6)


def test_inverse_gain_bounded_and_zero_at_singularity():
    w = np.linspace(0.0, 0.05, 100_001)
    g = np.divide(w, w**2 + smooth_damping(w, LAM), out=np.zeros_like(w), where=w > 0)
    assert g[0] == 0.0
    assert g.max() < 0.7 / LAM                  # bounded (max ~0.674 / lambda at w ~1.13 lambda)
    big = w >= 2 * LAM
    np.testing.assert_allclose(g[big], 1 / w[big])   # plain inverse where undamped


# -- eq. 7.17 --------------------------------------------------------------------------------

@pytest.mark.parametrize("shape", [(3, 7), (3, 6), (3, 3), (2, 5), (3, 2), (6, 7)])
def test_svd_solve_matches_direct_eq_7_17(shape):
    rng = np.random.default_rng(hash(shape) % 2**32)
    m, n = shape
    for trial in range(30):
        J = rng.normal(size=shape) * rng.uniform(0.01, 1.0)
        if trial % 3 == 1:          # rank deficient with a tiny singular value (damped regime)
            U, w, Vt = np.linalg.svd(J, full_matrices=False)
            w[-1] = rng.uniform(0, 2 * LAM)
            J = (U * w) @ Vt
        if trial % 3 == 2:          # exactly rank deficient
            J[-1] = J[0] * 2.0
        dx = rng.normal(size=m)
        dq0 = rng.normal(size=n)
        np.testing.assert_allclose(svd_solve(J, dx, dq0, LAM), eq_7_17(J, dx, dq0, LAM),
                                   rtol=1e-9, atol=1e-10)


def test_nullspace_motion_does_not_move_the_task():
    rng = np.random.default_rng(3)
    for _ in range(20):
        J = rng.normal(size=(3, 7))
        dq = svd_solve(J, np.zeros(3), rng.normal(size=7), LAM)
        assert np.linalg.norm(dq) > 1e-3
        np.testing.assert_allclose(J @ dq, 0.0, atol=1e-12)


def test_well_conditioned_step_realizes_dx_exactly():
    kin = TaskKinematics.of(load_robot("arm7"))
    q = load_robot("arm7").default
    J = kin.jacobian(q)
    dx = np.array([0.1, -0.2, 0.05])
    ctrl = SvdController(secondary=JointCenter(*(load_robot("arm7").lower,
                                                 load_robot("arm7").upper)))
    np.testing.assert_allclose(J @ ctrl.step(J, dx, q, 0.05), dx, atol=1e-12)


def test_non_finite_input_gives_zero_and_is_counted():
    ctrl = SvdController()
    J = np.ones((3, 4))
    J[1, 2] = np.nan
    dq = ctrl.step(J, np.ones(3), np.zeros(4), 0.05)
    assert np.all(dq == 0.0) and ctrl.stats["nonfinite"] == 1
    dq = ctrl.step(np.ones((3, 4)), np.array([np.inf, 0, 0]), np.zeros(4), 0.05)
    assert np.all(dq == 0.0) and ctrl.stats["nonfinite"] == 2


def test_exact_singularity_bounded_joint_speeds():
    robot = load_robot("arm7")
    kin = TaskKinematics.of(robot)
    ctrl = SvdController()
    for eps in (0.0, 1e-12, 1e-8, 1e-5, 1e-3, 1e-2):
        q = np.zeros(7)
        q[3] = eps                          # elbow almost (or exactly) stretched
        J = kin.jacobian(q)
        for dx in (np.array([-0.3, 0, 0]), np.array([-0.2, 0.1, 0.2]), np.array([0.3, 0, 0])):
            dq = ctrl.step(J, dx, q, 0.05)
            assert np.all(np.isfinite(dq))
            assert np.linalg.norm(dq) <= 0.7 / LAM * np.linalg.norm(dx)
    assert ctrl.stats["damped"] > 0


def test_dq_max_scales_the_whole_step():
    J = np.array([[1e-3, 0.0], [0.0, 1.0]])
    free = SvdController(damping=0.0).step(J, np.array([0.1, 0.1]), np.zeros(2), 0.05)
    capped = SvdController(damping=0.0, dq_max=2.0).step(J, np.array([0.1, 0.1]), np.zeros(2),
                                                        0.05)
    assert np.abs(capped).max() == pytest.approx(2.0)
    np.testing.assert_allclose(capped / np.linalg.norm(capped), free / np.linalg.norm(free))


def test_bad_parameters():
    with pytest.raises(ConfigError, match="damping"):
        SvdController(damping=-1)
    with pytest.raises(ConfigError, match="dq_max"):
        SvdController(dq_max=0)


# -- secondary constraints -------------------------------------------------------------------

def test_joint_center_is_eq_8_7():
    c = JointCenter([-1.0, 0.0], [3.0, 2.0], gain=2.0)
    np.testing.assert_allclose(c.dq0(np.array([0.0, 2.0])), [2.0, -2.0])
    with pytest.raises(ConfigError):
        JointCenter([1.0], [0.0])


def test_preferred_posture_is_eq_7_15_with_a_smooth_stop():
    c = PreferredPosture(5, 1.4, speed=0.8, smoothing=0.05)
    q = np.zeros(7)
    dq0 = c.dq0(q)
    np.testing.assert_allclose(dq0, [0, 0, 0, 0, 0, 0.8, 0])      # constant speed v, eq. 7.15
    q[5] = 1.4 - 0.02                                               # inside the smoothing band
    assert c.dq0(q)[5] == pytest.approx(0.8 * 0.02 / 0.05)
    q[5] = 1.4
    assert np.all(c.dq0(q) == 0.0)
    two = PreferredPosture([0, 1], [1.0, 1.0], speed=1.0)
    np.testing.assert_allclose(np.linalg.norm(two.dq0(np.zeros(3))), 1.0)
    with pytest.raises(ConfigError):
        PreferredPosture(9, 1.0).dq0(np.zeros(7))
    with pytest.raises(ConfigError):
        PreferredPosture([1, 2], [1.0, 2.0, 3.0])


def test_no_secondary_and_factory():
    assert np.all(NoSecondary().dq0(np.ones(4)) == 0)
    robot = load_robot("arm7")
    assert isinstance(make_secondary("center", robot.lower, robot.upper), JointCenter)
    assert isinstance(make_secondary("posture", robot.lower, robot.upper, index=5, value=1.4),
                      PreferredPosture)
    with pytest.raises(UnknownNameError, match="center"):
        make_secondary("centre", robot.lower, robot.upper)
    with pytest.raises(ConfigError, match="gainz"):
        make_secondary("center", robot.lower, robot.upper, gainz=1.0)


def test_make_controller():
    robot = load_robot("arm7")
    svd = make_controller("svd", robot)
    assert isinstance(svd, SvdController) and isinstance(svd.secondary, JointCenter)
    posture = make_controller("svd", robot, secondary={"kind": "posture", "index": 5,
                                                       "value": 1.4})
    assert isinstance(posture.secondary, PreferredPosture)
    assert isinstance(make_controller("svd", robot, secondary="none").secondary, NoSecondary)
    with pytest.raises(UnknownNameError, match="did you mean 'svd'"):
        make_controller("svdd", robot)
    with pytest.raises(ConfigError, match="valid: damping"):
        make_controller("svd", robot, dampign=0.1)


def test_secondary_swaps_at_run_time():
    robot = load_robot("arm7")
    kin = TaskKinematics.of(robot)
    ctrl = make_controller("svd", robot, secondary="none")
    q = robot.default
    J = kin.jacobian(q)
    before = ctrl.step(J, np.zeros(3), q, 0.05)
    ctrl.secondary = PreferredPosture(5, 1.4)
    after = ctrl.step(J, np.zeros(3), q, 0.05)
    assert np.all(before == 0) and after[5] > 0.1


# -- velocity profile (thesis 7.4) -----------------------------------------------------------

def test_profile_speed_phases():
    pr = VelocityProfile()
    assert profile_speed(1.0, 0.1, pr) == pytest.approx(0.06)          # accelerating: a t
    assert profile_speed(1.0, 5.0, pr) == pytest.approx(0.30)          # cruising: v_max
    assert profile_speed(0.01, 5.0, pr) == pytest.approx(math.sqrt(2 * 0.6 * 0.01))  # braking
    assert profile_speed(0.001, 5.0, pr, dt=0.05) == pytest.approx(0.001 / 0.05)    # no overshoot
    assert profile_speed(0.01, 5.0, pr, dt=0.05) == pytest.approx(math.sqrt(0.012))  # cap inactive


def test_desired_velocity_direction_and_target():
    x, xt = np.array([0.0, 0.0, 0.0]), np.array([0.0, 3.0, 4.0])
    dx = desired_velocity(x, xt, 10.0, VelocityProfile())
    np.testing.assert_allclose(dx, [0.0, 0.18, 0.24])
    assert np.all(desired_velocity(xt, xt, 1.0) == 0.0)
    with pytest.raises(ConfigError, match="v_max"):
        VelocityProfile(v_max=0.0)


def test_any_array_layout_and_dtype():
    rng = np.random.default_rng(9)
    J = rng.normal(size=(3, 7))
    ref = SvdController().step(J, np.array([0.1, 0.0, 0.2]), np.zeros(7), 0.05)
    wide = np.zeros((3, 14))
    wide[:, ::2] = J
    flipped = np.ascontiguousarray(J[::-1, ::-1])[::-1, ::-1]  # negative strides, equal to J
    for variant in (np.asfortranarray(J), wide[:, ::2], flipped):
        assert not variant.flags.c_contiguous
        np.testing.assert_allclose(
            SvdController().step(variant, [0.1, 0.0, 0.2], np.zeros(7), 0.05), ref, atol=1e-12)
    np.testing.assert_allclose(
        SvdController().step(J.astype(np.float32), [0.1, 0.0, 0.2], np.zeros(7), 0.05), ref,
        atol=1e-5)


@pytest.mark.parametrize("kind", ["svd", "qp"])
def test_wrong_shapes_are_refused_before_the_kernels_read_them(kind):
    from kinlearn.control import make_controller
    from kinlearn.robots import load_robot

    robot = load_robot("arm7")
    ctrl = make_controller(kind, robot)
    q = robot.default
    with pytest.raises(ValueError, match="dx_des has shape"):
        ctrl.step(np.ones((3, 7)), np.ones(2), q, 0.05)
    with pytest.raises(ValueError, match="q has shape"):
        ctrl.step(np.ones((3, 7)), np.ones(3), q[:5], 0.05)
    with pytest.raises(ValueError, match="2-D"):
        ctrl.step(np.ones(7), np.ones(3), q, 0.05)
    if kind == "qp":
        with pytest.raises(ValueError, match="J has 5 columns, this controller drives 7"):
            ctrl.step(np.full((3, 5), 0.1), np.full(3, 0.1), q[:5], 0.05)


def test_reach_refuses_a_nan_or_short_start_posture():
    from kinlearn.control import make_controller
    from kinlearn.control.reach import reach
    from kinlearn.errors import NotWithinLimitsError
    from kinlearn.kinematics import TaskKinematics
    from kinlearn.robots import load_robot
    from kinlearn.tasks import test_set

    robot = load_robot("arm7")
    tk = TaskKinematics.of(robot)
    task = test_set(tk, 1, seed=3)[0]
    ctrl = make_controller("svd", robot)
    with pytest.raises(NotWithinLimitsError):
        reach(tk, None, ctrl, np.full(7, np.nan), task)
    with pytest.raises(ValueError, match=r"q has shape \(1,\); arm7 has 7 joints"):
        reach(tk, None, ctrl, np.zeros(1), task)
