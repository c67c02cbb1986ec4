"""Output paths of the command line, checked before any work: a file or folder we can write.

A command that computes for minutes and then cannot write its result loses that work; these
checks run first and name the option and the path.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from kinlearn.errors import ConfigError


def _nearest_existing(path: Path) -> Path:
    """``path`` itself if it exists, else its closest ancestor that does."""
    for candidate in (path, *path.parents):
        if candidate.exists():
            return candidate
    return Path(".")


def _refuse(option: str, path: str | Path, why: str, expected: str) -> ConfigError:
    return ConfigError(f"{option} {path}: {why}; expected {expected}", source="<command line>",
                       field=option, value=str(path), expected=expected)


def _probe(option: str, path: str | Path, folder: Path, expected: str) -> None:
    """Create and remove a temporary file in ``folder``, or raise naming ``option``.

    A real attempt, not ``os.access``: that says yes to root on a read-only or virtual file
    system (``/proc``).
    """
    try:
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=".kinlearn-probe-", suffix=".tmp")
    except OSError as exc:
        raise _refuse(option, path, f"cannot write in {folder} ({exc.strerror or exc})",
                      expected) from None
    os.close(fd)
    Path(tmp).unlink(missing_ok=True)


def check_output_file(option: str, value: str | Path) -> None:
    """``value`` (given to ``option``) names a file this process can write.

    The file need not exist, nor its folder (it is created): the closest existing ancestor
    must be a folder in which a file can be created.

    Raises:
        ConfigError: a folder, a path below a file, or a place nothing can be written.
    """
    path = Path(value)
    expected = "the path of a file to write"
    if path.is_dir():
        raise ConfigError(f"{option} {value}: is a folder; expected the path of a file to "
                          "write", source="<command line>", field=option, value=str(value),
                          expected="a file path")
    base = _nearest_existing(path.parent)
    if not base.is_dir():
        raise _refuse(option, value, f"{base} is not a folder", expected)
    _probe(option, value, base, expected)


def check_output_folder(option: str, value: str | Path) -> None:
    """``value`` (given to ``option``) names a folder this process can create or write in.

    Raises:
        ConfigError: an existing file, a path below a file, or a place nothing can be
            written.
    """
    path = Path(value)
    expected = "a folder to write (new or a results folder)"
    if path.exists() and not path.is_dir():
        raise _refuse(option, value, "exists and is not a folder", expected)
    base = _nearest_existing(path)
    if not base.is_dir():
        raise _refuse(option, value, f"{base} is not a folder", expected)
    _probe(option, value, base, expected)
