"""One case from its file to its result: load the case and its vehicle,
fly the engines, difference every pair, evaluate the models at the same
points, check the t = 0 identity, judge the tolerances.  Every command is
this plus sinks (harness.sinks): `run` writes a result, `gate` judges it,
`report` renders it.  This is also the Python API:

    from harness.pipeline import fly_case
    result = fly_case("cases/nesc_atmos_06.toml")
    result.frames["afrc"]                         # a trajectory, pandas
    result.differences["afrc-jsbsim"]             # a pair's differences
    result.metrics["afrc-jsbsim"]["altitude_ft"]  # {max, t_max, final, rms}

`fly_cases` flies many in parallel processes.
"""

from __future__ import annotations

import hashlib
import os
import signal
import subprocess
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path

import pandas as pd

from harness import compare, interrupts
from harness.case import Case, CaseError, load_case
from harness.childio import die_with_parent
from harness.compare import band as bands, identity, tolerances
from harness.compare.trajectory import with_entry_columns
from harness.engines import ENGINES, IDENTITY_PAIR, POINT_MASS_ENGINES, model_engine, pairs
from harness.engines.registry import check_engines
from harness.engines import recorded as recorded_engines
from harness.engines.recorded import play_recorded
from harness.engines.common import Timing
from harness.vehicle import Vehicle, VehicleError
from harness.trim import trim_json, trimmed
from harness.vehicle.loader import vehicle_for


class BadInput(ValueError):
    """A case, vehicle or engine list that cannot be flown, in one line
    naming the file and the field."""


# What each metric of metrics.json is (harness.compare.differences.metrics), written into the file.
METRIC_DEFINITIONS = {
    "max": "the largest |value| over the output times (a magnitude: the sign is in final)",
    "t_max": "the time of max, s",
    "final": "the value at the last output time, signed",
    "rms": "the root mean square over the output times",
    "band_width, floor, band_ratio": "against a band of recorded engines (harness.compare.band): its spread, its resolution floor, and max / max(spread, floor)",
}


@dataclass
class Result:
    """Everything one case gives.  `error` is set (and nothing flown) when
    the input is unusable; `failures` names the engines that failed (the
    others flew)."""

    path: str
    case: Case | None = None
    engines: tuple[str, ...] = ()  # asked for, in order
    case_name: str = ""  # the case's name where `case` is not kept (one past its wall-time limit)
    frames: dict[str, pd.DataFrame] = field(default_factory=dict)  # engine -> trajectory
    recorded: dict[str, pd.DataFrame] = field(default_factory=dict)  # recorded engine -> its trajectory at the output times
    recordings: dict = field(default_factory=dict)  # recorded engine -> harness.engines.recorded.Recording (as read)
    band: pd.DataFrame | None = None  # the case's [band]: min, median, max of its members (harness.compare.band)
    timings: dict[str, Timing] = field(default_factory=dict)
    failures: dict[str, str] = field(default_factory=dict)  # engine -> its error
    warnings: dict[str, list] = field(default_factory=dict)  # engine -> what it flew on past (afrc past the TP's latitude limit)
    differences: dict[str, pd.DataFrame] = field(default_factory=dict)  # "a-b" -> a - b
    model_engine: str | None = None  # the trajectory the model differences are evaluated along
    model: pd.DataFrame | None = None  # same-point model differences
    metrics: dict = field(default_factory=dict)  # "a-b" -> quantity -> {max, t_max, final, rms}
    model_metrics: dict = field(default_factory=dict)
    identity: list[dict] | None = None  # the t = 0 identity rows, when afrc and jsbsim flew
    checks: list[tolerances.Check] = field(default_factory=list)  # the case's tolerances judged
    checks_error: str | None = None  # a tolerance on a pair that did not fly
    provenance: dict = field(default_factory=dict)
    error: str | None = None  # unusable input
    seconds: float = 0.0  # wall time of the whole case
    extra: object = None  # what a sink computed beside the flight (fly_cases `then`)

    @property
    def name(self) -> str:
        return self.case.name if self.case is not None else (self.case_name or Path(self.path).stem)

    @property
    def flown(self) -> bool:
        return self.error is None

    @property
    def failure(self) -> str | None:
        """Why the case cannot be judged: unusable input, or the engines
        (or the worker) that failed."""
        if self.error:
            return self.error
        if self.failures:
            return "; ".join(f"{n}: {e}" for n, e in self.failures.items())
        return None

    def pair_differences(self) -> dict[str, pd.DataFrame]:
        """The differences of the engine pairs, without those against the
        case's band or its members (the band's own tables and plots show
        them): what a run prints, the report plots and the summary names."""
        band = (*self.case.band.members, self.case.band.name) if self.case is not None and self.case.band is not None else ()
        return {p: d for p, d in self.differences.items() if p.partition("-")[2] not in band}

    def engine_status(self) -> dict[str, dict]:
        """Each engine asked for: {"status": "ok"} or {"status": "failed", "error": ...}."""
        return {e: {"status": "failed", "error": self.failures[e]} if e in self.failures else {"status": "ok"} for e in self.engines}

    def metrics_json(self) -> dict:
        """metrics.json: each engine's status, the pairs' and the model
        differences' metrics and the identity rows."""
        out = {"case": self.name, "engines": self.engine_status(), "metric_definitions": METRIC_DEFINITIONS, "pairs": {}, "model": {}}
        if self.warnings:
            out["warnings"] = self.warnings
        if self.model is not None:
            out.update(model_engine=self.model_engine, model=self.model_metrics, pairs=self.metrics)
        if self.recordings:
            out["recorded"] = {n: {"label": r.label, "path": r.path, "time": r.time_note, "columns": [c for c in r.frame.columns if c != "time"],
                                   "ignored": list(r.ignored), "resolution": r.resolution} for n, r in self.recordings.items()}
        if self.band is not None:
            out["band"] = {"name": self.case.band.name, "label": self.case.band.label, "members": list(self.case.band.members)}
        if self.identity is not None:
            out["identity"] = self.identity
        if self.case is not None and self.case.trim is not None and self.case.trim.solved:
            out["trim"] = trim_json(self.case.trim)
        out["provenance"] = self.provenance
        return out


