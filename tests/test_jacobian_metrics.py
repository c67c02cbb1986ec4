"""The direction error of a learned Jacobian's inverse (kinlearn.jacobian_metrics)."""

import math

import numpy as np
import pytest
from kinlearn.jacobian_metrics import direction_error_deg, task_directions
from kinlearn.kinematics import TaskKinematics
from kinlearn.robots import load_robot


def _arm_J(seed=0):
    tk = TaskKinematics.of(load_robot("arm7"), "cartesian")
    r = tk.robot
    q = np.random.default_rng(seed).uniform(r.lower + 0.2 * (r.upper - r.lower),
                                            r.upper - 0.2 * (r.upper - r.lower))
    return tk.jacobian(q)


def test_directions_are_the_symmetric_set():
    d = task_directions(3)
    assert d.shape == (13, 3)
    np.testing.assert_allclose(np.linalg.norm(d, axis=1), 1.0)
    # no direction twice, none the negative of another
    dots = d @ d.T - np.eye(13)
    assert np.all(np.abs(dots) < 1 - 1e-9)
    assert task_directions(2).shape == (4, 2)
    with pytest.raises(ValueError, match="task dimension"):
        task_directions(0)


def test_exact_and_scaled_jacobians_have_no_direction_error():
    J = _arm_J()
    assert direction_error_deg(J, J) == pytest.approx(0.0, abs=1e-6)
    assert direction_error_deg(0.3 * J, J) == pytest.approx(0.0, abs=1e-6)   # speed, not direction
    assert direction_error_deg(np.zeros_like(J), J) == 90.0                   # no motion


def test_a_rotated_model_errs_by_the_rotation_angle():
    """J_hat = R J with R a rotation about z by theta: the arm moves by J J_hat^+ e = R^T e, so
    each direction errs by its angle to R^T e: theta for e in the xy-plane, 0 along z, and
    arccos(cos^2(a) cos(theta) + sin^2(a)) for e at elevation a."""
    J = _arm_J(1)
    theta = math.radians(20.0)
    R = np.array([[math.cos(theta), -math.sin(theta), 0], [math.sin(theta), math.cos(theta), 0],
                  [0, 0, 1]])
    expected = []
    for e in task_directions(3):
        a = math.asin(abs(e[2]))
        expected.append(math.degrees(math.acos(math.cos(a) ** 2 * math.cos(theta) + math.sin(a) ** 2)))
    assert direction_error_deg(R @ J, J) == pytest.approx(np.mean(expected), rel=1e-9)


def test_it_sees_an_error_in_the_weak_direction_that_jac_err_barely_sees():
    """The same Frobenius-size error costs far more direction when it lies along J's weakest
    singular direction than along its strongest."""
    J = _arm_J(2)
    U, s, Vt = np.linalg.svd(J)
    size = 0.05 * np.linalg.norm(J)
    strong = J + size * np.outer(U[:, 1], Vt[0])     # moves the strong input direction
    weak = J + size * np.outer(U[:, 1], Vt[2])       # moves the weakest one
    assert np.linalg.norm(strong - J) == pytest.approx(np.linalg.norm(weak - J))
    assert direction_error_deg(weak, J) > 2.0 * direction_error_deg(strong, J)


def test_shapes_are_checked():
    with pytest.raises(ValueError, match="equal 2-D shapes"):
        direction_error_deg(np.zeros((3, 7)), np.zeros((3, 6)))


def test_compiled_and_plain_python_agree():
    from kinlearn.jacobian_metrics import _mean_angle_py

    rng = np.random.default_rng(3)
    for _ in range(20):
        J, Jh = rng.standard_normal((3, 7)), rng.standard_normal((3, 7))
        assert direction_error_deg(Jh, J) == pytest.approx(_mean_angle_py(Jh, J, task_directions(3)),
                                                           rel=1e-12)


