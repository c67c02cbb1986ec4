"""The iCub servoing scene: mesh cache, welded URDF, Drake vs Pinocchio ball, PD tracking."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest

pytest.importorskip("pydrake")
pytest.importorskip("trimesh")

from kinlearn.icub import meshes  # noqa: E402
from kinlearn.icub.description import load_additions, servo_robot  # noqa: E402
from kinlearn.kinematics import Kinematics  # noqa: E402
from kinlearn.learning.persistence import current_umask  # noqa: E402
from kinlearn.robots import load_robot  # noqa: E402
from kinlearn.urdf_edit import matrix_to_rpy, rpy_to_matrix  # noqa: E402


@pytest.fixture(scope="module")
def scene():
    from kinlearn.icub.scene import SceneConfig, build_scene

    return build_scene(SceneConfig(cameras=False))


def test_rpy_round_trip():
    rng = np.random.default_rng(1)
    for _ in range(20):
        rpy = rng.uniform([-3, -1.5, -3], [3, 1.5, 3])
        R = rpy_to_matrix(rpy)
        np.testing.assert_allclose(R, pin.rpy.rpyToMatrix(*rpy), atol=1e-12)
        np.testing.assert_allclose(rpy_to_matrix(matrix_to_rpy(R)), R, atol=1e-12)


def test_mesh_cache_is_written_once_and_reused(tmp_path, monkeypatch):
    monkeypatch.setenv("KINLEARN_CACHE", str(tmp_path / "cache"))
    robot = load_robot("icub-left-arm-neck")
    root = ET.parse(robot.urdf).getroot()
    hand = [v for v in root.iter("visual")
            if v.find("geometry/mesh").get("filename").endswith("icub_l_hand.dae")]
    small = ET.Element("robot", name="hand_only")
    link = ET.SubElement(small, "link", name="l_hand")
    link.append(hand[0])
    urdf = tmp_path / "hand.urdf"
    urdf.write_text(ET.tostring(small, encoding="unicode"))
    folder, table = meshes.convert_meshes(urdf, robot.package_dirs)
    assert folder.parent == tmp_path / "cache"
    (uri,) = table
    parts = table[uri]
    assert len(parts) == 2 and all((folder / p.file).is_file() for p in parts)
    text = (folder / parts[0].file).read_text()
    assert "\nvn " in text and "\nf " in text, "OBJ without normals or faces"
    assert not [p for p in (tmp_path / "cache").iterdir() if ".tmp-" in p.name]
    # a shared cache: the folder gets the umask's permissions, not mkdtemp's 0700
    assert folder.stat().st_mode & 0o777 == 0o777 & ~current_umask()
    stamp = (folder / parts[0].file).stat().st_mtime_ns
    folder2, table2 = meshes.convert_meshes(urdf, robot.package_dirs)
    assert folder2 == folder and table2 == table
    assert (folder / parts[0].file).stat().st_mtime_ns == stamp, "cache was rewritten"
    # Y_UP turned to z up: the hand box is 24 mm thick along the URDF's y, 65 mm wide along z.
    import trimesh

    box = trimesh.util.concatenate([trimesh.load(folder / p.file, force="mesh") for p in parts])
    np.testing.assert_allclose(box.extents, [0.069, 0.024, 0.065], atol=1e-3)


def test_missing_mesh_is_a_clear_error(tmp_path):
    from kinlearn import KinlearnError

    urdf = tmp_path / "bad.urdf"
    urdf.write_text('<robot name="x"><link name="a"><visual><geometry>'
                    '<mesh filename="package://nowhere/m.dae"/></geometry></visual></link></robot>')
    with pytest.raises(KinlearnError, match="nowhere/m.dae"):
        meshes.convert_meshes(urdf, (tmp_path,))


def test_welded_urdf_ball_matches_catalog_hand_plus_offset():
    """Ground truth: the servo URDF's ball == catalog robot's l_hand_dh_frame + fixed offset."""
    robot = servo_robot()
    kin = Kinematics(robot)
    assert kin.model.nq == 6
    base = Kinematics(load_robot("icub-left-arm-neck"))
    offset = np.array(load_additions().ball.xyz)
    rng = np.random.default_rng(0)
    hand_id = base.model.getFrameId("l_hand_dh_frame")
    head_id = base.model.getFrameId("head")
    for _ in range(10):
        q = rng.uniform(robot.lower, robot.upper)
        qm = base._set(q)
        pin.forwardKinematics(base.model, base.data, qm)
        pin.updateFramePlacements(base.model, base.data)
        X_H, X_D = base.data.oMf[head_id], base.data.oMf[hand_id]
        expect = X_H.rotation.T @ (X_D.act(offset) - X_H.translation)
        np.testing.assert_allclose(kin.position(q), expect, atol=1e-12)


def test_drake_ball_matches_pinocchio(scene):
    diagram, pieces = scene
    ctx = diagram.CreateDefaultContext()
    kin = Kinematics(pieces.robot)
    rng = np.random.default_rng(2)
    for _ in range(10):
        q = rng.uniform(pieces.robot.lower, pieces.robot.upper)
        pieces.set_posture(ctx, q)
        np.testing.assert_allclose(pieces.positions(ctx), q)
        np.testing.assert_allclose(pieces.ball_in_head(ctx), kin.position(q), atol=1e-9)


def test_pd_actuators_track_the_integrated_command(scene):
    from pydrake.systems.analysis import Simulator

    diagram, pieces = scene
    ctx = diagram.CreateDefaultContext()
    q0 = np.array([-1.3, 0.4, 0.6, 0.8, -0.3, 0.2])
    pieces.set_posture(ctx, q0)
    dq = np.array([0.2, -0.1, 0.15, 0.2, 0.1, -0.2])
    diagram.get_input_port(0).FixValue(ctx, dq)
    sim = Simulator(diagram, ctx)
    sim.AdvanceTo(1.0)
    q_cmd = pieces.integrator.desired_position_output.Eval(
        pieces.integrator.GetMyContextFromRoot(ctx))
    # updates at t = 0, 0.05, ..., 0.95: 20 periods of 0.05 s
    np.testing.assert_allclose(q_cmd, q0 + dq * 1.0, atol=1e-9)
    err = np.abs(pieces.positions(ctx) - q_cmd)
    assert err.max() < 0.03, f"PD tracking error {err} rad"
    diagram.get_input_port(0).FixValue(ctx, np.zeros(6))
    sim.AdvanceTo(2.0)
    err = np.abs(pieces.positions(ctx) - q_cmd)
    assert err.max() < 2e-3, f"PD steady-state error {err} rad"
