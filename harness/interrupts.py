"""Ctrl-C and SIGTERM, held on to.  Python raises KeyboardInterrupt where
the signal lands; where that is inside a C callback (numba's compiler calls
llvmlite back through ctypes, which prints "Exception ignored" and carries
on), the interrupt is lost: the engine being compiled fails, the others fly,
and a complete-looking folder replaces the earlier run.  So the handler
also remembers the signal, and the pipeline asks (`check`) after each
engine and before anything is written.  SIGTERM (CI's timeout, `kill`)
unwinds as Ctrl-C does, children and temporary files with it."""

from __future__ import annotations

import signal
import threading
from contextlib import contextmanager

_received: int | None = None


def _handler(signum, _frame):
    global _received
    _received = signum
    raise KeyboardInterrupt


@contextmanager
def handled():
    """SIGINT and SIGTERM to KeyboardInterrupt, remembered, for the
    duration (in the main thread only: elsewhere signals cannot be set)."""
    global _received
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    _received = None
    previous = {s: signal.signal(s, _handler) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, h in previous.items():
            signal.signal(s, h)


def check() -> None:
    """KeyboardInterrupt if an interrupt came and was swallowed on its way."""
    if _received is not None:
        raise KeyboardInterrupt
