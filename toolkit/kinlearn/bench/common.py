"""What every benchmark JSON carries: machine, versions, and a robust summary of repeats."""

from __future__ import annotations

import functools
import json
import os
import platform
import resource
import statistics
import time
from collections.abc import Callable, Sequence
from importlib import metadata
from pathlib import Path
from typing import Any, TypeVar

from kinlearn.errors import ConfigError
from kinlearn.learning.persistence import atomic_write_bytes

T = TypeVar("T")

_PINNED: int | None = None  # the core pin_one_core chose in this process


def cpu_model() -> str:
    """The CPU model name from /proc/cpuinfo (or platform.processor())."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def machine_info(plugins: Sequence[str] = ()) -> dict[str, Any]:
    """CPU model, core count, Python and the versions of kinlearn and the named plugins."""
    versions = {}
    for dist in ("kinlearn", "drake", "pin", "numpy", "numba", *plugins):
        try:
            versions[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            pass
    return {
        "cpu_model": cpu_model(),
        "cpu_count": os.cpu_count(),
        "cpu_pinned": _PINNED,
        "python": platform.python_version(),
        "versions": versions,
    }


def _proc_status_mib(key: str) -> float | None:
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith(key + ":"):
                return int(line.split()[1]) / 1024.0  # kB
    except (OSError, ValueError, IndexError):
        pass
    return None


def current_rss_mib() -> float | None:
    """The current process' resident set size now [MiB] (Linux /proc; None elsewhere)."""
    return _proc_status_mib("VmRSS")


def _maxrss_mib(who: int) -> float:
    scale = 1.0 / 1024.0 if platform.system() == "Linux" else 1.0 / (1024.0 * 1024.0)
    return resource.getrusage(who).ru_maxrss * scale


def state_bytes(state: dict[str, Any] | None) -> int | None:
    """Bytes of a learner's ``get_state()`` arrays: the size of the learned model itself."""
    if state is None:
        return None
    import numpy as np

    return int(sum(np.asarray(v).nbytes for v in state.values()))


def memory_info(**extra: Any) -> dict[str, Any]:
    """The memory part of a benchmark JSON, in MiB.

    ``peak_rss_mib`` is this process' largest resident set so far (imports and the
    benchmark's own data included); ``peak_rss_children_mib`` the largest of its
    finished worker processes (0 when it had none). ``extra`` adds benchmark-specific
    entries (e.g. ``model_bytes``).
    """
    peak = _proc_status_mib("VmHWM")  # the same accounting as VmRSS
    out: dict[str, Any] = {
        "peak_rss_mib": peak if peak is not None else _maxrss_mib(resource.RUSAGE_SELF),
        "peak_rss_children_mib": _maxrss_mib(resource.RUSAGE_CHILDREN),
    }
    out.update({k: v for k, v in extra.items() if v is not None})
    return out


def add_quiet(parser: Any) -> None:
    """The benchmarks' ``--quiet`` option (no progress lines)."""
    parser.add_argument("--quiet", action="store_true",
                        help="no progress lines on stderr (printed between timings, never "
                             "inside one)")


def progress(args: Any) -> Any:
    """A function printing one progress line to stderr, or doing nothing with ``--quiet``."""
    import sys

    if getattr(args, "quiet", False):
        return lambda text: None
    return lambda text: print(text, file=sys.stderr, flush=True)


def summarize(values: Sequence[float]) -> dict[str, float]:
    """Median, min and max of repeated measurements (the machine is shared and noisy)."""
    return {"median": statistics.median(values), "min": min(values), "max": max(values),
            "repeats": len(values)}


def _json_text(result: dict[str, Any]) -> str:
    return json.dumps(result, indent=2, default=float)


def save_json(result: dict[str, Any], path: str) -> None:
    """Write the result to ``path`` atomically."""
    atomic_write_bytes(path, (_json_text(result) + "\n").encode())


def write_json(result: dict[str, Any], path: str | None) -> None:
    """Write the result atomically to ``path`` if given, then print it.

    The file comes first, so that a reader of the printed text that goes away (``| head``, a
    broken pipe) cannot cost it.
    """
    if path:
        save_json(result, path)
    print(_json_text(result))


