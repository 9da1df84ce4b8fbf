"""`python -m harness` and the `harness` command: the interrupt handlers
first (the command line's imports take about a second), then the command
line (harness/cli.py)."""

import time

STARTED_S = time.perf_counter()  # harness bench's "import" phase counts from here

from harness import interrupts  # noqa: E402 (after the clock starts)


def entry() -> None:
    interrupts.early()
    from harness import cli

    cli.entry()


if __name__ == "__main__":
    entry()
