"""The protocol machine: its test phase equals kinlearn.control.reach; phases, resets, samples."""

import numpy as np
import pytest
from kinlearn.control import make_controller, reach
from kinlearn.experiment.engine import run_direct
from kinlearn.experiment.samples import SampleBuilder
from kinlearn.experiment.setup import parts_of
from kinlearn.scenario import load_scenario


def _short(name, **extra):
    return load_scenario(name, {"protocol.train_steps": 300, "protocol.test_every": 150,
                                "protocol.test_tasks": 20, **extra})


def test_test_phase_metrics_equal_reach_on_the_same_tasks():
    sc = _short("arm7-cartesian-analytic")
    res = run_direct(sc, seed=0)
    parts = parts_of(sc, 0)
    assert parts.test_controller.secondary.gain == sc.protocol.test_secondary_gain == 0.1
    ctrl = make_controller("svd", parts.robot, secondary={"kind": "center", "gain": 0.1})
    per_task = [reach(parts.tk, None, ctrl, t.q_start, t).metrics for t in parts.test_tasks]
    for key in ("gr", "pe", "ae_deg", "steps"):
        expected = np.mean([m[key] for m in per_task])
        assert res.final[key] == pytest.approx(expected, rel=1e-9), key


def test_analytic_jacobian_reaches_every_goal():
    res = run_direct(_short("arm7-cartesian-analytic"), seed=1)
    assert res.final["gr"] == 100.0 and res.final["pe"] > 99.0 and res.final["jac_err"] == 0.0
    assert 0.0 <= res.final["dir_err_deg"] < 1e-4
    assert [row["train_step"] for row in res.curve] == [150, 300]


def test_same_seed_same_numbers_and_learning_changes_the_model():
    a = run_direct(_short("arm7-cartesian-linear"), seed=3)
    b = run_direct(_short("arm7-cartesian-linear"), seed=3)
    assert a.curve == b.curve
    learner = a.parts.source.learner
    assert learner.impl.n_samples > 100
    # J starts at 0 (relative error 1 against Pinocchio); the learned one is closer, and closer
    # after 300 steps than after 150 (measured: 0.87, 0.76)
    errs = [row["jac_err"] for row in a.curve]
    assert errs[0] < 0.95 and errs[1] < errs[0]


def test_sample_builder_timing_and_skips():
    b = SampleBuilder(np.array([-1.0, -1.0]), np.array([1.0, 1.0]), dt=0.1)
    assert b.push(np.array([0.0, 0.0]), np.array([0.0])) is None
    s = b.push(np.array([0.1, 0.0]), np.array([0.2]))
    np.testing.assert_allclose(s.q, [0.0, 0.0])  # at q_{t-1}
    np.testing.assert_allclose(s.dq, [1.0, 0.0])
    np.testing.assert_allclose(s.dx, [2.0])
    assert b.push(np.array([1.0, 0.0]), np.array([0.3])) is None  # joint at its limit
    b.reset()
    assert b.push(np.array([0.0, 0.0]), np.array([0.0])) is None  # no sample across a reset
    strict = SampleBuilder(np.array([-1.0]), np.array([1.0]), dt=1.0, min_error=0.5)
    strict.push(np.array([0.0]), np.array([0.0]))
    assert strict.push(np.array([0.1]), np.array([0.2]), J_prev=np.array([[2.0]])) is None


def test_egocentric_samples_cross_the_branch_cut_as_small_steps():
    from kinlearn.kinematics import TaskKinematics
    from kinlearn.robots import load_robot

    tk = TaskKinematics.of(load_robot("arm7"), "egocentric")
    assert tk.task_map.periodic == (True, False, False)
    vp = np.array(tk.task_map.viewpoint)
    # two points behind the viewpoint, 2 mm apart across x = vp_x: phi goes from ~+pi to ~-pi
    a, b = tk.task_map.map(vp + [-0.001, 0.0, 0.3]), tk.task_map.map(vp + [0.001, 0.0, 0.3])
    assert a[0] > 3.1 and b[0] < -3.1
    wrapped = SampleBuilder(-np.ones(1), np.ones(1), dt=0.05, periodic=tk.task_map.periodic)
    plain = SampleBuilder(-np.ones(1), np.ones(1), dt=0.05)
    for builder in (wrapped, plain):
        builder.push(np.array([0.0]), a)
    dphi_true = 0.002 / 0.3 / 0.05  # phi passes +pi increasing: +(2 mm / 0.3 m) per 0.05 s
    assert wrapped.push(np.array([0.01]), b).dx[0] == pytest.approx(dphi_true, rel=1e-3)
    assert abs(plain.push(np.array([0.01]), b).dx[0]) > 100  # the jump of 2 pi / dt
    sc = _short("arm7-egocentric-linear")
    assert parts_of(sc, 0).source.builder.periodic == (True, False, False)
    assert parts_of(_short("arm7-cartesian-linear"), 0).source.builder.periodic is None


