"""Ground truth: Pinocchio against finite differences and against Drake, for every catalog robot."""

import math

import numpy as np
import pytest
from kinlearn.kinematics import Kinematics, TaskKinematics
from kinlearn.robots import catalog_names, load_robot
from kinlearn.taskspace import Cartesian, Egocentric

ROBOTS = catalog_names()


def _random_q(robot, n, seed):
    return np.random.default_rng(seed).uniform(robot.lower, robot.upper, size=(n, robot.n_joints))


@pytest.mark.parametrize("name", ROBOTS)
def test_position_jacobian_matches_finite_differences(name, fd_jacobian):
    robot = load_robot(name)
    kin = Kinematics(robot)
    for q in _random_q(robot, 20, seed=1):
        J = kin.jacobian(q)
        J_fd = fd_jacobian(kin.position, q)
        assert J.shape == (3, robot.n_joints)
        np.testing.assert_allclose(J, J_fd, atol=1e-7, err_msg=f"{name} at q={q}")


@pytest.mark.parametrize("kind", ["cartesian", "egocentric"])
def test_task_jacobian_matches_finite_differences(kind, fd_jacobian):
    robot = load_robot("arm7")
    tk = TaskKinematics.of(robot, kind)
    for q in _random_q(robot, 20, seed=2):
        _, x, J = tk.task_jacobian(q)
        np.testing.assert_allclose(x, tk.task(q))
        np.testing.assert_allclose(J, fd_jacobian(tk.task, q), atol=1e-6)


def test_task_maps_have_exact_jacobians(fd_jacobian):
    rng = np.random.default_rng(3)
    for tm in (Cartesian(), Egocentric(), Egocentric(viewpoint=(0.1, -0.2, 0.3))):
        for p in rng.normal(scale=0.5, size=(50, 3)):
            np.testing.assert_allclose(tm.jacobian(p), fd_jacobian(tm.map, p), atol=1e-6)


def test_egocentric_distance_unit_scales_only_the_distance_row(fd_jacobian):
    """d in cm: the distance and its Jacobian row are 100 times the metre ones, exactly (FD)."""
    rng = np.random.default_rng(4)
    metres, cm = Egocentric(), Egocentric(distance_unit=0.01)
    for p in rng.normal(scale=0.5, size=(50, 3)):
        np.testing.assert_allclose(cm.jacobian(p), fd_jacobian(cm.map, p), rtol=1e-6, atol=1e-5)
        np.testing.assert_array_equal(cm.map(p)[:2], metres.map(p)[:2])
        assert cm.map(p)[2] == pytest.approx(100 * metres.map(p)[2], rel=1e-14)
        np.testing.assert_array_equal(cm.jacobian(p)[:2], metres.jacobian(p)[:2])
        np.testing.assert_allclose(cm.jacobian(p)[2], 100 * metres.jacobian(p)[2], rtol=1e-14)
    # the default unit is the arithmetic of the map before the unit existed, bit for bit
    vp = np.array([-0.15, 0.10, 0.0])
    for p in rng.normal(scale=0.5, size=(50, 3)):
        px, py, pz = (p - vp).tolist()
        r = float(np.hypot(px, pz))
        x_before = np.array([math.atan2(-px, -pz), math.atan2(py, r), math.sqrt(r * r + py * py)])
        r2 = px * px + pz * pz
        r, d2 = math.sqrt(r2), r2 + py * py
        d = math.sqrt(d2)
        J_before = np.array([[pz / r2, 0.0, -px / r2],
                             [-py * px / (r * d2), r / d2, -py * pz / (r * d2)],
                             [px / d, py / d, pz / d]])
        assert metres.map(p).tobytes() == x_before.tobytes()
        assert metres.jacobian(p).tobytes() == J_before.tobytes()
    robot = load_robot("arm7")
    tk = TaskKinematics.of(robot, "egocentric", None, 0.01)
    for q in _random_q(robot, 10, seed=5):
        _, x, J = tk.task_jacobian(q)
        np.testing.assert_allclose(J, fd_jacobian(tk.task, q), rtol=1e-6, atol=1e-5)


@pytest.mark.parametrize("unit", [0.0, -1.0, float("nan"), float("inf")])
def test_egocentric_distance_unit_must_be_a_positive_length(unit):
    from kinlearn.errors import ConfigError

    with pytest.raises(ConfigError, match="distance_unit"):
        Egocentric(distance_unit=unit)


