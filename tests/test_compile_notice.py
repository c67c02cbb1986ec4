"""The notice that a plugin's Numba kernels are not cached yet (a first run must not look stalled)."""

import importlib
import sys

import pytest
from kinlearn import numba_cache
from kinlearn.experiment.runner import run_scenario
from kinlearn.learning import registry
from kinlearn.scenario import load_scenario


def _package(tmp_path, name):
    pkg = tmp_path / name
    pkg.mkdir()
    (pkg / "__init__.py").write_text(
        "from kinlearn.numba_cache import drop_stale_cache\nCOLD = drop_stale_cache(__file__)\n")
    return pkg


def _import(tmp_path, name, monkeypatch):
    monkeypatch.syspath_prepend(str(tmp_path))
    sys.modules.pop(name, None)
    return importlib.import_module(name)


def test_a_package_without_cached_kernels_gets_a_notice_and_a_cached_one_none(tmp_path, monkeypatch):
    monkeypatch.setattr(numba_cache, "_COLD", set())
    pkg = _package(tmp_path, "kl_cold_pkg")
    _import(tmp_path, "kl_cold_pkg", monkeypatch)
    note = numba_cache.cold_note("kl_cold_pkg.plugin:plugin")
    assert note is not None and note.startswith("kl_cold_pkg: no compiled kernels cached")
    assert numba_cache.cold_note("kl_cold_pkg") is None, "given once per process"
    # an index of another Python's kernels does not make the cache warm for this one
    other = f"py{sys.version_info[0]}{sys.version_info[1] - 1}"
    (pkg / "__pycache__" / f"mod.f-1.{other}.nbi").write_bytes(b"")
    _import(tmp_path, "kl_cold_pkg", monkeypatch)
    assert numba_cache.cold_note("kl_cold_pkg") is not None
    # the same sources and a compiled kernel of this Python in the cache: a later process is warm
    (pkg / "__pycache__" / f"mod.f-1{numba_cache._INDEX_SUFFIX}").write_bytes(b"")
    monkeypatch.setattr(numba_cache, "_COLD", set())
    _import(tmp_path, "kl_cold_pkg", monkeypatch)
    assert numba_cache.cold_note("kl_cold_pkg") is None
    # an edit of a source drops the cache: cold again
    (pkg / "extra.py").write_text("X = 1\n")
    _import(tmp_path, "kl_cold_pkg", monkeypatch)
    assert numba_cache.cold_note("kl_cold_pkg") is not None
    assert not list((pkg / "__pycache__").glob("*.nbi"))
    # NUMBA_CACHE_DIR moves Numba's cache: the folder beside the sources says nothing
    (pkg / "extra.py").write_text("X = 2\n")
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "elsewhere"))
    _import(tmp_path, "kl_cold_pkg", monkeypatch)
    assert numba_cache.cold_note("kl_cold_pkg") is None
    # a module that is not imported, or not a plugin's package: no notice
    assert numba_cache.cold_note("no_such_package_here") is None
    assert registry.compile_notice("no-such-learner") is None


@pytest.mark.parametrize("progress", [True, False])
def test_run_prints_the_notice_before_the_runs_unless_progress_is_off(tmp_path, monkeypatch,
                                                                    capsys, progress):
    monkeypatch.setattr(registry, "compile_notice",
                        lambda name: f"{name}: NOTICE" if name == "linear" else None)
    sc = load_scenario("arm7-cartesian-linear", {"protocol.train_steps": 200,
                                                 "protocol.test_every": 200,
                                                 "protocol.test_tasks": 3, "runs": 1})
    run_scenario(sc, tmp_path / "out", progress=progress)
    assert ("linear: NOTICE" in capsys.readouterr().err) == progress
