"""Command line: `harness check | run | bench | gate | report | explain | sweep | import-daveml | view`.

Exit codes: 0 all good, 1 a run failed, 2 unusable input (one line on
stderr naming the file, the field and what is wrong; never a traceback;
output paths and baselines are checked before anything flies; an output
folder another harness command is writing is refused), 130 interrupted
(Ctrl-C or SIGTERM: one line; no JSBSim child outlives it).  A run's
folder is complete when its manifest.json, written last, is there.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
from pathlib import Path

from harness.case import ROOT_VARIABLE, CaseError, case_files, load_case, render_case
from harness.interrupts import EXIT_INTERRUPTED
from harness.vehicle.check import VehicleError, check_loads

EXIT_OK = 0
EXIT_RUN_FAILED = 1
EXIT_BAD_INPUT = 2

# -q: errors and each command's one closing line; -v: also a plain line per
# finished item where stderr is a log (a terminal gets tqdm's bar either way).
QUIET, NORMAL, VERBOSE = 0, 1, 2
_verbosity = NORMAL


def _say(*args, **kwargs) -> None:
    """print, unless -q."""
    if _verbosity > QUIET:
        print(*args, **kwargs)


class Progress:
    """Progress of `total` items on stderr.  On a terminal a tqdm bar (done,
    rate, ETA, the last item; tqdm tells a terminal from a log, so a
    redirected stderr gets no carriage returns or escapes); where stderr is
    a log, nothing, or with -v one plain line per item; with -q nothing."""

    def __init__(self, total: int | None, unit: str, desc: str = ""):
        self.bar, self.lines, self.total = None, False, total
        if _verbosity > QUIET and sys.stderr.isatty():
            from tqdm import tqdm

            self.bar = tqdm(total=total, unit=unit, desc=desc, dynamic_ncols=True, file=sys.stderr, leave=False)
        else:
            self.lines = _verbosity >= VERBOSE
        self.desc = desc

    def update(self, done: int, label: str = "", **postfix) -> None:
        if self.bar is not None:
            self.bar.update(done - self.bar.n)
            if postfix:
                self.bar.set_postfix(postfix, refresh=False)
            elif label:
                self.bar.set_postfix_str(printable(label), refresh=False)
        elif self.lines and label:
            print(f"[{done}/{self.total}] {self.desc + ': ' if self.desc else ''}{printable(label)}", file=sys.stderr, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None


class _Counted:
    """A progress callback (done, total, label) as a Progress, made on the
    first call (when the total is known) and closed at the last."""

    def __init__(self, unit: str):
        self.unit, self.bar = unit, None

    def __call__(self, done: int, total: int, label: str) -> None:
        if self.bar is None:
            self.bar = Progress(total, self.unit)
        self.bar.update(done, label)
        if done == total:
            self.bar.close()
            self.bar = None


def _case_progress():
    """fly_cases' progress callback (done, total, result) as a Progress."""
    counted = _Counted("case")
    return lambda done, total, result: counted(done, total, f"{result.name}: {'error' if (result.error or result.failures) else 'flown'}")


def _error(command: str, message: str) -> None:
    """One line on stderr: `harness COMMAND: message`, every control
    character of the message escaped (a file name or value with a newline,
    a carriage return or a terminal escape cannot break the line, overwrite
    it or colour the terminal)."""
    print(f"harness{' ' + command if command else ''}: {printable(message)}", file=sys.stderr)


def printable(text: str) -> str:
    """`text` with what would end a line or drive a terminal (the C0 and C1
    controls, DEL, and the separators str.splitlines splits on) escaped as
    Python writes them."""
    return "".join(ch.encode("unicode_escape").decode("ascii") if _control(ch) else ch for ch in text)


def _control(ch: str) -> bool:
    code = ord(ch)
    return code < 0x20 or 0x7F <= code < 0xA0 or ch in "\u2028\u2029"


def _check(args) -> int:
    from harness.compare import tolerances

    status = EXIT_OK
    paths = case_files(args.cases)
    if not paths:
        _error("check", f"{', '.join(args.cases)}: no case files (*.toml)")
        return EXIT_BAD_INPUT
    if _duplicate_names("check", paths) is None:
        status = EXIT_BAD_INPUT
    loaded = {}  # one JSBSim child a vehicle file (its bytes) a check, however many cases fly it
    for path in paths:
        try:
            case = load_case(Path(path))
            tolerances.check_quantities(case)
            key = (case.root, case.vehicle, Path(case.vehicle_xml).read_bytes())
            if key not in loaded:
                loaded[key] = check_loads(case.root, case.vehicle)
            vehicle = loaded[key]
            from harness.vehicle.loader import vehicle_for

            vehicle_for(case)  # and the harness's own reader, as run has it
            if case.recorded:  # read as run reads them (pandas: the one heavy import of a check)
                from harness.engines.recorded import play_recorded

                play_recorded(case)
        except CaseError as exc:
            _error("check", f"{exc}")
            status = EXIT_BAD_INPUT
            continue
        except VehicleError as exc:
            _error("check", f"{path}: case.vehicle: {exc}")
            status = EXIT_BAD_INPUT
            continue
        except ValueError as exc:  # a recorded file (its error names the case)
            _error("check", f"{exc}")
            status = EXIT_BAD_INPUT
            continue
        inertia = ", ".join(f"{vehicle.inertia_slug_ft2[i][i]:.9g}" for i in range(3))
        if _verbosity == QUIET:
            continue
        print(render_case(case), end="")
        print(
            f"# vehicle check: JSBSim {vehicle.jsbsim_version} loads {case.vehicle_xml.relative_to(case.root)}"
            f" ({vehicle.model_name}): mass {vehicle.mass_slug:.12g} slug, Ixx Iyy Izz {inertia} slug ft^2\n"
        )
    if status == EXIT_OK:  # a bad one: its line on stderr is all there is to say
        print(f"# {len(paths)} case files checked: all valid")
    return status


def output_problem(path, kind: str = "folder", inside=(), holds: str | None = None) -> str | None:
    """Why `path` cannot take a command's output (a `kind` "folder" or
    "file"), or None; asked before anything flies.  `inside`: the names a
    folder will receive, none of which may be a folder there; `holds`: what
    the folder is for (harness.sinks.files RUN, BASELINES, REPORT), which a
    folder whose manifest says it holds another is not."""
    if not str(path):
        return "an empty path (name a folder; . for this one)" if kind == "folder" else "an empty path"
    try:
        problem = _output_problem(Path(path), kind, inside)
        if problem is None and holds is not None:
            from harness.sinks.files import foreign_folder

            problem = foreign_folder(Path(path), holds)
        return problem
    except OSError as exc:  # a name too long for the file system, a loop of links, ...
        return f"{path} cannot be used: {exc.strerror or exc}"
    except RecursionError:  # pathlib.mkdir recurses once per missing folder
        return f"{str(path)[:80]}...: over {sys.getrecursionlimit()} folders deep"


def _output_problem(path: Path, kind: str, inside) -> str | None:
    if kind == "folder" and path.exists() and not path.is_dir():
        return f"{path} is a file, not a folder"
    if kind == "file" and path.is_dir():
        return f"{path} is a folder, not a file"
    for name in inside:
        if (path / name).is_dir():
            return f"{path / name} is a folder, where the run writes a file"
    existing = path.parent
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir():
        return f"{existing} is a file: {path} cannot be made under it"
    folder = path if kind == "folder" else path.parent
    try:  # what would stop the write: permissions, a read-only file system, /proc
        import tempfile

        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".harness-probe-"):
            pass
    except OSError as exc:
        return f"{path} cannot be written: {exc.strerror or exc}"
    return None


