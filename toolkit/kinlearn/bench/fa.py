"""``kinlearn bench fa``: function approximation with any plugin's regressor (thesis 6.1-6.2).

Two protocols:

- ``curves`` (thesis Fig. 6.10-6.12): ``--runs`` independent runs of ``--iterations``
  uniformly drawn samples of a test function. Every ``--eval-every`` iterations it
  records the training error (mean absolute error of the predictions made for the
  training samples of that window, before each update: what the thesis reports), the
  error on a fixed noise-free test set, and the number of RFs. It reports the
  iteration at which the target error is first reached and, per variant, the median,
  minimum and maximum curves; ``--compare key=v1,v2`` runs one variant per value
  (e.g. baseline against guided mutation). With ``--json`` every finished run is
  written at once (``"complete": false`` until the last), so a stopped invocation keeps
  its runs; ``--from-json a.json,b.json`` joins the runs of one variant made by several
  invocations (other seeds, e.g. one per core) and re-plots.
- ``cross2d`` (the LWPR library's cross test): 20,000 samples of the 2-D cross with
  uniform noise of +-0.05, then the normalized mean squared error on a noise-free
  41 x 41 grid, the number of RFs and the training throughput.

The benchmark is generic: it builds ``kinlearn.learning.create_regressor(learner, spec,
**params)`` and uses only ``learn_one``, ``predict_one`` and ``n_rfs`` (plus
``learn_predict_one`` and ``predict_many`` where a plugin offers them, for speed).
"""

from __future__ import annotations

import argparse
import time
from typing import Any

import numpy as np

from kinlearn.bench.common import (
    add_quiet,
    machine_info,
    memory_info,
    pin_one_core,
    progress,
    restores_affinity,
    save_json,
    state_bytes,
)
from kinlearn.bench.fa_pool import execute_curves
from kinlearn.bench.fa_results import (  # noqa: F401 - reached_at: part of this module's API
    merge_results,
    reached_at,
    spread,
    summarize_variant,
)
from kinlearn.cli_util import parse_overrides, parse_value
from kinlearn.errors import ConfigError
from kinlearn.functions import NAMES, TestFunction, get_function
from kinlearn.learning import RegressionSpec, create_regressor, discover

