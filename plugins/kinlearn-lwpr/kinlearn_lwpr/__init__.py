"""kinlearn-lwpr: locally weighted projection regression as a kinlearn learner plugin.

LWPR (Vijayakumar, D'Souza & Schaal 2005), following the LWPR library of
Klanke, Vijayakumar & Schaal (2008): per-RF incremental PLS, forgetting
sufficient statistics, penalized leave-one-out distance metric adaptation
with optional meta learning, RF creation and pruning, normalization and
confidence bounds. Modules, one concept each:

* :mod:`kinlearn_lwpr.params` -- parameters and defaults
* :mod:`kinlearn_lwpr.layout`, :mod:`kinlearn_lwpr.storage` -- RF storage
* :mod:`kinlearn_lwpr.compiled`, :mod:`kinlearn_lwpr.workspace`,
  :mod:`kinlearn_lwpr.prefetch` -- how the kernels are compiled, their scratch space,
  software prefetch
* :mod:`kinlearn_lwpr.kernel` -- activation
* :mod:`kinlearn_lwpr.projection` -- PLS projections and local slopes
* :mod:`kinlearn_lwpr.statistics` -- sufficient statistics and the PLS update
* :mod:`kinlearn_lwpr.distance_metric` -- the distance metric gradient (and meta learning)
* :mod:`kinlearn_lwpr.structure` -- RF creation/pruning, adding projections
* :mod:`kinlearn_lwpr.update` -- one learning step
* :mod:`kinlearn_lwpr.prediction` -- prediction, confidence, Jacobian
* :mod:`kinlearn_lwpr.normalization` -- input and output normalization
* :mod:`kinlearn_lwpr.model`, :mod:`kinlearn_lwpr.jacobian`, :mod:`kinlearn_lwpr.regressor`
"""

from kinlearn.numba_cache import drop_stale_cache

drop_stale_cache(__file__)  # before any compiled module is imported

from kinlearn.learning import LearnerPlugin, LearnerSpec, RegressionSpec  # noqa: E402

from kinlearn_lwpr.jacobian import LwprJacobian  # noqa: E402
from kinlearn_lwpr.model import LwprModel  # noqa: E402
from kinlearn_lwpr.params import LwprParams  # noqa: E402
from kinlearn_lwpr.regressor import LwprRegressor  # noqa: E402


def make_jacobian_learner(spec: LearnerSpec, params: LwprParams) -> LwprJacobian:
    """The plugin's ``create``."""
    return LwprJacobian(spec, params)


def make_regressor(spec: RegressionSpec, params: LwprParams) -> LwprRegressor:
    """The plugin's ``create_regressor``."""
    return LwprRegressor(spec, params)


plugin = LearnerPlugin(
    name="lwpr",
    summary="locally weighted projection regression (Vijayakumar et al. 2005; thesis 8.5.4)",
    params=LwprParams,
    create=make_jacobian_learner,
    create_regressor=make_regressor,
    local=True,
)

__all__ = ["LwprJacobian", "LwprModel", "LwprParams", "LwprRegressor", "plugin"]
