"""Task generator of the thesis protocol (8.3): shrunk box, chained tasks, displacement, seeds."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from kinlearn.errors import ConfigError, KinlearnError
from kinlearn.kinematics import TaskKinematics
from kinlearn.robots import load_robot
from kinlearn.tasks import Task, TaskStream, test_set


@pytest.fixture(scope="module")
def arm7():
    return TaskKinematics.of(load_robot("arm7"))


def test_tasks_follow_the_protocol(arm7):
    robot = arm7.robot
    span = robot.upper - robot.lower
    lo, hi = robot.lower + 0.1 * span, robot.upper - 0.1 * span
    step = 0.01 * span.min()
    tasks = test_set(arm7, n=100, seed=3)
    assert len(tasks) == 100 and all(isinstance(t, Task) for t in tasks)
    for prev, t in itertools.pairwise(tasks):
        np.testing.assert_array_equal(t.q_start, prev.q_goal)           # tasks chain
    for t in tasks:
        for q in (t.q_start, t.q_goal):
            assert np.all(q >= lo) and np.all(q <= hi)                   # 10% border kept
        p0 = arm7.position(t.q_start)
        np.testing.assert_allclose(arm7.position(t.q_goal), t.p_target, atol=1e-12)
        np.testing.assert_allclose(arm7.task_map.map(t.p_target), t.x_target)
        d = np.linalg.norm(t.p_target - p0)
        # just beyond delta_min: the last increment moves the hand by at most |J| step
        assert 0.10 < d < 0.10 + 1.0 * step
    # joint-space increments are 1% of the smallest range (0.012 rad for arm7)
    assert step == pytest.approx(0.012)


def test_seeded_and_independent(arm7):
    a = test_set(arm7, n=20, seed=11)
    b = test_set(arm7, n=20, seed=11)
    c = test_set(arm7, n=20, seed=12)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x.q_start, y.q_start)
        np.testing.assert_array_equal(x.p_target, y.p_target)
    assert not np.allclose(a[0].q_start, c[0].q_start)
    gen = np.random.default_rng(11)
    d = test_set(arm7, n=20, seed=gen)                    # a Generator works as well
    np.testing.assert_array_equal(d[5].q_goal, a[5].q_goal)


def test_stream_is_endless_and_equals_the_test_set(arm7):
    stream = TaskStream(arm7, seed=21)
    first = list(itertools.islice(stream, 30))
    more = list(itertools.islice(stream, 400))          # keeps going, redraws at the limits
    ref = test_set(arm7, n=30, seed=21)
    for x, y in zip(first, ref, strict=True):
        np.testing.assert_array_equal(x.q_goal, y.q_goal)
    np.testing.assert_array_equal(more[0].q_start, first[-1].q_goal)
    # directions are redrawn at the border: the walk covers much of the shrunk box
    Q = np.array([t.q_goal for t in first + more])
    robot = arm7.robot
    coverage = (Q.max(0) - Q.min(0)) / (0.8 * (robot.upper - robot.lower))
    assert np.all(coverage > 0.5), coverage


def test_start_posture_and_task_distance(arm7):
    robot = arm7.robot
    stream = TaskStream(arm7, seed=0, q_start=robot.default, delta_min=0.05)
    t = next(stream)
    np.testing.assert_allclose(t.q_start, np.clip(robot.default, stream.lower, stream.upper))
    assert 0.05 < np.linalg.norm(t.p_target - arm7.position(t.q_start)) < 0.07


def test_egocentric_targets_are_in_the_task_space():
    tk = TaskKinematics.of(load_robot("arm7"), "egocentric")
    t = test_set(tk, n=1, seed=0)[0]
    np.testing.assert_allclose(t.x_target, tk.task(t.q_goal))
    assert np.linalg.norm(t.p_target - tk.position(t.q_start)) > 0.10   # Cartesian distance


def test_bad_parameters(arm7):
    with pytest.raises(ConfigError, match="delta_min"):
        TaskStream(arm7, delta_min=0.0)
    with pytest.raises(ConfigError, match="border"):
        TaskStream(arm7, border=0.5)
    with pytest.raises(ConfigError, match="step_fraction"):
        TaskStream(arm7, step_fraction=0.0)
    with pytest.raises(KinlearnError, match="workspace"):
        next(TaskStream(arm7, delta_min=5.0, max_increments=2000))


def _reference_walk(task_kin, seed, n, delta_min=0.10, border=0.10, step_fraction=0.01):
    """The generator as first written, in plain NumPy: the compiled walk must equal it bit for bit."""
    robot = task_kin.robot
    span = robot.upper - robot.lower
    lo, hi = robot.lower + border * span, robot.upper - border * span
    step = step_fraction * float(np.min(span))
    rng = np.random.default_rng(seed)

    def direction(size):
        d = np.asarray(rng.standard_normal(size), dtype=np.float64)
        return d * (step / float(np.linalg.norm(d)))

    q = rng.uniform(lo, hi)
    p = task_kin.position(q)
    d = direction(q.shape[0])
    out = []
    for _ in range(n):
        q0, p0 = q, p
        while True:
            qn = q + d
            if np.any(qn < lo) or np.any(qn > hi):
                d = direction(q.shape[0])
                continue
            q = qn
            p = task_kin.position(q)
            e = p - p0
            if e @ e > delta_min ** 2:
                break
        out.append((q0.copy(), q.copy(), p.copy()))
    return out


@pytest.mark.parametrize(("robot", "space", "seed", "delta"), [
    ("arm7", "cartesian", 0, 0.10), ("arm7", "egocentric", 424242, 0.10),
    ("planar2", "cartesian", 5, 0.05), ("icub-left-arm-neck", "cartesian", 1, 0.05)])
def test_walk_equals_the_reference_bit_for_bit(robot, space, seed, delta):
    tk = TaskKinematics.of(load_robot(robot), space)
    stream = TaskStream(tk, seed=seed, delta_min=delta)
    ref = _reference_walk(tk, seed, 150, delta_min=delta)
    for t, (q0, q1, p1) in zip(itertools.islice(stream, 150), ref, strict=True):
        assert np.array_equal(t.q_start, q0)
        assert np.array_equal(t.q_goal, q1)
        assert np.array_equal(t.p_target, p1)


def test_nearest_target_moves_a_periodic_coordinate_by_whole_turns_only():
    from kinlearn.taskspace import nearest_target

    periodic = (True, False, False)
    x = np.array([3.0, 0.2, 0.5])
    near = np.array([2.5, -0.1, 0.4])
    assert nearest_target(x, near, periodic) is near              # within pi: untouched
    far = np.array([-3.0, -0.1, 0.4])                           # 0.28 rad the short way
    moved = nearest_target(x, far, periodic)
    assert moved[0] == pytest.approx(-3.0 + 2 * np.pi) and list(moved[1:]) == [-0.1, 0.4]
    assert far[0] == -3.0                                        # not modified in place
    assert nearest_target(x, far + [4 * np.pi, 0, 0], periodic)[0] == pytest.approx(moved[0])
    assert nearest_target(x, far, (False,) * 3) is far


def test_egocentric_tasks_across_the_branch_cut_take_the_short_way():
    """Test set 1 holds two tasks whose horizontal angle crosses +-pi (29 and 32): before the
    short way round, the analytic Jacobian failed both (GR 98 %), driving phi the long way."""
    from kinlearn.control import reach
    from kinlearn.experiment.engine import run_direct
    from kinlearn.experiment.setup import parts_of
    from kinlearn.scenario import load_scenario

    sc = load_scenario("arm7-egocentric-analytic", {"protocol.train_steps": 0,
                                                     "protocol.test_seed": 1})
    parts = parts_of(sc, 0)
    tk = parts.tk
    crossing = [i for i, t in enumerate(parts.test_tasks)
                if abs(tk.task(t.q_start)[0] - t.x_target[0]) > np.pi]
    assert crossing == [29, 32]
    for i in crossing:
        r = reach(tk, None, parts.test_controller, parts.test_tasks[i].q_start,
                  parts.test_tasks[i])
        assert r.reached and r.steps < 30 and r.metrics["pe"] > 95.0
    res = run_direct(sc, 0)
    assert res.final["gr"] == 100.0
    assert [res.tasks[i]["gr"] for i in crossing] == [100.0, 100.0]
