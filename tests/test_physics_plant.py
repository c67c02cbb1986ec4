"""The physics plant (DESIGN.md ``plant: physics``): a Drake MultibodyPlant with PD actuators.

Checked against what the physics must do, not against itself: at rest with gravity compensated
the arm holds its posture exactly and sags without the compensation; under a constant command it
lags the integrated posture and settles on it once the command stops; it never leaves the joint
limits; non-chain joints are welded; and both engines give the same numbers bit for bit.
"""

import numpy as np
import pytest
from kinlearn.diagrams import run_drake
from kinlearn.experiment.engine import run_direct
from kinlearn.kinematics import Kinematics
from kinlearn.robots import load_robot
from kinlearn.scenario import load_scenario
from kinlearn.systems.physics import PhysicsSettings, PhysicsStepper, physics_urdf

DT = 0.05


@pytest.fixture(scope="module")
def arm7():
    return load_robot("arm7")


def test_at_rest_with_gravity_feedforward_the_arm_holds_and_without_it_sags(arm7):
    q0 = arm7.default + np.array([0.3, 0.4, 0.0, 0.2, 0.0, 0.0, 0.0])
    held = PhysicsStepper(robot=arm7, settings=PhysicsSettings(), dt=DT, q0=q0)
    for _ in range(20):
        q = held.step(np.zeros(7))
    np.testing.assert_allclose(q, q0, atol=1e-9)
    sag = PhysicsStepper(robot=arm7, settings=PhysicsSettings(gravity_feedforward=False),
                         dt=DT, q0=q0)
    for _ in range(20):
        q = sag.step(np.zeros(7))
    # PD alone holds against gravity only with a steady error tau_g / kp
    assert np.abs(q - q0).max() > 1e-3


def test_a_constant_command_is_tracked_with_a_lag_and_settles_on_the_integrated_posture(arm7):
    st = PhysicsStepper(robot=arm7, settings=PhysicsSettings(), dt=DT, q0=arm7.default)
    dq = np.array([0.4, -0.3, 0.2, 0.5, -0.2, 0.3, 0.1])
    q_d = arm7.default.copy()
    lags = []
    for _ in range(10):
        q_d = q_d + dq * DT
        lags.append(np.abs(st.step(dq) - q_d).max())
    assert 1e-3 < max(lags) < 0.05          # dynamics: a lag, but a tracking one
    for _ in range(40):
        q = st.step(np.zeros(7))
    np.testing.assert_allclose(q, q_d, atol=1e-4)


def test_the_arm_stays_inside_its_joint_limits(arm7):
    st = PhysicsStepper(robot=arm7, settings=PhysicsSettings(), dt=DT, q0=arm7.default)
    dq = np.full(7, 2.0)
    for _ in range(60):
        q = st.step(dq)
        assert np.all(q <= arm7.upper + 1e-3) and np.all(q >= arm7.lower - 1e-3)
    np.testing.assert_allclose(q, arm7.upper, atol=1e-3)


def test_reset_puts_the_arm_at_rest_at_the_posture(arm7):
    st = PhysicsStepper(robot=arm7, settings=PhysicsSettings(), dt=DT, q0=arm7.default)
    for _ in range(5):
        st.step(np.full(7, 0.5))
    q1 = arm7.center + 0.1
    np.testing.assert_array_equal(st.reset(q1), q1)
    np.testing.assert_allclose(st.step(np.zeros(7)), q1, atol=1e-9)   # no velocity left


def test_non_chain_joints_are_welded_where_pinocchio_holds_them():
    panda = load_robot("panda")
    text = physics_urdf(panda).read_text()
    assert "panda_finger_joint1\" type=\"fixed\"" in text and "<visual" not in text
    st = PhysicsStepper(robot=panda, settings=PhysicsSettings(), dt=DT, q0=panda.default)
    assert st.core.arm.plant.num_positions() == 7
    # the hand frame where Drake's plant puts it is where Pinocchio puts it
    plant = st.core.arm.plant
    ctx = plant.CreateDefaultContext()
    plant.SetPositions(ctx, panda.default)
    p_drake = plant.CalcRelativeTransform(ctx, plant.world_frame(),
                                          plant.GetFrameByName(panda.ee_frame)).translation()
    p_pin = Kinematics(panda).position(panda.default)
    np.testing.assert_allclose(p_drake, p_pin, atol=1e-9)


@pytest.mark.parametrize("name", ["arm7-cartesian-analytic", "arm7-cartesian-linear"])
def test_both_engines_run_the_physics_plant_to_the_same_numbers(name):
    sc = load_scenario(name, {"protocol.train_steps": 200, "protocol.test_every": 100,
                              "protocol.test_tasks": 4, "plant.kind": "physics"})
    a, b = run_direct(sc, seed=1), run_drake(sc, seed=1)
    assert a.curve == b.curve and a.tasks == b.tasks
    assert a.control_steps == b.control_steps
    kin = load_scenario(name, {"protocol.train_steps": 200, "protocol.test_every": 100,
                               "protocol.test_tasks": 4})
    assert run_direct(kin, seed=1).curve != a.curve      # the dynamics change the run
    if name.endswith("analytic"):
        assert a.final["gr"] == 100.0


def test_a_period_depends_on_the_state_and_the_command_alone(arm7):
    """Replayed in another order on another core, every period gives the same state bit for bit
    (the review found Drake's event times drifting against a running clock: 9 or 11 steps)."""
    from kinlearn.systems.physics import PhysicsCore

    a = PhysicsCore(robot=arm7, settings=PhysicsSettings(), dt=DT, q0=arm7.default)
    b = PhysicsCore(robot=arm7, settings=PhysicsSettings(), dt=DT, q0=arm7.default)
    rng = np.random.default_rng(0)
    x, pairs = a.initial, []
    for _ in range(60):
        dq = rng.normal(0, 0.5, 7)
        pairs.append((x, dq))
        x = a.advance(x, dq)
    outs = [a.advance(x0, d) for x0, d in pairs]
    for (x0, d), out in reversed(list(zip(pairs, outs))):
        np.testing.assert_array_equal(b.advance(x0, d), out)


def test_the_command_drives_the_first_plant_step_of_its_period(arm7):
    """With one plant step per period the arm still moves in the period it is commanded."""
    st = PhysicsStepper(robot=arm7, settings=PhysicsSettings(time_step=DT), dt=DT,
                        q0=arm7.default)
    assert np.abs(st.step(np.full(7, 1.0)) - arm7.default).max() > 0.01