def load(path, engines=None) -> tuple[Case, Vehicle, list[str]]:
    """The case, its vehicle and the engines to fly (`engines`: names, or
    None for the case's own); BadInput on any problem."""
    try:
        case = path if isinstance(path, Case) else load_case(Path(path))
        tolerances.check_quantities(case)
        vehicle = vehicle_for(case)
        if case.trim is not None and not case.trim.solved:
            case = trimmed(case, vehicle)
        play_recorded(case)
    except (CaseError, VehicleError, recorded_engines.RecordedError) as exc:
        raise BadInput(str(exc)) from None
    if engines is None:
        return case, vehicle, list(case.engines)
    names = list(engines)
    try:
        check_engines(names)
    except ValueError as exc:
        raise BadInput(str(exc)) from None
    attitude = [e for e in names if e not in POINT_MASS_ENGINES]
    if case.point_mass is not None and attitude:
        raise BadInput(f"--engines: {case.path} prescribes the attitude of a point mass ([point_mass]), which only "
                       f"{' and '.join(POINT_MASS_ENGINES)} fly; {', '.join(attitude)} cannot")
    return case, vehicle, names


def fly(case: Case, vehicle: Vehicle, names, on_engine=None, on_rows=None, result: Result | None = None, overlap: bool = True) -> Result:
    """Fly `names` into `result` (a new one by default); one engine failing
    does not stop the others.  `on_engine(name, frame_or_None, timing,
    error_or_None)` reports progress; `on_rows(name, first_index, rows)`
    receives an engine's output rows while it flies, where it can.  With
    `overlap` an engine in a child process (JSBSim) flies while the others
    do; without, each flies alone (harness bench's timings)."""
    result = result or Result(str(case.path), case, tuple(names))
    if case.recorded and not result.recordings:  # the recorded engines "fly" first: their files are read
        played = play_recorded(case)
        result.recordings = {n: rec for n, (rec, _) in played.items()}
        result.recorded = {n: frame for n, (_, frame) in played.items()}
    for name in names if overlap else ():  # an engine in a child process flies while the others do (JSBSim: 0.3 s to start, then its flight)
        try:
            ENGINES[name].start(case)
        except Exception:  # its fly() below says what went wrong
            interrupts.check()
    for name in names:
        timing = Timing()
        if on_engine:
            on_engine(name, None, None, None)
        try:
            rows_of = (lambda first, rows, name=name: on_rows(name, first, rows)) if on_rows else None
            frame = ENGINES[name].fly(case, vehicle, timing, on_rows=rows_of)
        except Exception as exc:  # an engine's failure is reported, not raised
            interrupts.check()  # unless an interrupt, swallowed on its way, made it fail
            result.failures[name] = f"{type(exc).__name__}: {exc}"
            if on_engine:
                on_engine(name, None, timing, result.failures[name])
            continue
        interrupts.check()
        if frame.attrs.get("warnings"):
            result.warnings[name] = list(frame.attrs["warnings"])
        frame = with_entry_columns(frame, case, vehicle.mass_slug)
        result.frames[name] = frame
        result.timings[name] = timing
        if on_engine:
            on_engine(name, frame, timing, None)
    return result


