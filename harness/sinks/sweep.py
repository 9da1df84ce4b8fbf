"""What a sweep's folder (harness.sweep) gives its users, read from the
folder alone: the worst runs flown again in full, the gate on the runs'
percentiles, and the report of the distribution of every pair's
differences.

The worst runs, all in `DIR/worst/`: each is written as its own case
file, `cases/<case>_runNNNNN.toml` (harness.case.render_case: the run's
draws in it, nothing else of the sweep), beside a copy of its aircraft
folder (`aircraft/<vehicle>/`), so `harness run DIR/worst/cases/<file>`
flies it again anywhere; then flown from that file, as `harness run`
does, into `<case>_runNNNNN/` (trajectories, differences, metrics,
run.rrd, manifest.json).  A sweep replaces the `worst/` its folder holds
only if a sweep made it (its MARKER file).

The gate: each of the case's tolerances on a pair that the sweep flew,
on the runs' `<pair>.<quantity>.<metric>` column: the tolerance's
`percentile` of the finished runs (every run, the 100th, when it gives
none) must be at most its limit.  A failed run fails the gate (what it
would have measured is unknown).
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np

from harness import sweep as sweeps
from harness.case import CaseError, parse_case, render_case
from harness.compare.tolerances import Check
from harness.dispersion import DispersedCase, run_name
from harness.sinks.files import MANIFEST, atomic_write, write_manifest, write_outputs
from harness.sinks import report
from harness.sinks.plots import png

WORST = "worst"
CASES = "cases"  # in WORST
AIRCRAFT = "aircraft"  # in WORST
MARKER = ".harness-sweep-worst"


def _spec(folder: Path) -> dict:
    spec = sweeps.read_spec(folder)
    if spec is None:
        raise sweeps.SweepError(f"{folder}: no {sweeps.SPEC_FILE}: not a sweep's folder")
    return spec


def nominal_case(folder: Path):
    """The swept case as the sweep read it (sweep.json keeps its text)."""
    spec = _spec(folder)
    try:
        return parse_case(spec["case_text"], Path(spec["case_path"]), Path(spec["root"]))
    except CaseError as exc:
        raise sweeps.SweepError(f"{folder}: the sweep's case no longer resolves: {exc}") from None


def remove_worst(folder) -> None:
    """Remove the worst runs a sweep wrote into `folder` (SweepError, and
    nothing removed, for a worst/ that no sweep made)."""
    worst = Path(folder) / WORST
    if worst.exists():
        if not (worst / MARKER).is_file():
            raise sweeps.SweepError(f"{worst} was not made by a sweep: move it, or sweep into another folder")
        shutil.rmtree(worst)


def reflow_worst(folder, recording: bool = True, progress=None) -> dict[int, Path]:
    """Write and fly again each run of summary.json's worst lists (each
    run once, whichever pairs name it): run -> its output folder."""
    from harness.pipeline import fly_case

    folder = Path(folder)
    spec = _spec(folder)
    summary = sweeps.summary_of(folder)
    runs = sorted({k for worst in summary["worst"].values() for k in worst})
    remove_worst(folder)
    if not runs:
        return {}
    worst = folder / WORST
    dc = DispersedCase(spec["case_path"], Path(spec["root"]), spec["case_text"])  # the case the sweep flew
    (worst / CASES).mkdir(parents=True)
    (worst / MARKER).write_text("the worst runs of the sweep in this folder's parent (harness.sinks.sweep)\n")
    shutil.copytree(dc.case.root / AIRCRAFT / dc.case.vehicle, worst / AIRCRAFT / dc.case.vehicle)
    out = {}
    for i, k in enumerate(runs):
        case = dc.run(k, spec["seed"], worst / CASES)
        path = worst / CASES / f"{case.name}.toml"
        atomic_write(path, lambda tmp, case=case: Path(tmp).write_text(render_case(case)))
        result = fly_case(path, spec["engines"])  # from the file written: that file is the run
        target = worst / case.name
        if result.error:
            raise sweeps.SweepError(f"run {k}: its case file {path} does not fly: {result.error}")
        files = write_outputs(result, target, recording=recording)
        write_manifest(target, result, files, {"engines": list(spec["engines"]), "recording": recording, "command": "sweep --worst"},
                       1 if result.failures else 0)
        out[k] = target
        if progress:
            progress(i + 1, len(runs), case.name)
    return out


def judge(folder) -> tuple[list[Check], list[str]]:
    """The checks of the sweep in `folder` (module docstring), and the
    failed runs, one line each."""
    folder = Path(folder)
    spec = _spec(folder)
    case = nominal_case(folder)
    frame = sweeps.read_runs(folder)
    frame = frame[frame["run"] < spec["runs"]]
    failed = [f"run {int(r.run)}: {r.error}" for r in frame.itertuples() if r.status != "ok"]
    missing = spec["runs"] - len(frame)
    if missing:
        failed.append(f"{missing} of {spec['runs']} runs not flown (interrupted: harness sweep --resume)")
    ok = frame[frame["status"] == "ok"]
    flown = set(spec["engines"])
    judges = {r.name for r in case.recorded} | ({case.band.name} if case.band else set())
    checks = []
    for t in case.tolerances:
        if t.pair[1] in judges:
            continue  # a pair with a recorded engine or band: the sweep's runs have none (docs/cases.md)
        if not set(t.pair) <= flown:
            checks.append(Check(case.name, t.name, "-".join(t.pair), t.quantity, t.metric, math.nan, t.limit, t.reason, None, False,
                                f"the sweep flew {', '.join(spec['engines'])}, not {' and '.join(e for e in t.pair if e not in flown)}"))
            continue
        column = f"{'-'.join(t.pair)}.{t.quantity}.{t.metric}"
        values = sweeps.metric_values(ok, column) if column in ok else np.array([])
        percentile = 100.0 if t.percentile is None else t.percentile
        if not len(values) or not np.isfinite(values).all():
            checks.append(Check(case.name, t.name, "-".join(t.pair), t.quantity, t.metric, math.nan, t.limit, t.reason, None, False,
                                "no run has this metric" if not len(values) else "a run's metric is not a number"))
            continue
        value = sweeps.percentile(values, percentile)
        passed = bool(value <= t.limit)
        why = "" if passed else f"p{percentile:g} of {len(values)} runs {value:.3g} > {t.limit:.3g}"
        checks.append(Check(case.name, t.name, "-".join(t.pair), t.quantity, f"{t.metric} p{percentile:g}", value, t.limit, t.reason,
                            None, passed, why))
    return checks, failed


# --------------------------------------------------------------------------
# The report

_FIG = (5.0, 3.0)  # inches, a panel
# the quantities drawn for every pair; the summary table has them all
DRAWN = ("position_error_ft", "altitude_ft", "attitude_error_rad", "velocity_ned_fps_N", "gravity_magnitude_ftps2")


def _distribution(pair: str, quantity: str, metric: str, values) -> bytes:
    """Histogram (log-spaced bins where the values span decades; one bar,
    said so, where the runs agree to 1e-9 of their size: the same number
    but for round-off, not a spread to draw) and the empirical CDF with the
    50th, 90th and 99th percentiles marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    v = np.sort(values[np.isfinite(values)])
    fig, (a, b) = plt.subplots(1, 2, figsize=(2 * _FIG[0], _FIG[1]), layout="constrained")
    positive = v[v > 0]
    flat = v[-1] - v[0] <= 1e-9 * max(abs(v[0]), abs(v[-1]))
    logx = not flat and len(positive) == len(v) and positive[-1] / positive[0] > 100
    bins = np.geomspace(positive[0], positive[-1], 30) if logx else 1 if flat else 30
    try:
        a.hist(v, bins=bins, range=(v[0] - 0.5 * abs(v[0]) - 1e-300, v[-1] + 0.5 * abs(v[-1]) + 1e-300) if flat else None, color="#4c72b0")
    except ValueError:  # a spread of a few subnormal steps: no bins to be had in it
        a.cla()
        a.hist(v, bins=1, range=(v[0] - 1e-300, v[-1] + 1e-300), color="#4c72b0")
    b.step(v, np.arange(1, len(v) + 1) / len(v), where="post", color="#4c72b0")
    for p, style in zip(sweeps.PERCENTILES, (":", "--", "-")):
        x = sweeps.percentile(v, p)
        b.axvline(x, color="#c44e52", ls=style, lw=1, label=f"p{p:g} = {x:.3g}")
    for ax in (a, b):
        if logx:
            ax.set_xscale("log")
        ax.set_xlabel(f"{quantity} {metric}")
        ax.grid(True, alpha=0.3)
    a.set(title=f"{pair}: {quantity} ({len(v)} runs" + (f"; all {v[0]:.6g} to 1e-9)" if flat else ")"), ylabel="runs")
    b.set(title="empirical CDF", ylabel="fraction of runs")
    b.legend(fontsize=7)
    for ax in (a, b):
        ax.title.set_fontsize(9)
    return png(fig)


