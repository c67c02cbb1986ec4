"""XCSF for kinlearn: the learning classifier system of thesis ch. 4-6 as a learner plugin.

Rotating hyperellipsoidal receptive fields with binary matching on normalized inputs,
recursive-least-squares local models, accuracy-based shared fitness, a steady-state
niche GA (tournament selection, uniform crossover, mutation, guided mutation),
subsumption, fitness-weighted deletion, covering, condensation and greedy compaction.
The population is a preallocated structure of arrays; every per-sample step is
compiled with Numba.
"""

from kinlearn.numba_cache import drop_stale_cache

drop_stale_cache(__file__)  # before any compiled module is imported

from kinlearn.learning import LearnerPlugin, LearnerSpec, RegressionSpec  # noqa: E402

from kinlearn_xcsf.core import XcsfCore  # noqa: E402
from kinlearn_xcsf.jacobian import XcsfJacobian  # noqa: E402
from kinlearn_xcsf.params import XcsfParams  # noqa: E402
from kinlearn_xcsf.regressor import XcsfRegressor  # noqa: E402


def make_jacobian_learner(spec: LearnerSpec, params: XcsfParams) -> XcsfJacobian:
    """The plugin's ``create``: an XCSF Jacobian learner."""
    return XcsfJacobian(spec, params)


def make_regressor(spec: RegressionSpec, params: XcsfParams) -> XcsfRegressor:
    """The plugin's ``create_regressor``: an XCSF function approximator."""
    return XcsfRegressor(spec, params)


plugin = LearnerPlugin(
    name="xcsf",
    summary="XCSF learning classifier system: rotating ellipsoids, RLS, GA (thesis ch. 4-6)",
    params=XcsfParams,
    create=make_jacobian_learner,
    create_regressor=make_regressor,
    local=True,
)

__all__ = ["XcsfCore", "XcsfJacobian", "XcsfParams", "XcsfRegressor", "make_jacobian_learner",
           "make_regressor", "plugin"]
