"""``kinlearn retest``: test the saved models of a results folder on other test sets.

Every run of ``kinlearn run`` leaves its final model in ``runs/NNN/model.npz``. Retesting runs
one test phase (learning off, thesis 8.3) with each model on the fixed test set drawn from each
given ``test_seed`` — the same engine and metrics as the protocol (the scenario is the results
folder's own ``scenario.yaml`` with ``learner.init_from`` set and ``protocol.train_steps: 0``).
It shows how much a figure depends on the particular 100 test tasks rather than on the model.
``learner_params`` changes parameters of the saved models for the test (each model is rebuilt
with them and given its saved state): a query-time rule, for instance, can be compared on the
very same learned state.
"""

from __future__ import annotations

import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from kinlearn.errors import ConfigError
from kinlearn.experiment.engine import run_direct
from kinlearn.experiment.protocol import CART_METRICS
from kinlearn.experiment.results import read_summary, summarized_runs
from kinlearn.metrics import METRICS
from kinlearn.scenario import load_scenario, read_yaml

COLUMNS = (*METRICS, "jac_err", "dir_err_deg", *CART_METRICS)
"""The metrics of each retest row and of the medians."""


def saved_models(results: Path) -> list[tuple[int, Path]]:
    """(run index, model path) of every run with a saved model, in run order."""
    runs = results / "runs"
    found = sorted((int(p.parent.name), p) for p in runs.glob("[0-9][0-9][0-9]/model.npz"))
    if not found:
        why = "no run has finished there"
        try:
            learner = (read_yaml(results / "scenario.yaml").get("learner") or {}).get("name")
        except (ConfigError, AttributeError):
            learner = None
        if learner == "analytic":
            why = "its scenario uses the analytic Jacobian, which learns and saves nothing"
        elif any(runs.glob("[0-9][0-9][0-9]")):
            why = "the run folders hold no model.npz (removed?)"
        raise ConfigError(f"{results}: no runs/NNN/model.npz to retest: {why}",
                          source=str(results), field="runs",
                          expected="a results folder of a learned scenario")
    return found


def with_params(model: Path, params: dict[str, Any], out: Path) -> Path:
    """Write ``model`` rebuilt with ``params`` changed (its learned state kept) to ``out``."""
    from kinlearn.learning import create, load, read_header, save
    from kinlearn.learning.params import params_to_dict

    learner = load(model)
    try:
        rebuilt = create(learner.name, learner.spec, **{**params_to_dict(learner.params), **params})
    except ConfigError as exc:
        raise ConfigError(f"{model}: --learner-set {params}: {exc}", source=str(model),
                          field="learner_params", value=params) from exc
    try:
        rebuilt.set_state(learner.get_state())
    except (KeyError, ValueError) as exc:
        raise ConfigError(f"{model}: the saved state does not fit --learner-set {params}: {exc}",
                          source=str(model), field="learner_params", value=params) from exc
    save(rebuilt, out, extra=read_header(model).get("extra"))   # robot, task space, units
    return out


_WHY_FIXED = {
    "learner": "the saved models are tested, learning off; use --learner-set for a model's "
               "parameters",
    "protocol.train_steps": "the saved models are tested, learning off",
    "protocol.test_seed": "use --test-seed for the test set",
    "runs": "it tests the folder's saved models, one per run; use --run to choose them",
    "seed": "each saved model keeps the seed it was learned with, and the test set depends on "
            "the test seed only; use --test-seed for another test set",
}
"""Scenario fields kinlearn retest sets itself (a key, or a section of them), and why."""


def _refuse_fixed(overrides: dict[str, Any]) -> None:
    """Refuse a ``--set`` of a field kinlearn retest fixes (it would be ignored otherwise).

    Raises:
        ConfigError: naming ``--set KEY`` and why retest fixes it.
    """
    for key, value in overrides.items():
        # the field itself, a key below it, or a section holding it (`--set protocol={...}`)
        hits = [f for f in _WHY_FIXED if key == f or key.startswith(f + ".")]
        if isinstance(value, dict):
            hits += [f for f in _WHY_FIXED if f.startswith(key + ".")
                     and f.split(".", 1)[1] in value]
        if hits:
            raise ConfigError(f"--set {key}: kinlearn retest fixes it ({_WHY_FIXED[hits[0]]})",
                              source="<command line>", field="--set", value=key,
                              expected="a field other than learner.*, protocol.train_steps, "
                                       "protocol.test_seed, runs and seed")