def compare_flown(result: Result, vehicle: Vehicle) -> Result:
    """The pairs' differences and metrics, the model differences along one
    trajectory (harness.engines.model_engine), the identity check and the
    tolerances, from the trajectories in `result`."""
    case, frames = result.case, result.frames
    if not frames:
        return result
    result.differences = {f"{a}-{b}": compare.trajectory_differences(frames[a], frames[b], case.planet) for a, b in pairs(frames)}
    for r, recorded in result.recorded.items():
        for a in frames:
            result.differences[f"{a}-{r}"] = compare.trajectory_differences(frames[a], recorded, case.planet)
    result.metrics = {p: compare.metrics(d) for p, d in result.differences.items()}
    if case.band is not None:
        members = case.band.members
        result.band = bands.band_frame(result.recorded, members)
        floor = bands.floors(result.recorded, {m: result.recordings[m].resolution for m in members}, members, case.planet)
        for a in frames:
            pair = f"{a}-{case.band.name}"
            result.differences[pair], result.metrics[pair] = bands.against({m: result.differences[f"{a}-{m}"] for m in members}, result.band, floor)
    result.model_engine = model_engine(frames)
    result.model = compare.model_differences(frames[result.model_engine], case.planet)
    result.model_metrics = compare.metrics(result.model)
    a, j = IDENTITY_PAIR
    if a in frames and j in frames:
        result.identity = identity.check(case, vehicle, frames[a], frames[j])
    try:
        result.checks = tolerances.judge(case, result.metrics, flown=result.engines)
    except KeyError as exc:  # a tolerance on a pair that did not fly
        result.checks, result.checks_error = [], f"a tolerance names pair or quantity {exc} that this run has not got"
    return result


def fly_case(case, engines=None, on_engine=None, on_rows=None) -> Result:
    """Load (a path or a Case), fly and compare one case.  Unusable input
    gives a result with `error` set, never an exception."""
    t0 = time.perf_counter()
    path = str(case.path if isinstance(case, Case) else case)
    try:
        case, vehicle, names = load(case, engines)
        unknown = [t.quantity for t in case.tolerances if t.quantity not in compare.DIFFERENCE_QUANTITIES]
        if unknown:
            raise BadInput(f"{path}: tolerances: unknown quantity {', '.join(unknown)} (known: {', '.join(compare.DIFFERENCE_QUANTITIES)})")
    except BadInput as exc:
        return Result(path, error=str(exc), seconds=time.perf_counter() - t0)
    result = fly_loaded(case, vehicle, names, on_engine, on_rows)
    result.seconds = time.perf_counter() - t0
    return result


def fly_loaded(case: Case, vehicle: Vehicle, names, on_engine=None, on_rows=None) -> Result:
    """Fly and compare a case already loaded (harness.pipeline.load)."""
    result = Result(str(case.path), case, tuple(names), provenance=provenance(case))
    fly(case, vehicle, names, on_engine, on_rows, result)
    return compare_flown(result, vehicle)