CROSS2D = {"iterations": 20000, "noise": 0.05, "noise_kind": "uniform", "grid": 41}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the function-approximation benchmark."""
    parser.add_argument("--learner", default="xcsf", help="plugin name (needs a regressor mode)")
    parser.add_argument("--function", default="sine", choices=NAMES)
    parser.add_argument("--dims", type=int, default=None,
                        help="input dimension (default 6; cross2d: 2)")
    parser.add_argument("--protocol", default="auto", choices=["auto", "curves", "cross2d"],
                        help="auto: cross2d for --function cross2d, else curves")
    parser.add_argument("--iterations", type=int, default=None,
                        help="training samples per run (default 100000; cross2d: 20000)")
    parser.add_argument("--runs", type=int, default=None,
                        help="independent runs per variant (default 20; cross2d: 1)")
    parser.add_argument("--seed", type=int, default=0, help="run r uses seed + r")
    parser.add_argument("--eval-every", type=int, default=1000,
                        help="iterations between two evaluation points")
    parser.add_argument("--test-points", type=int, default=1000,
                        help="size of the fixed noise-free test set (0: training error only)")
    parser.add_argument("--target", type=float, default=0.01,
                        help="target error (mean absolute error) to reach")
    parser.add_argument("--measure", default="train", choices=["train", "test"],
                        help="which error decides when the target is reached")
    parser.add_argument("--reach-by", default="",
                        help="comma-separated iterations at which to count the runs that "
                             "reached the target (default: the last iteration)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="learner parameter (repeatable), e.g. --set n_max=6400")
    parser.add_argument("--compare", default=None, metavar="KEY=V1,V2",
                        help="one variant per value of a learner parameter")
    parser.add_argument("--noise", type=float, default=None,
                        help="noise on training targets: std (gaussian) or half-width "
                             "(uniform); default 0, cross2d 0.05")
    parser.add_argument("--noise-kind", default=None, choices=["gaussian", "uniform"])
    parser.add_argument("--gamma", type=float, default=1.0, help="gradient of `linear`")
    parser.add_argument("--grid", type=int, default=CROSS2D["grid"],
                        help="cross2d: test grid points per axis")
    parser.add_argument("--figure", default=None, help="write a PNG figure to this path")
    parser.add_argument("--from-json", default=None, metavar="A.json,B.json",
                        help="run nothing: merge the variants of earlier curves results "
                             "(e.g. a baseline and a variant run separately; runs of one "
                             "variant with other seeds are joined), re-plot")
    parser.add_argument("--workers", type=int, default=1,
                        help="curves: run the runs in this many processes, one core each "
                             "(default 1: this process, pinned to the least busy core)")
    add_quiet(parser)


# --------------------------------------------------------------------------- helpers
def variants(base: dict[str, Any], compare: str | None) -> list[tuple[str, dict[str, Any]]]:
    """``[(label, params)]``: the base params, or one entry per value of ``--compare``."""
    if not compare:
        return [("default" if not base else "params", dict(base))]
    key, sep, values = compare.partition("=")
    key = key.strip()
    if not sep or not key or not values.strip():
        raise ConfigError(f"--compare expects KEY=V1,V2,..., got {compare!r}",
                          source="<command line>", field="compare", value=compare,
                          expected="KEY=V1,V2")
    out = []
    for text in values.split(","):
        v = parse_value(text.strip())
        out.append((f"{key}={text.strip()}", {**base, key: v}))
    return out


def checkpoints_of(text: str, iterations: int) -> list[int]:
    """The iterations of ``--reach-by`` (comma-separated; default: the last iteration).

    Raises:
        ConfigError: an item that is not a positive integer, or no item at all.
    """
    if not text:
        return [iterations]
    items = [c.strip() for c in text.split(",") if c.strip()]
    for item in items:
        try:
            ok = int(item) >= 1
        except ValueError:
            ok = False
        if not ok:
            raise ConfigError(f"--reach-by {text!r}: {item!r} is not an iteration; expected "
                              "comma-separated positive integers", source="<command line>",
                              field="--reach-by", value=item,
                              expected="comma-separated positive integers")
    if not items:
        raise ConfigError(f"--reach-by {text!r}: no iteration; expected comma-separated "
                          "positive integers", source="<command line>", field="--reach-by",
                          value=text, expected="comma-separated positive integers")
    return [int(c) for c in items]


def read_results(paths: str) -> list[tuple[str, dict[str, Any]]]:
    """(path, result) of every JSON file of ``--from-json`` (comma-separated paths).

    Raises:
        ConfigError: no path, a file that is not JSON or not a JSON object.
        OSError: a file that cannot be read.
    """
    import json
    from pathlib import Path

    names = [p.strip() for p in paths.split(",") if p.strip()]
    if not names:
        raise ConfigError(f"--from-json {paths!r}: no file; expected A.json[,B.json...]",
                          source="<command line>", field="--from-json", value=paths,
                          expected="comma-separated JSON files")
    out = []
    for name in names:
        try:
            data = json.loads(Path(name).read_text(encoding="utf-8"))
        except ValueError as exc:   # JSONDecodeError, UnicodeDecodeError
            raise ConfigError(f"--from-json: {name} is not valid JSON ({exc})", source=name,
                              field="--from-json", value=name,
                              expected="a JSON file written by `kinlearn bench fa --json`"
                              ) from exc
        out.append((name, data))
    return out


def _noise(rng: np.random.Generator, kind: str, level: float, size: int) -> np.ndarray:
    if level <= 0:
        return np.zeros(size)
    if kind == "uniform":
        return rng.uniform(-level, level, size)
    return rng.normal(0.0, level, size)


def _predict(reg: Any, X: np.ndarray) -> np.ndarray:
    many = getattr(reg, "predict_many", None)
    if many is not None:
        return np.asarray(many(X), dtype=float).reshape(X.shape[0], -1)[:, 0]
    return np.array([float(np.asarray(reg.predict_one(x)).reshape(-1)[0]) for x in X])


def _learner_spec(fn: TestFunction, seed: int) -> RegressionSpec:
    return RegressionSpec(n_in=fn.dims, n_out=1, lower=fn.lower, upper=fn.upper, seed=seed)


# ---------------------------------------------------------------------------- curves
def run_curve(learner: str, params: dict[str, Any], fn: TestFunction, *, seed: int,
              iterations: int, eval_every: int, X_test: np.ndarray, y_test: np.ndarray,
              noise: float, noise_kind: str) -> dict[str, Any]:
    """One training run; returns its evaluation curve and throughput."""
    reg = create_regressor(learner, _learner_spec(fn, seed), **params)
    rng = np.random.default_rng([seed, 1])
    X = fn.sample(rng, iterations)
    y_true = fn(X)
    y = y_true + _noise(rng, noise_kind, noise, iterations)
    learn_predict = getattr(reg, "learn_predict_one", None)
    rows = []
    errs = np.empty(iterations)
    train_wall = train_cpu = 0.0
    start = 0
    while start < iterations:
        stop = min(start + eval_every, iterations)
        w0, c0 = time.perf_counter(), time.process_time()
        for i in range(start, stop):
            yi = y[i:i + 1]
            if learn_predict is not None:
                p = learn_predict(X[i], yi)
            else:
                p = reg.predict_one(X[i])
                reg.learn_one(X[i], yi)
            errs[i] = abs(float(np.asarray(p).reshape(-1)[0]) - y_true[i])
        train_wall += time.perf_counter() - w0
        train_cpu += time.process_time() - c0
        row = {"iteration": stop, "train_error": float(errs[start:stop].mean()),
               "n_rfs": int(reg.n_rfs)}
        if X_test.shape[0]:
            row["test_error"] = float(np.mean(np.abs(_predict(reg, X_test) - y_test)))
        rows.append(row)
        start = stop
    return {"seed": seed, "curve": rows, "samples_per_s": iterations / train_wall,
            "samples_per_s_cpu": iterations / max(train_cpu, 1e-12), **_model_bytes(reg)}


def _model_bytes(reg: Any) -> dict[str, int]:
    """``{"model_bytes": ...}`` of a regressor with ``get_state`` (else nothing)."""
    get_state = getattr(reg, "get_state", None)
    return {} if get_state is None else {"model_bytes": state_bytes(get_state())}


def figure_curves(path: str, fn_label: str, result: dict[str, Any], target: float,
                  measure: str) -> None:
    """One panel per variant: median and min-max band of the error and of the RFs."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from kinlearn.experiment.report import save_figure

    labels = list(result["variants"])
    ncols = min(len(labels), 2 if len(labels) == 4 else 3)
    nrows = -(-len(labels) // ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(5.2 * ncols, 4.0 * nrows), squeeze=False,
                             sharey=True)
    for ax in axes.flat[len(labels):]:
        ax.set_visible(False)
    key = f"{measure}_error"
    for ax, label in zip(axes.flat, labels):
        v = result["variants"][label]
        it = np.array(v["iterations"]) / 1000.0
        for field, color, name in ((key, "C0", f"{measure} error"), ("n_rfs", "C3", "#RFs")):
            st = v["curves"].get(field)
            if not st:
                continue
            med = [s["median"] for s in st]
            lo = [s["min"] for s in st]
            hi = [s["max"] for s in st]
            ax.fill_between(it, lo, hi, color=color, alpha=0.25, linewidth=0)
            ax.plot(it, med, color=color, label=f"{name} (median, min-max)")
        ax.axhline(target, color="k", linestyle="--", linewidth=0.8, label="target error")
        ax.set_yscale("log")
        ax.set_xlabel("iteration (1000s)")
        n_hit = v["reached"][str(max(int(c) for c in v["reached"]))]
        shown = label.replace(",", ", ")
        if len(shown) > 40:
            shown = shown.replace(", ", "\n")
        ax.set_title(f"{fn_label}: {shown}\nreached target in {n_hit}/{v['runs']} runs",
                     fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
    for row in axes:
        row[0].set_ylabel("prediction error, #RFs")
    axes[0][0].legend(loc="lower left", fontsize=8)
    fig.tight_layout()
    save_figure(fig, path, dpi=120, bbox=None)
    plt.close(fig)


# --------------------------------------------------------------------------- cross2d
def run_cross2d(learner: str, params: dict[str, Any], fn: TestFunction, *, seed: int,
                iterations: int, noise: float, noise_kind: str, grid: int
                ) -> tuple[dict[str, Any], Any]:
    """One cross2d run: train on noisy samples, test nMSE on the noise-free grid."""
    reg = create_regressor(learner, _learner_spec(fn, seed), **params)
    rng = np.random.default_rng([seed, 2])
    X = fn.sample(rng, iterations)
    y = fn(X) + _noise(rng, noise_kind, noise, iterations)
    w0, c0 = time.perf_counter(), time.process_time()
    for i in range(iterations):
        reg.learn_one(X[i], y[i:i + 1])
    wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    G = fn.grid(grid)
    g = fn(G)
    t0 = time.perf_counter()
    pred = _predict(reg, G)
    pred_wall = time.perf_counter() - t0
    mse = float(np.mean((pred - g) ** 2))
    return ({"seed": seed, "nmse": mse / float(np.var(g)), "mse": mse, "n_rfs": int(reg.n_rfs),
             "samples_per_s": iterations / wall, "samples_per_s_cpu": iterations / max(cpu, 1e-12),
             "predictions_per_s": G.shape[0] / pred_wall, **_model_bytes(reg)}, (G, g, pred))


def figure_cross2d(path: str, grid: int, G: np.ndarray, g: np.ndarray, pred: np.ndarray,
                   title: str) -> None:
    """Truth, prediction and error on the test grid."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from kinlearn.experiment.report import save_figure

    xs = G[:, 0].reshape(grid, grid)
    ys = G[:, 1].reshape(grid, grid)
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    for ax, z, name in ((axes[0], g, "target"), (axes[1], pred, "prediction"),
                        (axes[2], pred - g, "error")):
        im = ax.contourf(xs, ys, z.reshape(grid, grid), levels=30, cmap="viridis")
        fig.colorbar(im, ax=ax)
        ax.set_title(name)
        ax.set_aspect("equal")
    fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, path, dpi=110, bbox=None)
    plt.close(fig)


# ------------------------------------------------------------------------------ run
@restores_affinity
def run(args: argparse.Namespace) -> dict[str, Any]:
    """Run the benchmark described by ``args``; returns a JSON-able dict."""
    if getattr(args, "from_json", None):
        files = read_results(args.from_json)
        merged = merge_results([r for _, r in files], [name for name, _ in files])
        if args.figure:
            figure_curves(args.figure, f"{merged['function']} {merged['dims']}-D", merged,
                          merged["target"], merged["measure"])
            merged["figure"] = args.figure
        return merged
    workers = args.workers
    protocol = args.protocol
    if protocol == "auto":
        protocol = "cross2d" if args.function == "cross2d" else "curves"
    is_cross = protocol == "cross2d"
    dims = args.dims if args.dims is not None else (2 if args.function == "cross2d" else 6)
    iterations = args.iterations or (CROSS2D["iterations"] if is_cross else 100_000)
    runs = args.runs or (1 if is_cross else 20)
    noise = args.noise if args.noise is not None else (CROSS2D["noise"] if is_cross else 0.0)
    noise_kind = args.noise_kind or (CROSS2D["noise_kind"] if is_cross else "gaussian")
    if iterations < 1 or runs < 1 or args.eval_every < 1:
        raise ConfigError("--iterations, --runs and --eval-every must be >= 1",
                          source="<command line>")
    checkpoints = checkpoints_of(args.reach_by, iterations)
    if not is_cross and args.measure == "test" and args.test_points == 0:
        raise ConfigError("--measure test needs a test set; --test-points is 0 (the training "
                          "error only)", source="<command line>", field="--test-points",
                          value=0, expected="a positive integer with --measure test")
    if workers == 1:
        pin_one_core()  # (with workers, each worker pins itself to a core of its own)
    fn = get_function(args.function, dims, gamma=args.gamma)
    info = discover().get(args.learner)
    if info.plugin.create_regressor is None:
        raise ConfigError(f"learner {args.learner!r} has no regressor mode", field="learner",
                          value=args.learner, expected="a plugin with create_regressor")
    base = parse_overrides(args.set)
    result: dict[str, Any] = {
        "benchmark": "fa",
        "protocol": protocol,
        "learner": args.learner,
        "function": fn.name,
        "dims": dims,
        "iterations": iterations,
        "runs": runs,
        "seed": args.seed,
        "seeds": [args.seed + r for r in range(runs)],
        "workers": workers,
        "noise": {"kind": noise_kind, "level": noise},
        "params": base,
        "plugin_distribution": info.distribution,
    }
    log = progress(args)
    if is_cross:
        out = {}
        for label, params in variants(base, args.compare):
            rows, last = [], None
            for r in range(runs):
                row, last = run_cross2d(args.learner, params, fn, seed=args.seed + r,
                                        iterations=iterations, noise=noise,
                                        noise_kind=noise_kind, grid=args.grid)
                log(f"[fa cross2d] {label} run {r + 1}/{runs}: nMSE {row['nmse']:.4f}, "
                    f"{row['n_rfs']} RFs, {row['samples_per_s']:.0f} samples/s")
                rows.append(row)
            out[label] = {"params": params, "runs": rows,
                          **{k: spread([r[k] for r in rows]) for k in
                             ("nmse", "n_rfs", "samples_per_s", "samples_per_s_cpu",
                              "model_bytes") if all(k in r for r in rows)}}
            if args.figure and last is not None and len(out) == 1:
                G, g, pred = last
                figure_cross2d(args.figure, args.grid, G, g, pred,
                               f"{args.learner} on cross2d: nMSE {rows[-1]['nmse']:.4f}, "
                               f"{rows[-1]['n_rfs']} RFs")
        result.update({"grid": [args.grid, args.grid], "variants": out})
        first = next(iter(out.values()))
        result.update({"nmse": first["nmse"]["median"], "n_rfs": first["n_rfs"]["median"],
                       "samples_per_s": first["samples_per_s"]["median"]})
    else:
        test_rng = np.random.default_rng([12345, dims])
        X_test = fn.sample(test_rng, args.test_points)
        y_test = fn(X_test)
        header = {"target": args.target, "measure": args.measure,
                  "eval_every": args.eval_every, "test_points": args.test_points,
                  "reach_checkpoints": checkpoints}
        partial_path = getattr(args, "json", None)
        labelled = variants(base, args.compare)
        # seed by seed, every variant in turn: a stopped invocation leaves comparable sets
        jobs = [(label, params, args.seed + r) for r in range(runs) for label, params in labelled]
        kw = dict(iterations=iterations, eval_every=args.eval_every, X_test=X_test,
                  y_test=y_test, noise=noise, noise_kind=noise_kind)
        done: dict[str, list[dict[str, Any]]] = {label: [] for label, _ in labelled}
        out = {}
        for label, row in execute_curves(run_curve, args.learner, fn, jobs, kw, workers):
            hit = reached_at(row["curve"], f"{args.measure}_error", args.target)
            last = row["curve"][-1]
            rows = done[label]
            rows.append(row)
            rows.sort(key=lambda r: r["seed"])
            log(f"[fa {fn.name}-{dims}d] {label} run {len(rows)}/{runs} (seed {row['seed']}): "
                f"target {'at ' + str(hit) if hit else 'not reached'}, final train "
                f"{last['train_error']:.4f}" + (f", test {last['test_error']:.4f}"
                                                 if "test_error" in last else "")
                + f", {last['n_rfs']} RFs, {row['samples_per_s']:.0f} samples/s")
            out[label] = {"params": dict(labelled)[label],
                          **summarize_variant(rows, args.target, args.measure, checkpoints),
                          "per_run": rows}
            if partial_path:  # every finished run is kept if the invocation stops
                save_json({**result, **header, "variants": out, "complete": False}, partial_path)
        out = {label: out[label] for label, _ in labelled if label in out}  # variant order
        result.update({**header, "variants": out})
        first = next(iter(out.values()))
        result["samples_per_s"] = first["samples_per_s"]["median"]
        result["n_rfs"] = first["final"]["n_rfs"]["median"]
        if args.figure:
            figure_curves(args.figure, f"{fn.name} {dims}-D", result, args.target, args.measure)
    if args.figure:
        result["figure"] = args.figure
    result["complete"] = True
    result["memory"] = memory_info()
    result.update(machine_info([info.distribution]))
    return result