def _cpu_busy_times(text: str) -> dict[int, tuple[int, int]]:
    """Per-CPU (busy, total) jiffies from the text of /proc/stat."""
    out = {}
    for line in text.splitlines():
        head, _, rest = line.partition(" ")
        if head.startswith("cpu") and head[3:].isdigit():
            vals = [int(v) for v in rest.split()]
            idle = vals[3] + (vals[4] if len(vals) > 4 else 0)  # idle + iowait
            out[int(head[3:])] = (sum(vals) - idle, sum(vals))
    return out


def pick_core(allowed: Sequence[int], before: dict[int, tuple[int, int]],
              after: dict[int, tuple[int, int]]) -> int:
    """The allowed CPU that was least busy between two /proc/stat samples (ties: lowest)."""
    def busy(c: int) -> float:
        if c not in before or c not in after:
            return 1.0
        db = after[c][0] - before[c][0]
        dt = after[c][1] - before[c][1]
        return db / dt if dt > 0 else 0.0

    return min(sorted(allowed), key=busy)


def restores_affinity(func: Callable[..., T]) -> Callable[..., T]:
    """Decorator of a benchmark's ``run``: the CPU affinity after it is the one before it.

    ``run`` pins its process to one core (:func:`pin_one_core`). From the command line the
    process ends there, but a caller in the same process (a notebook, a test, two pytest
    workers on two cores) would otherwise keep one core for good.
    """
    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> T:
        global _PINNED
        try:
            cores = os.sched_getaffinity(0)
        except (AttributeError, OSError):
            return func(*args, **kwargs)
        pinned = _PINNED
        try:
            return func(*args, **kwargs)
        finally:
            _PINNED = pinned
            try:
                os.sched_setaffinity(0, cores)
            except OSError:
                pass

    return wrapper


def pin_one_core(sample_s: float = 0.25) -> int | None:
    """Restrict this process (and BLAS threads) to one core, as the targets are per core.

    The core is the allowed one that was least busy over ``sample_s`` seconds, so that
    benchmarks started side by side (e.g. one per variant) land on different cores;
    ``KINLEARN_BENCH_CPU`` names one explicitly. Returns the core, or None where the
    platform cannot pin.
    """
    try:
        allowed = sorted(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return None
    forced = os.environ.get("KINLEARN_BENCH_CPU", "").strip()
    if forced:
        if not forced.isdigit() or int(forced) not in allowed:
            raise ConfigError(f"KINLEARN_BENCH_CPU = {forced!r}: expected one of the CPUs "
                              f"this process may use, {allowed}", source="environment",
                              field="KINLEARN_BENCH_CPU", value=forced,
                              expected=f"one of {allowed}")
        core = int(forced)
    else:
        core = allowed[0]
        try:
            stat = Path("/proc/stat")
            before = _cpu_busy_times(stat.read_text())
            time.sleep(sample_s)
            core = pick_core(allowed, before, _cpu_busy_times(stat.read_text()))
        except (OSError, ValueError, IndexError):
            pass
    try:
        os.sched_setaffinity(0, {core})
    except OSError:
        return None
    global _PINNED
    _PINNED = core
    return core


def choices_of(text: str, option: str, allowed: Sequence[str], noun: str) -> list[str]:
    """The comma-separated items of ``option`` (each once, in order), all out of ``allowed``.

    Raises:
        ConfigError: no item, or one that is not allowed (``noun`` names what an item is).
    """
    from kinlearn.errors import ConfigError

    items = list(dict.fromkeys(e.strip() for e in text.split(",") if e.strip()))
    expected = f"comma-separated {noun}s out of {', '.join(allowed)}"
    unknown = [e for e in items if e not in allowed]
    if unknown or not items:
        what = f"{unknown[0]!r} is not {'an' if noun[0] in 'aeiou' else 'a'} {noun}" if unknown \
            else f"no {noun}"
        raise ConfigError(f"{option} {text!r}: {what}; expected {expected}",
                          source="<command line>", field=option,
                          value=unknown[0] if unknown else text, expected=expected)
    return items
