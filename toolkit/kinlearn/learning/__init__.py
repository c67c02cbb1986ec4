"""The learner plugin system: data types, protocols, discovery, creation and persistence."""

from kinlearn.learning.model import Learner
from kinlearn.learning.params import build_params, params_to_dict
from kinlearn.learning.persistence import load, read_header, save
from kinlearn.learning.plugin import LearnerPlugin
from kinlearn.learning.registry import Catalog, PluginInfo, create, create_regressor, discover
from kinlearn.learning.types import (
    MAX_MAGNITUDE,
    FloatArray,
    JacobianLearner,
    LearnerSpec,
    RegressionSpec,
    Regressor,
    Sample,
    check_query,
    check_sample,
)

__all__ = [
    "MAX_MAGNITUDE",
    "Catalog",
    "FloatArray",
    "JacobianLearner",
    "Learner",
    "LearnerPlugin",
    "LearnerSpec",
    "PluginInfo",
    "RegressionSpec",
    "Regressor",
    "Sample",
    "build_params",
    "check_query",
    "check_sample",
    "create",
    "create_regressor",
    "discover",
    "load",
    "params_to_dict",
    "read_header",
    "save",
]
