"""The plugin system: discovery, creation, params validation, persistence, the linear baseline."""

import re
from importlib import metadata

import numpy as np
import pytest
from kinlearn.errors import (
    ConfigError,
    KinlearnError,
    ModelFileError,
    PluginLoadError,
    SampleError,
    UnknownNameError,
)
from kinlearn.learners.linear import plugin as linear_plugin
from kinlearn.learning import (
    MAX_MAGNITUDE,
    LearnerSpec,
    Sample,
    check_sample,
    create,
    discover,
    load,
    read_header,
    save,
)
from kinlearn.learning.registry import load_entry_points
from kinlearn.testing import learner_checks

SPEC = LearnerSpec(3, 2, (-1, -1, -1), (1, 1, 1), seed=0)


@learner_checks(linear_plugin)
def test_linear_conformance(check):
    check()


def test_linear_is_discovered_from_the_core_entry_point():
    info = discover(refresh=True).plugins["linear"]
    assert info.distribution == "kinlearn"
    assert info.plugin is linear_plugin


def test_unknown_learner_suggests_the_closest_name():
    with pytest.raises(UnknownNameError, match="did you mean 'linear'"):
        create("linaer", SPEC)


def test_unknown_param_lists_valid_keys():
    with pytest.raises(ConfigError) as info:
        create("linear", SPEC, forgeting=0.5)
    msg = str(info.value)
    assert "did you mean 'forgetting'" in msg and "delta" in msg and "trace_max" in msg


def test_ill_typed_param_is_rejected():
    with pytest.raises(ConfigError, match="forgetting.*expected float"):
        create("linear", SPEC, forgetting="fast")
    with pytest.raises(ConfigError, match="forgetting must lie in"):
        create("linear", SPEC, forgetting=1.5)


def test_int_is_accepted_for_float_params():
    assert create("linear", SPEC, delta=10).params.delta == 10.0


def test_broken_plugin_is_reported_and_others_keep_working():
    eps = [
        metadata.EntryPoint("linear", "kinlearn.learners.linear:plugin", "kinlearn.learners"),
        metadata.EntryPoint("broken", "kinlearn_no_such_module:plugin", "kinlearn.learners"),
        metadata.EntryPoint("wrongtype", "kinlearn.learners.linear:LinearParams",
                            "kinlearn.learners"),
    ]
    cat = load_entry_points(eps)
    assert set(cat.plugins) == {"linear"}
    assert "ModuleNotFoundError" in cat.failures["broken"]
    assert "not a kinlearn.learning.LearnerPlugin" in cat.failures["wrongtype"]
    with pytest.raises(PluginLoadError, match="broken"):
        cat.get("broken")


def _trained():
    rng = np.random.default_rng(0)
    learner = create("linear", SPEC, forgetting=0.99)
    J = rng.normal(size=(2, 3))
    for _ in range(100):
        q, dq = rng.uniform(-1, 1, 3), rng.normal(size=3)
        learner.learn(Sample(q, dq, J @ q, J @ dq))
    return learner


def test_save_load_round_trip(tmp_path):
    learner = _trained()
    path = tmp_path / "m.npz"
    save(learner, path)
    back = load(path)
    assert back.name == "linear" and back.params == learner.params and back.spec == SPEC
    np.testing.assert_array_equal(back.jacobian(np.zeros(3)), learner.jacobian(np.zeros(3)))
    assert not list(tmp_path.glob(".*tmp")), "temporary file left behind"


