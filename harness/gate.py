"""The regression gate: every case's metrics against the [tolerances] in its
file and against a stored baseline of earlier metrics.

A check passes when the metric (max, final or RMS of the pair's difference,
harness.compare) is within the tolerance's limit, and, with a baseline, when
it has not grown beyond the baseline by more than the tolerance's
`regression` fraction (plus a floor of 1e-6 of the limit, so that round-off
far below the limit is not called a regression).  Cases run in parallel
processes; one case failing (JSBSim aborting, a bad file) fails that case
with its message, and the others still run.
"""

from __future__ import annotations

import json
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path
from xml.sax.saxutils import escape, quoteattr

from harness.case import CaseError, load_case


@dataclass
class CaseResult:
    path: str
    name: str = ""
    error: str | None = None  # the case could not be flown or compared
    bad_input: bool = False
    metrics: dict = field(default_factory=dict)  # pair -> quantity -> {max, t_max, final, rms}
    seconds: float = 0.0


@dataclass
class Check:
    case: str
    name: str
    pair: str
    quantity: str
    metric: str
    value: float
    limit: float
    reason: str
    baseline: float | None = None
    passed: bool = True
    why: str = ""


def _evaluate(path: str) -> CaseResult:
    """Fly one case with its engines and compute its metrics (in a worker)."""
    from harness import compare
    from harness.run import fly
    from harness.vehicle import VehicleError, load_vehicle

    t0 = time.perf_counter()
    result = CaseResult(path)
    try:
        case = load_case(Path(path))
        result.name = case.name
        vehicle = load_vehicle(case.root, case.vehicle, [s.property for s in case.inputs])
    except (CaseError, VehicleError) as exc:
        result.error, result.bad_input = str(exc), True
        return result
    unknown = [t.quantity for t in case.tolerances if t.quantity not in compare.DIFFERENCE_QUANTITIES]
    if unknown:
        result.error, result.bad_input = f"{path}: tolerances: unknown quantity {', '.join(unknown)} (known: {', '.join(compare.DIFFERENCE_QUANTITIES)})", True
        return result
    flown = fly(case, vehicle, case.engines)
    if flown.failures:
        result.error = "; ".join(f"{n}: {e}" for n, e in flown.failures.items())
    else:
        for a, b in compare.pairs_for(list(flown.frames)):
            diff = compare.trajectory_differences(flown.frames[a], flown.frames[b], case.planet)
            result.metrics[f"{a}-{b}"] = compare.metrics(diff)
    result.seconds = time.perf_counter() - t0
    return result


def _metric_value(metrics: dict, pair: str, quantity: str, metric: str) -> float:
    m = metrics[pair][quantity]
    return abs(m["final"]) if metric == "final" else m[metric]


def judge(result: CaseResult, baseline: dict | None) -> list[Check]:
    """The checks of one flown case."""
    case = load_case(Path(result.path))
    checks = []
    for t in case.tolerances:
        pair = "-".join(t.pair)
        value = _metric_value(result.metrics, pair, t.quantity, t.metric)
        check = Check(case.name, t.name, pair, t.quantity, t.metric, value, t.limit, t.reason)
        if value > t.limit:
            check.passed, check.why = False, f"{value:.3g} exceeds the limit {t.limit:.3g}"
        if baseline is not None:
            try:
                old = _metric_value(baseline, pair, t.quantity, t.metric)
            except KeyError:
                old = None
            check.baseline = old
            if old is not None and value > old * (1.0 + t.regression) + 1e-6 * t.limit:
                check.passed = False
                check.why = (check.why + "; " if check.why else "") + f"grew from the baseline {old:.3g} by more than {100 * t.regression:g} %"
        checks.append(check)
    return checks


def expand(paths) -> list[str]:
    """Case files and folders (every *.toml inside) in order."""
    out = []
    for p in paths:
        p = Path(p)
        out += [str(f) for f in sorted(p.glob("*.toml"))] if p.is_dir() else [str(p)]
    return out


def parallel(fn, paths, workers: int | None = None, progress=None, died=None) -> list:
    """fn(path) for every path in parallel processes, results in the given
    order; died(path, exception) stands in for a worker that died (e.g. an
    abort) so that the other cases still run; progress(done, total, result)."""
    workers = max(1, workers or min(len(paths), os.cpu_count() or 1))
    results = {}
    with ProcessPoolExecutor(max_workers=workers) as pool:
        futures = {pool.submit(fn, p): p for p in paths}
        for future in as_completed(futures):
            path = futures[future]
            try:
                results[path] = future.result()
            except Exception as exc:  # a worker that died
                results[path] = died(path, exc)
            if progress:
                progress(len(results), len(paths), results[path])
    return [results[p] for p in paths]


def run_cases(paths, workers: int | None = None, progress=None) -> list[CaseResult]:
    """Evaluate the cases in parallel processes; results in the given order."""
    return parallel(_evaluate, paths, workers, progress, lambda path, exc: CaseResult(path, error=f"{type(exc).__name__}: {exc}"))


def load_baseline(folder: Path, name: str) -> dict | None:
    path = folder / f"{name}.json"
    return json.loads(path.read_text())["pairs"] if path.is_file() else None


def save_baseline(folder: Path, result: CaseResult) -> None:
    from harness.trajectory import write_json

    write_json({"case": result.name, "pairs": result.metrics}, folder / f"{result.name}.json")


def junit(results: list[CaseResult], checks: dict[str, list[Check]]) -> str:
    """JUnit XML: a test suite per case, a test case per tolerance."""
    lines = ['<?xml version="1.0" encoding="UTF-8"?>', "<testsuites>"]
    for r in results:
        cs = checks.get(r.path, [])
        failures = sum(not c.passed for c in cs)
        errors = 1 if r.error else 0
        lines.append(f'  <testsuite name={quoteattr(r.name or r.path)} tests="{max(len(cs), 1)}" failures="{failures}" errors="{errors}" time="{r.seconds:.3f}">')
        if r.error:
            lines.append(f'    <testcase name="flight" classname={quoteattr(r.name or r.path)}><error message={quoteattr(r.error)}/></testcase>')
        for c in cs:
            lines.append(f'    <testcase name={quoteattr(c.name)} classname={quoteattr(c.case)}>')
            if not c.passed:
                lines.append(f"      <failure message={quoteattr(c.why)}>{escape(c.pair)} {escape(c.quantity)} {c.metric} = {c.value!r}, limit {c.limit!r}: {escape(c.reason)}</failure>")
            lines.append("    </testcase>")
        lines.append("  </testsuite>")
    lines.append("</testsuites>")
    return "\n".join(lines) + "\n"


def progress_bar(done: int, total: int, result: CaseResult, stream=sys.stderr) -> None:
    width = 30
    filled = round(width * done / total)
    verdict = "error" if result.error else "flown"
    stream.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} {result.name or result.path}: {verdict}\033[K")
    if done == total:
        stream.write("\n")
    stream.flush()
