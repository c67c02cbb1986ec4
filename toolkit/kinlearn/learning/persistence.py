"""Saving and loading learned models as ``.npz`` with a JSON header (never pickle)."""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from kinlearn.errors import ConfigError, ModelFileError, UnknownNameError
from kinlearn.learning.model import Learner
from kinlearn.learning.params import params_to_dict
from kinlearn.learning.types import LearnerSpec

HEADER_KEY = "__kinlearn_header__"
FORMAT = "kinlearn-model/1"


def current_umask() -> int:
    """The process' umask.

    Read from ``/proc/self/status`` where there is one; elsewhere by setting and restoring it,
    which another thread creating a file in between would see.
    """
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (temporary file in the same folder, then rename).

    The file gets the permissions ``open`` would give it (0666 less the umask), not the
    temporary file's 0600.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:   # owns fd from here on: closed whatever follows
            os.chmod(tmp, 0o666 & ~current_umask())
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def header_of(learner: Learner) -> dict[str, Any]:
    """The JSON header saved with a model.

    ``spec.periodic`` is written only when a coordinate is periodic, so that a model of a space
    without angles reads as before (and in toolkits older than the field).
    """
    spec = learner.spec
    header = {
        "format": FORMAT,
        "plugin": learner.name,
        "version": learner.version,
        "state_version": learner.state_version,
        "params": params_to_dict(learner.params),
        "spec": {
            "n_joints": spec.n_joints,
            "n_task": spec.n_task,
            "joint_lower": list(spec.joint_lower),
            "joint_upper": list(spec.joint_upper),
            "seed": spec.seed,
        },
    }
    if spec.periodic:
        header["spec"]["periodic"] = list(spec.periodic)
    return header


def save(learner: Learner, path: str | os.PathLike[str], *, extra: dict[str, Any] | None = None,
         ) -> None:
    """Save ``learner`` (built by :func:`kinlearn.learning.create`) to ``path`` atomically.

    Args:
        learner: the model.
        path: target ``.npz`` file.
        extra: JSON-serializable metadata stored in the header under ``"extra"``.
    """
    import io

    state = learner.get_state()
    arrays: dict[str, np.ndarray] = {}
    for k, v in state.items():
        if k == HEADER_KEY:
            raise ValueError(f"state key {k!r} is reserved")
        arr = np.asarray(v)
        if arr.dtype == object:
            raise ValueError(f"state entry {k!r} is an object array; only numeric arrays are saved")
        arrays[k] = arr
    header = header_of(learner)
    if extra:
        header["extra"] = extra
    arrays[HEADER_KEY] = np.frombuffer(json.dumps(header).encode(), dtype=np.uint8)
    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    atomic_write_bytes(path, buf.getvalue())


def read_header(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Read and check only the header of a model file."""
    header, _ = _read(path)
    return header


def _read(path: str | os.PathLike[str]) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    path = Path(path)
    if not path.is_file():
        raise ModelFileError(f"{path}: no such model file")
    try:
        with open(path, "rb") as fh:
            magic = fh.read(4)
    except OSError as exc:
        raise ModelFileError(f"{path}: cannot be read ({exc.strerror})") from exc
    if magic != b"PK\x03\x04":   # every .npz is a zip archive
        raise ModelFileError(f"{path}: not a kinlearn model (not an .npz archive: it does not "
                             f"start like a zip file)")
    try:
        # the file is opened here so that it is closed even when np.load fails on it
        with open(path, "rb") as fh, np.load(fh, allow_pickle=False) as npz:
            if HEADER_KEY not in npz.files:
                raise ModelFileError(f"{path}: not a kinlearn model (no {HEADER_KEY} entry)")
            raw = bytes(npz[HEADER_KEY].tobytes())
            arrays = {k: npz[k] for k in npz.files if k != HEADER_KEY}
    except ModelFileError:
        raise
    except Exception as exc:  # noqa: BLE001 - damaged bytes surface as zipfile.BadZipFile,
        # zlib.error, NotImplementedError ("strong encryption" flag), RuntimeError, OSError ...
        raise ModelFileError(f"{path}: corrupt or truncated model file ({exc})") from exc
    try:
        header = json.loads(raw.decode())
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ModelFileError(f"{path}: unreadable header ({exc})") from exc
    if not isinstance(header, dict) or header.get("format") != FORMAT:
        raise ModelFileError(
            f"{path}: header format {header.get('format') if isinstance(header, dict) else header!r}"
            f", expected {FORMAT!r}"
        )
    for key in ("plugin", "params", "spec"):
        if key not in header:
            raise ModelFileError(f"{path}: header lacks the field {key!r}")
    for key, kind, what in (("plugin", str, "a plugin name"), ("params", dict, "a mapping"),
                            ("spec", dict, "a mapping"), ("extra", dict, "a mapping"),
                            ("state_version", int, "a whole number")):
        if key in header and not isinstance(header[key], kind):
            raise ModelFileError(f"{path}: header field {key!r} is {header[key]!r}, expected "
                                 f"{what}")
    return header, arrays


def load(path: str | os.PathLike[str]) -> Learner:
    """Load a model saved by :func:`save`; the plugin must be installed.

    Raises:
        ModelFileError: the file is missing, corrupt, truncated or foreign.
        UnknownNameError: its plugin is not installed.
    """
    from kinlearn.learning.registry import create

    header, arrays = _read(path)
    try:
        spec = LearnerSpec(**header["spec"])
    except (TypeError, ValueError) as exc:
        raise ModelFileError(f"{path}: bad field 'spec' in header: {exc}") from exc
    try:
        learner = create(header["plugin"], spec, **header["params"])
    except UnknownNameError as exc:
        raise UnknownNameError(f"{path}: {exc}") from exc
    except ConfigError as exc:
        raise ModelFileError(f"{path}: its header's params do not fit plugin "
                             f"{header['plugin']!r}: {exc}") from exc
    saved = header.get("state_version", 1)    # files written before it was recorded: 1
    if saved != learner.state_version:
        raise ModelFileError(f"{path}: saved with state layout {saved} of plugin "
                             f"{header['plugin']!r} (version {header.get('version')}); the "
                             f"installed version {learner.version} reads layout "
                             f"{learner.state_version}")
    try:
        learner.set_state(arrays)
    except KeyError as exc:   # str(KeyError) is just the quoted key
        raise ModelFileError(f"{path}: state of plugin {header['plugin']!r} lacks the array "
                             f"{exc.args[0]!r}") from exc
    except (ValueError, IndexError, TypeError) as exc:
        raise ModelFileError(f"{path}: state does not fit plugin {header['plugin']!r}: {exc}") from exc
    return learner
