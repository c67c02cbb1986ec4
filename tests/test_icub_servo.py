"""The section 9.2 servo law (pure), the training targets, the scenario schema."""

from __future__ import annotations

import numpy as np
import pytest
from kinlearn.errors import ConfigError
from kinlearn.icub.config import load_icub_scenario
from kinlearn.icub.description import BALL_FRAME, load_additions, servo_robot
from kinlearn.icub.perception import StereoRig
from kinlearn.icub.posture import aim_neck, head_pose, reach_arm, view_frame
from kinlearn.icub.servo import ServoConfig, ServoLaw
from kinlearn.icub.tasks import TrainingTargets, asterisk_targets
from kinlearn.kinematics import Kinematics
from kinlearn.robots import from_urdf

CENTER = np.array([-0.31, -0.16, 0.19])


@pytest.fixture(scope="module")
def world():
    robot = servo_robot()
    rig = StereoRig.from_spec(load_additions().cameras)
    kh = Kinematics(robot)
    kw = Kinematics(from_urdf(robot.urdf, joints=robot.joints, ee_frame=BALL_FRAME,
                              root=robot.root, default=list(robot.default)))
    q, err = reach_arm(kw, CENTER, robot.default)
    assert err < 1e-3
    return robot, rig, kh, kw, aim_neck(kh, rig, q)


def _law(robot, rig, **cfg):
    o, R = view_frame(rig)
    return ServoLaw(view_origin=o, view_rotation=R, lower=robot.lower, upper=robot.upper,
                    config=ServoConfig(**cfg))


def test_head_columns_centre_the_target(world):
    robot, rig, kh, kw, q = world
    law = _law(robot, rig)
    J = kh.jacobian(q)
    R_WH, p_WH = head_pose(kh, q)
    target_W = CENTER + np.array([0.0, 0.06, 0.04])
    e0 = law.view_offset(R_WH.T @ (target_W - p_WH))[:2]
    dq_h = law.head_velocity(J[:, 4:], R_WH.T @ (target_W - p_WH), 0.05)
    q2 = q.copy()
    q2[4:] += dq_h * 0.05
    R2, p2 = head_pose(kh, q2)
    e1 = law.view_offset(R2.T @ (target_W - p2))[:2]
    assert np.linalg.norm(e1) < np.linalg.norm(e0)
    # the lateral offset moves against itself (eq. 9.5), not sideways
    assert np.dot(e1 - e0, e0) / (np.linalg.norm(e1 - e0) * np.linalg.norm(e0)) < -0.95


def test_split_law_draws_the_asterisk_kinematically(world):
    """Kinematic loop with the analytic Jacobian: every ray reached, target kept centred."""
    robot, rig, kh, _, q = world
    law = _law(robot, rig)
    dt = 0.05
    for target_W in asterisk_targets(CENTER, 0.10, 8):
        for step in range(100):
            R_WH, p_WH = head_pose(kh, q)
            tgt = R_WH.T @ (target_W - p_WH)
            x, J = kh.position_jacobian(q)
            if np.linalg.norm(x - tgt) < 0.01:
                break
            dq = law.step(J, x, tgt, q, (step + 1) * dt, dt)
            assert np.all(np.isfinite(dq)) and np.abs(dq).max() <= 2.0 + 1e-12
            q = robot.clip(q + dq * dt)
            assert rig.in_view(x, 0.025), "ball left the view"
        assert np.linalg.norm(x - tgt) < 0.01, f"target {target_W} not reached"
        assert step < 30
        off = law.view_offset(tgt)
        assert np.hypot(off[0], off[1]) < 0.05, "target not kept near the view centre"


def test_singular_or_nonfinite_jacobian_gives_bounded_finite_dq(world):
    robot, rig, kh, _, q = world
    law = _law(robot, rig)
    x = kh.position(q)
    for J in (np.zeros((3, 6)), np.full((3, 6), np.nan), np.ones((3, 6))):
        dq = law.step(J, x, x + 0.05, q, 0.1, 0.05)
        assert np.all(np.isfinite(dq)) and np.abs(dq).max() <= law.config.dq_max + 1e-12
    with pytest.raises(ValueError, match="shape"):
        law.step(np.zeros((3, 4)), x, x, q, 0.1, 0.05)


def test_servo_config_rejects_bad_values():
    with pytest.raises(ConfigError, match="head_gain"):
        ServoConfig(head_gain=-1.0)


def test_training_targets_are_trackable_and_apart(world):
    robot, rig, kh, kw, q_home = world
    tt = TrainingTargets(kin_world=kw, kin_head=kh, rig=rig, radius=0.025, q_home=q_home,
                         walk_box=0.25, delta_min=0.05, seed=3)
    prev = kw.position(q_home)
    eyes = 0.5 * (rig.X_HL[:3, 3] + rig.X_HR[:3, 3])
    for _ in range(15):
        t = next(tt)
        np.testing.assert_allclose(kw.position(t.q), t.p_W, atol=1e-12)
        assert np.linalg.norm(t.p_W - prev) >= 0.05
        p_H = kh.position(t.q)
        assert rig.in_view(p_H, 0.025, 5.0) and np.linalg.norm(p_H - eyes) >= 0.25
        assert np.all(t.q[:4] >= tt.lo - 1e-12) and np.all(t.q[:4] <= tt.hi + 1e-12)
        prev = t.p_W
    again = TrainingTargets(kin_world=kw, kin_head=kh, rig=rig, radius=0.025, q_home=q_home,
                            walk_box=0.25, delta_min=0.05, seed=3)
    t0 = TrainingTargets(kin_world=kw, kin_head=kh, rig=rig, radius=0.025, q_home=q_home,
                         walk_box=0.25, delta_min=0.05, seed=3)
    np.testing.assert_array_equal(next(again).p_W, next(t0).p_W)


