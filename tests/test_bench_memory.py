"""Every benchmark JSON carries memory figures (DESIGN: throughput *and* memory)."""

import json

import numpy as np
import pytest
from kinlearn.bench.common import current_rss_mib, memory_info, state_bytes
from kinlearn.cli import main


def test_state_bytes_sums_the_arrays():
    state = {"a": np.zeros((3, 4)), "b": np.zeros(5, dtype=np.int32), "n": np.array(7)}
    assert state_bytes(state) == 3 * 4 * 8 + 5 * 4 + 8
    assert state_bytes(None) is None


def test_peak_rss_is_in_mib_and_not_below_the_current_rss():
    blob = np.ones(20 * 2**20 // 8)  # 20 MiB resident now
    now = current_rss_mib()
    mem = memory_info(model_bytes=123, skipped=None)
    assert now is not None and now > 20
    assert mem["peak_rss_mib"] >= now  # the peak can't be below what is resident
    assert mem["peak_rss_mib"] < 64 * 1024  # MiB, not KiB or bytes
    assert mem["model_bytes"] == 123 and "skipped" not in mem
    assert mem["peak_rss_children_mib"] >= 0
    del blob


def test_bench_learner_reports_the_model_size(tmp_path):
    out = tmp_path / "bench.json"
    assert main(["bench", "learner", "rbfn", "--samples", "200", "--warmup", "200",
                 "--repeats", "1", "--json", str(out)]) == 0
    mem = json.loads(out.read_text())["memory"]
    # 3^7 neurons: beta (7 x 3), P (7 x 7) and an int64 count each, plus two scalars
    assert mem["model_bytes"] == 2187 * (21 + 49 + 1) * 8 + 2 * 8
    assert mem["model_bytes_per_rf"] == mem["model_bytes"] / 2187
    assert mem["peak_rss_mib"] > mem["model_bytes"] / 2**20


@pytest.mark.xdist_group("lwpr")   # LWPR compiles on the LWPR tests' worker (their conftest.py)
def test_bench_fa_reports_model_sizes_per_variant(tmp_path):
    out = tmp_path / "fa.json"
    assert main(["bench", "fa", "--learner", "lwpr", "--function", "cross2d",
                 "--iterations", "500", "--grid", "11", "--quiet", "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    variant = next(iter(data["variants"].values()))
    assert variant["runs"][0]["model_bytes"] > 0
    assert variant["model_bytes"]["median"] == variant["runs"][0]["model_bytes"]
    assert data["memory"]["peak_rss_mib"] > 0