def _missing(command: str, paths) -> bool:
    """One line per case path that does not exist; True if any."""
    missing = [p for p in paths if not Path(p).exists()]
    for p in missing:
        _error(command, f"{p}: no such file or folder")
    return bool(missing)


def _load_or_complain(command: str, args, path=None):
    """(case, vehicle, engines) of args.case (or `path`), or None after one
    line on stderr."""
    from harness.case import with_recorded
    from harness.pipeline import BadInput, load

    engines = _engine_names(args)
    try:
        case = load_case(Path(args.case if path is None else path))
        for spec in getattr(args, "recorded", None) or ():
            name, sep, path = spec.partition("=")
            if not sep or not name or not path:
                raise CaseError("--recorded", spec, "expected NAME=PATH, as mysim=out/mysim.csv")
            case = with_recorded(case, name.strip(), path.strip())
        return load(case, engines)
    except CaseError as exc:
        _error(command, str(exc))
        return None
    except BadInput as exc:
        _error(command, str(exc))
        return None


def _lock(command: str, flag: str, folder: Path):
    """The lock of an output folder for this command (held from before
    anything flies until its last file), or None, said in one line, when
    another harness process holds it or it cannot be made."""
    from harness.sinks.files import FolderBusy, lock_folder

    try:
        return lock_folder(Path(folder), command)
    except (FolderBusy, OSError) as exc:
        _error(command, f"{flag}: {exc}")
        return None


def _run(args) -> int:
    """One case; or a folder: each case in it, into DIR/<case name>."""
    if not Path(args.case).is_dir():
        return _run_one(args, args.case, Path(args.out) if args.out else None)
    paths = case_files([args.case])
    if not paths:
        _error("run", f"{args.case}: a folder without case files (*.toml)")
        return EXIT_BAD_INPUT
    if args.recorded or args.spawn:
        _error("run", f"{args.case}: --recorded and --spawn are for one case: give its file")
        return EXIT_BAD_INPUT
    names = _duplicate_names("run", paths)
    if names is None:
        return EXIT_BAD_INPUT
    statuses = [_run_one(args, path, Path(args.out or "out") / name) for path, name in zip(paths, names)]
    return max(statuses)  # 2 unusable input over 1 a failed run over 0


def _engine_names(args) -> list[str] | None:
    """--engines as a list (checked in main), or None for each case's own."""
    return [e.strip() for e in args.engines.split(",")] if getattr(args, "engines", None) is not None else None


def _duplicate_names(command: str, paths) -> list[str] | None:
    """Each case file's `name` (its stem where it cannot be read: the
    flight says why, and it is no case to clash with), or None after one
    line per name two readable files share: outputs, baselines and report
    sections are keyed by it."""
    names, readable = [], []
    for path in paths:
        try:
            names.append(load_case(Path(path)).name)
            readable.append(True)
        except CaseError:
            names.append(Path(path).stem)
            readable.append(False)
    seen, clash = {}, False
    for path, name, ok in zip(paths, names, readable):
        if not ok:
            continue
        if name in seen:
            _error(command, f"{path}: case name {name!r} is also the name of {seen[name]}: outputs, baselines and reports are keyed by it")
            clash = True
        seen.setdefault(name, path)
    return None if clash else names


def _run_one(args, path, out: Path | None) -> int:
    from harness.sinks.files import OUTPUT_FILES, RUN

    loaded = _load_or_complain("run", args, path)
    if loaded is None:
        return EXIT_BAD_INPUT
    case = loaded[0]
    out = out if out is not None else Path("out") / case.name
    problem = output_problem(out, "folder", OUTPUT_FILES, holds=RUN)
    if problem:
        _error("run", f"--out: {problem}")
        return EXIT_BAD_INPUT
    lock = _lock("run", "--out", out)  # until the manifest is written: a second run into `out` is refused, not mixed in
    if lock is None:
        return EXIT_BAD_INPUT
    with lock:
        return _run_locked(args, loaded, out)


def _run_locked(args, loaded, out: Path) -> int:
    from harness import interrupts
    from harness.compare import identity
    from harness.pipeline import fly_loaded
    from harness.sinks.files import write_manifest, write_outputs

    case, vehicle, names = loaded
    status = EXIT_OK
    live = None
    if args.spawn:
        from harness.sinks.recording import LiveView

        try:
            live = LiveView(case)
        except RuntimeError as exc:  # no viewer here (no display): a warning, not a failed run; every file is still written
            _error("run", f"warning: {case.name}: {exc}" + ("" if args.no_recording else f"; the recording is still written to {out / 'run.rrd'}"))

    bars = {}
    terminal = sys.stderr.isatty() and _verbosity > QUIET

    def progress(name, frame, timing, error):
        if frame is None and error is None:
            if terminal:  # simulated seconds flown (JSBSim's come when its child ends)
                bars[name] = Progress(len(case.output_times()), "row", desc=f"{case.name}: {name}")
            else:
                _say(f"{case.name}: {name} ... ", end="", flush=True)
            return
        if name in bars:
            bars.pop(name).close()
            _say(f"{case.name}: {name} ... ", end="")
        if error is not None:
            _say(f"FAILED: {printable(str(error))}")
        else:
            last = frame.iloc[-1]
            _say(
                f"{timing.seconds:.2f} s, {timing.us_per_step:.1f} us/step; t = {last['time']:g} s: alt {last['altitudeMsl_ft']:.6f} ft, "
                f"lat {last['latitude_deg']:.9f} deg, lon {last['longitude_deg']:.9f} deg"
            )
            if live is not None:
                live.engine(name, frame)  # the rest of it, while the next engine flies

    def rows(name, first, batch):
        if name in bars:
            bars[name].update(first + len(batch))
        if live is not None:
            live.rows(name, first, batch)

    result = fly_loaded(case, vehicle, names, progress, on_rows=rows if (live is not None or terminal) else None)
    if result.failures:
        status = EXIT_RUN_FAILED
    bad = identity.failures(result.identity) if result.identity is not None else []
    if bad:
        status = EXIT_RUN_FAILED
    interrupts.check()  # an interrupt that an engine's compile swallowed: the earlier run stays as it was
    try:
        files = write_outputs(result, out, recording=not args.no_recording, csv=args.csv)
        write_manifest(out, result, files, {"engines": list(names), "recording": not args.no_recording, "csv": args.csv, "command": "run"}, status)
    except RuntimeError as exc:  # Rerun disabled
        _error("run", f"{case.name}: {exc}")
        return EXIT_RUN_FAILED
    except OSError as exc:  # a full disk, a folder gone meanwhile
        _error("run", f"{case.name}: cannot write the outputs in {out}: {exc.strerror or exc}; the folder has no manifest")
        return EXIT_RUN_FAILED
    if live is not None:
        try:
            live.finish(result)
        except RuntimeError as exc:  # the viewer went away
            _error("run", f"{case.name}: {exc}")
            status = EXIT_RUN_FAILED
    print(f"{case.name}: wrote {', '.join(files)} and manifest.json in {out}")
    for engine, notes in result.warnings.items():
        for note in notes:
            _error("run", f"warning: {case.name}: {engine}: {note}")
    if _verbosity == QUIET:
        if bad:
            _error("run", f"{case.name}: the t=0 identity check fails ({identity.describe(bad)}): AFRC and JSBSim do not start from the same state and vehicle")
        return status
    shown = list(result.pair_differences())  # the band's own table below
    if shown:
        print(f"  {'difference':<26}" + "".join(f" {pair + ' max':>22}" for pair in shown))
        for q in _SUMMARY:
            print(f"  {q:<26}" + "".join(f" {_max_cell(result.metrics[pair].get(q, {}).get('max', math.nan)):>22}" for pair in shown))
    if result.band is not None:
        print(_band_table(result))
    if case.trim is not None and case.trim.solved:
        from harness.trim import describe

        print(f"  {describe(case.trim)}")
    if result.identity is not None:
        print(identity.table(result.identity))
        if bad:
            _error("run", f"{case.name}: the t=0 identity check fails ({identity.describe(bad)}): AFRC and JSBSim do not start from the same state and vehicle")
    return status


