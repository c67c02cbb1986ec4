"""Find the first training sample after which an LWPR RF's distance metric is non-finite.

python docs/results/scripts/lwpr_nonfinite_trace.py SEED [SCENARIO]

Runs one protocol run of SCENARIO (default arm7-egocentric-lwpr) with meta learning on and a
test at the end (``learner.params.meta=true``, ``protocol.test_every=200000``). The plugin's
``learn`` is wrapped: after every learned sample each RF's metric block (M, D, alpha, b, h) is
checked, and the first non-finite one is printed with its output, RF and field indices (into
FIELDS: 4 is h), and the run stops. Slow (the check scans every RF after every sample). Used in
docs/results/lwpr.md, "Why the distance metric stays put" (session 19): before 41684ac seed 5
stopped at sample 105,094 in field 4 (h, the meta trace); after it, the whole run has none
(docs/results/data/s19/trace-meta-seed5-*.txt). Reads the plugin's storage
(``model.store.metric``): a diagnosis of this plugin, not public API.
"""

from __future__ import annotations

import sys

import kinlearn_lwpr.jacobian as lwpr_jacobian
import numpy as np
from kinlearn.experiment.engine import run_direct
from kinlearn.scenario import load_scenario

FIELDS = ("M", "D", "alpha", "b", "h")


class _Found(Exception):
    pass


def main(seed: int, scenario: str) -> None:
    """Run seed SEED of the scenario with meta learning, checking every RF after every sample."""
    count = [0]
    learn = lwpr_jacobian.LwprJacobian.learn

    def checked(self, sample):  # noqa: ANN001, ANN202 - the plugin's own signature
        count[0] += 1
        learn(self, sample)
        store = self.model.store
        for d in range(store.n_out):
            metric = store.metric[d, :store.count[d]]
            if not np.isfinite(metric).all():
                bad = np.where(~np.isfinite(metric).all(axis=(1, 2)))[0]
                fields = [f for f in range(len(FIELDS)) if not np.isfinite(metric[bad[0], f]).all()]
                print(f"first non-finite after sample {count[0]} output {d} rf {bad.tolist()} "
                      f"fields {fields}", flush=True)
                raise _Found

    lwpr_jacobian.LwprJacobian.learn = checked
    sc = load_scenario(scenario, {"learner.params.meta": True, "protocol.test_every": 200000})
    try:
        run_direct(sc, seed)
    except Exception as exc:  # the toolkit wraps the plugin's exception in a PluginError
        if not isinstance(exc, _Found) and not isinstance(exc.__cause__, _Found):
            raise
        return
    print(f"no non-finite metric in {count[0]} samples")


if __name__ == "__main__":
    main(int(sys.argv[1]), sys.argv[2] if len(sys.argv) > 2 else "arm7-egocentric-lwpr")
