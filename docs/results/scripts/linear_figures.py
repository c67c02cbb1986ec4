"""Figures of docs/results/linear.md from the JSON the other linear_*.py scripts wrote.

Reads /tmp/linear_data/{q2_final,q2_l1,q2_screen,q2_sym,snapshots_seed0,drift_seed0,
q1_variants,q1_variants2,fixedj}.json (whichever exist) and writes docs/figures/linear_*.png.

Usage: python docs/results/scripts/linear_figures.py
"""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DATA = Path("/tmp/linear_data")
FIG = Path(__file__).resolve().parents[2] / "figures"
KEYS = (("gr", "GR %"), ("pe", "PE %"), ("ae_deg", "AE deg"), ("steps", "steps"))


def load(name: str):  # noqa: ANN201
    """A saved result of the scripts (JSON), or None if it was not run."""
    p = DATA / f"{name}.json"
    return json.loads(p.read_text()) if p.exists() else None


def boxes(ax, runs, title: str) -> None:  # noqa: ANN001
    """Fig. 8.5/8.6 style: online (training) and offline (final test) per metric, per run."""
    pos, data, labels, colors = [], [], [], []
    for i, (k, lab) in enumerate(KEYS):
        on = [r["online"][k] for r in runs]
        off = [r["offline"][k] for r in runs]
        pos += [3 * i, 3 * i + 1]
        data += [on, off]
        labels += [f"{lab}\nonline", f"{lab}\noffline"]
        colors += ["tab:green", "tab:red"]
    bp = ax.boxplot(data, positions=pos, widths=0.7, patch_artist=True, whis=(0, 100))
    for patch, c in zip(bp["boxes"], colors, strict=True):
        patch.set_facecolor(c)
        patch.set_alpha(0.35)
    for p_, d in zip(pos, data, strict=True):
        ax.plot([p_] * len(d), d, "k.", ms=4)
    ax.set_xticks(pos, labels, fontsize=7)
    ax.set_ylim(0, 150)
    ax.set_title(title, fontsize=9)
    ax.grid(axis="y", alpha=0.3)


def fig_forget_boxes() -> None:
    """Box plots of the forgetting variants."""
    q2, l1 = load("q2_final"), load("q2_l1")
    panels = []
    if l1:
        panels += [(v["runs"], f"{k}: online vs offline") for k, v in l1.items()]
    if q2:
        panels += [(v["runs"], f"{k}: online vs offline") for k, v in q2.items()]
    if not panels:
        return
    fig, axes = plt.subplots(1, len(panels), figsize=(4.6 * len(panels), 3.8), squeeze=False)
    for ax, (runs, title) in zip(axes[0], panels, strict=True):
        boxes(ax, runs, f"{title} ({len(runs)} seeds)")
    fig.suptitle("Global linear RLS, arm7 Cartesian: online (training tasks, green) vs offline "
                 "(final test, red); min-max whiskers", fontsize=9)
    fig.tight_layout()
    fig.savefig(FIG / "linear_online_offline.png", dpi=130)
    plt.close(fig)


def fig_forget_P() -> None:
    """The RLS gain's trace under forgetting."""
    q2 = load("q2_final")
    if not q2:
        return
    fig, axes = plt.subplots(1, 3, figsize=(14, 3.6))
    for name, v in q2.items():
        r = v["runs"][0]
        tr = np.array(r["trace_p"], float)
        steps = np.arange(len(tr)) * 10
        with np.errstate(all="ignore"):
            axes[0].plot(steps, np.sign(tr) * np.log10(1 + np.abs(tr)), label=name)
        me = np.array(r["p_min_eig"], float)
        axes[1].plot(np.arange(len(me)) * 10, np.sign(me) * np.log10(1 + np.abs(me)),
                     label=name)
        on = r["online_tasks"]
        s = np.array([t["train_step"] for t in on])
        g = np.array([t["gr"] for t in on])
        w = 50
        if len(g) > w:
            axes[2].plot(s[w - 1:], np.convolve(g, np.ones(w) / w, "valid"), label=name)
    axes[0].set(xlabel="training step", ylabel="sign(t) log10(1 + |t|)",
                title="trace t of P (seed 0; gaps: NaN)")
    axes[1].set(xlabel="training step", ylabel="sign(e) log10(1 + |e|)",
                title="smallest eigenvalue e of P (seed 0)")
    axes[2].set(xlabel="training step", ylabel="online GR % (50-task mean)",
                title="online goal rate (seed 0)", ylim=(0, 105))
    for ax in axes:
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(FIG / "linear_forget_P.png", dpi=130)
    plt.close(fig)


