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


class BaselineError(ValueError):
    """A baseline that cannot be used, in one line naming the file."""


def read_baselines(folder: Path, names, create: bool = False) -> dict[str, dict]:
    """Each named case's stored metrics (pair -> quantity -> metrics) from
    `folder`, read and checked before anything flies.  A missing folder or
    file is an error unless `create` (the gate is writing the baseline now:
    a case without one is judged without it); so is a file that is not
    JSON, not of this shape, or of another case."""
    folder = Path(folder)
    if not folder.is_dir():
        if create:
            return {}
        raise BaselineError(f"--baseline {folder}: no such folder (make one with --update-baseline {folder})")
    out = {}
    for name in names:
        path = folder / f"{name}.json"
        if not path.is_file():
            if create:
                continue
            raise BaselineError(f"{path}: no baseline for case {name} (make one with --update-baseline {folder})")
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, ValueError) as exc:
            raise BaselineError(f"{path}: not a baseline: {exc}") from None
        pairs = data.get("pairs") if isinstance(data, dict) else None
        if not isinstance(pairs, dict) or not all(
            isinstance(q, dict) and all(isinstance(m, dict) and all(isinstance(m.get(k, 0.0), (int, float)) for k in ("max", "final", "rms")) for m in q.values())
            for q in pairs.values()
        ):
            raise BaselineError(f"{path}: not a baseline: expected {{\"case\": ..., \"pairs\": {{pair: {{quantity: {{max, final, rms}}}}}}}}")
        if data.get("case") != name:
            raise BaselineError(f"{path}: the baseline of case {data.get('case')!r}, not of {name!r}")
        out[name] = pairs
    return out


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
