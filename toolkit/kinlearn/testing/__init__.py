"""The conformance kit every learner plugin runs in its tests.

Either run everything at once::

    from kinlearn.testing import check_learner
    check_learner(plugin)

or get one pytest test per check::

    from kinlearn.testing import learner_checks

    @learner_checks(plugin)
    def test_conformance(check):
        check()
"""

from kinlearn.testing.checks import Check, ConformanceError, KitConfig, check_learner, iter_checks
from kinlearn.testing.pytest_helper import keep_on_one_worker, learner_checks
from kinlearn.testing.streams import (
    TaskPositions,
    constant_problem,
    constant_stream,
    kinematic_stream,
    relative_error,
)

__all__ = [
    "Check",
    "ConformanceError",
    "KitConfig",
    "TaskPositions",
    "check_learner",
    "constant_problem",
    "constant_stream",
    "iter_checks",
    "keep_on_one_worker",
    "kinematic_stream",
    "learner_checks",
    "relative_error",
]
