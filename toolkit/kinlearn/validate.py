"""``kinlearn validate``: a saved model's Jacobian against Pinocchio on random configurations."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from kinlearn.errors import ConfigError
from kinlearn.jacobian_metrics import errors_at, row_errors_at
from kinlearn.kinematics import TaskKinematics
from kinlearn.learning import LearnerSpec, load, read_header
from kinlearn.robots import Robot, catalog_chain, catalog_names, from_urdf, load_robot
from kinlearn.taskspace import TASK_SPACES

REGION_ARM = "joint box shrunk by 10% per side (where the arm's tasks are generated)"
REGION_SERVO = ("joint box shrunk by 10% per side; the iCub experiment trains only near its home "
                "posture (home +- protocol.walk_box of each arm range, the neck aimed at the "
                "ball), so most of these postures were never trained: not comparable to a "
                "run's jac_err")

# the task coordinates of each task space, in the order of J's rows
COORDINATES = {"cartesian": ("x", "y", "z"), "egocentric": ("phi", "psi", "d")}


def _check_spec(path: str | Path, spec: LearnerSpec, robot: Robot, n_task: int,
                kind: str) -> None:
    """The model's spec (its header's) against the robot and task space it is validated on.

    Raises:
        ConfigError: another number of joints or task dimensions, or other joint limits.
    """
    if spec.n_joints != robot.n_joints:
        raise ConfigError(f"{path}: model has {spec.n_joints} joints, robot {robot.name!r} "
                          f"{robot.n_joints}", source=str(path), field="spec.n_joints",
                          value=spec.n_joints, expected=str(robot.n_joints))
    if spec.n_task != n_task:
        raise ConfigError(f"{path}: model has {spec.n_task} task dimensions, the {kind} task "
                          f"space {n_task}", source=str(path), field="spec.n_task",
                          value=spec.n_task, expected=str(n_task))
    tol = dict(rtol=0, atol=1e-9)
    if not (np.allclose(spec.lower, robot.lower, **tol)
            and np.allclose(spec.upper, robot.upper, **tol)):
        def box(lo: np.ndarray, hi: np.ndarray) -> str:
            return f"{np.round(lo, 4).tolist()} .. {np.round(hi, 4).tolist()} [rad]"

        raise ConfigError(f"{path}: a model learned for the joint limits "
                          f"{box(spec.lower, spec.upper)} (its header's spec); robot "
                          f"{robot.name!r} has {box(robot.lower, robot.upper)}",
                          source=str(path), field="spec.joint_limits",
                          value=[spec.joint_lower, spec.joint_upper],
                          expected=f"the limits of {robot.name!r}")


def validate_model(path: str | Path, *, robot: str | None = None, task_space: str | None = None,
                   n: int = 1000, seed: int = 0) -> dict[str, Any]:
    """Check a model's Jacobian against Pinocchio at n uniform random q.

    Reports the relative Frobenius error of the model's J there, the direction error of its
    inverse, and the median relative error of each of J's rows, i.e. of each task coordinate
    (``row_err_median``; :mod:`kinlearn.jacobian_metrics`).

    Args:
        path: the ``.npz`` model (from ``kinlearn run`` or :func:`kinlearn.learning.save`).
        robot: robot name (``--robot``); default: the one recorded in the model's header, and
            where the header names one it must be that one. A model without one is checked
            against the robot: number of joints and joint limits.
        task_space: ``cartesian`` or ``egocentric`` (``--task-space``); default: from the
            header, which it must agree with where the header records one.
        n: number of random configurations (> 0).
        seed: their seed.

    Raises:
        ConfigError: a bad option, or a model that does not fit the robot or task space (the
            message names the file, the option and both values).
    """
    if n < 1:
        raise ConfigError(f"--samples must be a positive number of test postures, got {n}",
                          source="<command line>", field="--samples", value=n, expected="> 0")
    if task_space is not None and task_space not in TASK_SPACES:
        raise ConfigError(f"--task-space {task_space!r}: expected one of "
                          f"{', '.join(TASK_SPACES)}", source="<command line>",
                          field="--task-space", value=task_space,
                          expected=" | ".join(TASK_SPACES))
    header = read_header(path)
    extra = header.get("extra", {})
    robot_name = robot or extra.get("robot")
    if not robot_name:
        raise ConfigError(f"{path}: the header names no robot; pass --robot", source=str(path),
                          field="robot", expected="a catalog robot name")
    for key, flag, given in (("robot", "--robot", robot), ("task_space", "--task-space",
                                                            task_space)):
        recorded = extra.get(key)
        if given is not None and recorded is not None and given != recorded:
            raise ConfigError(f"{path}: the model was learned for {key} {recorded!r}, not "
                              f"{given!r}; {flag} must agree with the model's header where it "
                              "names one (or be left out)", source=str(path), field=flag,
                              value=given, expected=str(recorded))
    kind = task_space or extra.get("task_space", "cartesian")
    from kinlearn.icub.description import SERVO_ROBOT, servo_robot

    if robot is None and extra.get("joints") and extra.get("ee_frame"):   # a chain of its own
        if robot_name in catalog_names():   # of a catalog robot's URDF
            r = catalog_chain(robot_name, extra["joints"], extra["ee_frame"])
        else:                               # of a URDF of the user's
            r = from_urdf(robot_name, joints=extra["joints"], ee_frame=extra["ee_frame"])
    elif robot_name == SERVO_ROBOT:   # the iCub experiment's chain: the ball in the head frame
        r = servo_robot()
    else:
        r = load_robot(robot_name)
    unit = extra.get("distance_unit") if kind == "egocentric" else None
    tk = TaskKinematics.of(r, kind, tuple(extra["viewpoint"]) if "viewpoint" in extra else None,
                           unit)
    model = load(path)
    _check_spec(path, model.spec, r, tk.dim, kind)
    rng = np.random.default_rng(seed)
    lo, hi = model.spec.lower, model.spec.upper
    inner = (lo + 0.1 * (hi - lo), hi - 0.1 * (hi - lo))
    postures = rng.uniform(*inner, size=(n, r.n_joints))
    learned = [model.jacobian(q) for q in postures]   # each Jacobian evaluated once,
    true = [tk.jacobian(q) for q in postures]         # for both metrics
    index = range(n)
    errs, dir_errs = errors_at(learned.__getitem__, true.__getitem__, index)
    rows = np.median(row_errors_at(learned.__getitem__, true.__getitem__, index), axis=0)
    names = COORDINATES.get(kind, tuple(f"x{i}" for i in range(tk.dim)))
    return {"model": str(path), "learner": header["plugin"], "robot": robot_name,
            "task_space": kind,
            **({"distance_unit": tk.task_map.distance_unit} if kind == "egocentric" else {}),
            "n_rfs": model.n_rfs, "test_postures": n,
            "jac_err_mean": float(errs.mean()), "jac_err_median": float(np.median(errs)),
            "jac_err_q90": float(np.percentile(errs, 90)),
            "dir_err_deg_mean": float(dir_errs.mean()),
            "dir_err_deg_median": float(np.median(dir_errs)),
            "row_err_median": {c: float(e) for c, e in zip(names, rows, strict=True)},
            "region": REGION_SERVO if robot_name == SERVO_ROBOT else REGION_ARM}
