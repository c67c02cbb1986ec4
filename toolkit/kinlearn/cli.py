"""The ``kinlearn`` command line (see docs/quickstart.md)."""

from __future__ import annotations

import argparse
import importlib
import math
import sys
from collections.abc import Sequence
from pathlib import Path

from kinlearn.errors import ConfigError, KinlearnError


class _Formatter(argparse.HelpFormatter):
    """Help that shows each option's default, unless it has none or the help names it."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        default = action.default
        if ("default" in text or default in (None, False, [], argparse.SUPPRESS)
                or not action.option_strings):
            return text
        return f"{text} (default: %(default)s)"


def _int_at_least(minimum: int):  # noqa: ANN202 - an argparse type
    """An argparse type: an integer >= ``minimum`` (1: counts; 0: seeds and indices)."""
    what = "a positive integer" if minimum == 1 else f"an integer >= {minimum}"

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"expected {what}, got {value}")
        return value

    return parse


_count = _int_at_least(1)
_seed = _int_at_least(0)


# Options of the benchmarks that count something: each must be >= 1 (checked after parsing,
# so that every benchmark module keeps declaring its own options). `bench fa --test-points 0`
# is meaningful: no test set, the training error only.
_BENCH_COUNTS = ("repeats", "runs", "iterations", "ticks", "samples", "train_steps", "renders",
                 "eval_every", "n", "workers", "grid", "solves", "tasks")
_BENCH_NON_NEGATIVE = ("warmup", "seed", "check", "rendered_ticks", "test_points")
_BENCH_BOUNDS = ((_BENCH_COUNTS, 1, "a positive integer"), (_BENCH_NON_NEGATIVE, 0, "an integer >= 0"))
# Real-valued options of the benchmarks: each must be finite and within its bound.
_BENCH_REALS = (("noise", "a finite number >= 0", lambda v: v >= 0),
                ("gamma", "a finite number", lambda v: True),
                ("target", "a finite number > 0", lambda v: v > 0))
# Options naming a file a command writes.
_OUTPUTS = ("json", "figure")


def _cmd_learners(args: argparse.Namespace) -> int:
    from kinlearn.learning import discover

    cat = discover(refresh=True)
    rows = [(n, i.distribution, i.version, i.plugin.summary)
            for n, i in sorted(cat.plugins.items())]
    _table(["name", "distribution", "version", "summary"], rows)
    for name, err in sorted(cat.failures.items()):
        print(f"FAILED to load {name!r}: {err}", file=sys.stderr)
    return 0


def _cmd_robots(args: argparse.Namespace) -> int:
    from kinlearn.robots import catalog_names, load_robot

    rows = []
    for name in catalog_names():
        r = load_robot(name)
        rows.append((name, str(r.n_joints), r.ee_frame + (f" in {r.ref_frame}" if r.ref_frame
                                                          else ""), r.summary))
    _table(["name", "joints", "end effector", "summary"], rows)
    return 0


def _cmd_scenarios(args: argparse.Namespace) -> int:
    from kinlearn.scenario import read_yaml, scenarios_dir

    rows = []
    for path in sorted(scenarios_dir().glob("*.yaml")):
        name, raw = path.stem, read_yaml(path)
        rows.append((name, str(raw.get("description", "")).split(". ")[0][:90]))
    _table(["name", "description"], rows)
    return 0


def _cmd_validate(args: argparse.Namespace) -> int:
    from kinlearn.experiment.results import write_json
    from kinlearn.validate import validate_model

    _check_outputs(args)
    if args.json and Path(args.json).resolve() == Path(args.model).resolve():
        raise ConfigError(f"--json {args.json}: that is the model file; the report would "
                          "replace it", source="<command line>", field="--json", value=args.json,
                          expected="a path other than MODEL's")
    report = validate_model(args.model, robot=args.robot, task_space=args.task_space,
                            n=args.samples, seed=args.seed)
    if args.json:   # before the table: a closed pipe (| head) must not lose the file
        write_json(Path(args.json), report)
    for k, v in report.items():
        if isinstance(v, dict):   # row_err_median: one value per task coordinate
            v = ", ".join(f"{c} {e:.4f}" for c, e in v.items())
        print(f"{k:>18}: {v}")
    return 0


def _cmd_retest(args: argparse.Namespace) -> int:
    from kinlearn.cli_util import parse_overrides
    from kinlearn.experiment.results import write_json
    from kinlearn.experiment.retest import retest

    if args.per_task and not args.json:
        raise ConfigError("--per-task adds each test task's metrics to the --json file; give "
                          "--json PATH with it (the table shows medians only)",
                          source="<command line>", field="--per-task", value=True,
                          expected="--per-task together with --json PATH")
    _check_outputs(args)
    report = retest(args.results, args.test_seed or None, runs=args.run,
                    overrides=parse_overrides(args.set),
                    learner_params=parse_overrides(args.learner_set, "--learner-set"),
                    progress=not args.no_progress, per_task=args.per_task)
    # the files first: a reader of the table that goes away (a broken pipe) cannot cost them
    if args.json:
        write_json(Path(args.json), report)
    figure = None
    if args.figure:
        from kinlearn.experiment.retest import plot_retest

        figure = plot_retest(report, args.figure)
    print(f"{'test_seed':>10} {'gr':>7} {'pe':>7} {'ae_deg':>7} {'steps':>7} {'jac_err':>8} "
          f"{'dir_err':>8} {'pe_cart':>7} {'ae_cart':>7}   (medians over the runs)")
    for ts, m in report["median_by_test_seed"].items():
        print(f"{ts:>10} {m['gr']:7.1f} {m['pe']:7.2f} {m['ae_deg']:7.2f} {m['steps']:7.2f} "
              f"{m['jac_err']:8.4f} {m['dir_err_deg']:8.2f} {m['pe_cart']:7.2f} {m['ae_cart_deg']:7.2f}")
    if figure is not None:
        print(f"figure: {figure}")
    return 0


def _cmd_run(args: argparse.Namespace) -> int:
    from kinlearn.experiment.runner import run_command

    _check_outputs(args)
    return run_command(args)


def _cmd_demo(args: argparse.Namespace) -> int:
    from kinlearn.experiment.demo import demo_command

    _check_outputs(args)
    return demo_command(args)


def _cmd_report(args: argparse.Namespace) -> int:
    from kinlearn.experiment.report import report_command

    return report_command(args)


def _cmd_compare(args: argparse.Namespace) -> int:
    from kinlearn.experiment.compare import compare, plot_compare, table
    from kinlearn.experiment.results import write_json

    _check_outputs(args)
    report = compare(args.results, args.label or None)
    # the files first: a reader of the table that goes away (a broken pipe) cannot cost them
    if args.json:
        write_json(Path(args.json), report)
    figure = plot_compare(report, args.figure) if args.figure else None
    print(table(report))
    if figure is not None:
        print(f"figure: {figure}")
    return 0


def _cmd_bench(args: argparse.Namespace) -> int:
    from kinlearn.bench.common import write_json

    for names, minimum, what in _BENCH_BOUNDS:
        for name in names:
            value = getattr(args, name, None)
            if isinstance(value, int) and not isinstance(value, bool) and value < minimum:
                raise KinlearnError(f"kinlearn bench {args.bench}: --{name.replace('_', '-')} "
                                    f"must be {what}, got {value}")
    for name, what, within in _BENCH_REALS:
        value = getattr(args, name, None)
        if isinstance(value, float) and not (math.isfinite(value) and within(value)):
            raise ConfigError(f"kinlearn bench {args.bench}: --{name} must be {what}, got {value}",
                              source="<command line>", field=f"--{name}", value=value,
                              expected=what)
    _check_outputs(args)
    result = args.bench_module.run(args)
    write_json(result, args.json)
    return 0


def _check_outputs(args: argparse.Namespace) -> None:
    """Refuse, before any work, an output option that cannot be written.

    --json or --figure naming a folder or a place where no file can be created; --out naming
    no folder this process can create or write in.
    """
    from kinlearn.output_paths import check_output_file, check_output_folder

    for name in _OUTPUTS:
        value = getattr(args, name, None)
        if value:
            check_output_file(f"--{name}", value)
    if getattr(args, "out", None):
        check_output_folder("--out", args.out)


def _table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> None:
    widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h)
              for i, h in enumerate(header)]
    print("  ".join(h.ljust(w) for h, w in zip(header, widths)).rstrip())
    print("  ".join("-" * w for w in widths))
    for r in rows:
        print("  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip())


def _add_run_options(p: argparse.ArgumentParser, out_help: str,
                     runs_default: str = "the scenario's") -> None:
    p.add_argument("--runs", type=_count, help=f"independent runs (default: {runs_default})")
    p.add_argument("--seed", type=_seed, help="base seed, run i uses seed + i (default: the "
                                              "scenario's)")
    p.add_argument("--out", help=out_help)
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override a scenario field, e.g. --set protocol.train_steps=20000 "
                        "(quote values with spaces: --set 'learner.params={grid: 5}')")
    p.add_argument("--backend", choices=["local", "ray"], default="local",
                   help="where runs execute: local worker processes, or a Ray cluster "
                        "(needs `pip install ray`)")
    p.add_argument("--workers", type=_count, default=None,
                   help="parallel worker processes (default: 1 for run, 2 for demo)")
    p.add_argument("--engine", choices=["direct", "drake"], default=None,
                   help="run the loop directly (fast) or through the Drake diagram; the same "
                        "numbers either way (default: the scenario's `engine`, direct)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    parser = argparse.ArgumentParser(prog="kinlearn", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("run", help="run a scenario (learn-and-test protocol)",
                       formatter_class=_Formatter)
    p.add_argument("scenario", help="a scenario YAML path or the name of a shipped scenario "
                                    "(`kinlearn scenarios` lists them)")
    _add_run_options(p, "results folder (default: results/<scenario name>)")
    p.set_defaults(func=_cmd_run)

    from kinlearn.experiment.demo import DEMO_SETTINGS, describe

    p = sub.add_parser("demo", help="short versions of the arm7 scenarios and a results table",
                       description=describe(), formatter_class=_Formatter)
    _add_run_options(p, "folder of the scenarios' results folders, one per scenario "
                        "(default: results/demo)",
                     runs_default=f"{DEMO_SETTINGS['runs']}, the demo's")
    p.set_defaults(func=_cmd_demo)

    sub.add_parser("learners", help="installed learner plugins").set_defaults(func=_cmd_learners)
    sub.add_parser("robots", help="the robot catalog").set_defaults(func=_cmd_robots)
    sub.add_parser("scenarios", help="the shipped scenarios").set_defaults(func=_cmd_scenarios)

    p = sub.add_parser("validate", help="a saved model's Jacobian against Pinocchio",
                       formatter_class=_Formatter)
    p.add_argument("model", help="model .npz file")
    p.add_argument("--robot", help="robot name, for a model whose header names none (its joint "
                                   "count and limits must be the robot's); where the header "
                                   "names one, --robot must agree with it (default: the "
                                   "header's)")
    p.add_argument("--task-space", help="cartesian | egocentric; where the header names one, it "
                                        "must agree with it (default: the header's, else "
                                        "cartesian)")
    p.add_argument("--samples", type=_count, default=1000,
                   help="random test postures, uniform in the joint box shrunk by 10 %% per side")
    p.add_argument("--seed", type=_seed, default=0, help="seed of the test postures")
    p.add_argument("--json", help="also write the report to this JSON file")
    p.set_defaults(func=_cmd_validate)

    p = sub.add_parser("retest", help="test a results folder's saved models on other test sets",
                       formatter_class=_Formatter)
    p.add_argument("results", help="results folder written by `kinlearn run`")
    p.add_argument("--test-seed", type=_seed, action="append",
                   help="seed of a test set (repeatable; default: the folder's protocol.test_seed)")
    p.add_argument("--run", type=_seed, action="append",
                   help="run index (repeatable; default: the runs of the folder's summary.json)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override a scenario field for the test, e.g. "
                        "--set controller.secondary_gain=0.1")
    p.add_argument("--learner-set", action="append", default=[], metavar="KEY=VALUE",
                   help="change a parameter of the saved models for the test, keeping their "
                        "learned state, e.g. --learner-set closest_k=20 (xcsf)")
    p.add_argument("--json", help="also write every run's metrics to this JSON file")
    p.add_argument("--per-task", action="store_true",
                   help="with --json: each run's metrics per test task as well (`tasks`)")
    p.add_argument("--figure", help="also draw box plots per test set into this PNG file")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=_cmd_retest)

    p = sub.add_parser("report", help="figures and report.html from a results folder")
    p.add_argument("results", help="results folder written by `kinlearn run`")
    p.set_defaults(func=_cmd_report)

    p = sub.add_parser("compare", help="results folders side by side: finals, paired runs, curves",
                       formatter_class=_Formatter)
    p.add_argument("results", nargs="+", help="two or more `kinlearn run` folders; the first is "
                                               "the reference of the paired counts")
    p.add_argument("--label", action="append", help="a name per folder, in order "
                                                    "(default: the folder names)")
    p.add_argument("--figure", help="also draw the median curves into this PNG file")
    p.add_argument("--json", help="also write the comparison to this JSON file")
    p.set_defaults(func=_cmd_compare)

    p = sub.add_parser("bench", help="benchmarks (JSON out)")
    bsub = p.add_subparsers(dest="bench", required=True)
    from kinlearn.bench import BENCHMARKS

    for kind, modname in BENCHMARKS.items():
        try:
            mod = importlib.import_module(modname)
        except ImportError as exc:
            bp = bsub.add_parser(kind, help=f"unavailable: {exc}", formatter_class=_Formatter)
            bp.set_defaults(func=lambda a, e=exc: _unavailable(e))
            continue
        bp = bsub.add_parser(kind, help=(mod.__doc__ or "").strip().splitlines()[0],
                             formatter_class=_Formatter)
        mod.add_arguments(bp)
        for action in bp._actions:   # options a benchmark left without help still show a default
            if action.help is None and action.option_strings and action.default is not None:
                action.help = "default: %(default)s"
        bp.add_argument("--json", help="also write the result to this JSON file")
        bp.set_defaults(func=_cmd_bench, bench_module=mod)
    return parser


def _unavailable(exc: Exception) -> int:
    print(f"kinlearn: this benchmark is unavailable: {exc}", file=sys.stderr)
    return 2


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``kinlearn`` console script."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except KinlearnError as exc:
        print(f"kinlearn: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:   # the reader of our output went away (`kinlearn ... | head`)
        return 0
    except OSError as exc:   # a file or folder the command could not read or write
        # a failed rename names the target second: the user's path, not the temporary file
        name = exc.filename2 or exc.filename
        where = f": {name}" if name else ""
        print(f"kinlearn: error: {exc.strerror or exc}{where}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("kinlearn: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