def test_bench_learner_reports_both_jacobian_errors(tmp_path):
    import json

    from kinlearn.cli import main

    out = tmp_path / "bench.json"
    assert main(["bench", "learner", "linear", "--samples", "300", "--warmup", "300",
                 "--repeats", "1", "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    assert data["jac_err"] > 0 and 0.0 < data["dir_err_deg"] < 90.0


def test_row_errors_are_each_task_coordinates_relative_error():
    from kinlearn.jacobian_metrics import row_errors, row_errors_at

    J = np.array([[1.0, 2.0, 2.0], [0.0, 3.0, 4.0], [0.0, 0.0, 0.0]])
    J_hat = J * np.array([[1.1], [0.5], [1.0]])
    J_hat[2] = [0.0, 0.3, 0.4]                     # a zero row of J: the absolute error
    assert np.allclose(row_errors(J_hat, J), [0.1, 0.5, 0.5], rtol=0, atol=1e-15)
    assert np.array_equal(row_errors(J, J), np.zeros(3))
    qs = np.zeros((4, 3))
    assert row_errors_at(lambda q: J_hat, lambda q: J, qs).shape == (4, 3)
    assert row_errors_at(lambda q: J_hat, lambda q: J, []).shape == (0, 0)
    with pytest.raises(ValueError, match="equal 2-D shapes"):
        row_errors(J_hat[:2], J)


def test_validate_reports_the_error_of_each_task_coordinate(tmp_path, capsys):
    from kinlearn.cli import main
    from kinlearn.jacobian_metrics import row_errors_at
    from kinlearn.learning import LearnerSpec, Sample, create, load, save
    from kinlearn.validate import validate_model

    robot = load_robot("arm7")
    truth = TaskKinematics.of(robot, "egocentric")
    spec = LearnerSpec(n_joints=7, n_task=3, joint_lower=robot.lower, joint_upper=robot.upper,
                       seed=0)
    lin = create("linear", spec)
    path = tmp_path / "m.npz"
    save(lin, path, extra={"robot": "arm7", "task_space": "egocentric"})
    # an untrained model predicts J = 0: every row is wrong by exactly its own norm
    assert validate_model(path, n=20, seed=1)["row_err_median"] == {"phi": 1.0, "psi": 1.0,
                                                                    "d": 1.0}
    rng = np.random.default_rng(2)
    lo, hi = robot.lower, robot.upper
    for q in rng.uniform(lo + 0.1 * (hi - lo), hi - 0.1 * (hi - lo), (300, 7)):
        dq = rng.normal(scale=0.3, size=7)
        lin.learn(Sample(q=q, dq=dq, x=truth.task(q), dx=truth.jacobian(q) @ dq))
    save(lin, path, extra={"robot": "arm7", "task_space": "egocentric"})
    report = validate_model(path, n=20, seed=1)
    qs = np.random.default_rng(1).uniform(lo + 0.1 * (hi - lo), hi - 0.1 * (hi - lo), (20, 7))
    expected = np.median(row_errors_at(load(path).jacobian, truth.jacobian, qs), axis=0)
    assert list(report["row_err_median"]) == ["phi", "psi", "d"]
    assert np.allclose(list(report["row_err_median"].values()), expected, rtol=1e-12, atol=0)
    assert np.all(expected < 1.0)                  # the trained model is better than zero
    assert main(["validate", str(path), "--samples", "20", "--seed", "1"]) == 0
    line = [ln for ln in capsys.readouterr().out.splitlines() if "row_err_median" in ln][0]
    e = report["row_err_median"]
    assert line.split(": ")[1] == f"phi {e['phi']:.4f}, psi {e['psi']:.4f}, d {e['d']:.4f}"
    out = tmp_path / "v.json"
    assert main(["validate", str(path), "--samples", "20", "--seed", "1", "--json", str(out)]) == 0
    import json

    assert json.loads(out.read_text()) == report
    assert main(["validate", str(path), "--json", str(tmp_path)]) == 2   # a folder: refused
    assert "--json" in capsys.readouterr().err
