"""Plumbing shared by the child processes that run JSBSim (the vehicle
check and the JSBSim engine): JSBSim prints its banner and notices on
stdout, which the children keep for their one-line JSON result."""

from __future__ import annotations

import os
import sys
from contextlib import contextmanager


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
