"""kinlearn-rbfn: the radial basis function network learner plugin for kinlearn.

Installed, it registers the learner ``rbfn`` (entry point group ``kinlearn.learners``)::

    from kinlearn.learning import create
    learner = create("rbfn", spec, grid=3, sigma=0.25)
"""

from kinlearn.numba_cache import drop_stale_cache

drop_stale_cache(__file__)  # before any compiled module is imported

from kinlearn_rbfn.grid import Grid  # noqa: E402
from kinlearn_rbfn.jacobian import RbfnJacobian  # noqa: E402
from kinlearn_rbfn.params import RbfnParams  # noqa: E402
from kinlearn_rbfn.plugin import plugin  # noqa: E402
from kinlearn_rbfn.regressor import RbfnRegressor  # noqa: E402

__all__ = ["Grid", "RbfnJacobian", "RbfnParams", "RbfnRegressor", "plugin"]