def _band_table(result) -> str:
    """Each engine against the case's band: its band_ratio per quantity
    (worst distance from the median over the band's spread; <= 1 inside)."""
    band = result.case.band
    engines = [e for e in result.frames if f"{e}-{band.name}" in result.metrics]
    quantities = list(dict.fromkeys(q for e in engines for q in result.metrics[f"{e}-{band.name}"]))
    lines = [f"  against the band {band.name} ({band.label}): distance from its median / its spread, <= 1 inside",
             f"  {'quantity':<26} {'spread':>10}" + "".join(f" {e:>16}" for e in engines)]
    for q in quantities:
        cells, spread = [], math.nan
        for e in engines:
            m = result.metrics[f"{e}-{band.name}"].get(q)
            if m is None or math.isnan(m["band_ratio"]):
                cells.append("n/a")
                continue
            spread = max(m["band_width"], m["floor"])
            cells.append(f"{m['band_ratio']:.3g} {'inside' if m['band_ratio'] <= 1.0 else 'OUTSIDE'}")
        lines.append(f"  {q:<26} {_max_cell(spread):>10}" + "".join(f" {c:>16}" for c in cells))
    return "\n".join(lines)


def _max_cell(value: float) -> str:
    """NaN is a quantity one engine has not got (a point mass's attitude)."""
    return "n/a" if math.isnan(value) else f"{value:.3g}"


# The quantities the run prints (all of them go to metrics.json).
_SUMMARY = ("position_error_ft", "altitude_ft", "latitude_ft", "longitude_ft", "attitude_error_rad", "gravity_magnitude_ftps2")


def _started_s() -> float | None:
    """When this process's `harness` command started (harness/__main__.py),
    under either name it runs by; None when the command line is called in
    a process that did not start there."""
    for name in ("harness.__main__", "__main__"):
        started = getattr(sys.modules.get(name), "STARTED_S", None)
        if started is not None:
            return started
    return None


def _bench(args) -> int:
    """Each case (files, or folders of them) benchmarked in turn: one JSON
    line, or one block of text, a case.  The first case's phases include
    the process's imports, which the others do not pay again."""
    import time

    t_import = time.perf_counter()

    started = _started_s()
    imported = time.perf_counter() - (started if started is not None else t_import)
    paths = case_files([args.case])
    if not paths:
        _error("bench", f"{args.case}: no case files (*.toml) there")
        return EXIT_BAD_INPUT
    status = EXIT_OK
    for k, path in enumerate(paths):
        status = max(status, _bench_case(args, path, imported if k == 0 else None))
    return status


def _bench_case(args, path: str, import_s: float | None) -> int:
    import tempfile
    import time

    t_import = time.perf_counter()
    from harness.pipeline import compare_flown, fly, provenance
    from harness.sinks.files import write_outputs

    phases = {} if import_s is None else {"import": import_s + time.perf_counter() - t_import}
    t0 = time.perf_counter()
    loaded = _load_or_complain("bench", args, path)
    if loaded is None:
        return EXIT_BAD_INPUT
    phases["load"] = time.perf_counter() - t0
    case, vehicle, names = loaded
    best, result, marks = {}, None, {}

    def mark(name, frame, timing, error):  # the first run's wall time of each engine, its own imports and child included
        marks[name] = time.perf_counter() - marks[name] if name in marks else time.perf_counter()

    # The phases from a run as `harness run` flies it (JSBSim beside the
    # others); the timings from runs of one engine at a time, so that no
    # engine's us per step counts another's use of the second core.
    for k in range(1 + args.repeat):
        result = fly(case, vehicle, names, on_engine=mark if k == 0 else None, overlap=k == 0)
        if k == 0:
            phases.update({f"engine {name}": seconds for name, seconds in marks.items()})
        if result.failures:
            _error("bench", f"{case.name}: {result.failure}")
            return EXIT_RUN_FAILED
        for name, timing in result.timings.items() if k > 0 else ():
            if name not in best or timing.seconds < best[name].seconds:
                best[name] = timing
    overhead_s = float("inf")
    result.provenance = provenance(case)
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(max(2, args.repeat)):  # the first pays the one-time imports (rerun: ~0.3 s)
            t0 = time.perf_counter()
            compare_flown(result, vehicle)
            t1 = time.perf_counter()
            write_outputs(result, Path(tmp), recording=False)
            t2 = time.perf_counter()
            if not args.no_recording:
                from harness.sinks.recording import write_recording

                write_recording(Path(tmp) / "run.rrd", result)
            t3 = time.perf_counter()
            overhead_s = min(overhead_s, t3 - t0)
            if k == 0:  # as a run pays them
                phases.update({"compare": t1 - t0, "files": t2 - t1, "recording": t3 - t2})
    simulation_s = sum(t.seconds for t in best.values())
    report = {
        "case": case.name,
        "dt_s": case.dt_s,
        "steps": case.n_steps,
        "engines": {n: {"us_per_step": t.us_per_step, "evaluations": t.evaluations, "seconds": t.seconds} for n, t in best.items()},
        "overhead_seconds": overhead_s,
        "overhead_fraction": overhead_s / simulation_s if simulation_s else float("nan"),
        # the first run of the case as `harness run` pays it, phase by phase (s)
        "phases_s": phases,
    }
    if "afrc" in best and "jsbsim" in best:
        report["afrc_over_jsbsim"] = best["afrc"].us_per_step / best["jsbsim"].us_per_step
    if args.sweep:
        if not case.dispersions:
            _error("bench", f"--sweep: {case.path} has no [[dispersions]]")
            return EXIT_BAD_INPUT
        swept = _bench_sweep(path, names, args.sweep, args.workers, simulation_s)
        if swept is None:
            return EXIT_BAD_INPUT
        report["sweep"] = swept
    if args.json:
        print(json.dumps(report), flush=True)
    else:
        print(f"{case.name}: {case.n_steps} steps of {case.dt_s:g} s, best of {args.repeat}")
        for name, r in report["engines"].items():
            print(f"  {name:<10} {r['us_per_step']:9.1f} us/step  {r['evaluations']:7d} derivative evaluations  {r['seconds']:.3f} s")
        if "afrc_over_jsbsim" in report:
            print(f"  afrc / jsbsim per step: {report['afrc_over_jsbsim']:.2f}")
        print(f"  harness overhead (compare, parquet, Rerun): {overhead_s:.3f} s = {100 * report['overhead_fraction']:.1f} % of the simulation time")
        print("  the first run, by phase: " + ", ".join(f"{name} {seconds:.2f} s" for name, seconds in phases.items())
              + f"; {sum(phases.values()):.2f} s in all", flush=True)
        if "sweep" in report:
            w = report["sweep"]
            print(f"  sweep of {w['runs']} runs on {w['workers']} workers: {w['seconds']:.1f} s, {w['runs_per_s']:.2f} runs/s "
                  f"({w['steady_runs_per_s']:.2f} once the cluster is up); ideal {w['ideal_runs_per_s']:.2f} runs/s "
                  f"(workers / the engines' integration a run, {simulation_s:.3f} s): {100 * w['fraction_of_ideal']:.0f} %; "
                  f"with the integration's CPU time as the sweep's runs measured it ({w['integration_in_sweep_s']:.3f} s a run): "
                  f"{100 * w['fraction_of_ideal_in_sweep']:.0f} %", flush=True)
    return EXIT_OK


