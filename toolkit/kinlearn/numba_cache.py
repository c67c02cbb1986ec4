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
"""

from __future__ import annotations

import hashlib
from pathlib import Path

__all__ = ["drop_stale_cache", "sources_digest"]

STAMP = "kinlearn.sources.sha1"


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
    return True
