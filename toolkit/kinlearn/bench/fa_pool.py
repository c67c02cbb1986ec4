"""``kinlearn bench fa --workers N``: the curves protocol's runs in N processes, one core each."""

from __future__ import annotations

import os
import queue
from collections.abc import Callable, Iterator
from typing import Any

from kinlearn.functions import TestFunction
from kinlearn.interrupt import sigterm_as_interrupt, stop_pool


def _curve_job(run_fn: Callable[..., dict[str, Any]], learner: str, fn: TestFunction,
               label: str, params: dict[str, Any], seed: int,
               kw: dict[str, Any]) -> tuple[str, dict[str, Any]]:
    return label, run_fn(learner, params, fn, seed=seed, **kw)


def _pin_worker(cores: Any) -> None:
    """Pool initializer: take the next core of the queue and pin this worker to it."""
    try:
        os.sched_setaffinity(0, {cores.get_nowait()})
    except (AttributeError, OSError, queue.Empty):
        pass


def execute_curves(run_fn: Callable[..., dict[str, Any]], learner: str, fn: TestFunction,
                   jobs: list[tuple[str, dict[str, Any], int]], kw: dict[str, Any],
                   workers: int) -> Iterator[tuple[str, dict[str, Any]]]:
    """Yield (label, run) for every job: in order with one worker, else as runs finish.

    ``run_fn(learner, params, fn, seed=..., **kw)`` makes one run (with workers it must be a
    module-level function, as it is pickled by reference); ``jobs`` are (label, params, seed).

    With ``workers`` > 1 each run is a job of a pool of spawned processes, each pinned to a
    core of its own (cycling through the allowed ones). The runs do not depend on each
    other, so they are the same as in one process; only their timings differ.
    """
    if workers == 1 or len(jobs) <= 1:
        for label, params, seed in jobs:
            yield label, run_fn(learner, params, fn, seed=seed, **kw)
        return
    import multiprocessing as mp
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    ctx = mp.get_context("spawn")
    try:
        allowed = sorted(os.sched_getaffinity(0))
    except AttributeError:
        allowed = []
    cores = ctx.Queue()
    for i in range(workers):
        if allowed:
            cores.put(allowed[i % len(allowed)])
    pool = ProcessPoolExecutor(max_workers=min(workers, len(jobs)), mp_context=ctx,
                               initializer=_pin_worker, initargs=(cores,))
    with sigterm_as_interrupt():
        try:
            pending = {pool.submit(_curve_job, run_fn, learner, fn, label, params, seed, kw)
                       for label, params, seed in jobs}
            while pending:
                finished, pending = wait(pending, return_when=FIRST_COMPLETED)
                for f in finished:
                    yield f.result()
        except BaseException:
            stop_pool(pool)
            raise
    pool.shutdown(wait=True)
