"""SIGTERM handled like Ctrl-C, so that commands with worker processes stop their workers."""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any


@contextmanager
def sigterm_as_interrupt() -> Iterator[None]:
    """Inside the block, SIGTERM raises KeyboardInterrupt (in the main thread only).

    A pool's spawned workers do not die with their parent: a terminated parent would leave
    them computing. Raised as KeyboardInterrupt, the signal reaches the code that stops
    them, as Ctrl-C does. The previous handler is restored on leaving the block.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def interrupt(signum: int, frame: Any) -> None:
        raise KeyboardInterrupt(f"signal {signum}")

    previous = signal.signal(signal.SIGTERM, interrupt)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def stop_pool(pool: Any) -> None:
    """Terminate a ProcessPoolExecutor's workers now and drop its queued jobs.

    ``shutdown`` alone waits for the running jobs, which can take minutes.
    """
    for p in list(getattr(pool, "_processes", {}).values()):
        p.terminate()
    pool.shutdown(wait=False, cancel_futures=True)
