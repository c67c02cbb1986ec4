"""Reaching metrics (thesis 8.4): path efficiency, angular error, goals reached, aggregation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from kinlearn.metrics import METRICS, aggregate, task_metrics


def test_straight_path_is_perfect():
    x = np.linspace([0.0, 0.0, 0.0], [0.1, 0.2, -0.1], 11)
    m = task_metrics(x, True, 10, x_target=np.array([0.1, 0.2, -0.1]))
    assert m == {"gr": 100.0, "pe": pytest.approx(100.0), "ae_deg": pytest.approx(0.0, abs=1e-6),
                 "steps": 10.0}


def test_detour_path_efficiency_and_angles():
    # target (1, 1): one step along x, then one along y
    x = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
    m = task_metrics(x, False, 2, x_target=np.array([1.0, 1.0]))
    assert m["pe"] == pytest.approx(100.0 * math.sqrt(2.0) / 2.0)
    assert m["ae_deg"] == pytest.approx(22.5)     # 45 deg off, then straight: mean 22.5
    assert m["gr"] == 0.0 and m["steps"] == 2.0


def test_angular_error_against_a_direct_formula():
    rng = np.random.default_rng(0)
    x = np.cumsum(rng.normal(size=(30, 3)), axis=0)
    xt = rng.normal(size=3) * 5
    d = np.diff(x, axis=0)
    to = xt - x[:-1]
    ang = np.degrees(np.arccos(np.sum(d * to, 1) / np.linalg.norm(d, axis=1)
                               / np.linalg.norm(to, axis=1)))
    m = task_metrics(x, False, 29, xt)
    assert m["ae_deg"] == pytest.approx(ang.mean(), rel=1e-12)
    assert m["pe"] == pytest.approx(100 * np.linalg.norm(x[-1] - x[0])
                                    / np.linalg.norm(d, axis=1).sum(), rel=1e-12)


def test_degenerate_tasks():
    still = np.zeros((5, 3))
    assert task_metrics(still, False, 4, np.ones(3)) == {"gr": 0.0, "pe": 0.0, "ae_deg": 90.0,
                                                         "steps": 4.0}
    at_goal = np.zeros((1, 3))
    assert task_metrics(at_goal, True, 0, np.zeros(3))["pe"] == 100.0
    # a step without motion is left out of the angle mean
    x = np.array([[0.0, 0.0], [0.0, 0.0], [1.0, 0.0]])
    assert task_metrics(x, True, 2, np.array([2.0, 0.0]))["ae_deg"] == pytest.approx(0.0)
    with pytest.raises(ValueError, match="x_traj"):
        task_metrics(np.zeros(3), True, 0, np.zeros(3))


def test_aggregate():
    rows = [{"gr": 100.0, "pe": 99.0, "ae_deg": 1.0, "steps": 10.0},
            {"gr": 0.0, "pe": 50.0, "ae_deg": 30.0, "steps": 100.0},
            {"gr": 100.0, "pe": 90.0, "ae_deg": 5.0, "steps": 20.0}]
    agg = aggregate(rows)
    assert list(agg) == list(METRICS)
    assert agg["gr"] == pytest.approx(200 / 3)
    assert agg["pe"] == pytest.approx(239 / 3)
    assert agg["ae_deg"] == pytest.approx(12.0)
    assert agg["steps"] == pytest.approx(130 / 3)
    with pytest.raises(ValueError, match="at least one"):
        aggregate([])
    with pytest.raises(ValueError, match="ae_deg"):
        aggregate([{"gr": 1.0, "pe": 1.0, "steps": 1.0}])


def test_a_periodic_coordinate_is_measured_the_short_way_round():
    """A straight egocentric path across phi = +-pi: perfect when phi is periodic; without that
    information the 2 pi jump of the branch cut looks like a detour."""
    phi = (2.9 + 0.1 * np.arange(5) + math.pi) % (2 * math.pi) - math.pi   # +0.1 rad per step
    assert phi[-1] < 0 < phi[0]                                             # across the cut
    x = np.column_stack([phi, np.linspace(0.0, 0.4, 5), np.full(5, 0.5)])
    target = x[-1].copy()
    wrapped = task_metrics(x, True, 4, target, periodic=(True, False, False))
    assert wrapped["pe"] == pytest.approx(100.0) and wrapped["ae_deg"] == pytest.approx(0.0, abs=1e-5)
    naive = task_metrics(x, True, 4, target)
    assert naive["pe"] < 95.0 and naive["ae_deg"] > 10.0
    # the target itself may be given on the other side of the cut
    shifted = target + np.array([2 * math.pi, 0.0, 0.0])
    again = task_metrics(x, True, 4, shifted, periodic=(True, False, False))
    assert again == pytest.approx(wrapped)
    # a periodic path that needs no wrapping: the same numbers as without the argument, bit for
    # bit (the sequential kernel, not the vectorized sums of the wrapped path)
    rng = np.random.default_rng(3)
    for _ in range(50):
        y = np.cumsum(rng.normal(scale=0.05, size=(15, 3)), axis=0)
        t = rng.normal(scale=0.3, size=3)
        assert task_metrics(y, True, 14, t, periodic=(True, False, False)) == \
            task_metrics(y, True, 14, t)
    with pytest.raises(ValueError, match="periodic"):
        task_metrics(y, False, 14, t, periodic=(True, False))