def _bench_sweep(path: str, names, runs: int, workers: int | None, integration_s: float) -> dict | None:
    """A sweep of `runs` runs of the case into a temporary folder on a
    LocalCluster: its rate, whole and once the first run is in, against
    the ideal of the issue that asked for it: the workers, each flying
    runs of the engines' integration time alone (`integration_s`)."""
    import tempfile
    import time

    from harness import sweep as sweeps

    stamps = []
    with tempfile.TemporaryDirectory() as tmp:
        try:
            done = sweeps.sweep(path, Path(tmp) / "sweep", runs=runs, engines=names, workers=workers,
                                progress=lambda n, total, failed: stamps.append((n, time.perf_counter())))
        except sweeps.SweepError as exc:
            _error("bench", f"--sweep: {exc}")
            return None
    steady = (stamps[-1][0] - stamps[0][0]) / (stamps[-1][1] - stamps[0][1]) if len(stamps) > 1 and stamps[-1][1] > stamps[0][1] else math.nan
    ideal = done.workers / integration_s if integration_s else math.nan
    # The same ideal with the integration's CPU time as the sweep's own
    # runs measured it, while they shared the machine: this machine's speed
    # drifts by up to 1.6x within minutes (another tenant's load), which
    # moves the ideal of the runs flown alone before the sweep as much as
    # the sweep.  CPU, not wall time: a worker's engine and its JSBSim
    # child fly at once, each on a share of the cores.
    timed = [c for c in done.runs.columns if c.endswith(".integration_s")]
    ok = done.runs[done.runs["status"] == "ok"]
    in_sweep_s = float(ok[timed].sum(axis=1).mean()) if timed and len(ok) else math.nan
    ideal_in_sweep = done.workers / in_sweep_s if in_sweep_s else math.nan
    return {"runs": runs, "workers": done.workers, "failed": done.failed, "seconds": done.seconds, "runs_per_s": done.flown / done.seconds,
            "steady_runs_per_s": steady, "ideal_runs_per_s": ideal, "fraction_of_ideal": steady / ideal,
            "integration_in_sweep_s": in_sweep_s, "ideal_in_sweep_runs_per_s": ideal_in_sweep, "fraction_of_ideal_in_sweep": steady / ideal_in_sweep}


def _gate(args) -> int:
    import contextlib

    from harness.sinks.files import BASELINES, REPORT
    from harness.sweep import is_sweep

    swept = [p for p in args.cases if Path(p).is_dir() and is_sweep(p)]  # sweep folders: their runs' percentiles
    paths = case_files([p for p in args.cases if p not in swept])
    if not paths and not swept:
        _error("gate", "no case files given")
        return EXIT_BAD_INPUT
    junit_problem = args.junit and (output_problem(args.junit, "file") or (
        None if args.junit.endswith(".xml") else f"{args.junit}: a JUnit file ends in .xml"))  # not a baseline's .json or a manifest by a slip
    problems = [f"--junit: {junit_problem}"] if junit_problem else []
    if swept and (args.baseline or args.update_baseline or args.report):
        problems.append(f"{swept[0]}: a sweep's folder is gated on its runs' percentiles: --baseline, --update-baseline and --report are for "
                        "cases (harness report DIR draws a sweep)")
    problems += [f"{flag}: {p}" for flag, value, holds in (("--report", args.report, REPORT), ("--update-baseline", args.update_baseline, BASELINES))
                 if value and (p := output_problem(value, "folder", holds=holds))]
    for p in problems:
        _error("gate", f"{p}")
    if problems or _missing("gate", args.cases) or _duplicate_names("gate", paths) is None:
        return EXIT_BAD_INPUT
    with contextlib.ExitStack() as held:  # until their last file: two commands never mix one folder
        for flag, folder in (("--update-baseline", args.update_baseline), ("--report", args.report)):
            lock = _lock("gate", flag, folder) if folder else contextlib.nullcontext()
            if lock is None:
                return EXIT_BAD_INPUT
            held.enter_context(lock)
        return _gate_locked(args, paths, swept)


def _sweep_rows(folders) -> tuple[list[tuple], int, int, bool, list]:
    """The gate's rows of sweep folders (harness.sinks.sweep.judge): rows,
    checks, failed checks, whether any run failed or is missing, and per
    folder (name, checks, failed runs or the error) for JUnit."""
    from harness import sweep as sweeps
    from harness.sinks import sweep as sweep_sink

    rows, n_checks, n_failed, runs_failed, judged = [], 0, 0, False, []
    for folder in folders:
        try:
            checks, failed = sweep_sink.judge(Path(folder))
        except (sweeps.SweepError, OSError, ValueError, KeyError) as exc:
            rows.append((printable(str(folder)), "sweep", "", "", "", "", "", "", f"FAILED: {printable(str(exc))}"))
            runs_failed = True
            judged.append((str(folder), [], [str(exc)]))
            continue
        judged.append((str(folder), checks, failed))
        for c in checks:
            rows.append((f"{c.case} (sweep)", c.name, c.pair, c.quantity, c.metric, f"{c.value:.3g}", f"{c.limit:.3g}", "", "ok" if c.passed else f"FAILED: {c.why}"))
        if failed:
            rows.append((f"{printable(str(folder))} (sweep)", "runs", "", "", "", str(len(failed)), "0", "", f"FAILED: {printable(failed[0])}"
                         + (f" (and {len(failed) - 1} more)" if len(failed) > 1 else "")))
        n_checks += len(checks)
        n_failed += sum(not c.passed for c in checks)
        runs_failed |= bool(failed)
    return rows, n_checks, n_failed, runs_failed, judged