def test_test_secondary_gain_changes_the_tests_only():
    base = _short("arm7-cartesian-linear", **{"protocol.test_secondary_gain": None})
    assert base.controller.secondary_gain == 1.0
    same = _short("arm7-cartesian-linear", **{"protocol.test_secondary_gain": 1.0})
    weak = _short("arm7-cartesian-linear", **{"protocol.test_secondary_gain": 0.0})
    a, b, c = run_direct(base, 3), run_direct(same, 3), run_direct(weak, 3)
    assert a.curve == b.curve  # the same gain in the test: the same numbers
    assert [r["pe"] for r in a.curve] != [r["pe"] for r in c.curve]
    # training is untouched: the same model, the same online statistics
    for k, v in a.parts.source.learner.get_state().items():
        np.testing.assert_array_equal(v, c.parts.source.learner.get_state()[k])
    assert [r["train_gr"] for r in a.curve] == [r["train_gr"] for r in c.curve]
    assert c.parts.test_controller.secondary.gain == 0.0


def test_the_test_interval_does_not_change_training():
    """Test phases leave training alone: a run tested every 100 steps ends with the same model
    and the same final test as one tested only at the end (so coarser test intervals give the
    full protocol's final figures)."""
    sparse = load_scenario("arm7-cartesian-rbfn", {"protocol.train_steps": 300,
                                                   "protocol.test_every": 300,
                                                   "protocol.test_tasks": 20})
    dense = load_scenario("arm7-cartesian-rbfn", {"protocol.train_steps": 300,
                                                  "protocol.test_every": 100,
                                                  "protocol.test_tasks": 20})
    a, b = run_direct(sparse, 2), run_direct(dense, 2)
    assert [r["train_step"] for r in b.curve] == [100, 200, 300]
    test_metrics = ("gr", "pe", "ae_deg", "steps", "n_rfs", "jac_err")
    assert [a.final[k] for k in test_metrics] == [b.final[k] for k in test_metrics]
    for k, v in a.parts.source.learner.get_state().items():
        np.testing.assert_array_equal(v, b.parts.source.learner.get_state()[k])


def test_test_secondary_gain_is_checked():
    from kinlearn.errors import ConfigError

    with pytest.raises(ConfigError, match=r"arm7-cartesian-linear\.yaml .*protocol\."
                       r"test_secondary_gain must be null unless controller\.secondary is center"
                       r".*'none'; add --set protocol\.test_secondary_gain=null"):
        _short("arm7-cartesian-linear", **{"protocol.test_secondary_gain": 0.1,
                                           "controller.secondary": "none"})
    with pytest.raises(ConfigError, match="must be >= 0"):
        _short("arm7-cartesian-linear", **{"protocol.test_secondary_gain": -1.0})


def _machine(**cfg):
    from kinlearn.experiment.protocol import ProtocolMachine
    from kinlearn.scenario import ProtocolConfig
    from kinlearn.tasks import Task

    def task(i):
        return Task(q_start=np.full(2, float(i)), q_goal=np.zeros(2),
                    p_target=np.array([float(i), 0.0, 0.0]), x_target=np.array([float(i), 0.0, 0.0]))

    training = (task(i) for i in range(1, 10_000))
    pc = ProtocolConfig(train_steps=50, test_every=50, test_tasks=1, **cfg)
    return ProtocolMachine(pc, 0.05, [task(0)], training, lambda: 0), task


