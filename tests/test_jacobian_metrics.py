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