def _gate_locked(args, paths, swept=()) -> int:
    import time

    from harness.pipeline import fly_cases
    from harness.sinks import gate

    baselines = {}
    if args.baseline:
        names = []
        for path in paths:
            try:
                names.append(load_case(Path(path)).name)
            except CaseError:
                pass  # reported when the case is flown
        try:
            baselines = gate.read_baselines(Path(args.baseline), names, create=bool(args.update_baseline))
        except gate.BaselineError as exc:
            _error("gate", f"{exc}")
            return EXIT_BAD_INPUT
    saved = gate.start_baseline(Path(args.update_baseline)) if args.update_baseline else []
    t0 = time.perf_counter()
    then = None
    if args.report:
        from harness.sinks.report import section as then
    engines = _engine_names(args)
    results = fly_cases(paths, args.workers, _case_progress(), then=then, keep_frames=False, engines=engines) if paths else []
    bad = [r for r in results if r.error]
    for r in bad:
        _error("gate", f"{r.error}")
    checks, failed = {}, False
    rows, sweep_checks, sweep_failed, sweep_runs_failed, judged = _sweep_rows(swept)
    failed = bool(sweep_failed or sweep_runs_failed)
    for r in results:
        why = r.failure
        if why:
            failed = True
            if not r.error:
                rows.append((r.name if (r.case is not None or r.case_name) else printable(r.path), "flight", "", "", "", "", "", "", f"FAILED: {printable(why)}"))
            continue
        baseline = baselines.get(r.name) if args.baseline else None
        checks[r.path] = gate.judge(r, baseline)
        for c in checks[r.path]:
            failed |= not c.passed
            base = "" if c.baseline is None else f"{c.baseline:.3g}"
            verdict = f"skipped: {c.skipped}" if c.skipped else ("ok" if c.passed else f"FAILED: {c.why}")
            rows.append((c.case, c.name, c.pair, c.quantity, c.metric, "" if c.skipped else f"{c.value:.3g}", f"{c.limit:.3g}", base, verdict))
        if gate.nothing_judged(checks[r.path]):  # a gate that judged nothing must not pass silently
            failed = True
            rows.append((r.name, "tolerances", "", "", "", "", "", "", f"FAILED: {gate.UNJUDGED}"))
        if args.update_baseline:
            saved.append(gate.save_baseline(Path(args.update_baseline), r))
    if args.update_baseline:
        gate.finish_baseline(Path(args.update_baseline), saved)
    header = ("case", "check", "pair", "quantity", "metric", "value", "limit", "baseline", "verdict")
    if _verbosity == QUIET:  # what failed, and the closing line
        rows = [row for row in rows if str(row[-1]).startswith("FAILED")]
    widths = [max(len(str(row[k])) for row in rows + [header]) for k in range(len(header) - 1)]
    for row in ([header] if rows or _verbosity > QUIET else []) + rows:
        print("  ".join(f"{str(v):<{w}}" for v, w in zip(row, widths)) + "  " + str(row[-1]))
    if args.junit:
        from harness.sinks.files import atomic_write

        text = gate.junit(results, checks, judged)
        atomic_write(Path(args.junit), lambda tmp: Path(tmp).write_text(text))
    if args.report:
        from harness.sinks import report

        html_path, md_path = report.write_report(report.sections(results), Path(args.report))
        print(f"wrote {html_path} and {md_path}")
    n_checks = sum(len(c) for c in checks.values()) + sweep_checks
    n_failed = sum(not c.passed for cs in checks.values() for c in cs) + sweep_failed
    n_skipped = sum(bool(c.skipped) for cs in checks.values() for c in cs)
    unjudged = sum(gate.nothing_judged(cs) for cs in checks.values())
    print(f"{len(results)} cases{f', {len(swept)} sweeps' if swept else ''}, {n_checks} checks, {n_failed} failed"
          + (f", {n_skipped} skipped" if n_skipped else "") + (f", {unjudged} cases with nothing judged" if unjudged else "")
          + f", {sum(1 for r in results if r.failure)} cases in error; {time.perf_counter() - t0:.1f} s")
    if bad:
        return EXIT_BAD_INPUT
    return EXIT_RUN_FAILED if failed else EXIT_OK


def _report(args) -> int:
    from harness.sinks.files import REPORT
    from harness.sweep import is_sweep

    swept = [p for p in args.cases if Path(p).is_dir() and is_sweep(p)]
    if swept and (len(swept) > 1 or len(args.cases) > 1):
        _error("report", f"a sweep's report is of that sweep alone: give {swept[0]} by itself")
        return EXIT_BAD_INPUT
    paths = case_files(args.cases)
    if not paths and not swept:
        _error("report", "no case files given")
        return EXIT_BAD_INPUT
    problem = output_problem(args.out, "folder", holds=REPORT)
    if problem:
        _error("report", f"--out: {problem}")
    if problem or _missing("report", args.cases) or _duplicate_names("report", paths) is None:  # before the earlier report is replaced
        return EXIT_BAD_INPUT
    lock = _lock("report", "--out", args.out)
    if lock is None:
        return EXIT_BAD_INPUT
    with lock:
        if swept:
            from harness import sweep as sweeps
            from harness.sinks import sweep as sweep_sink

            try:
                html_path, md_path = sweep_sink.write_report(Path(swept[0]), Path(args.out))
            except (sweeps.SweepError, OSError, ValueError, KeyError) as exc:
                _error("report", f"{swept[0]}: {exc}")
                return EXIT_BAD_INPUT
            print(f"wrote {html_path} and {md_path}")
            checks, failed = sweep_sink.judge(Path(swept[0]))
            return EXIT_RUN_FAILED if failed or not all(c.passed for c in checks) else EXIT_OK
        return _report_locked(args, paths)


def _report_locked(args, paths) -> int:
    import time

    from harness.pipeline import fly_cases
    from harness.sinks import report

    t0 = time.perf_counter()
    results = fly_cases(paths, args.workers, _case_progress(), then=report.section, keep_frames=False)
    sections = report.sections(results)
    if args.explain:
        from harness.explain import ExplainError, explain

        for r, section in zip(results, sections):
            if r.error or r.failures or not {"afrc", "jsbsim"} <= set(r.engines):
                continue
            try:
                section["explain"] = explain(r.path, cache=Path(args.out) / "explain-cache", workers=args.workers, progress=_Counted("flight"))
            except ExplainError as exc:
                section["error"] = f"explain: {exc}"
    bad = [r for r in sections if r["bad_input"]]
    for r in bad:
        _error("report", f"{r['error']}")
    html_path, md_path = report.write_report(sections, Path(args.out))
    failed = any(r["error"] and not r["bad_input"] for r in sections)
    failed |= any(report.gate_verdict(r)[0] is False or report.identity_verdict(r)[0] is False for r in sections if not r["bad_input"])
    print(f"{len(results)} cases, {len(bad)} unusable; wrote {html_path} and {md_path}; {time.perf_counter() - t0:.1f} s")
    if bad:
        return EXIT_BAD_INPUT
    return EXIT_RUN_FAILED if failed else EXIT_OK


def _sweep(args) -> int:
    from harness import sweep as sweeps
    from harness.sinks.files import SWEEP

    out = Path(args.out) if args.out else None
    if args.scheduler is not None and not args.scheduler.strip():  # an unset variable: not a LocalCluster by a slip
        _error("sweep", "--scheduler: an empty address (tcp://host:8786)")
        return EXIT_BAD_INPUT
    if _missing("sweep", [args.case]):
        return EXIT_BAD_INPUT
    try:
        case = load_case(Path(args.case))
    except CaseError as exc:
        _error("sweep", str(exc))
        return EXIT_BAD_INPUT
    if not case.dispersions:
        _error("sweep", f"{args.case}: no [[dispersions]]: nothing to sweep (docs/cases.md, \"Dispersions\")")
        return EXIT_BAD_INPUT
    if args.print_run is not None:  # one run as its own case file, to fly alone
        from harness.dispersion import DispersedCase

        dc = DispersedCase(args.case)
        try:
            print(render_case(dc.run(args.print_run, args.seed)), end="")
        except CaseError as exc:
            _error("sweep", f"run {args.print_run}: {exc}")
            return EXIT_RUN_FAILED
        return EXIT_OK
    out = out or Path("out") / f"{case.name}-sweep"
    problem = output_problem(out, "folder", (sweeps.RUNS_FILE, sweeps.SUMMARY_FILE, sweeps.SPEC_FILE), holds=SWEEP)
    if problem:
        _error("sweep", f"--out: {problem}")
        return EXIT_BAD_INPUT
    lock = _lock("sweep", "--out", out)
    if lock is None:
        return EXIT_BAD_INPUT
    with lock:
        return _sweep_locked(args, out)


