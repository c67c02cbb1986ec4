"""Paired comparison of two `kinlearn retest --json` files of the same seeds.

Per test seed: in how many runs B has the lower AE (and the lower jac_err, the higher PE)
than A.

usage: python docs/results/scripts/paired_retests.py A.json B.json
"""
import json
import sys


def rows(path):
    """The rows of a retest JSON file, keyed by (run, test seed)."""
    return {(r["run"], r["test_seed"]): r for r in json.load(open(path))["rows"]}


a, b = rows(sys.argv[1]), rows(sys.argv[2])
for ts in sorted({k[1] for k in a}, key=lambda t: (t != 424242, t)):
    keys = [k for k in a if k[1] == ts and k in b]
    ae = sum(b[k]["ae_deg"] < a[k]["ae_deg"] for k in keys)
    je = sum(b[k]["jac_err"] < a[k]["jac_err"] for k in keys)
    pe = sum(b[k]["pe"] > a[k]["pe"] for k in keys)
    print(f"test seed {ts:>6}: B lower AE in {ae} of {len(keys)} runs, lower jac_err in {je}, "
          f"higher PE in {pe}")
