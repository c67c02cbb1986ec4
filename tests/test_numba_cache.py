"""kinlearn.numba_cache: a package's Numba cache is dropped when any of its sources changes."""

from kinlearn.numba_cache import drop_stale_cache


def test_cache_is_dropped_exactly_when_a_source_changes(tmp_path):
    (tmp_path / "ga.py").write_text("x = 1\n")
    (tmp_path / "system.py").write_text("y = 2\n")
    cache = tmp_path / "__pycache__"
    cache.mkdir()
    kept = cache / "system.learn_step-1.py311.nbi"
    kept.write_text("old")
    (cache / "system.learn_step-1.py311.1.nbc").write_text("old")
    (cache / "ga.cpython-311.pyc").write_text("bytecode")
    assert drop_stale_cache(tmp_path)  # no stamp yet: unknown state, drop
    assert not kept.exists() and (cache / "ga.cpython-311.pyc").exists()
    kept.write_text("fresh")
    assert not drop_stale_cache(tmp_path)  # unchanged sources: the cache stays
    assert kept.exists()
    (tmp_path / "ga.py").write_text("x = 3\n")  # a dependency changed, not system.py
    assert drop_stale_cache(tmp_path)
    assert not kept.exists()


def test_a_file_of_the_package_names_its_folder(tmp_path):
    (tmp_path / "core.py").write_text("x = 1\n")
    assert drop_stale_cache(tmp_path / "core.py")  # no stamp yet
    assert (tmp_path / "__pycache__" / "kinlearn.sources.sha1").is_file()
    assert not drop_stale_cache(tmp_path)  # the same package, unchanged