def _sweep_locked(args, out: Path) -> int:
    from harness import sweep as sweeps
    from harness.sinks import sweep as sweep_sink
    from harness.sinks.files import MANIFEST, SWEEP, write_folder_manifest

    engines = _engine_names(args)
    bar = _SweepBar()

    def prepare():  # once the sweep is known to be usable: what this command wrote there before goes
        (out / MANIFEST).unlink(missing_ok=True)  # a folder without it is a sweep that did not finish
        for name in ("report.html", "report.md"):
            (out / name).unlink(missing_ok=True)
        sweep_sink.remove_worst(out)

    try:
        done = sweeps.sweep(args.case, out, runs=args.runs, seed=args.seed, engines=engines, scheduler=args.scheduler,
                            workers=args.workers, resume=args.resume, progress=bar, prepare=prepare)
    except sweeps.SweepError as exc:
        _error("sweep", str(exc))
        return EXIT_BAD_INPUT
    finally:
        bar.close()
    s = done.summary
    print(f"{s['case']}: {s['finished']} of {s['runs']} runs finished ({done.flown} flown now, {s['failed']} failed) on {done.workers} workers "
          f"in {done.seconds:.1f} s, {done.flown / done.seconds:.2f} runs/s; {out / sweeps.RUNS_FILE}, {out / sweeps.SUMMARY_FILE}")
    for pair, table in s["pairs"].items():
        shown = [q for q in sweep_sink.DRAWN if q in table]
        print(f"  {pair} ({s['metric']}):  " + ";  ".join(f"{q} p50 {table[q]['p50']:.3g} p99 {table[q]['p99']:.3g} max {table[q]['max']:.3g}" for q in shown))
        drivers = s["drivers"].get(pair)
        if drivers:
            first = next(iter(drivers))
            print(f"    driven most by {first} (rank correlation with {s['worst_by']} {drivers[first]:+.2f}); worst runs {s['worst'].get(pair)}")
    for run, error in list(s["failures"].items())[:10]:
        _error("sweep", f"run {run} failed: {printable(str(error))}")
    if s["failed"] > 10:
        _error("sweep", f"... and {s['failed'] - 10} more failed runs ({out / sweeps.RUNS_FILE}: status, error)")
    if args.worst and any(s["worst"].values()):
        try:
            reflown = sweep_sink.reflow_worst(out, recording=not args.no_recording, progress=_Counted("worst run"))
        except sweeps.SweepError as exc:
            _error("sweep", f"the worst runs: {exc}")
            return EXIT_RUN_FAILED
        print(f"  the worst runs flown again in full: {', '.join(str(p) for p in reflown.values())} (their case files in {out / sweep_sink.WORST / sweep_sink.CASES})")
    html_path, md_path = sweep_sink.write_report(out, out)
    status = EXIT_RUN_FAILED if s["failed"] or s["finished"] < s["runs"] else EXIT_OK
    write_folder_manifest(out, [sweeps.SPEC_FILE, sweeps.RUNS_FILE, sweeps.SUMMARY_FILE, html_path.name, md_path.name], what=SWEEP,
                          case=s["case"], asked={"runs": s["runs"], "seed": s["seed"], "engines": s["engines"], "scheduler": s["scheduler"]},
                          exit_status=status)
    print(f"  wrote {html_path} and {md_path}")
    return status