def _scatter(pair: str, column: str, inputs: list[str], frame) -> bytes:
    """The pair's worst quantity against each dispersed input."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(inputs)
    fig, axes = plt.subplots(1, n, figsize=(min(4.0 * n, 16.0), _FIG[1]), squeeze=False, layout="constrained")
    y = sweeps.metric_values(frame, column)
    logy = np.all(y[np.isfinite(y)] > 0) and np.nanmax(y) / max(np.nanmin(y), 1e-300) > 100
    for ax, name in zip(axes[0], inputs):
        ax.scatter(frame[f"in.{name}"].to_numpy(dtype=float), y, s=6, color="#4c72b0")
        if logy:
            ax.set_yscale("log")
        ax.set(xlabel=name, ylabel=column.split(".", 1)[1] if ax is axes[0][0] else "")
        ax.grid(True, alpha=0.3)
        ax.xaxis.label.set_fontsize(8)
    fig.suptitle(f"{pair}: {column.split('.', 1)[1]} against each dispersed input", fontsize=9)
    return png(fig)


def _blocks(folder: Path, worst_links: bool):
    """The report's content: ("h2"|"h3"|"p", text), ("table", (header, rows)), ("plot", (key, title, png)), ("links", [(text, href)])."""
    spec = _spec(folder)
    summary = sweeps.summary_of(folder)
    frame = sweeps.read_runs(folder)
    ok = frame[frame["status"] == "ok"]
    metric = summary["metric"]
    checks, failed = judge(folder)
    verdict = all(c.passed for c in checks) and not failed
    yield "p", (f"Sweep of {spec['case']} ({spec['case_path']}): {summary['finished']} of {spec['runs']} runs finished, "
                f"{summary['failed']} failed; seed {spec['seed']}; engines {', '.join(spec['engines'])}; dispersed: {', '.join(spec['fields'])}.")
    yield "p", ("Verdict: " + ("every tolerance holds" if verdict else "FAILED") + f" ({sum(c.passed for c in checks)} of {len(checks)} checks pass"
                + (f"; {failed[0]}" + (f" and {len(failed) - 1} more" if len(failed) > 1 else "") if failed else "") + ").")
    if checks:
        yield "table", (("check", "pair", "quantity", "metric", "value", "limit", "verdict"),
                        [((c.name, None), (c.pair, None), (c.quantity, None), (c.metric, None), (f"{c.value:.3g}", None), (f"{c.limit:.3g}", None),
                          ("ok" if c.passed else f"FAILED: {c.why}", c.passed)) for c in checks])
    if failed:
        yield "h3", "Failed runs"
        yield "table", (("run", ), [((line, False),) for line in failed[:50]])
    for pair, table in summary["pairs"].items():
        yield "h2", f"{pair}"
        drivers = summary["drivers"].get(pair, {})
        if drivers:
            first = next(iter(drivers))
            yield "p", (f"The input that drives {summary['worst_by']} most: {first} (Spearman rank correlation {drivers[first]:+.2f}; "
                        + ", ".join(f"{k} {v:+.2f}" for k, v in list(drivers.items())[1:]) + ").")
        rows = [((q, None), *((f"{s[k]:.3g}", None) for k in ("p50", "p90", "p99", "max")), (str(s["run_of_max"]), None)) for q, s in table.items()]
        yield "table", ((f"quantity ({metric})", "p50", "p90", "p99", "max", "run of max"), rows)
        for q in DRAWN:
            column = f"{pair}.{q}.{metric}"
            if column in ok and np.isfinite(ok[column].to_numpy(dtype=float)).any():
                yield "plot", (f"{pair}_{q}", f"{pair} {q}", _distribution(pair, q, metric, sweeps.metric_values(ok, column)))
        column = f"{pair}.{summary['worst_by']}"
        inputs = [c[3:] for c in frame.columns if c.startswith("in.")]
        if column in ok and inputs and len(ok):
            yield "plot", (f"{pair}_scatter", f"{pair} against the inputs", _scatter(pair, column, inputs, ok))
        worst = summary["worst"].get(pair, [])
        if worst:
            yield "h3", f"The {len(worst)} worst runs by {summary['worst_by']}"
            links = []
            for k in worst:
                name = run_name(spec["case"], k)
                value = float(ok.loc[ok["run"] == k, column].iloc[0])
                draws = ", ".join(f"{c[3:]} = {float(ok.loc[ok['run'] == k, c].iloc[0]):.6g}" for c in frame.columns if c.startswith("in."))
                if worst_links and (folder / WORST / name / MANIFEST).is_file():  # flown again to its end
                    links.append((f"run {k}: {value:.3g} ({draws})", [("case file", f"{WORST}/{CASES}/{name}.toml"), ("outputs", f"{WORST}/{name}/"),
                                                                      ("recording", f"{WORST}/{name}/run.rrd")]))
                else:
                    links.append((f"run {k}: {value:.3g} ({draws}; not flown again)", []))
            yield "links", links


