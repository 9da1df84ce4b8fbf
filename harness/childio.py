"""Plumbing shared by the child processes that run JSBSim (the vehicle
check and the JSBSim engine): JSBSim prints its banner and notices on
stdout, which the children keep for their one-line JSON result; a child
dies with the harness that started it."""

from __future__ import annotations

import os
import sys
from contextlib import contextmanager
from pathlib import Path


@contextmanager
def stdout_to_stderr():
    """Point file descriptor 1 at stderr for the duration (JSBSim writes
    from C++, below sys.stdout), then restore it."""
    saved = os.dup(1)
    os.dup2(2, 1)
    try:
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


def last_words(text: str) -> str:
    """The last non-empty line of a child's output: its error message."""
    lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
    return lines[-1] if lines else "no message"


PARENT_PID_VARIABLE = "HARNESS_PARENT_PID"


def child_environment() -> dict:
    """The environment of a child: this one, who its parent is, and this very
    package first on its path (the child imports it, wherever the parent was
    run from)."""
    package_parent = str(Path(__file__).resolve().parent.parent)
    return dict(os.environ, **{PARENT_PID_VARIABLE: str(os.getpid()),
                               "PYTHONPATH": package_parent + os.pathsep + os.environ.get("PYTHONPATH", "")})


def die_with_parent(parent: int | None = None) -> None:
    """First thing in a child: on Linux, ask for SIGKILL when the parent
    dies (prctl PR_SET_PDEATHSIG), then exit at once if it died already
    (before the request).  A harness killed by `kill -9`, CI's timeout or
    Ctrl-C leaves no JSBSim running, writing into a folder nobody removes.
    `parent`: its pid (default: the environment's, child_environment)."""
    parent = parent if parent is not None else os.environ.get(PARENT_PID_VARIABLE)
    if sys.platform.startswith("linux"):
        import ctypes
        import signal

        ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGKILL))  # 1: PR_SET_PDEATHSIG
    if parent is not None and os.getppid() != int(parent):
        os._exit(1)