class _SweepBar:
    """A sweep's progress (runs done, failed, runs per second, ETA) as a
    Progress."""

    def __init__(self):
        self.bar = None

    def __call__(self, done: int, total: int, failed: int) -> None:
        if self.bar is None:
            self.bar = Progress(total, "run")
        step = max(1, total // 20)  # a log with -v: a line every 5 % of the runs, not one a run
        self.bar.update(done, f"{failed} failed" if done % step == 0 or done == total else "", failed=failed)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _explain(args) -> int:
    pair = tuple(args.pair.split("-"))
    if len(pair) != 2:
        _error("explain", f"--pair {args.pair}: expected two engines, as afrc-jsbsim")
        return EXIT_BAD_INPUT
    cache = Path(args.cache) if args.cache else (Path(args.out) / "cache" if args.out else Path("out") / "explain-cache")
    for option, folder in (("--out", Path(args.out) if args.out else None), ("--cache", cache)):
        try:  # before anything flies
            if folder is not None:
                folder.mkdir(parents=True, exist_ok=True)
                if not os.access(folder, os.W_OK):
                    raise PermissionError(f"{folder}: not writable")
        except OSError as exc:
            _error("explain", f"{option} {folder}: {exc.strerror or exc}")
            return EXIT_BAD_INPUT
    lock = _lock("explain", "--cache", cache)  # the cache and the explanation: one explain at a time
    if lock is None:
        return EXIT_BAD_INPUT
    with lock:
        return _explain_locked(args, pair, cache)


def _explain_locked(args, pair, cache: Path) -> int:
    from harness.explain import ExplainError, explain
    from harness.pipeline import BadInput
    from harness.sinks import explanation

    try:
        result = explain(args.case, pair, cache=cache, workers=args.workers, progress=_Counted("flight"))
    except BadInput as exc:
        _error("explain", f"{exc}")
        return EXIT_BAD_INPUT
    except ExplainError as exc:  # a flight failed
        _error("explain", f"{exc}")
        return EXIT_RUN_FAILED
    print(explanation.table(result))
    out = Path(args.out) if args.out else Path("out") / result["case"] / "explain"
    try:
        files = explanation.write(result, out, rrd=not args.no_recording)
    except (RuntimeError, OSError) as exc:
        _error("explain", f"{exc}")
        return EXIT_RUN_FAILED
    print(f"wrote {', '.join(files)} in {out}")
    return EXIT_OK


def _view(args) -> int:
    from harness.sinks.recording import is_recording, view

    path = Path(args.recording)
    if not path.is_file():
        _error("view", f"{path}: no such recording")
        return EXIT_BAD_INPUT
    if not is_recording(path):  # random bytes started a viewer that then waited on every interface
        _error("view", f"{path}: not a Rerun recording (a .rrd begins with RRF)")
        return EXIT_BAD_INPUT
    try:
        view(path)
    except RuntimeError as exc:
        _error("view", f"{exc}")
        return EXIT_RUN_FAILED
    return EXIT_OK


class _Parser(argparse.ArgumentParser):
    """argparse, its errors in one line (exit 2) like every other refusal."""

    def error(self, message):
        _error(self.prog.partition(" ")[2], f"{message} (see {self.prog} --help)")
        raise SystemExit(EXIT_BAD_INPUT)


def _count(low: int, high: int, what: str):
    """An argparse type: a whole number in [low, high]."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"{value} is outside {low}..{high} ({what})")
        return value

    return parse


WORKERS = _count(1, 256, "processes; never more start than there are cases or flights")
REPEAT = _count(1, 1000, "runs per engine")


# Each command's exit statuses, in its --help.
EXIT_CODES = {
    "check": "0 every case is valid and JSBSim and the harness load its vehicle; 2 a case is not (one line each)",
    "run": "0 flown and written; 1 an engine failed or the t = 0 identity check fails (the other engines still fly, every file is written); 2 unusable input",
    "bench": "0 measured; 1 an engine failed; 2 unusable input",
    "gate": "0 every check passes; 1 a check fails, a case has no tolerances, or a flight failed; 2 unusable input",
    "report": "0 written and no case fails (one with no tolerances is not judged: the gate fails it); 1 written and a case fails or was not flown; "
              "2 unusable input (the other cases are still reported)",
    "explain": "0 explained; 1 a flight failed; 2 unusable input",
    "sweep": "0 every run flown and every tolerance holds; 1 a run or a check failed; 2 unusable input",
    "import-daveml": "0 written and every check case passes; 1 written and a check case fails; 2 unusable input",
    "view": "0 the viewer opened; 1 it cannot start here (no display); 2 not a recording",
}
CASE_HELP = "a case file (cases/*.toml; docs/cases.md)"
CASES_HELP = "case files, or folders: each *.toml in them"


def _version() -> str:
    from importlib import metadata

    def version(package):
        try:
            return metadata.version(package)
        except metadata.PackageNotFoundError:
            return "not installed"

    return f"harness {version('harness')} (JSBSim {version('jsbsim')}, Rerun {version('rerun-sdk')}, Python {sys.version.split()[0]})"


def _setting(text: str) -> tuple[str, float]:
    """An argparse type: NAME=VALUE, a DAVE-ML input fixed to a number."""
    name, eq, value = text.partition("=")
    if not eq or not name.strip():
        raise argparse.ArgumentTypeError(f"{text!r}: write NAME=VALUE (an input's name or varID)")
    try:
        number = float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: {value!r} is not a number") from None
    if not math.isfinite(number):
        raise argparse.ArgumentTypeError(f"{text!r}: {value!r} is not a finite number")
    return name.strip(), number


def _import_daveml(args) -> int:
    """Convert DAVE-ML files to aircraft/NAME/NAME.xml, keep the sources and
    the check cases beside it, and run the check cases three ways."""
    import shutil

    from harness.daveml import checks
    from harness.daveml.jsbsim import to_jsbsim
    from harness.daveml.model import DaveMLError, read_model

    if _missing("import-daveml", args.files):
        return EXIT_BAD_INPUT
    if not re.fullmatch(r"[A-Za-z0-9_][A-Za-z0-9_.-]*", args.name) or args.name in (".", ".."):
        _error("import-daveml", f"--name {args.name!r}: a folder name under aircraft/ (letters, digits, '_', '-', '.')")
        return EXIT_BAD_INPUT
    settings = dict(args.set or ())
    root = os.environ.get(ROOT_VARIABLE) or "."
    if root == "jsbsim":
        _error("import-daveml", "--root jsbsim: the harness does not write into JSBSim's installation; give a project folder")
        return EXIT_BAD_INPUT
    folder = Path(root) / "aircraft" / args.name
    try:
        models = [read_model(Path(f)) for f in args.files]
        text = to_jsbsim(models, args.name, settings, inputs=tuple(args.input or ()))
        shots = checks.check_shots(models)
    except DaveMLError as exc:
        _error("import-daveml", str(exc))
        return EXIT_BAD_INPUT
    try:
        aircraft = (Path(root) / "aircraft").resolve()
        for m in models:  # the sources beside the file made from them (its header names their sha256), unless another aircraft of
            if aircraft in m.path.resolve().parents:  # the project keeps them already (the F-16's two control laws share its airframe)
                continue
            (folder / "daveml").mkdir(parents=True, exist_ok=True)
            target = folder / "daveml" / m.path.name
            if not target.exists() or not target.samefile(m.path):
                shutil.copyfile(m.path, target)
        from harness.sinks.files import atomic_write

        atomic_write(folder / f"{args.name}.xml", lambda tmp: Path(tmp).write_text(text))  # a cut-off import leaves the old
        check_json = checks.to_json(shots)
        atomic_write(folder / "checkdata.json", lambda tmp: Path(tmp).write_text(check_json))  # files, never half a file
    except OSError as exc:
        _error("import-daveml", f"cannot write {folder}: {exc.strerror or exc}")
        return EXIT_BAD_INPUT
    _say(f"# wrote {folder / (args.name + '.xml')} and {folder / 'checkdata.json'} ({len(shots)} check cases)")
    if not shots:
        return EXIT_OK
    try:
        results = {"direct": checks.direct_values(models, shots), "harness": checks.harness_values(models, settings, shots),
                   "jsbsim": checks.jsbsim_values(models, settings, shots)}
    except (DaveMLError, RuntimeError) as exc:
        _error("import-daveml", f"the check cases: {exc}")
        return EXIT_RUN_FAILED
    failed = False
    print("| file | shots | outputs | evaluator | worst error | worst / tol | at |")
    print("|---|---|---|---|---|---|---|")
    for evaluator, values in results.items():
        for w in checks.worst(shots, values):
            failed |= w.ratio > 1.0
            print(f"| {w.file} | {w.shots} | {w.outputs} | {evaluator} | {w.error:.3g} | {w.ratio:.3g} | {w.where} |")
    for m in models:
        if not m.shots:
            print(f"| {m.path.name} | 0 | 0 | - | - | - | no checkData in the file |")
    if failed:
        _error("import-daveml", "a check case is outside its tolerance: the converted file does not reproduce the model")
        return EXIT_RUN_FAILED
    return EXIT_OK


def build_parser() -> argparse.ArgumentParser:
    from harness.engines.registry import ENGINES

    engines_help = f"comma-separated engines, of {', '.join(ENGINES)} (default: the case's)"
    parser = _Parser(prog="harness", description="Prove that two 6-DOF flight simulations agree (afrc, the TP's equations; reference, the ECI truth; "
                                                 "jsbsim; flightpath, the point mass), and find out why they don't.",
                     epilog="harness COMMAND --help: a command's options and exit statuses.  Interrupted (Ctrl-C, SIGTERM): one line, exit 130.")  # fmt: skip
    parser.add_argument("--version", action="version", version=_version())
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    verbosity = argparse.ArgumentParser(add_help=False)
    group = verbosity.add_mutually_exclusive_group()
    group.add_argument("-q", "--quiet", action="store_const", dest="verbosity", const=QUIET, default=NORMAL,
                       help="errors and the closing line only: no progress, tables or resolved cases")
    group.add_argument("-v", "--verbose", action="store_const", dest="verbosity", const=VERBOSE,
                       help="where stderr is a log, not a terminal, a progress line per case, flight or run")
    verbosity.add_argument("--root", metavar="DIR", help="the project folder holding aircraft/ (default: the nearest above each case file; "
                                                         "'jsbsim': the aircraft installed with JSBSim); also $HARNESS_ROOT")

    def command(name, help):
        return sub.add_parser(name, help=help, description=help[0].upper() + help[1:] + ".", parents=[verbosity],
                              epilog=f"exit status: {EXIT_CODES[name]}; 130 interrupted.")

    check = command("check", "validate case files and print them fully resolved")
    check.add_argument("cases", nargs="+", metavar="CASE", help=CASES_HELP)
    check.set_defaults(run=_check)
    run = command("run", "fly a case with its engines and write DIR/<engine>.parquet, the differences, metrics.json and run.rrd")
    run.add_argument("case", metavar="CASE", help=CASE_HELP + ", or a folder: each case in it, into DIR/<case name>")
    run.add_argument("--engines", help=engines_help)
    run.add_argument("--out", metavar="DIR", help="output folder (default: out/<case name>)")
    run.add_argument("--spawn", action="store_true", help="also stream the run to a Rerun viewer as it goes (a warning where none can start)")
    run.add_argument("--no-recording", action="store_true", help="skip the Rerun recording (run.rrd)")
    run.add_argument("--csv", action="store_true", help="also write each trajectory as DIR/<engine>.csv (JSBSim's CSV output's users)")
    run.add_argument("--recorded", action="append", metavar="NAME=PATH",
                     help="also compare a recorded trajectory (CSV or parquet, S-119 column names, time in 'time'); repeatable")
    run.set_defaults(run=_run)
    bench = command("bench", "microseconds per integration step of each engine, and a run's time by phase, on each case")
    bench.add_argument("case", metavar="CASE", help="a case file, or a folder: each *.toml in it")
    bench.add_argument("--engines", help=engines_help)
    bench.add_argument("--repeat", type=REPEAT, default=3, help="runs per engine, 1-1000; the best counts (default 3)")
    bench.add_argument("--json", action="store_true", help="print one JSON object a case, a line each")
    bench.add_argument("--no-recording", action="store_true", help="leave the Rerun recording out of the overhead")
    bench.add_argument("--sweep", type=_count(2, 1_000_000, "runs"), metavar="N",
                       help="also fly a sweep of N runs of a case with [[dispersions]] on a LocalCluster: runs per second against the ideal")
    bench.add_argument("--workers", type=WORKERS, help="the sweep's worker processes, 1-256 (default: one per core)")
    bench.set_defaults(run=_bench)
    gate_p = command("gate", "check cases against their tolerances and a baseline, or a sweep folder against its percentiles")
    gate_p.add_argument("cases", nargs="+", metavar="CASE", help=CASES_HELP + ", or sweep folders (harness sweep --out)")
    gate_p.add_argument("--engines", help=engines_help + "; a tolerance on an engine left out is skipped, and says so")
    gate_p.add_argument("--baseline", metavar="DIR", help="compare with the metrics stored here")
    gate_p.add_argument("--update-baseline", metavar="DIR", help="store this run's metrics here")
    gate_p.add_argument("--junit", metavar="FILE", help="write JUnit XML (a suite a case, a test case a tolerance, with its value and time)")
    gate_p.add_argument("--workers", type=WORKERS, help="parallel processes, 1-256 (default: one per core, at most one per case)")
    gate_p.add_argument("--report", metavar="DIR", help="also write the report of the same flights (DIR/report.html, report.md): each case flies once")
    gate_p.set_defaults(run=_gate)
    report_p = command("report", "fly cases and write DIR/report.html (self-contained) and DIR/report.md")
    report_p.add_argument("cases", nargs="+", metavar="CASE", help=CASES_HELP + ", or one sweep folder")
    report_p.add_argument("--out", metavar="DIR", required=True, help="output folder (report.html, report.md, plots/)")
    report_p.add_argument("--workers", type=WORKERS, help="parallel processes, 1-256 (default: one per core, at most one per case)")
    report_p.add_argument("--explain", action="store_true", help="also explain each afrc-jsbsim gap (harness explain: about a minute a case)")
    report_p.set_defaults(run=_report)
    explain_p = command("explain", "attribute a pair's disagreement to its causes: convergence in dt and one model switch at a time")
    explain_p.add_argument("case", metavar="CASE", help=CASE_HELP)
    explain_p.add_argument("--pair", default="afrc-jsbsim", help="the two engines (default afrc-jsbsim)")
    explain_p.add_argument("--out", metavar="DIR", help="output folder (default out/<case name>/explain)")
    explain_p.add_argument("--cache", metavar="DIR", help="where each flight is kept by its content hash (default DIR/cache, or out/explain-cache)")
    explain_p.add_argument("--workers", type=WORKERS, help="parallel processes, 1-256 (default: one per core, at most one per case)")
    explain_p.add_argument("--no-recording", action="store_true", help="skip explain.rrd")
    explain_p.set_defaults(run=_explain)
    sweep_p = command("sweep", "fly the dispersed runs of a case on Dask and write the distribution of every pair's differences")
    sweep_p.add_argument("case", metavar="CASE", help="a case file with [[dispersions]] (cases/sweeps/*.toml)")
    sweep_p.add_argument("--runs", type=_count(1, 10_000_000, "runs"), help="number of runs (default: the case's [sweep] runs)")
    sweep_p.add_argument("--seed", type=_count(0, 2**63 - 1, "a seed"), help="seed of the draws (default: the case's [sweep] seed)")
    sweep_p.add_argument("--engines", help=engines_help)
    sweep_p.add_argument("--scheduler", metavar="ADDRESS", help="a running Dask scheduler, as tcp://host:8786 (default: a LocalCluster here)")
    sweep_p.add_argument("--workers", type=WORKERS, help="LocalCluster worker processes, 1-256 (default: one per core)")
    sweep_p.add_argument("--out", metavar="DIR", help="output folder (default: out/<case name>-sweep)")
    sweep_p.add_argument("--resume", action="store_true", help="keep the finished runs in DIR and fly only the others")
    sweep_p.add_argument("--worst", type=_count(0, 1, "0 or 1"), default=1,
                         help="1 (default): fly the worst runs of each pair again in full; 0: do not")
    sweep_p.add_argument("--no-recording", action="store_true", help="no run.rrd for the worst runs")
    sweep_p.add_argument("--print-run", type=_count(0, 10_000_000, "a run's index"), metavar="K",
                         help="print run K as its own case file (fly it with harness run) and fly nothing")
    sweep_p.set_defaults(run=_sweep)
    daveml_p = command("import-daveml", "convert DAVE-ML (S-119) models to one JSBSim aircraft file every engine flies, and run their check cases")
    daveml_p.add_argument("files", nargs="+", metavar="FILE.dml", help="the vehicle's DAVE-ML files (aerodynamics, propulsion, inertia, ...)")
    daveml_p.add_argument("--name", required=True, help="the aircraft: writes aircraft/NAME/NAME.xml under --root (default: here)")
    daveml_p.add_argument("--set", action="append", type=_setting, metavar="NAME=VALUE",
                          help="fix an input to a number (its name or varID; e.g. vrsPositionOfCM=25); repeatable")
    daveml_p.add_argument("--input", action="append", metavar="NAME",
                          help="make a constant an input a case sets, its initialValue the default (e.g. trimmedTheta); repeatable")
    daveml_p.set_defaults(run=_import_daveml)
    view = command("view", "open a recording (DIR/run.rrd) in the Rerun viewer")
    view.add_argument("recording", metavar="RRD", help="a recording: harness run's DIR/run.rrd, or harness explain's explain.rrd")
    view.set_defaults(run=_view)
    return parser


def main(argv: list[str] | None = None) -> int:
    from harness import interrupts

    global _verbosity
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help (0), or a bad argument, said in one line (2)
        return exc.code
    if args.command is None:  # bare `harness`: what it can do
        parser.print_help()
        return EXIT_OK
    _verbosity = args.verbosity
    command = args.command
    given = [v for v in (getattr(args, "case", None), getattr(args, "recording", None), *(getattr(args, "cases", None) or ())) if v is not None]
    if any(not v.strip() for v in given):  # an unset $CASE: not "every case in this folder" by a slip
        _error(command, "an empty path where a case, folder or recording is asked for")
        return EXIT_BAD_INPUT
    if getattr(args, "engines", None) is not None:
        from harness.engines.registry import check_engines

        try:
            check_engines(_engine_names(args))
        except ValueError as exc:
            _error(command, str(exc))
            return EXIT_BAD_INPUT
    if getattr(args, "root", None) is not None:  # through the environment: the workers of gate, report, explain and sweep see it too
        if not args.root.strip():
            _error(command, "--root: an empty path")
            return EXIT_BAD_INPUT
        os.environ[ROOT_VARIABLE] = args.root
    for option in ("out", "cache", "junit", "report", "baseline", "update_baseline"):
        if getattr(args, option, None) == "":  # Path("") is ".": the outputs would land in the current folder
            _error(command, f"--{option.replace('_', '-')}: an empty path")
            return EXIT_BAD_INPUT
    import warnings

    try:
        with interrupts.handled(), warnings.catch_warnings():
            # numpy's overflow and invalid-value warnings are not for the
            # user: a state they make non-finite stops its engine, naming the
            # quantity and time (harness.engines.common.require_finite)
            warnings.simplefilter("ignore", RuntimeWarning)
            return args.run(args)
    except KeyboardInterrupt:
        _error(command, "interrupted")
        return EXIT_INTERRUPTED
    except OSError as exc:  # the machine, not the input: a full disk, a folder removed meanwhile
        _error(command, f"{exc.filename + ': ' if exc.filename else ''}{exc.strerror or exc}")
        return EXIT_RUN_FAILED


def entry() -> None:
    """The `harness` command (harness/__main__.py): main's exit status."""
    from harness import interrupts

    code = main()
    interrupts.finished()
    if code == EXIT_INTERRUPTED:
        # An interrupted process exits at once: the interpreter's shutdown
        # can wait forever on what the interrupt cut short (seen once in
        # about 50 interrupts on a loaded machine: "interrupted" printed, no
        # exit).  Children die with their parent (harness.childio);
        # temporary files went while the interrupt unwound.
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    sys.exit(code)

