"""The regression gate: every flown case's metrics against the [tolerances]
in its file (harness.compare.tolerances) and against a stored baseline of
earlier metrics; the table of checks and JUnit XML for CI.  One case
failing (JSBSim aborting, a bad file) fails that case with its message,
and the others are still judged.
"""

from __future__ import annotations

import json
from pathlib import Path
from xml.sax.saxutils import escape, quoteattr

from harness.compare import tolerances
from harness.compare.tolerances import Check
from harness.sinks.files import write_json


def judge(result, baseline: dict | None) -> list[Check]:
    """The checks of one flown case, with the baseline's regression check."""
    if baseline is None:
        return result.checks
    return tolerances.judge(result.case, result.metrics, baseline)


def load_baseline(folder: Path, name: str) -> dict | None:
    path = folder / f"{name}.json"
    return json.loads(path.read_text())["pairs"] if path.is_file() else None


def save_baseline(folder: Path, result) -> None:
    write_json({"case": result.name, "pairs": result.metrics}, folder / f"{result.name}.json")


def junit(results, checks: dict[str, list[Check]]) -> str:
    """JUnit XML: a test suite per case, a test case per tolerance."""
    lines = ['<?xml version="1.0" encoding="UTF-8"?>', "<testsuites>"]
    for r in results:
        cs = checks.get(r.path, [])
        failed = sum(not c.passed for c in cs)
        error = r.failure
        name = r.name if r.case is not None else r.path
        lines.append(f'  <testsuite name={quoteattr(name)} tests="{max(len(cs), 1)}" failures="{failed}" errors="{1 if error else 0}" time="{r.seconds:.3f}">')
        if error:
            lines.append(f'    <testcase name="flight" classname={quoteattr(name)}><error message={quoteattr(error)}/></testcase>')
        for c in cs:
            lines.append(f'    <testcase name={quoteattr(c.name)} classname={quoteattr(c.case)}>')
            if not c.passed:
                lines.append(f"      <failure message={quoteattr(c.why)}>{escape(c.pair)} {escape(c.quantity)} {c.metric} = {c.value!r}, limit {c.limit!r}: {escape(c.reason)}</failure>")
            lines.append("    </testcase>")
        lines.append("  </testsuite>")
    lines.append("</testsuites>")
    return "\n".join(lines) + "\n"
