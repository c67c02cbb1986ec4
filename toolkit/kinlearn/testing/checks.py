"""The learner conformance checks: one function per check, picked by the plugin's capabilities."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

from kinlearn.errors import ConfigError
from kinlearn.learning.model import Learner
from kinlearn.learning.params import build_params
from kinlearn.learning.plugin import LearnerPlugin
from kinlearn.learning.types import LearnerSpec, RegressionSpec, Sample
from kinlearn.taskspace import wrap_difference
from kinlearn.testing.streams import (
    constant_problem,
    constant_stream,
    kinematic_stream,
    relative_error,
)


class ConformanceError(AssertionError):
    """A learner failed one or more conformance checks."""


@dataclass(frozen=True)
class KitConfig:
    """How hard the kit pushes a plugin.

    Attributes:
        params: plugin params used for every check (e.g. a finer grid for planar2).
        constant_samples: samples for the constant-Jacobian check.
        constant_tol: relative Frobenius error required on the constant Jacobian.
        planar_samples: samples of the planar2 stream.
        planar_tol: mean relative Frobenius error required on planar2 (local learners only).
        angle_samples: samples of the check with a periodic task coordinate.
        test_points: random configurations the errors are averaged over.
    """

    params: dict[str, Any] = field(default_factory=dict)
    constant_samples: int = 5000
    constant_tol: float = 1e-6
    planar_samples: int = 5000
    planar_tol: float = 0.2
    angle_samples: int = 3000
    test_points: int = 200


@dataclass(frozen=True)
class Check:
    """One named conformance check; call it to run it (raises ConformanceError)."""

    name: str
    run: Callable[[], None]

    def __call__(self) -> None:
        self.run()

    def __repr__(self) -> str:
        return self.name


def _fail(msg: str) -> None:
    raise ConformanceError(msg)


def _new(plugin: LearnerPlugin, spec: LearnerSpec, cfg: KitConfig) -> Learner:
    params = build_params(plugin.params, cfg.params, owner=f"learner {plugin.name!r}")
    return Learner(impl=plugin.create(spec, params), name=plugin.name, version="kit",
                   spec=spec, params=params, local=plugin.local,
                   state_version=plugin.state_version)


def _planar2() -> tuple[Any, LearnerSpec]:
    from kinlearn.kinematics import Kinematics
    from kinlearn.robots import load_robot

    robot = load_robot("planar2")
    return Kinematics(robot), robot.spec(n_task=3, seed=7)


def _planar_box(spec: LearnerSpec) -> tuple[np.ndarray, np.ndarray]:
    """The central half of planar2's joint ranges: where the kit's samples and tests lie."""
    c, h = 0.5 * (spec.lower + spec.upper), 0.25 * (spec.upper - spec.lower)
    return c - h, c + h


def _mean_error(learner: Learner, truth: Callable[[np.ndarray], np.ndarray],
                spec: LearnerSpec, n: int, seed: int = 99) -> float:
    rng = np.random.default_rng(seed)
    lo, hi = _planar_box(spec) if spec.n_joints == 2 else (spec.lower, spec.upper)
    errs = [relative_error(learner.jacobian(q), truth(q))
            for q in rng.uniform(lo, hi, size=(n, spec.n_joints))]
    return float(np.mean(errs))


def _states_equal(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> bool:
    if set(a) != set(b):
        return False
    return all(np.array_equal(np.asarray(a[k]), np.asarray(b[k]), equal_nan=True) for k in a)


def iter_checks(plugin: LearnerPlugin, config: KitConfig | None = None) -> Iterator[Check]:
    """The checks that apply to ``plugin``, in a stable order."""
    cfg = config or KitConfig()
    name = plugin.name

    def shapes() -> None:
        spec, J = constant_problem(seed=3)
        learner = _new(plugin, spec, cfg)
        q = np.zeros(spec.n_joints)
        for stage in ("untrained", "trained"):
            Jh = learner.jacobian(q)
            if not isinstance(Jh, np.ndarray) or Jh.shape != (spec.n_task, spec.n_joints):
                _fail(f"{name}: {stage} jacobian() returned {type(Jh).__name__} of shape "
                      f"{getattr(Jh, 'shape', None)}, expected ndarray {(spec.n_task, spec.n_joints)}")
            if Jh.dtype != np.float64 or not np.isfinite(Jh).all():
                _fail(f"{name}: {stage} jacobian() must be finite float64, got {Jh.dtype}")
            if not isinstance(learner.n_rfs, int) or learner.n_rfs < 0:
                _fail(f"{name}: n_rfs must be a non-negative int, got {learner.n_rfs!r}")
            for s in constant_stream(spec, J, 50):
                learner.learn(s)
        state = learner.get_state()
        if not isinstance(state, dict) or not state:
            _fail(f"{name}: get_state() must return a non-empty dict of arrays")
        for k, v in state.items():
            if not isinstance(k, str) or np.asarray(v).dtype == object:
                _fail(f"{name}: state entry {k!r} is not a numeric array")

    def constant() -> None:
        spec, J = constant_problem(seed=4)
        learner = _new(plugin, spec, cfg)
        learner.learn_many(list(constant_stream(spec, J, cfg.constant_samples, seed=5)))
        err = _mean_error(learner, lambda q: J, spec, cfg.test_points)
        if not err < cfg.constant_tol:
            _fail(f"{name}: constant Jacobian learned to relative error {err:.3g} after "
                  f"{cfg.constant_samples} samples; required < {cfg.constant_tol:g}")

    def planar2() -> None:
        kin, spec = _planar2()
        learner = _new(plugin, spec, cfg)
        before = _mean_error(learner, kin.jacobian, spec, cfg.test_points)
        learner.learn_many(list(kinematic_stream(kin, spec, cfg.planar_samples, seed=11,
                                                   box=_planar_box(spec))))
        after = _mean_error(learner, kin.jacobian, spec, cfg.test_points)
        if plugin.local and not after < cfg.planar_tol:
            _fail(f"{name}: planar2 Jacobian learned to mean relative error {after:.3f} after "
                  f"{cfg.planar_samples} samples; a local learner must reach < {cfg.planar_tol}")
        if not after < before:
            _fail(f"{name}: planar2 error did not improve with training ({before:.3f} -> {after:.3f})")

    def deterministic() -> None:
        kin, spec = _planar2()
        samples = list(kinematic_stream(kin, spec, 1500, seed=12))
        a, b = _new(plugin, spec, cfg), _new(plugin, spec, cfg)
        for s in samples:
            a.learn(s)
            b.learn(s)
        rng = np.random.default_rng(0)
        for q in rng.uniform(spec.lower, spec.upper, size=(50, spec.n_joints)):
            if not np.array_equal(a.jacobian(q), b.jacobian(q)):
                _fail(f"{name}: two learners with the same seed and samples differ at q={q}")

    def state_roundtrip() -> None:
        kin, spec = _planar2()
        a = _new(plugin, spec, cfg)
        a.learn_many(list(kinematic_stream(kin, spec, 1500, seed=13)))
        b = _new(plugin, spec, cfg)
        b.set_state(a.get_state())
        _same_jacobians(a, b, spec, "get_state/set_state")
        if b.n_rfs != a.n_rfs:
            _fail(f"{name}: n_rfs {a.n_rfs} became {b.n_rfs} after set_state")

    def save_load() -> None:
        import tempfile
        from pathlib import Path

        from kinlearn.learning.persistence import load, save
        from kinlearn.learning.registry import discover

        if name not in discover(refresh=True).plugins:
            _fail(f"{name}: plugin is not installed under the entry point group "
                  "'kinlearn.learners', so save/load cannot find it (pip install it first)")
        kin, spec = _planar2()
        a = _new(plugin, spec, cfg)
        a.learn_many(list(kinematic_stream(kin, spec, 1500, seed=14)))
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "model.npz"
            save(a, path)
            b = load(path)
        _same_jacobians(a, b, spec, "save/load")

    def _same_jacobians(a: Learner, b: Learner, spec: LearnerSpec, what: str) -> None:
        rng = np.random.default_rng(1)
        for q in rng.uniform(spec.lower, spec.upper, size=(50, spec.n_joints)):
            if not np.array_equal(a.jacobian(q), b.jacobian(q)):
                _fail(f"{name}: {what} changed the Jacobian at q={q}: "
                      f"{a.jacobian(q)} vs {b.jacobian(q)}")

    def survives_extreme_samples() -> None:
        # finite samples pass the toolkit's check (sizes, finiteness) and reach the plugin;
        # values this large overflow squares and products: the plugin must either refuse the
        # sample with ValueError and keep its model, or learn it and stay finite
        kin, spec = _planar2()
        learner = _new(plugin, spec, cfg)
        learner.learn_many(list(kinematic_stream(kin, spec, 300, seed=15)))
        good = next(kinematic_stream(kin, spec, 1, seed=16))
        for what, scale in (("dq and dx", {"dq": 1e200, "dx": 1e200}), ("dx", {"dx": 1e300}),
                            ("x", {"x": 1e300})):
            before = learner.get_state()
            arrays = {f: getattr(good, f) * scale.get(f, 1.0) for f in ("q", "dq", "x", "dx")}
            try:
                learner.impl.learn(Sample(**arrays))
            except ValueError:
                if not _states_equal(before, learner.get_state()):
                    _fail(f"{name}: a refused sample ({what} scaled by "
                          f"{max(scale.values()):g}) changed the model")
                continue
            state = learner.get_state()
            broken = [k for k, v in state.items()
                      if np.asarray(v).dtype.kind == "f" and not np.isfinite(v).all()]
            J = learner.jacobian(good.q)
            if broken or not np.isfinite(J).all():
                _fail(f"{name}: a finite sample with {what} scaled by {max(scale.values()):g} "
                      f"was learned and made the model non-finite ({broken or 'jacobian'}); "
                      "refuse such a sample with ValueError, leaving the model unchanged")

    def angle_coordinate() -> None:
        # x0 = wrap(a . q + b) is an angle (spec.periodic) that crosses the branch cut +-pi in
        # the box; its Jacobian is the constant A there too. A first-order learner sees the short
        # way round in dx anyway; one that regresses x must not fit the 2 pi jump
        spec = LearnerSpec(2, 2, (-1.0, -1.0), (1.0, 1.0), 8, (True, False))
        A = np.array([[2.5, 1.0], [0.4, -0.7]])
        rng = np.random.default_rng(17)

        def angle(q: np.ndarray) -> np.ndarray:
            return wrap_difference(A @ q + np.array([0.5, 0.0]), spec.periodic)

        learner = _new(plugin, spec, cfg)
        qs = rng.uniform(spec.lower, spec.upper, size=(cfg.angle_samples, 2))
        dqs = rng.normal(scale=0.5, size=qs.shape)
        learner.learn_many([Sample(q=q, dq=dq, x=angle(q), dx=A @ dq) for q, dq in zip(qs, dqs)])
        tests = rng.uniform(0.9 * spec.lower, 0.9 * spec.upper, size=(400, 2))
        err = np.array([relative_error(learner.jacobian(q), A) for q in tests])
        near = np.array([abs(angle(q)[0]) > np.pi - 0.5 for q in tests])
        at_cut, elsewhere = float(err[near].mean()), float(err[~near].mean())
        if not at_cut <= 2.0 * elsewhere + 0.05:
            _fail(f"{name}: next to the branch cut of a periodic task coordinate "
                  f"(spec.periodic) the Jacobian's mean relative error is {at_cut:.3g}, against "
                  f"{elsewhere:.3g} elsewhere (allowed: 2 x + 0.05); a learner that regresses x "
                  "itself must take the angle modulo 2 pi")

    def validates_params() -> None:
        spec, _ = constant_problem()
        try:
            build_params(plugin.params, {"no_such_parameter": 1}, owner=name)
        except ConfigError as exc:
            valid = [f.name for f in fields(plugin.params)]
            if valid and valid[0] not in str(exc):
                _fail(f"{name}: the unknown-parameter error does not list the valid keys: {exc}")
        else:
            _fail(f"{name}: an unknown parameter was accepted")
        numeric = [f for f in fields(plugin.params)
                   if isinstance(f.default, (int, float)) and not isinstance(f.default, bool)]
        if numeric:
            try:
                build_params(plugin.params, {numeric[0].name: "not a number"}, owner=name)
            except ConfigError:
                pass
            else:
                _fail(f"{name}: parameter {numeric[0].name!r} accepted a string")
        _new(plugin, spec, cfg)  # the kit's own params must be valid

    def regressor() -> None:
        assert plugin.create_regressor is not None
        spec = RegressionSpec(n_in=1, n_out=1, lower=(-1.0,), upper=(1.0,), seed=0)
        params = build_params(plugin.params, cfg.params, owner=name)
        reg = plugin.create_regressor(spec, params)
        rng = np.random.default_rng(2)
        for x in rng.uniform(-1, 1, size=(2000, 1)):
            reg.learn_one(x, np.array([0.5 * x[0] + 0.2]))
        xs = np.linspace(-0.9, 0.9, 19)
        pred = np.array([np.asarray(reg.predict_one(np.array([x]))).reshape(-1) for x in xs])
        if pred.shape != (19, 1):
            _fail(f"{name}: predict_one must return shape (n_out,), got {pred.shape[1:]}")
        err = float(np.max(np.abs(pred[:, 0] - (0.5 * xs + 0.2))))
        if not err < 0.05:
            _fail(f"{name}: regressor misses the line y = 0.5x + 0.2 by {err:.3g} (> 0.05)")
        bad = {"x = NaN": (np.array([np.nan]), np.array([0.2])),
               "y = inf": (np.array([0.1]), np.array([np.inf])),
               "x of 2 entries (n_in 1)": (np.array([0.1, 0.2]), np.array([0.2])),
               "y of 2 entries (n_out 1)": (np.array([0.1]), np.array([0.2, 0.3]))}
        for what, (x, y) in bad.items():
            try:
                reg.learn_one(x, y)
            except ValueError:
                pass
            else:
                _fail(f"{name}: the regressor accepted a sample with {what}; expected ValueError")
            again = np.array([np.asarray(reg.predict_one(np.array([x]))).reshape(-1) for x in xs])
            if not np.array_equal(again, pred):
                _fail(f"{name}: a rejected regressor sample ({what}) changed its predictions")

    yield Check(f"{name}-shapes", shapes)
    yield Check(f"{name}-constant-jacobian", constant)
    yield Check(f"{name}-planar2-jacobian", planar2)
    yield Check(f"{name}-deterministic", deterministic)
    yield Check(f"{name}-state-roundtrip", state_roundtrip)
    yield Check(f"{name}-save-load", save_load)
    yield Check(f"{name}-survives-extreme-samples", survives_extreme_samples)
    yield Check(f"{name}-angle-coordinate", angle_coordinate)
    yield Check(f"{name}-validates-params", validates_params)
    if plugin.create_regressor is not None:
        yield Check(f"{name}-regressor", regressor)


def check_learner(plugin: LearnerPlugin, config: KitConfig | None = None, /,
                  **overrides: Any) -> None:
    """Run every applicable check; raise :class:`ConformanceError` listing all failures.

    Args:
        plugin: the plugin object (``LearnerPlugin``).
        config: kit settings.
        **overrides: fields of :class:`KitConfig` to replace, e.g. ``params={...}``.
    """
    cfg = config or KitConfig()
    if overrides:
        cfg = KitConfig(**{**cfg.__dict__, **overrides})
    failures = []
    for check in iter_checks(plugin, cfg):
        try:
            check()
        except ConformanceError as exc:
            failures.append(f"[{check.name}] {exc}")
        except Exception as exc:  # noqa: BLE001 - a crash is a failure of that check
            failures.append(f"[{check.name}] crashed: {type(exc).__name__}: {exc}")
    if failures:
        raise ConformanceError(f"{len(failures)} check(s) failed:\n" + "\n".join(failures))
