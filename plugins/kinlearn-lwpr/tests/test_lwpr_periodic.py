"""An output that is an angle (``LearnerSpec.periodic``): each RF learns on its own branch.

The toy: one joint, one output x = wrap(2.5 q + 0.3 sin 3q + 1) on q in [-2, 2], which crosses the
branch cut +-pi twice. Its true derivative is 2.5 + 0.9 cos 3q everywhere, the cuts included.
"""

import math

import numpy as np
import pytest
from kinlearn.learning import LearnerSpec, Sample
from kinlearn_lwpr import LwprJacobian, LwprParams
from kinlearn_lwpr.periodic import canonical, on_branch


def _wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def _angle(q):
    return 2.5 * q + 0.3 * np.sin(3 * q) + 1.0


def _slope(q):
    return 2.5 + 0.9 * np.cos(3 * q)


def _learner(periodic: bool, mode: str = "zeroth") -> LwprJacobian:
    spec = LearnerSpec(1, 1, (-2.0,), (2.0,), periodic=(True,) if periodic else ())
    learner = LwprJacobian(spec, LwprParams(init_D=100.0, joint_units="rad", mode=mode))
    rng = np.random.default_rng(0)
    for q in rng.uniform(-2.0, 2.0, size=(6000, 1)):
        learner.learn(Sample(q=q, dq=np.zeros(1), x=_wrap(_angle(q)), dx=np.zeros(1)))
    return learner


@pytest.fixture(scope="module")
def learners():
    return {True: _learner(True), False: _learner(False)}


QS = np.linspace(-1.9, 1.9, 96)
NEAR_CUT = np.abs(_wrap(_angle(QS))) > math.pi - 0.4


def test_on_branch_and_canonical():
    assert on_branch(3.0, -3.0, 2 * math.pi) == pytest.approx(3.0 - 2 * math.pi)
    assert on_branch(-3.0, 3.0, 2 * math.pi) == pytest.approx(-3.0 + 2 * math.pi)
    assert on_branch(1.0, 1.5 + 4 * math.pi, 2 * math.pi) == pytest.approx(1.0 + 4 * math.pi)
    assert on_branch(0.25, -0.5, 2 * math.pi) == 0.25          # already within half a period
    assert on_branch(3.0, -3.0, 0.0) == 3.0                    # not periodic: unchanged
    assert canonical(3.5, 2 * math.pi) == pytest.approx(3.5 - 2 * math.pi)
    assert canonical(-math.pi, 2 * math.pi) == -math.pi        # [-pi, pi): -pi stays
    assert canonical(math.pi, 2 * math.pi) == pytest.approx(-math.pi)
    assert canonical(1.25, 2 * math.pi) == 1.25
    assert canonical(7.0, 0.0) == 7.0
    below = np.nextafter(-math.pi, -np.inf)                   # rounds onto +pi in the modulo
    assert -math.pi <= canonical(below, 2 * math.pi) < math.pi


def test_periodic_output_has_the_true_slope_across_the_cut(learners):
    J = np.array([learners[True].jacobian(np.array([q]))[0, 0] for q in QS])
    assert NEAR_CUT.sum() >= 10
    rel = np.abs(J - _slope(QS)) / _slope(QS)
    # 13 RFs on a curved function: ~17 % at worst anywhere (measured); at the cut no worse
    assert rel.max() < 0.25
    assert rel[NEAR_CUT].max() < 1.5 * rel[~NEAR_CUT].max()


def test_without_the_flag_the_jump_spoils_the_slope_near_the_cut(learners):
    """The same stream learned as if the angle were an ordinary number: the check above fails."""
    J = np.array([learners[False].jacobian(np.array([q]))[0, 0] for q in QS])
    assert np.max(np.abs(J[NEAR_CUT] - _slope(QS[NEAR_CUT]))) > 5.0


def test_periodic_prediction_is_the_angle_in_its_range(learners):
    P = np.array([learners[True].predict(np.array([q]))[0][0] for q in QS])
    assert np.all((P >= -math.pi) & (P < math.pi))
    assert np.max(np.abs(_wrap(P - _angle(QS)))) < 0.05


def test_periodic_jacobian_is_the_derivative_of_the_prediction(learners, fd_jacobian):
    learner = learners[True]
    for q in QS[::7]:
        J = learner.jacobian(np.array([q]))
        # the prediction's differences taken the short way round, as the toolkit's samples do
        J_fd = fd_jacobian(
            lambda p, q=q: _wrap(learner.predict(p)[0] - learner.predict(np.array([q]))[0]),
            np.array([q]))
        np.testing.assert_allclose(J, J_fd, rtol=1e-5, atol=1e-6)


def test_first_order_ignores_the_flag():
    """First order learns dx, which the toolkit already differences the short way round."""
    a, b = _learner(True, "first"), _learner(False, "first")
    for key, value in a.get_state().items():
        np.testing.assert_array_equal(value, b.get_state()[key])


def test_the_kits_angle_check_fails_a_learner_blind_to_the_flag():
    """The conformance kit's angle check can fail: LWPR with the flag hidden from it does."""
    import dataclasses

    from kinlearn.testing import ConformanceError, iter_checks
    from kinlearn_lwpr import plugin

    blind = dataclasses.replace(
        plugin, create=lambda spec, p: plugin.create(dataclasses.replace(spec, periodic=()), p))
    check = next(c for c in iter_checks(blind) if c.name.endswith("angle-coordinate"))
    with pytest.raises(ConformanceError, match="branch cut"):
        check()
