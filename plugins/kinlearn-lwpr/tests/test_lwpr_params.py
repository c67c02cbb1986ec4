import dataclasses
import re

import pytest
from kinlearn.errors import ConfigError
from kinlearn.learning import build_params
from kinlearn_lwpr import LwprParams, plugin

# lwpr_init_model in the LWPR library (lwpr.c)
LIBRARY_DEFAULTS = {
    "w_gen": 0.1, "w_prune": 1.0, "penalty": 1e-6, "init_D": 25.0, "init_alpha": 50.0,
    "update_D": True, "meta": False, "meta_rate": 250.0, "diag_only": True,
    "add_threshold": 0.5, "init_lambda": 0.999, "final_lambda": 0.99999,
    "tau_lambda": 0.9999, "init_S2": 1e-10, "kernel": "gaussian", "init_projections": 2,
}


def test_defaults_are_the_library_defaults():
    p = LwprParams()
    for name, value in LIBRARY_DEFAULTS.items():
        assert getattr(p, name) == value, name
    assert p.mode == "zeroth"


def test_every_field_is_documented():
    doc = LwprParams.__doc__ or ""
    for f in dataclasses.fields(LwprParams):
        assert re.search(rf"^\s+{f.name}:", doc, re.M), f"{f.name} lacks a docstring entry"


@pytest.mark.parametrize("field,value", [
    ("w_gen", 0.0), ("w_prune", 1.5), ("init_D", -1.0), ("init_lambda", 1.2),
    ("mode", "second"), ("kernel", "box"), ("penalty", -1e-3), ("norm_out", (0.0,)),
    ("init_D_diagonal", (1.0, -2.0)), ("min_D", -1.0), ("zeroth_jacobian", "partial"),
    ("slopes_D_scale", 0.0), ("slopes_D_scale", float("nan")), ("slopes_D_scale", "wide"),
])
def test_bad_values_raise_config_error_naming_the_field(field, value):
    with pytest.raises(ConfigError) as exc:
        build_params(LwprParams, {field: value}, owner="learner 'lwpr'")
    assert field in str(exc.value)


def test_unknown_parameter_lists_the_valid_ones():
    with pytest.raises(ConfigError) as exc:
        build_params(plugin.params, {"init_d": 27.0}, owner="learner 'lwpr'")
    assert "init_D" in str(exc.value)


@pytest.mark.parametrize("others,needs", [
    ({}, "zeroth_jacobian: slopes"),
    ({"zeroth_jacobian": "full"}, "zeroth_jacobian: slopes"),
    ({"zeroth_jacobian": "slopes", "kernel": "bisquare"}, "Gaussian"),
])
def test_slopes_D_scale_other_than_1_needs_the_slopes_and_the_gaussian(others, needs):
    with pytest.raises(ConfigError) as exc:
        build_params(LwprParams, {"slopes_D_scale": 0.5, **others}, owner="learner 'lwpr'")
    assert "slopes_D_scale" in str(exc.value) and needs in str(exc.value)


def test_slopes_D_scale_applies_in_the_first_order_mode():
    assert build_params(LwprParams, {"slopes_D_scale": 0.5, "mode": "first"},
                        owner="learner 'lwpr'").slopes_D_scale == 0.5