def retest(results: str | Path, test_seeds: Sequence[int] | None = None, *,
           runs: Sequence[int] | None = None,
           overrides: dict[str, Any] | None = None,
           learner_params: dict[str, Any] | None = None,
           progress: bool = False, per_task: bool = False) -> dict[str, Any]:
    """Final metrics of each saved model on the test set of each seed.

    Args:
        results: a results folder of ``kinlearn run``.
        test_seeds: seeds of the test sets (``protocol.test_seed``); default: the folder's own
            (which reproduces its summary.json).
        runs: run indices to retest (default: the runs of the folder's summary.json, as
            ``kinlearn run --runs N`` summarized them; all with a saved model for a folder
            without one or with an older summary).
        overrides: further scenario fields for the test, e.g.
            ``{"controller.secondary_gain": 0.1}`` (the learner's fields are fixed).
        learner_params: parameters of the saved models to change for the test, e.g.
            ``{"closest_k": 20}``; each model is rebuilt with them and its saved state.
        progress: show a progress bar (on stderr) over the model x test-set phases.
        per_task: also give each row ``tasks``, the metrics of every test task in the test
            set's order (``{gr, pe, ae_deg, steps, pe_cart, ae_cart_deg}``; the row's values are their
            means), to
            see where on a test set two learners differ.

    Returns:
        ``{"results", "scenario", "rows": [{"run", "test_seed", gr, pe, ae_deg, steps,
        jac_err, dir_err_deg, pe_cart, ae_cart_deg[, tasks]}],
        "median_by_test_seed": {seed: {metric: median over runs}}}``.
    """
    folder = Path(results)
    if not folder.is_dir():
        raise ConfigError(f"{folder}: results folder not found", source=str(folder),
                          field="results", value=str(folder),
                          expected="a folder written by `kinlearn run`")
    scenario_file = folder / "scenario.yaml"
    if not scenario_file.is_file():
        raise ConfigError(f"{folder}: no scenario.yaml; not a kinlearn results folder",
                          source=str(folder), field="scenario.yaml")
    _refuse_fixed(overrides or {})
    raw = read_yaml(scenario_file)
    if "experiment" in raw:
        raise ConfigError(f"{scenario_file}: experiment {raw['experiment']!r}; kinlearn retest "
                          "tests the arm scenarios' saved models on other test sets, this is "
                          "not one of them", source=str(scenario_file), field="experiment",
                          value=raw["experiment"], expected="an arm scenario's results folder")
    models = saved_models(folder)
    # a broken scenario.yaml is reported as such; the folder's own init_from (if any) is not
    # needed: each run's saved model replaces it
    own = load_scenario(str(scenario_file), fixed={"learner.init_from": str(models[0][1]),
                                                   "learner.params": {}})
    if not test_seeds:
        test_seeds = [own.protocol.test_seed]
    summary = folder / "summary.json"
    if runs is None and summary.is_file():
        runs = summarized_runs(read_summary(folder))  # None for an older summary
        if runs == []:
            raise ConfigError(f"{summary}: no finished runs in {folder} to retest (the summary "
                              "lists none)", source=str(summary), field="runs", value=[],
                              expected="a summary.json of one or more finished runs")
    if runs is not None:
        if not runs:
            raise ConfigError(f"{folder}: no runs to retest (an empty list of run indices)",
                              field="runs", value=[], expected="one or more run indices")
        missing = sorted(set(runs) - {i for i, _ in models})
        if missing:
            raise ConfigError(f"{folder}: no saved model for run(s) {missing} (runs with a "
                              f"model: {[i for i, _ in models]})", source=str(folder),
                              field="--run", value=missing[0])
        models = [(i, p) for i, p in models if i in set(runs)]
    rows: list[dict[str, Any]] = []
    bar = None
    if progress:
        import sys

        from tqdm import tqdm

        bar = tqdm(total=len(models) * len(test_seeds), desc=f"retest {folder.name}",
                   unit="test", file=sys.stderr, dynamic_ncols=True)
    with tempfile.TemporaryDirectory(prefix="kinlearn-retest-") as tmp:
        for index, model in models:
            if learner_params:
                model = with_params(model, learner_params, Path(tmp) / f"{index:03d}.npz")
            for ts in test_seeds:
                sc = load_scenario(str(scenario_file), overrides, fixed={
                    "learner.init_from": str(model), "learner.params": {},
                    "protocol.train_steps": 0, "protocol.test_seed": int(ts)})
                result = run_direct(sc, sc.seed + index)
                rows.append({"run": index, "test_seed": int(ts),
                             **{k: result.final[k] for k in COLUMNS}})
                if per_task:
                    rows[-1]["tasks"] = [dict(t) for t in result.tasks]
                if bar is not None:
                    final = result.final
                    bar.set_postfix(run=index, test_seed=int(ts), gr=f"{final['gr']:.0f}",
                                    ae=f"{final['ae_deg']:.1f}", refresh=False)
                    bar.update(1)
    if bar is not None:
        bar.close()
    medians = {int(ts): {k: float(np.median([r[k] for r in rows if r["test_seed"] == ts]))
                         for k in COLUMNS} for ts in test_seeds}
    return {"results": str(folder), "scenario": sc.name if rows else "", "rows": rows,
            "overrides": dict(overrides or {}), "learner_params": dict(learner_params or {}),
            "median_by_test_seed": medians}


def plot_retest(report: dict[str, Any], path: str | Path) -> Path:
    """Box plots of GR, PE and AE over the runs, one box per test set (PNG, written atomically)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from kinlearn.experiment.report import save_figure

    seeds = list(dict.fromkeys(r["test_seed"] for r in report["rows"]))
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
    for ax, (key, label) in zip(axes, (("gr", "GR %"), ("pe", "PE %"), ("ae_deg", "AE deg"))):
        data = [[r[key] for r in report["rows"] if r["test_seed"] == s] for s in seeds]
        ax.boxplot(data, whis=(0, 100))
        ax.set_xticks(range(1, len(seeds) + 1), [str(s) for s in seeds], rotation=45)
        ax.set_xlabel("test_seed")
        ax.set_title(label)
        ax.grid(alpha=0.3)
    n_runs = len({r["run"] for r in report["rows"]})
    fig.suptitle(f"{report['scenario']}: the same {n_runs} saved models on different test sets "
                 "(box: quartiles, whiskers: min-max)")
    fig.tight_layout()
    out = Path(path)
    save_figure(fig, out)
    plt.close(fig)
    return out