def test_corrupt_truncated_and_foreign_files_get_clear_errors(tmp_path):
    path = tmp_path / "m.npz"
    save(_trained(), path)
    data = path.read_bytes()
    (tmp_path / "trunc.npz").write_bytes(data[: len(data) // 2])
    with pytest.raises(ModelFileError, match="trunc.npz: corrupt or truncated"):
        load(tmp_path / "trunc.npz")
    (tmp_path / "junk.npz").write_bytes(b"not a zip at all")
    with pytest.raises(ModelFileError, match="junk.npz"):
        load(tmp_path / "junk.npz")
    np.savez(tmp_path / "foreign.npz", a=np.zeros(3))
    with pytest.raises(ModelFileError, match="not a kinlearn model"):
        load(tmp_path / "foreign.npz")
    with pytest.raises(ModelFileError, match="no such model file"):
        load(tmp_path / "missing.npz")


def test_damaged_bytes_anywhere_in_a_model_file_give_a_model_file_error(tmp_path):
    """Flipped bytes in the compressed data make zlib fail (zlib.error, not an OSError)."""
    path = tmp_path / "m.npz"
    save(_trained(), path)
    data = path.read_bytes()
    outcomes = set()
    for offset in range(0, len(data) - 8, max(1, len(data) // 97)):
        bad = bytearray(data)
        bad[offset:offset + 8] = bytes(b ^ 0x5A for b in bad[offset:offset + 8])
        (tmp_path / "bad.npz").write_bytes(bytes(bad))
        try:
            load(tmp_path / "bad.npz")
            outcomes.add("loaded")
        except ModelFileError as exc:
            assert "bad.npz" in str(exc)
            outcomes.add(type(exc.__cause__).__name__ if exc.__cause__ else "ModelFileError")
    assert "error" in outcomes, outcomes          # zlib.error reached, reported as ModelFileError


def test_a_model_saved_with_another_state_layout_is_refused(tmp_path):
    learner = _trained()
    assert learner.state_version == 1
    learner.state_version = 2                     # as if saved by a plugin with a new layout
    save(learner, tmp_path / "v2.npz")
    assert read_header(tmp_path / "v2.npz")["state_version"] == 2
    with pytest.raises(ModelFileError, match="state layout 2 .* reads layout 1"):
        load(tmp_path / "v2.npz")


def test_object_arrays_are_never_pickled(tmp_path):
    learner = _trained()

    class Evil:
        def get_state(self):
            return {"x": np.array([object()], dtype=object)}

    learner.impl = Evil()  # type: ignore[assignment]
    with pytest.raises(ValueError, match="object array"):
        save(learner, tmp_path / "x.npz")


def test_forgetting_rls_keeps_P_bounded_on_unexciting_data():
    learner = create("linear", SPEC, forgetting=0.6, eig_max=100.0)
    dq = np.array([1.0, 0.0, 0.0])  # only joint 0 moves: P winds up in the others
    for _ in range(20000):
        learner.learn(Sample(np.zeros(3), dq, np.zeros(2), np.array([0.5, 0.1])))
    P = learner.impl.P
    assert np.isfinite(P).all() and np.trace(P) <= 1000.0 * 3 + 1e-6
    eig = np.linalg.eigvalsh(P)
    assert eig.min() >= -1e-9 and eig.max() <= 100.0 + 1e-9
    np.testing.assert_allclose(learner.jacobian(np.zeros(3))[:, 0], [0.5, 0.1], atol=1e-9)


def test_forgetting_rls_stays_positive_definite_on_rich_data():
    """The symmetric downdate: at lambda 0.6 the textbook form went indefinite in ~250 steps."""
    from kinlearn.rls import rls_update

    rng = np.random.default_rng(8)
    beta, P = np.zeros((7, 3)), np.eye(7) * 1000.0
    J = rng.normal(size=(3, 7))
    for _ in range(5000):
        u = rng.normal(size=7) * rng.uniform(0.01, 1.0, size=7)
        rls_update(beta, P, u, J @ u, forgetting=0.6, trace_max=7000.0)
    np.testing.assert_array_equal(P, P.T)
    assert np.linalg.eigvalsh(P).min() > 0
    np.testing.assert_allclose(beta.T, J, atol=1e-6)


def test_rls_many_equals_single_updates():
    from kinlearn.rls import rls_update, rls_update_many

    rng = np.random.default_rng(5)
    R, d, k = 4, 3, 2
    B = rng.normal(size=(R, d, k))
    P = np.stack([np.eye(d) * 10.0 for _ in range(R)])
    B1, P1 = B.copy(), P.copy()
    for _ in range(20):
        u, y, w = rng.normal(size=d), rng.normal(size=k), rng.uniform(0.1, 1.0, size=R)
        rls_update_many(B, P, u, y, w, forgetting=0.95)
        for r in range(R):
            rls_update(B1[r], P1[r], u, y, forgetting=0.95, weight=w[r])
    np.testing.assert_allclose(B, B1, rtol=1e-10)
    np.testing.assert_allclose(P, P1, rtol=1e-10)


def test_an_overflowing_sample_or_a_non_finite_state_leaves_the_linear_model_unchanged():
    learner = create("linear", SPEC)
    learner.learn(Sample(np.zeros(3), np.array([0.3, -0.2, 0.1]), np.zeros(2), np.array([0.1, 0.2])))
    before = learner.get_state()
    huge = Sample(np.zeros(3), np.array([1e200, 1.0, 0.0]), np.zeros(2), np.array([1e200, 0.0]))
    with pytest.raises(ValueError, match="overflows the RLS update; rejected"), \
            np.errstate(over="ignore", invalid="ignore"):
        learner.impl.learn(huge)   # the plugin's own guard (the wrapper refuses it earlier)
    bad = dict(before, P=np.full_like(before["P"], np.nan))
    with pytest.raises(ValueError, match="non-finite"):
        learner.set_state(bad)
    for k, v in learner.get_state().items():
        np.testing.assert_array_equal(v, before[k])
    assert np.isfinite(learner.jacobian(np.zeros(3))).all()


def test_non_finite_params_and_a_non_dict_params_field_are_refused():
    with pytest.raises(ConfigError, match="parameter 'delta' = inf is not finite"):
        create("linear", SPEC, delta=float("inf"))
    with pytest.raises(ConfigError, match="parameter 'delta' = nan is not finite"):
        create("linear", SPEC, delta=float("nan"))
    from kinlearn.scenario import load_scenario

    with pytest.raises(ConfigError, match=r"learner.params = \[1\] has the wrong type"):
        load_scenario("arm7-cartesian-linear", {"learner.params": [1]})


def test_a_non_finite_jacobian_moves_nothing_and_counts_as_90_degrees_in_a_run():
    """A plugin's NaN Jacobian: the controller answers dq = 0 (counted), the metric 90 deg."""
    from kinlearn.control import make_controller
    from kinlearn.jacobian_metrics import direction_error_deg
    from kinlearn.robots import load_robot

    J = np.full((3, 7), np.nan)
    assert direction_error_deg(J, np.ones((3, 7))) == 90.0
    ctrl = make_controller("svd", load_robot("arm7"))
    dq = ctrl.step(J, np.ones(3), load_robot("arm7").default, 0.05)
    assert np.array_equal(dq, np.zeros(7)) and ctrl.stats["nonfinite"] == 1


def _with_header(src, dst, **changes):
    import json

    from kinlearn.learning.persistence import HEADER_KEY

    with np.load(src) as npz:
        arrays = {k: npz[k] for k in npz.files}
    header = {**json.loads(arrays[HEADER_KEY].tobytes().decode()), **changes}
    arrays[HEADER_KEY] = np.frombuffer(json.dumps(header).encode(), dtype=np.uint8)
    np.savez(dst, **arrays)
    return dst


@pytest.mark.parametrize("changes, message", [
    ({"params": [1, 2]}, "header field 'params' is \\[1, 2\\], expected a mapping"),
    ({"plugin": 5}, "header field 'plugin' is 5, expected a plugin name"),
    ({"extra": "str"}, "header field 'extra' is 'str', expected a mapping"),
    ({"params": {"bogus": 1}}, "its header's params do not fit plugin 'linear'.*unknown parameter"),
])
def test_a_model_header_of_the_wrong_form_is_a_model_file_error_naming_the_file(
        tmp_path, changes, message):
    path = tmp_path / "m.npz"
    save(_trained(), path)
    bad = _with_header(path, tmp_path / "bad.npz", **changes)
    with pytest.raises(ModelFileError, match="bad.npz: " + message):
        load(bad)


def test_a_model_of_an_uninstalled_plugin_names_the_file(tmp_path):
    path = tmp_path / "m.npz"
    save(_trained(), path)
    bad = _with_header(path, tmp_path / "other.npz", plugin="nosuchplugin")
    with pytest.raises(UnknownNameError, match="other.npz: .*nosuchplugin"):
        load(bad)


def test_a_plugin_failing_inside_a_call_is_a_plugin_error_with_its_name():
    from kinlearn.errors import PluginError

    learner = create("linear", SPEC)

    class Broken:
        n_rfs = float("nan")

        def learn(self, sample):
            raise ZeroDivisionError("division by zero")

        def learn_many(self, samples):
            raise KeyError("batch")

        def jacobian(self, q):
            raise IndexError("index 9 is out of bounds")

    learner.impl = Broken()
    s = Sample(np.zeros(3), np.ones(3), np.zeros(2), np.ones(2))
    with pytest.raises(PluginError, match=r"learner 'linear' .*learn\(\) raised ZeroDivisionError"):
        learner.learn(s)
    with pytest.raises(PluginError, match=r"learn_many\(\) raised KeyError"):
        learner.learn_many([s])
    with pytest.raises(PluginError, match=r"jacobian\(q\) raised IndexError: index 9"):
        learner.jacobian(np.zeros(3))
    with pytest.raises(PluginError, match="n_rfs"):
        _ = learner.n_rfs   # the property's read raises
    learner.impl = type("Rejects", (), {"learn": lambda self, s: (_ for _ in ()).throw(
        ValueError("sample rejected"))})()
    with pytest.raises(ValueError, match="sample rejected") as info:  # passed on as it is
        learner.learn(s)
    assert type(info.value) is ValueError


def test_atomic_files_get_the_umask_permissions_and_leave_no_temporary(tmp_path):
    import os
    import stat

    from kinlearn.learning.persistence import atomic_write_bytes

    old = os.umask(0o022)
    try:
        atomic_write_bytes(tmp_path / "a.json", b"{}")
        os.umask(0o077)
        atomic_write_bytes(tmp_path / "b.json", b"{}")
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "a.json").stat().st_mode) == 0o644
    assert stat.S_IMODE((tmp_path / "b.json").stat().st_mode) == 0o600
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.json", "b.json"]


def test_the_learner_handle_refuses_bad_samples_before_the_plugin_sees_them():
    learner = _trained()
    seen = []

    class Spy:
        def learn(self, sample):
            seen.append(sample)

        def learn_many(self, samples):
            seen.extend(samples)

    learner.impl = Spy()  # type: ignore[assignment]
    good = Sample(np.zeros(3), np.ones(3), np.zeros(2), np.ones(2))
    for field, bad in (("q", np.nan), ("dq", np.inf), ("x", -np.inf), ("dx", np.nan)):
        arrays = {f: getattr(good, f).copy() for f in ("q", "dq", "x", "dx")}
        arrays[field][0] = bad
        with pytest.raises(ValueError, match="non-finite"):
            learner.learn(Sample(**arrays))
        with pytest.raises(ValueError, match="non-finite"):
            learner.learn_many([good, Sample(**arrays)])   # the whole batch is refused
    with pytest.raises(ValueError, match="expects 3 joints"):
        learner.learn(Sample(np.zeros(2), np.ones(2), np.zeros(2), np.ones(2)))
    assert seen == []
    learner.learn(good)
    assert seen == [good]


def test_a_spec_with_periodic_coordinates_is_checked_saved_and_loaded(tmp_path):
    import json

    from kinlearn.learning.persistence import HEADER_KEY

    with pytest.raises(ValueError, match="periodic needs n_task = 3 entries"):
        LearnerSpec(3, 3, (-1.0,) * 3, (1.0,) * 3, periodic=(True, False))
    assert LearnerSpec(3, 3, (-1.0,) * 3, (1.0,) * 3, periodic=(False,) * 3).periodic == ()
    spec = LearnerSpec(3, 3, (-1.0,) * 3, (1.0,) * 3, 0, (True, False, False))
    assert spec.is_periodic(0) and not spec.is_periodic(1)
    learner = create("linear", spec)
    save(learner, tmp_path / "m.npz")
    assert read_header(tmp_path / "m.npz")["spec"]["periodic"] == [True, False, False]
    assert load(tmp_path / "m.npz").spec == spec
    # a file written before the field existed loads with no periodic coordinate
    with np.load(tmp_path / "m.npz") as npz:
        arrays = {k: npz[k] for k in npz.files}
    header = json.loads(bytes(arrays[HEADER_KEY].tobytes()).decode())
    del header["spec"]["periodic"]
    arrays[HEADER_KEY] = np.frombuffer(json.dumps(header).encode(), dtype=np.uint8)
    np.savez_compressed(tmp_path / "old.npz", **arrays)
    assert load(tmp_path / "old.npz").spec.periodic == ()


def test_the_egocentric_learner_is_told_which_coordinate_is_an_angle():
    from kinlearn.experiment.setup import parts_of
    from kinlearn.scenario import load_scenario

    ego = parts_of(load_scenario("arm7-egocentric-linear"), 0)
    assert ego.source.learner.spec.periodic == (True, False, False)
    cart = parts_of(load_scenario("arm7-cartesian-linear"), 0)
    assert cart.source.learner.spec.periodic == ()


@pytest.mark.parametrize("name", ["linear", "rbfn", "xcsf", "lwpr"])
@pytest.mark.parametrize("what,sample,reason", [
    ("q far outside", Sample([1e60, 0.0, 0.0], [0.1, 0.1, 0.1], [0, 0], [0.01, 0.01]),
     "joint 0 at 1e+60 rad, more than one range outside its limits"),
    ("q one range and a bit out", Sample([3.01, 0.0, 0.0], [0.1, 0.1, 0.1], [0, 0], [0.01, 0.01]),
     "joint 0 at 3.01 rad"),
    ("dx overflowing", Sample([0.2, 0.0, 0.0], [0.1, 0.1, 0.1], [0, 0], [1e300, 0.0]),
     f"an entry of magnitude above {MAX_MAGNITUDE:g}"),
    ("dq overflowing", Sample([0.2, 0.0, 0.0], [1e300, 0.1, 0.1], [0, 0], [0.0, 0.0]),
     "magnitude above"),
    ("NaN", Sample([0.2, np.nan, 0.0], [0.1, 0.1, 0.1], [0, 0], [0.0, 0.0]), "non-finite"),
])
def test_samples_no_model_should_learn_are_refused_and_change_nothing(name, what, sample,
                                                                      reason):
    learner = create(name, SPEC)
    rng = np.random.default_rng(3)
    for _ in range(50):
        q = rng.uniform(-1, 1, 3)
        dq = rng.normal(0, 0.3, 3)
        learner.learn(Sample(q, dq, q[:2], dq[:2] + 0.1 * dq[2]))
    before = learner.get_state()
    with pytest.raises(SampleError, match=re.escape(reason)) as info:
        learner.learn(sample)
    assert isinstance(info.value, KinlearnError) and isinstance(info.value, ValueError)
    assert f"learner {name!r}" in str(info.value) and "the model is unchanged" in str(info.value)
    for k, v in learner.get_state().items():
        np.testing.assert_array_equal(v, before[k])
    with pytest.raises(SampleError):          # the batch path checks first, too
        learner.learn_many([Sample(np.zeros(3), np.zeros(3), np.zeros(2), np.zeros(2)), sample])
    for k, v in learner.get_state().items():
        np.testing.assert_array_equal(v, before[k])


def test_plugins_refuse_such_samples_themselves_through_the_public_check():
    """What the helper found: XCSF covered forever at q = 1e60; RBFN learned dx = 1e300 into NaN."""
    for name in ("rbfn", "xcsf"):
        learner = create(name, SPEC)
        with pytest.raises(SampleError, match=name):
            learner.impl.learn(Sample([1e60, 0.0, 0.0], [0.1, 0.1, 0.1], [0, 0], [0.01, 0.01]))
        with pytest.raises(SampleError):
            learner.impl.learn(Sample([0.0, 0.0, 0.0], [0.1, 0.1, 0.1], [0, 0], [1e300, 0.0]))
    ok = Sample([2.9, -2.9, 0.0], [MAX_MAGNITUDE, 0.0, 0.0], [0, 0], [0.0, -MAX_MAGNITUDE])
    check_sample(ok, SPEC)   # within one range of the limits and at the bound: accepted


def test_a_state_with_a_bad_counter_is_refused_before_the_model_changes(tmp_path):
    for name in ("linear", "rbfn"):
        learner = create(name, SPEC)
        learner.learn(Sample([0.1, 0.2, 0.3], [0.3, -0.2, 0.1], [0, 0], [0.1, 0.2]))
        before = learner.get_state()
        bad = dict(before, n_samples=np.array([1, 2]))
        bad["beta"] = before["beta"] + 1.0
        with pytest.raises(ValueError, match="n_samples must be one non-negative integer"):
            learner.set_state(bad)
        for k, v in learner.get_state().items():
            np.testing.assert_array_equal(v, before[k])
        path = tmp_path / f"{name}.npz"
        save(learner, path)
        data = dict(np.load(path))
        data["n_samples"] = np.array([1, 2])
        np.savez(path, **data)
        with pytest.raises(ModelFileError, match=str(path)):
            load(path)


def test_a_text_file_and_a_missing_state_array_get_plain_messages(tmp_path):
    text = tmp_path / "notes.npz"
    text.write_text("hello\n")
    with pytest.raises(ModelFileError, match="not an .npz archive") as info:
        load(text)
    assert "pickle" not in str(info.value)
    learner = create("linear", SPEC)
    path = tmp_path / "m.npz"
    save(learner, path)
    data = dict(np.load(path))
    del data["beta"]
    np.savez(path, **data)
    with pytest.raises(ModelFileError, match="state of plugin 'linear' lacks the array 'beta'"):
        load(path)


# --- the plugin-author API's edges: errors under KinlearnError (and still ValueError) ---------

def test_wrong_sizes_in_samples_and_jacobian_queries_are_kinlearn_errors():
    from kinlearn.errors import ShapeError

    learner = create("linear", SPEC)
    with pytest.raises(SampleError, match="q and dq differ in length: 3 vs 2") as info:
        Sample(np.zeros(3), np.zeros(2), np.zeros(2), np.zeros(2))
    assert isinstance(info.value, KinlearnError) and isinstance(info.value, ValueError)
    with pytest.raises(SampleError, match="x and dx differ in length"):
        Sample(np.zeros(3), np.zeros(3), np.zeros(2), np.zeros(1))
    with pytest.raises(ShapeError, match="q has 2 entries, expected 3") as info:
        learner.jacobian(np.zeros(2))
    assert isinstance(info.value, KinlearnError) and isinstance(info.value, ValueError)


def test_regressor_spec_checks_raise_kinlearn_errors():
    from kinlearn.errors import ShapeError
    from kinlearn.learning import RegressionSpec

    spec = RegressionSpec(2, 1)
    with pytest.raises(ShapeError, match="x has 3 entries, expected n_in = 2"):
        spec.check_input(np.zeros(3))
    with pytest.raises(ShapeError, match="y has 2 entries"):
        spec.check_sample(np.zeros(2), np.zeros(2))
    with pytest.raises(SampleError, match="non-finite sample rejected"):
        spec.check_sample(np.array([np.nan, 0.0]), np.zeros(1))
    with pytest.raises(ShapeError, match="X has shape"):
        spec.check_batch(np.zeros((4, 3)), np.zeros((4, 1)))
    with pytest.raises(SampleError, match="row 1"):
        spec.check_batch(np.array([[0.0, 0.0], [np.inf, 0.0]]), np.zeros((2, 1)))


def test_a_jacobian_query_far_outside_the_limits_or_not_finite_is_refused():
    from kinlearn.errors import NotWithinLimitsError

    learner = _trained()   # limits [-1, 1] per joint: one range is 2 rad
    calls = []
    real = learner.impl.jacobian
    learner.impl.jacobian = lambda q: calls.append(q) or real(q)
    for q in ([0.0, 3.0, 0.0], [-3.0, 0.0, 0.0], [0.0, 0.0, 2.9]):   # within one range: answered
        assert learner.jacobian(np.array(q)).shape == (2, 3)
    for q, joint, value in (([0.0, 3.01, 0.0], "q[1]", "3.01"), ([0.0, 0.0, -40.0], "q[2]", "-40"),
                            ([np.nan, 0.0, 0.0], "q[0]", "nan"), ([0.0, np.inf, 0.0], "q[1]", "inf")):
        with pytest.raises(NotWithinLimitsError) as info:
            learner.jacobian(np.array(q))
        msg = str(info.value)
        assert f"joint '{joint}' = {value} rad is outside its limits [-1, 1]" in msg, msg
        assert "learner 'linear'" in msg and "one joint range" in msg
        assert isinstance(info.value, ValueError) and info.value.joint == joint
    assert len(calls) == 3   # the refused queries never reached the plugin


@pytest.mark.parametrize("name", ["", " ", "my learner", "-x", "a=b", "rbfn\n", "analytic", None])
def test_a_plugin_name_that_is_no_entry_point_name_is_refused_at_construction(name):
    from kinlearn.learners.linear import LinearJacobian, LinearParams
    from kinlearn.learning import LearnerPlugin

    with pytest.raises(PluginLoadError, match="LearnerPlugin name = ") as info:
        LearnerPlugin(name=name, summary="s", params=LinearParams, create=LinearJacobian)
    assert repr(name) in str(info.value)


@pytest.mark.parametrize("name", ["tiles", "my-learner", "x.y_2", "XCSF2"])
def test_entry_point_style_plugin_names_are_accepted(name):
    from kinlearn.learners.linear import LinearJacobian, LinearParams
    from kinlearn.learning import LearnerPlugin

    assert LearnerPlugin(name=name, summary="s", params=LinearParams, create=LinearJacobian).name \
        == name