def write_report(folder, out) -> tuple[Path, Path]:
    """out/report.html (self-contained) and out/report.md (plots in
    out/plots/) of the sweep in `folder`; the links to the worst runs are
    relative to `folder` (the report written into it) or absolute."""
    folder, out = Path(folder), Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "plots").mkdir(exist_ok=True)
    base = "" if out.resolve() == folder.resolve() else str(folder.resolve()) + "/"
    title = f"harness sweep report: {_spec(folder)['case']}"
    items = []
    for kind, payload in _blocks(folder, True):
        if kind == "table":
            payload = ("", *payload)
        elif kind == "links":
            payload = [(text, [(label, base + href) for label, href in refs]) for text, refs in payload]
        items.append((kind, payload))
    for _, (key, _, image) in (b for b in items if b[0] == "plot"):
        (out / "plots" / f"{key}.png").write_bytes(image)
    page = report.render("sweep.html.j2", False, title=title, items=report.with_sources(items, report.data_uri))
    md = report.render("sweep.md.j2", True, title=title, items=report.with_sources(items, lambda key, _png: f"plots/{key}.png"))
    atomic_write(out / "report.html", lambda tmp: Path(tmp).write_text(page, encoding="utf-8"))
    atomic_write(out / "report.md", lambda tmp: Path(tmp).write_text(md, encoding="utf-8"))
    return out / "report.html", out / "report.md"