@pytest.mark.parametrize("from_start", [False, True])
def test_train_from_start_resets_the_arm_after_every_task(from_start):
    """Continuous goal babbling keeps the arm where a reached task left it; with
    ``train_from_start`` every training task starts from its own start posture (no sample
    across the reset), as test tasks do."""
    m, task = _machine(train_from_start=from_start)
    cmd = m.start()
    np.testing.assert_array_equal(cmd.reset, task(1).q_start)
    J = np.zeros((3, 2))
    far = np.array([100.0, 0.0, 0.0])
    cmd = m.observe(task(1).q_start, far, far, J, J)    # the reset posture: a task start
    assert cmd.learn and cmd.reset is None
    # the arm reaches target 1: task 2 follows
    cmd = m.observe(np.zeros(2), task(1).p_target, task(1).x_target, J, J)
    np.testing.assert_array_equal(cmd.target, task(2).x_target)
    if from_start:
        assert not cmd.learn and cmd.t == 0.0
        np.testing.assert_array_equal(cmd.reset, task(2).q_start)
        cmd = m.observe(task(2).q_start, far, far, J, J)  # the reset counts no step
        assert cmd.learn and cmd.reset is None and m.train_step == 1
    else:
        assert cmd.learn and cmd.reset is None and m.train_step == 1


def test_train_from_start_changes_training_only_when_set():
    base = _short("arm7-cartesian-linear")
    assert base.protocol.train_from_start is False
    a = run_direct(base, 3)
    b = run_direct(_short("arm7-cartesian-linear", **{"protocol.train_from_start": True}), 3)
    assert a.curve != b.curve
    assert b.final["train_tasks"] > 0


def test_the_hand_path_metrics_equal_the_task_space_ones_in_cartesian_space():
    res = run_direct(_short("arm7-cartesian-linear"), seed=2)
    assert res.final["pe"] < 99.0       # a poor learner: the two pairs below are not trivially 100/0
    for row in (res.final, *res.tasks):
        assert row["pe_cart"] == row["pe"] and row["ae_cart_deg"] == row["ae_deg"]


def test_egocentric_tests_also_measure_the_hand_path_in_cartesian_space():
    """A hand moving on a straight line to its target point: pe_cart 100, ae_cart 0; the same
    path in egocentric coordinates (a curve) gets the task space's own, different figures."""
    from kinlearn.experiment.protocol import ProtocolMachine
    from kinlearn.metrics import task_metrics

    sc = load_scenario("arm7-egocentric-analytic", {"protocol.train_steps": 0,
                                                     "protocol.test_tasks": 3})
    parts = parts_of(sc, 0)
    tk, dt = parts.tk, sc.plant.dt
    machine = ProtocolMachine(sc.protocol, dt, parts.test_tasks, iter(parts.training), lambda: 0,
                              periodic=np.array(tk.task_map.periodic))   # as the engines do
    J = np.zeros((3, 7))
    q = parts.test_tasks[0].q_start
    machine.observe(q, tk.position(q), tk.task(q), J, J)          # after start(): to the tests
    thr = sc.protocol.goal_threshold
    paths = []
    for task in parts.test_tasks:
        p0 = tk.position(task.q_start)
        dist = np.linalg.norm(task.p_target - p0)
        assert dist > 2 * thr
        # five points short of the goal ball, then the target point: the goal is hit last
        s = np.append(np.linspace(0.0, 1.0 - 1.5 * thr / dist, 5), 1.0)
        paths.append([p0 + si * (task.p_target - p0) for si in s])
        for p in paths[-1]:
            machine.observe(task.q_start, p, tk.task_map.map(p), J, J)
    rows = machine.last_tasks
    assert len(rows) == 3 and machine.curve[-1]["gr"] == 100.0
    for task, row, path in zip(parts.test_tasks, rows, paths):
        ego = task_metrics(np.array([tk.task_map.map(p) for p in path]), True, 5, task.x_target)
        assert row["steps"] == 5
        assert row["pe_cart"] == pytest.approx(100.0, abs=1e-9)
        assert row["ae_cart_deg"] == pytest.approx(0.0, abs=1e-5)
        assert row["pe"] == ego["pe"] and row["ae_deg"] == ego["ae_deg"]
        assert row["ae_deg"] > 0.01                 # the straight line is a curve there
    assert machine.curve[-1]["ae_cart_deg"] == pytest.approx(
        np.mean([r["ae_cart_deg"] for r in rows]))
