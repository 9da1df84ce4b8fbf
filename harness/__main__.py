"""`python -m harness` and the `harness` command: the interrupt handlers
first (the command line's imports take about a second), then the command
line (harness/cli.py)."""

import os
import time

STARTED_S = time.perf_counter()  # harness bench's "import" phase counts from here

# One OpenBLAS thread (unless the user sets it), before numpy loads it: the
# harness's linear algebra is 3x3, and OpenBLAS's idle workers spin on the
# second core that the JSBSim child and the other gate worker fly on
# (measured: harness gate cases/ 10.8 -> 9.7 s, harness run of NESC case 6
# 3.39 -> 3.14 s, two runs each).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from harness import interrupts  # noqa: E402 (after the clock starts)


def entry() -> None:
    interrupts.early()
    from harness import cli

    cli.entry()


if __name__ == "__main__":
    entry()
