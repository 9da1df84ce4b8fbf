"""One case run: the engines fly, then the sinks write (trajectories,
differences, metrics, the Rerun recording) and the t = 0 identity check
judges.  The command line (harness.cli) prints; this module computes."""

from __future__ import annotations

import hashlib
import subprocess
import sys
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path

from harness import compare, identity
from harness.case import Case
from harness.engines import ENGINES
from harness.flight import Timing
from harness.trajectory import with_entry_columns, write_json, write_parquet


@dataclass
class Flown:
    """The engines' trajectories and costs, and the failures."""

    frames: dict = field(default_factory=dict)
    timings: dict = field(default_factory=dict)
    failures: dict = field(default_factory=dict)


def fly(case: Case, vehicle, names, on_engine=None, on_rows=None) -> Flown:
    """Fly `names`; one engine failing does not stop the others.
    `on_engine(name, frame_or_None, timing, error_or_None)` reports progress;
    `on_rows(name, first_index, rows)` receives an engine's output rows
    while it flies (harness.flight.RowStream), where the engine can."""
    flown = Flown()
    for name in names:
        timing = Timing()
        if on_engine:
            on_engine(name, None, None, None)
        try:
            rows_of = (lambda first, rows, name=name: on_rows(name, first, rows)) if on_rows else None
            frame = ENGINES[name](case, vehicle, timing, on_rows=rows_of)
        except Exception as exc:  # an engine's failure is reported, not raised
            flown.failures[name] = f"{type(exc).__name__}: {exc}"
            if on_engine:
                on_engine(name, None, timing, flown.failures[name])
            continue
        frame = with_entry_columns(frame, case, vehicle.mass_slug)
        flown.frames[name] = frame
        flown.timings[name] = timing
        if on_engine:
            on_engine(name, frame, timing, None)
    return flown


def provenance(case: Case) -> dict[str, str]:
    """File hashes, package versions and the git revision, for the record."""
    props = {"case": case.name}
    for label, path in (("case_file", case.path), ("aircraft_file", case.vehicle_xml)):
        props[f"{label}_sha256"] = hashlib.sha256(Path(path).read_bytes()).hexdigest()
        props[label] = str(path)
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


@dataclass
class Written:
    differences: dict
    model: object
    metrics: dict
    identity_rows: list | None
    files: list = field(default_factory=list)  # the names written, in order


# Every file a run may write into its folder.
OUTPUT_FILES = (*(f"{e}.parquet" for e in ENGINES), "diff.parquet", "model_diff.parquet", "metrics.json", "run.rrd")


def write_outputs(case: Case, vehicle, frames: dict, out: Path, recording: bool = True) -> Written:
    """Trajectories, diff.parquet, model_diff.parquet, metrics.json and
    run.rrd into `out`; the identity check when afrc and jsbsim both flew.
    A file an earlier run left there that this one does not write (an engine
    not flown now, run.rrd with recording off) is removed, so the folder
    never mixes two runs."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    for name in OUTPUT_FILES:
        (out / name).unlink(missing_ok=True)
    files = []

    def written(name):
        files.append(name)
        return out / name

    for name, frame in frames.items():
        write_parquet(frame, written(f"{name}.parquet"))
    differences = {}
    model = None
    result = {"case": case.name, "pairs": {}, "model": {}}
    if frames:
        pairs = compare.pairs_for(list(frames))
        differences = {f"{a}-{b}": compare.trajectory_differences(frames[a], frames[b], case.planet) for a, b in pairs}
        if differences:
            write_parquet(compare.wide(differences), written("diff.parquet"))
        first = "afrc" if "afrc" in frames else next(iter(frames))
        model = compare.model_differences(frames[first], case.planet)
        write_parquet(model, written("model_diff.parquet"))
        result = {"case": case.name, "model_engine": first, "model": compare.metrics(model), "pairs": {p: compare.metrics(f) for p, f in differences.items()}}
    rows = identity.check(case, vehicle, frames["afrc"], frames["jsbsim"]) if "afrc" in frames and "jsbsim" in frames else None
    if rows is not None:
        result["identity"] = rows
    write_json(result, written("metrics.json"))
    if recording and frames:
        from harness.recording import write_recording

        write_recording(written("run.rrd"), case, frames, differences, model, provenance(case))
    return Written(differences, model, result, rows, files)
