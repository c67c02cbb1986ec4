"""Drops a package's Numba on-disk cache when any of its source files changed.

Numba (``cache=True``) checks only the source file of the function it loads, not the
files of the functions compiled into it: after an edit of, say, ``ga.py`` a cached
``system.learn_step`` keeps running the old GA. Hashing all sources of the package
at import and clearing the cache when the hash differs keeps the compiled code in step
with the sources. Costs one read of the package's sources per import.

Public API for plugin authors: call it at the top of the plugin package's ``__init__``,
before any compiled module is imported::

    from kinlearn.numba_cache import drop_stale_cache
    drop_stale_cache(__file__)

It also records a package whose cache held no compiled kernels, so that commands can say, with
:func:`cold_note`, that the first steps will compile.
"""

from __future__ import annotations

import hashlib
import os
import sys
from pathlib import Path

__all__ = ["cold_note", "drop_stale_cache", "sources_digest"]

STAMP = "kinlearn.sources.sha1"

# Package folders whose cache held no compiled kernels when this process imported them (first
# use on this machine, or sources changed): their first calls compile, which can take minutes.
_COLD: set[Path] = set()

# Numba's index file of a cached function for this Python: ``<module>.<func>-<line>.py311.nbi``.
_INDEX_SUFFIX = f".py{sys.version_info[0]}{sys.version_info[1]}.nbi"


def sources_digest(package: Path) -> str:
    """SHA-1 over the names and contents of the package's ``*.py`` files."""
    h = hashlib.sha1()
    for path in sorted(package.glob("*.py")):
        h.update(path.name.encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def drop_stale_cache(package: str | Path) -> bool:
    """Delete the package's Numba cache files if the sources changed; True if it did.

    ``package`` is the package's folder or a file in it (the package's ``__file__``).
    Only the default cache location (``__pycache__`` beside the sources) is handled;
    an unwritable location is left alone (Numba then compiles in memory anyway).
    """
    package = Path(package).resolve()
    if package.is_file():
        package = package.parent
    cache = package / "__pycache__"
    stamp = cache / STAMP
    digest = sources_digest(package)
    try:
        if stamp.read_text() == digest:
            if not any(cache.glob(f"*{_INDEX_SUFFIX}")):
                _mark_cold(package)
            return False
    except OSError:
        pass
    try:
        cache.mkdir(exist_ok=True)
        for f in list(cache.glob("*.nbi")) + list(cache.glob("*.nbc")):
            f.unlink(missing_ok=True)
        stamp.write_text(digest)
    except OSError:
        return False
    _mark_cold(package)
    return True


def _mark_cold(package: Path) -> None:
    # With NUMBA_CACHE_DIR Numba caches elsewhere, and the folder beside the sources says nothing.
    if not os.environ.get("NUMBA_CACHE_DIR"):
        _COLD.add(package)


def cold_note(module: str) -> str | None:
    """A one-line notice if the package of ``module`` had no compiled kernels cached, else None.

    ``module`` is a module name or an entry point's value (``"kinlearn_xcsf.plugin:plugin"``);
    its top-level package must be imported already (loading the plugin imports it). Commands
    print the notice before long work, so that a first run does not look stalled. It is given
    once per process and package. No notice when ``NUMBA_CACHE_DIR`` moves the cache elsewhere.
    """
    top = module.split(":", 1)[0].split(".", 1)[0]
    path = getattr(sys.modules.get(top), "__file__", None)
    package = Path(path).resolve().parent if path is not None else None
    if package not in _COLD:
        return None
    _COLD.discard(package)   # once per process: the first run fills the cache
    return (f"{top}: no compiled kernels cached on this machine yet (first use, or its sources "
            "changed); Numba compiles them during the first steps, up to a few minutes per "
            "process. Later runs load them from the cache.")
