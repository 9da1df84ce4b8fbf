"""The regression gate: every flown case's metrics against the [tolerances]
in its file (harness.compare.tolerances) and against a stored baseline of
earlier metrics; the table of checks and JUnit XML for CI.  One case
failing (JSBSim aborting, a bad file) fails that case with its message,
and the others are still judged.
"""

from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import escape, quoteattr

from harness.compare import tolerances
from harness.compare.tolerances import Check
from harness.sinks.files import BASELINES, MANIFEST, IncompleteFolder, foreign_folder, read_manifest, read_small_json, write_folder_manifest, write_json


def judge(result, baseline: dict | None) -> list[Check]:
    """The checks of one flown case, with the baseline's regression check."""
    if baseline is None:
        return result.checks
    return tolerances.judge(result.case, result.metrics, baseline, flown=result.engines)


class BaselineError(ValueError):
    """A baseline that cannot be used, in one line naming the file."""


def read_baselines(folder: Path, names, create: bool = False) -> dict[str, dict]:
    """Each named case's stored metrics (pair -> quantity -> metrics) from
    `folder`, read and checked before anything flies.  A missing folder or
    file is an error unless `create` (the gate is writing the baseline now:
    a case without one is judged without it); so is a file that is not
    JSON, not of this shape, or of another case, and a folder whose
    manifest (written last by --update-baseline) is missing, unfinished or
    contradicted by its files: an interrupted or hand-mixed baseline."""
    folder = Path(folder)
    if not folder.is_dir():
        if create:
            return {}
        raise BaselineError(f"--baseline {folder}: no such folder (make one with --update-baseline {folder})")
    foreign = foreign_folder(folder, BASELINES)
    if foreign:
        raise BaselineError(f"--baseline {foreign}")
    try:
        listed = read_manifest(folder, f"make it again with --update-baseline {folder}")["files"]
    except IncompleteFolder as exc:
        if create:
            return {}  # being made again: every case is judged without one
        raise BaselineError(f"--baseline {exc}") from None
    out = {}
    for name in names:
        path = folder / f"{name}.json"
        if path.name not in listed:
            if create:
                continue
            raise BaselineError(f"{path}: no baseline for case {name} in {folder / MANIFEST} (make one with --update-baseline {folder})")
        try:
            data = read_small_json(path)
        except (OSError, ValueError) as exc:
            raise BaselineError(f"{path}: not a baseline: {exc}") from None
        pairs = data.get("pairs") if isinstance(data, dict) else None
        if not isinstance(pairs, dict) or not all(
            isinstance(q, dict) and all(isinstance(m, dict) and all(_number(m.get(k, 0.0)) for k in ("max", "final", "rms"))
                                        and not (m.get("max", 0.0) < 0.0 or m.get("rms", 0.0) < 0.0) for m in q.values())  # magnitudes
            for q in pairs.values()
        ):
            raise BaselineError(f"{path}: not a baseline: expected {{\"case\": ..., \"pairs\": {{pair: {{quantity: {{max, final, rms}}}}}}}}")
        if data.get("case") != name:
            raise BaselineError(f"{path}: the baseline of case {data.get('case')!r}, not of {name!r}")
        out[name] = pairs
    return out


def start_baseline(folder: Path) -> list[str]:
    """Before --update-baseline writes into `folder`: the baselines of its
    complete manifest that are still as it lists them (kept in the new
    manifest), and the manifest removed, so that until `finish_baseline`
    the folder reads as unfinished."""
    folder = Path(folder)
    try:
        kept = [n for n in read_manifest(folder, "")["files"] if n.endswith(".json")]
    except IncompleteFolder:
        kept = []
    (folder / MANIFEST).unlink(missing_ok=True)
    return kept


def _number(x) -> bool:
    # NaN is a quantity a pair has not got (a point mass's attitude); a NaN
    # where a tolerance looks fails that check (harness.compare.tolerances)
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def save_baseline(folder: Path, result) -> str:
    name = f"{result.name}.json"
    write_json({"case": result.name, "pairs": result.metrics}, Path(folder) / name)
    return name


