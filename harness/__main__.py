"""`python -m harness` and the `harness` command: the interrupt handlers
first (the command line's imports take about a second), then the command
line (harness/cli.py)."""

from harness import interrupts


def entry() -> None:
    interrupts.early()
    from harness import cli

    cli.entry()


if __name__ == "__main__":
    entry()
