"""Benchmarks pin themselves to one core: the least busy one, so side-by-side runs spread."""

import os

import pytest
from kinlearn.bench import common
from kinlearn.errors import ConfigError

STAT = """cpu  500 0 100 800 10 0 0 0 0 0
cpu0 {b0} 0 0 {i0} 0 0 0 0 0 0
cpu1 {b1} 0 0 {i1} 0 0 0 0 0 0
intr 12345
"""


def _stat(b0, i0, b1, i1):
    return common._cpu_busy_times(STAT.format(b0=b0, i0=i0, b1=b1, i1=i1))


def test_busy_times_are_read_per_cpu_without_the_total_line():
    t = _stat(300, 700, 50, 950)
    assert t == {0: (300, 1000), 1: (50, 1000)}


def test_the_least_busy_allowed_core_is_chosen():
    before = _stat(0, 0, 0, 0)
    after = _stat(95, 5, 10, 90)  # core 0 busy (a benchmark already runs there), core 1 idle
    assert common.pick_core([0, 1], before, after) == 1
    assert common.pick_core([0], before, after) == 0  # only what the affinity allows
    assert common.pick_core([1, 0], before, _stat(10, 90, 10, 90)) == 0  # ties: lowest


@pytest.mark.skipif(not hasattr(os, "sched_getaffinity"), reason="no CPU affinity here")
def test_pinning_is_recorded_and_an_unknown_forced_core_is_a_clear_error(monkeypatch):
    allowed = os.sched_getaffinity(0)
    try:
        monkeypatch.setenv("KINLEARN_BENCH_CPU", str(max(allowed) + 1000))
        with pytest.raises(ConfigError, match="KINLEARN_BENCH_CPU") as err:
            common.pin_one_core()
        assert err.value.field == "KINLEARN_BENCH_CPU"
        assert os.sched_getaffinity(0) == allowed  # nothing changed
        monkeypatch.setenv("KINLEARN_BENCH_CPU", str(min(allowed)))
        assert common.pin_one_core() == min(allowed)
        assert os.sched_getaffinity(0) == {min(allowed)}
        assert common.machine_info()["cpu_pinned"] == min(allowed)
        monkeypatch.delenv("KINLEARN_BENCH_CPU")
        os.sched_setaffinity(0, allowed)
        assert common.pin_one_core(sample_s=0.05) in allowed
    finally:
        os.sched_setaffinity(0, allowed)
        monkeypatch.setattr(common, "_PINNED", None)


@pytest.mark.skipif(not hasattr(os, "sched_getaffinity"), reason="no CPU affinity here")
def test_a_benchmark_run_gives_the_process_its_cores_back(monkeypatch, tmp_path):
    from kinlearn.cli import main

    allowed = os.sched_getaffinity(0)
    if len(allowed) < 2:
        pytest.skip("one core: nothing to give back")
    seen, before = [], common._PINNED

    @common.restores_affinity
    def run():
        common.pin_one_core(sample_s=0.01)
        seen.append(os.sched_getaffinity(0))
        return common.machine_info()["cpu_pinned"]

    pinned = run()
    assert len(seen[0]) == 1 and pinned in allowed
    assert os.sched_getaffinity(0) == allowed and common._PINNED == before
    # the same through the command line, in this process
    assert main(["bench", "learner", "linear", "--samples", "50", "--warmup", "0",
                 "--repeats", "1", "--quiet", "--json", str(tmp_path / "b.json")]) == 0
    assert os.sched_getaffinity(0) == allowed