def fig_lambda() -> None:
    """Online/offline goals reached against lambda."""
    rows = {}
    for tag in ("q2_screen", "q2_sym"):
        d = load(tag)
        if d:
            rows.update(d)
    if not rows:
        return
    core = {float(v["overrides"]["learner.params.forgetting"]): v["runs"][0] for k, v in
            rows.items() if k.endswith("core")}
    fixed = {float(v["overrides"]["learner.params.forgetting"]): v["runs"][0] for k, v in
             rows.items() if "eig<100" in k and "dt" not in k}
    fixed.setdefault(1.0, core.get(1.0))
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.6))
    for lab, d, c in (("core rls_update (trace bound only)", core, "tab:red"),
                      ("P symmetrized, eigenvalues <= 100", fixed, "tab:green")):
        lams = sorted(k for k in d if d[k] is not None)
        ax[0].plot(lams, [d[k]["online"]["gr"] for k in lams], "o-", c=c, label=lab)
        ax[1].plot(lams, [d[k]["offline"]["gr"] for k in lams], "o-", c=c, label=lab)
    ax[0].set(xlabel="forgetting lambda", ylabel="online GR %", ylim=(0, 105),
              title="online (training) goal rate, seed 0, 10 k steps")
    ax[1].set(xlabel="forgetting lambda", ylabel="offline GR %", ylim=(0, 105),
              title="offline goal rate after 10 k steps, seed 0")
    for a in ax:
        a.legend(fontsize=7)
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(FIG / "linear_lambda.png", dpi=130)
    plt.close(fig)


def fig_l1_drift() -> None:
    """How the lambda = 1 Jacobian drifts during training."""
    sn, dr = load("snapshots_seed0"), load("drift_seed0")
    if not sn:
        return
    fig, ax = plt.subplots(1, 2, figsize=(11, 3.6))
    rows = sn["rows"]
    s = [r["step"] for r in rows]
    ax[0].plot(s, [r["gr"] for r in rows], "o-", label="offline GR % of J(step)")
    ax[0].plot(s, [r["ae_deg"] for r in rows], "s-", label="offline AE deg of J(step)")
    ax[0].plot(s, [100 * r["rel_change_vs_final"] for r in rows], "^-",
               label="100 |J(step) - J(20k)| / |J(20k)|")
    fj = load("fixedj")
    if fj:
        ax[0].axhline(fj["results"]["mean | center g1"]["gr"], ls="--", c="gray",
                      label="GR % of the mean true J")
    ax[0].set(xlabel="training step", title="lambda = 1, seed 0: the learned J keeps moving",
              ylim=(0, 130))
    ax[0].legend(fontsize=7)
    ax[0].grid(alpha=0.3)
    if dr:
        w = dr["windows"]
        ax[1].plot([r["step"] for r in w], [r["at_limit"] for r in w], "o-",
                   label="steps with a joint at its limit")
        ax[1].plot([r["step"] for r in w], [r["learned"] for r in w], "s-",
                   label="steps that became a sample")
        ax[1].set(xlabel="training step (1000-step windows)", ylabel="fraction", ylim=(0, 1),
                  title="lambda = 1, seed 0: training steps at joint limits")
        ax[1].legend(fontsize=7)
        ax[1].grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(FIG / "linear_l1_drift.png", dpi=130)
    plt.close(fig)


def fig_l1_variants() -> None:
    """The lambda = 1 controller/learner variants."""
    res = {}
    for tag in ("q1_variants", "q1_variants2"):
        d = load(tag)
        if d:
            res.update(d)
    if not res:
        return
    names = list(res)
    fig, ax = plt.subplots(1, 2, figsize=(11, 3.6))
    for i, n in enumerate(names):
        gr = [r["curve"][-1]["gr"] for r in res[n]["runs"]]
        ae = [r["curve"][-1]["ae_deg"] for r in res[n]["runs"]]
        ax[0].plot([i] * len(gr), gr, "o", c="tab:blue")
        ax[0].plot([i - 0.25, i + 0.25], [np.median(gr)] * 2, "k-")
        ax[1].plot([i] * len(ae), ae, "o", c="tab:orange")
        ax[1].plot([i - 0.25, i + 0.25], [np.median(ae)] * 2, "k-")
    for a, lab, band in ((ax[0], "offline GR % after 20 k", (50, 85)),
                         (ax[1], "offline AE deg after 20 k", (40, 65))):
        a.axhspan(*band, color="green", alpha=0.1, label="issue's target band")
        a.set_xticks(range(len(names)), names, rotation=30, fontsize=7)
        a.set_ylabel(lab)
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    ax[0].set_title("lambda = 1: one change at a time (dots: seeds, bar: median)", fontsize=9)
    fig.tight_layout()
    fig.savefig(FIG / "linear_l1_variants.png", dpi=130)
    plt.close(fig)


def main() -> None:
    """Run the script (usage in the module docstring)."""
    FIG.mkdir(parents=True, exist_ok=True)
    for f in (fig_forget_boxes, fig_forget_P, fig_lambda, fig_l1_drift, fig_l1_variants):
        f()
    print(sorted(p.name for p in FIG.glob("linear_*.png")))


if __name__ == "__main__":
    main()