def finish_baseline(folder: Path, files) -> None:
    """The baseline folder's manifest, written last."""
    write_folder_manifest(folder, sorted(set(files)), what=BASELINES)


UNJUDGED = "nothing judged: the case has no tolerances, or every one names an engine left out (docs/cases.md, [tolerances.NAME])"


def nothing_judged(checks) -> bool:
    """A flown case's checks judge nothing (none, or every one skipped): the gate fails it."""
    return all(c.skipped for c in checks)


def _testcase(c: Check) -> list[str]:
    """A tolerance's test case: its value, limit and baseline as
    properties (passed or not), a <failure> or <skipped> with the reason;
    judged in no time (the case's "flight" test case has the time)."""
    lines = [f'    <testcase name={quoteattr(c.name)} classname={quoteattr(c.case)} time="0.000">', "      <properties>"]
    props = {"pair": c.pair, "quantity": c.quantity, "metric": c.metric, **({} if c.skipped else {"value": repr(c.value)}), "limit": repr(c.limit)}
    if c.baseline is not None:
        props["baseline"] = repr(c.baseline)
    lines += [f"        <property name={quoteattr(k)} value={quoteattr(v)}/>" for k, v in props.items()]
    lines.append("      </properties>")
    if c.skipped:
        lines.append(f"      <skipped message={quoteattr(c.skipped)}/>")
    elif not c.passed:
        lines.append(f"      <failure message={quoteattr(c.why)}>{escape(c.pair)} {escape(c.quantity)} {c.metric} = {c.value!r}, limit {c.limit!r}: {escape(c.reason)}</failure>")
    else:
        lines.append(f"      <system-out>{escape(c.pair)} {escape(c.quantity)} {c.metric} = {c.value!r} &lt;= {c.limit!r}</system-out>")
    return lines + ["    </testcase>"]


def junit(results, checks: dict[str, list[Check]], sweeps=()) -> str:
    """JUnit XML: a test suite per case, a test case per tolerance; and per
    sweep folder of `sweeps` ((folder, checks, failed runs) of
    harness.sinks.sweep.judge) a suite of its checks and a test case of
    its runs."""
    lines = ['<?xml version="1.0" encoding="UTF-8"?>', "<testsuites>"]
    for folder, cs, failed in sweeps:
        lines.append(f'  <testsuite name={quoteattr(folder)} tests="{len(cs) + 1}" failures="{sum(not c.passed for c in cs) + bool(failed)}" errors="0">')
        lines.append(f'    <testcase name="runs" classname={quoteattr(folder)}>')
        if failed:
            lines.append(f"      <failure message={quoteattr(failed[0] + (f' (and {len(failed) - 1} more)' if len(failed) > 1 else ''))}>{escape(chr(10).join(failed[:100]))}</failure>")
        lines.append("    </testcase>")
        lines += [line for c in cs for line in _testcase(c)]
        lines.append("  </testsuite>")
    for r in results:
        cs = checks.get(r.path, [])
        failed = sum(not c.passed for c in cs)
        error = r.failure
        name = r.name if (r.case is not None or r.case_name) else r.path  # a case past its time limit keeps its name
        skipped = sum(bool(c.skipped) for c in cs)
        unjudged = not error and nothing_judged(cs)
        # the flight is a test case of its own, with the case's time: the tolerances are judged in none
        lines.append(f'  <testsuite name={quoteattr(name)} tests="{len(cs) + 1 + unjudged}" failures="{failed + unjudged}" errors="{1 if error else 0}" '
                     f'skipped="{skipped}" time="{r.seconds:.3f}">')
        flight_error = f"<error message={quoteattr(error)}/>" if error else ""
        lines.append(f'    <testcase name="flight" classname={quoteattr(name)} time="{r.seconds:.3f}">{flight_error}</testcase>')
        if unjudged:
            lines.append(f'    <testcase name="tolerances" classname={quoteattr(name)} time="0.000"><failure message={quoteattr(UNJUDGED)}/></testcase>')
        lines += [line for c in cs for line in _testcase(c)]
        lines.append("  </testsuite>")
    lines.append("</testsuites>")
    return "\n".join(lines) + "\n"