def provenance(case: Case) -> dict[str, str]:
    """File hashes, package versions and the git revision, for the record."""
    props = {"case": case.name}
    for label, path in (("case_file", case.path), ("aircraft_file", case.vehicle_xml)):
        # a case made in memory (a sweep's run, harness.dispersion) has no file until it is written
        props[f"{label}_sha256"] = hashlib.sha256(Path(path).read_bytes()).hexdigest() if Path(path).is_file() else "no file"
        props[label] = str(Path(path).resolve())  # the same provenance from any working folder
    for package in ("harness", "jsbsim", "numpy", "pandas", "scipy", "rerun-sdk"):
        try:
            props[f"version_{package}"] = metadata.version(package)
        except metadata.PackageNotFoundError:
            props[f"version_{package}"] = "not installed"
    try:
        rev = subprocess.run(["git", "rev-parse", "HEAD"], cwd=case.root, capture_output=True, text=True, timeout=10)
        props["git_revision"] = rev.stdout.strip() if rev.returncode == 0 else "unknown"
    except (OSError, subprocess.TimeoutExpired):
        props["git_revision"] = "unknown"
    props["python"] = sys.version.split()[0]
    return props


# --------------------------------------------------------------------------
# Many cases


class WallTimeExceeded(BaseException):
    """A case past its wall_time_limit_s: a BaseException, so that no
    engine's `except Exception` takes it for that engine's failure."""


def _over_time(signum, frame):
    # Raised in whatever runs; where that swallows it (a ctypes callback of
    # numba's compiler prints "Exception ignored"), the timer rings again.
    signal.setitimer(signal.ITIMER_REAL, 0.5)
    raise WallTimeExceeded


def _fly_in_worker(path: str, then=None, keep_frames: bool = True, engines=None) -> Result:
    try:
        loaded = load_case(Path(path))
        limit_s, name = loaded.wall_time_limit_s, loaded.name
    except CaseError:
        limit_s, name = None, ""  # fly_case reports it
    if limit_s is not None:
        previous = signal.signal(signal.SIGALRM, _over_time)
        signal.setitimer(signal.ITIMER_REAL, limit_s)
    try:
        result = fly_case(path, engines)
    except WallTimeExceeded:
        return Result(path, case_name=name, failures={"case": f"exceeded its wall-time limit of {limit_s:g} s (wall_time_limit_s)"}, seconds=limit_s)
    finally:
        if limit_s is not None:
            signal.setitimer(signal.ITIMER_REAL, 0.0)
            signal.signal(signal.SIGALRM, previous)
    if then is not None and result.flown:
        result.extra = then(result)
    if not keep_frames:  # what the caller does not need does not cross the process boundary
        result.frames, result.differences, result.model, result.recorded, result.band = {}, {}, None, {}, None
    return result


def _worker_init(parent: int) -> None:
    """A worker leaves Ctrl-C to the parent (it reaches the whole process
    group), dies of the SIGTERM the parent stops it with (not the parent's
    inherited handler, under which a worker blocked on its queue outlived
    an interrupted gate), and dies with the parent however it dies."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    die_with_parent(parent)


@contextmanager
def worker_pool(workers: int):
    """A ProcessPoolExecutor whose workers leave Ctrl-C to the parent and
    are stopped, not waited for, when the parent is interrupted (a
    flight in progress would hold the exit up for its whole length)."""
    pool = ProcessPoolExecutor(max_workers=workers, initializer=_worker_init, initargs=(os.getpid(),))
    try:
        yield pool
    except BaseException:
        for process in list((pool._processes or {}).values()):  # the executor has no public way to stop them
            process.terminate()
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown()


def fly_cases(paths, workers: int | None = None, progress=None, then=None, keep_frames: bool = True, engines=None) -> list[Result]:
    """fly_case for every path (with `engines`, or each case's own) in
    parallel processes, results in the given order; a case still flying
    after its wall_time_limit_s fails with that message.  `then(result)` (a module-level function) runs in the worker
    after a case has flown and its return value is the result's `extra`
    (a report's plots are drawn there, in parallel); without `keep_frames`
    the trajectories and differences stay in the worker.  A worker that
    dies (JSBSim aborting the process) fails its case, and the others still
    run.  `progress(done, total, result)` after each case."""
    workers = min(workers or os.cpu_count() or 1, len(paths)) or 1  # never more processes than cases
    results = {}
    with worker_pool(workers) as pool:
        futures = {pool.submit(_fly_in_worker, p, then, keep_frames, engines): k for k, p in enumerate(paths)}
        for future in as_completed(futures):
            k = futures[future]
            try:
                results[k] = future.result()
            except Exception as exc:  # a worker that died
                results[k] = Result(paths[k], failures={"worker": f"{type(exc).__name__}: {exc}"})
            if progress:
                progress(len(results), len(paths), results[k])
    return [results[k] for k in range(len(paths))]