def test_asterisk_targets_alternate_ends_and_centre():
    pts = asterisk_targets(CENTER, 0.1, 8)
    assert len(pts) == 16
    for k in range(8):
        assert np.linalg.norm(pts[2 * k] - CENTER) == pytest.approx(0.1)
        assert pts[2 * k][0] == CENTER[0]
        np.testing.assert_array_equal(pts[2 * k + 1], CENTER)


def test_scenario_schema(tmp_path):
    sc = load_icub_scenario("icub-visual-servoing-analytic")
    assert sc.learner.name == "analytic" and sc.task_space.perception == "ideal"
    sc = load_icub_scenario("icub-visual-servoing-xcsf",
                            {"protocol.train_steps": 100, "learner.name": "rbfn",
                             "learner.params": {}})
    assert sc.protocol.train_steps == 100 and sc.learner.name == "rbfn"
    with pytest.raises(ConfigError, match="protocol.train_stepz"):
        load_icub_scenario("icub-visual-servoing-analytic", {"protocol.train_stepz": 1})
    with pytest.raises(ConfigError, match="task_space.perception"):
        load_icub_scenario("icub-visual-servoing-analytic", {"task_space.perception": "sonar"})
    with pytest.raises(ConfigError, match="protocol.step_limit"):
        load_icub_scenario("icub-visual-servoing-analytic", {"protocol.step_limit": 1.5})
    with pytest.raises(ConfigError, match="controller.v_max"):
        load_icub_scenario({"controller": {"v_max": 0.0}})
    bad = tmp_path / "bad.yaml"
    bad.write_text("experiment: icub-visual-servoing\nplant: {kp: fast}\n")
    with pytest.raises(ConfigError, match="plant.kp"):
        load_icub_scenario(bad)


def test_scenario_values_are_checked_at_load():
    """Ranges, the asterisk centre and the learner fail at load, naming the field."""
    base = "icub-visual-servoing-analytic"
    for key, value in (("task_space.quantum", -1.0), ("protocol.explore", -0.1),
                       ("protocol.home_tolerance", -0.01), ("protocol.view_margin", -5.0),
                       ("protocol.min_distance", float("nan")), ("seed", -1)):
        with pytest.raises(ConfigError, match=f"{key} must be >= 0"):
            load_icub_scenario(base, {key: value})
    for center in ([-0.3, -0.16], [-0.3, float("nan"), 0.2]):
        with pytest.raises(ConfigError, match="asterisk.center .* expected 3 finite numbers"):
            load_icub_scenario(base, {"asterisk.center": center})
    with pytest.raises(ConfigError, match="learner.name = 'xcsf_typo'.*did you mean 'xcsf'"):
        load_icub_scenario(base, {"learner.name": "xcsf_typo"})
    with pytest.raises(ConfigError, match="learner.params.no_such_param"):
        load_icub_scenario(base, {"learner.name": "xcsf", "learner.params": {"no_such_param": 1}})


def test_servo_chain_and_image_offset_jacobians_against_finite_differences(world,
                                                                            fd_jacobian):
    """The ball centre's Jacobian in the head frame, and the neck's image-offset derivative."""
    from kinlearn.icub.posture import image_offsets

    robot, rig, kh, _, q0 = world
    rng = np.random.default_rng(3)
    lo, hi = robot.lower, robot.upper
    for q in [q0, *rng.uniform(lo + 0.3 * (hi - lo), hi - 0.3 * (hi - lo), size=(4, robot.n_joints))]:
        _, J = kh.position_jacobian(q)
        J_fd = fd_jacobian(lambda x: kh.position_jacobian(x)[0], q)
        np.testing.assert_allclose(J, J_fd, rtol=1e-6, atol=1e-8)
        _, De = image_offsets(kh, rig, q)
        n_arm = robot.n_joints - De.shape[1]

        def offsets(neck, q=q, n_arm=n_arm):
            return image_offsets(kh, rig, np.concatenate([q[:n_arm], neck]))[0]

        np.testing.assert_allclose(De, fd_jacobian(offsets, q[n_arm:]), rtol=1e-6, atol=1e-8)


def test_sphere_residual_jacobian_against_finite_differences(fd_jacobian):
    from kinlearn.icub.perception import sphere_residuals

    rng = np.random.default_rng(4)
    pts = rng.normal(size=(30, 3)) * 0.03 + np.array([0.1, -0.2, 0.5])
    c = np.array([0.11, -0.19, 0.52])
    _, Jc = sphere_residuals(pts, c, 0.035)
    np.testing.assert_allclose(Jc, fd_jacobian(lambda x: sphere_residuals(pts, x, 0.035)[0], c),
                               rtol=1e-6, atol=1e-9)