def test_cartesian_task_space_has_no_distance_unit():
    from kinlearn.errors import ConfigError
    from kinlearn.taskspace import make_task_map

    assert isinstance(make_task_map("cartesian", None, 1.0), Cartesian)
    with pytest.raises(ConfigError, match="egocentric task space only"):
        make_task_map("cartesian", None, 0.01)


def test_egocentric_coordinates_follow_thesis_eq_8_8():
    ego = Egocentric(viewpoint=(-0.15, 0.10, 0.0))
    # a point straight ahead (forward is -z) at the viewpoint's height: phi = psi = 0
    phi, psi, d = ego.map(np.array([-0.15, 0.10, -0.5]))
    assert abs(phi) < 1e-12 and abs(psi) < 1e-12 and d == pytest.approx(0.5)
    p = np.array([0.2, -0.3, -0.4])
    px, py, pz = p - np.array([-0.15, 0.10, 0.0])
    dist = np.linalg.norm([px, py, pz])
    assert ego.map(p)[1] == pytest.approx(np.sign(py) * np.arccos(np.hypot(px, pz) / dist))
    assert ego.map(p)[0] == pytest.approx(np.arctan2(-px, -pz))


def test_arm7_geometry():
    kin = Kinematics(load_robot("arm7"))
    np.testing.assert_allclose(kin.position(np.zeros(7)), [0.80, 0.0, 0.0], atol=1e-12)
    q = np.zeros(7)
    q[0] = np.pi / 2  # shoulder flexion moves the stretched arm forward (-z)
    np.testing.assert_allclose(kin.position(q), [0.0, 0.0, -0.80], atol=1e-12)
    q = np.zeros(7)
    q[3] = np.pi / 2  # elbow flexion: forearm and hand point forward
    np.testing.assert_allclose(kin.position(q), [0.35, 0.0, -0.45], atol=1e-12)


def _drake_plant(robot):
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    plant = MultibodyPlant(0.0)
    parser = Parser(plant)
    for d in robot.package_dirs:
        if (d / "package.xml").is_file():
            parser.package_map().AddPackageXml(str(d / "package.xml"))
    from kinlearn.resources import erd_robots_dir

    parser.package_map().Add("example-robot-data", str(erd_robots_dir().parent))
    (model,) = parser.AddModels(str(robot.urdf))
    if robot.root != "world":
        plant.WeldFrames(plant.world_frame(), plant.GetFrameByName(robot.root, model))
    plant.Finalize()
    return plant, model


@pytest.mark.parametrize("name", ROBOTS)
def test_pinocchio_matches_drake(name):
    from pydrake.multibody.tree import JacobianWrtVariable

    robot = load_robot(name)
    kin = Kinematics(robot)
    plant, model = _drake_plant(robot)
    ctx = plant.CreateDefaultContext()
    full = kin.full_model
    q_full = np.zeros(plant.num_positions())
    for jid in range(1, full.njoints):
        jname = full.names[jid]
        if full.joints[jid].nq == 1 and jname not in robot.joints:
            joint = plant.GetJointByName(jname, model)
            q_full[joint.position_start()] = kin.q_locked_full[full.joints[jid].idx_q]
    chain = [plant.GetJointByName(j, model) for j in robot.joints]
    pos_idx = [j.position_start() for j in chain]
    vel_idx = [j.velocity_start() for j in chain]
    ee = plant.GetFrameByName(robot.ee_frame, model)
    ref = plant.GetFrameByName(robot.ref_frame, model) if robot.ref_frame else plant.world_frame()
    worst_p = worst_J = 0.0
    for q in _random_q(robot, 1000, seed=4):
        q_full[pos_idx] = q
        plant.SetPositions(ctx, q_full)
        p_drake = plant.CalcPointsPositions(ctx, ee, np.zeros(3), ref).ravel()
        J_drake = plant.CalcJacobianTranslationalVelocity(
            ctx, JacobianWrtVariable.kV, ee, np.zeros(3), ref, ref)[:, vel_idx]
        p, J = kin.position_jacobian(q)
        worst_p = max(worst_p, float(np.abs(p - p_drake).max()))
        worst_J = max(worst_J, float(np.abs(J - J_drake).max()))
    assert worst_p < 1e-9, f"{name}: position differs from Drake by {worst_p:.3g} m"
    assert worst_J < 1e-9, f"{name}: Jacobian differs from Drake by {worst_J:.3g}"
