"""Ctrl-C and SIGTERM, held on to.  Python raises KeyboardInterrupt where
the signal lands; where that is inside a C callback (numba's compiler calls
llvmlite back through ctypes, which prints "Exception ignored" and carries
on), the interrupt is lost: the engine being compiled fails, the others fly,
and a complete-looking folder replaces the earlier run.  So the handler
also remembers the signal, and the pipeline asks (`check`) after each
engine and before anything is written.  SIGTERM (CI's timeout, `kill`)
unwinds as Ctrl-C does, children and temporary files with it."""

from __future__ import annotations

import os
import signal
import sys
import threading
from contextlib import contextmanager

_received: int | None = None
EXIT_INTERRUPTED = 130  # 128 + SIGINT, as a shell reports it


def _exit_now(message: bytes, code: int):
    def handler(_signum, _frame):
        if message:
            os.write(2, message)
        os._exit(code)

    return handler


def early() -> None:
    """Before the command line is imported (about a second of imports, in
    which Python's default would print a KeyboardInterrupt traceback and
    SIGTERM would end the process without a word): one line, exit 130."""
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, _exit_now(b"harness: interrupted\n", EXIT_INTERRUPTED))


def finished() -> None:
    """After the command's work (its folder complete): SIGINT and SIGTERM
    are ignored for the interpreter's shutdown, so the process ends with the
    command's own status, not a traceback from an atexit callback.
    Ignored, not handled or blocked: Python puts its own handlers back to
    the default late in its finalization, and a mask holds for one thread
    while a signal may land on any (numba's, pyarrow's, rerun's); it leaves
    SIG_IGN alone.  SIGKILL still ends a shutdown that hangs."""
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, signal.SIG_IGN)


def _quiet_unraisable(previous):
    def hook(unraisable):
        if not isinstance(unraisable.exc_value, KeyboardInterrupt):  # the swallowed interrupt: remembered, not printed
            previous(unraisable)

    return hook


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
    hook, sys.unraisablehook = sys.unraisablehook, _quiet_unraisable(sys.unraisablehook)
    try:
        yield
    finally:
        _received = None  # outside, check() has nothing to act on (a library caller's later flights)
        sys.unraisablehook = hook
        for s, h in previous.items():
            signal.signal(s, h)


def check() -> None:
    """KeyboardInterrupt if an interrupt came and was swallowed on its way."""
    if _received is not None:
        raise KeyboardInterrupt
