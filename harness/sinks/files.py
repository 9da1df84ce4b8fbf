"""The files of a run: each engine's trajectory (`<engine>.parquet`), each
recorded engine's at the output times (`recorded_<name>.parquet`) and the
band of them (`band.parquet`), the pairs' differences (`diff.parquet`), the
same-point model differences (`model_diff.parquet`), `metrics.json` and the
Rerun recording (`run.rrd`), each written atomically (a failure never
leaves a partial file), and last `manifest.json`: what was asked, each
engine's status, every file written with its sha256, the exit status.  A
folder without a complete manifest is a run that did not finish (killed,
interrupted, or still writing); `read_manifest` refuses it.  A run holds
the folder's lock file (`lock_folder`) from before it flies until its
manifest is written, so two runs into one folder never mix.
"""

from __future__ import annotations

import errno
import fcntl
import hashlib
import json
import os
import tempfile
from datetime import datetime, timezone
from pathlib import Path

from harness import compare
from harness.engines import ENGINES

# Every file a run may write into its folder (and RECORDED_FILES).
MANIFEST = "manifest.json"
LOCK = ".harness.lock"
OUTPUT_FILES = (*(f"{e}.parquet" for e in ENGINES), *(f"{e}.csv" for e in ENGINES), "band.parquet", "diff.parquet", "model_diff.parquet", "metrics.json", "run.rrd", MANIFEST)
RECORDED_FILES = "recorded_*.parquet"


RUN, BASELINES, REPORT, SWEEP = "harness run", "harness gate baselines", "harness report", "harness sweep"  # what a manifest says its folder holds (a report writes none)


MAX_JSON_BYTES = 16 << 20  # a manifest or baseline: a few kB (metrics.json of a NESC case: 40 kB)


def read_small_json(path: Path):
    """A harness JSON file (a manifest, a baseline), ValueError for anything
    that is none: not a regular file (a link to /dev/zero read without
    end), over MAX_JSON_BYTES, not UTF-8, not JSON, nested past Python's
    recursion limit.  FileNotFoundError when it is not there."""
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(path)
    if not path.is_file():
        raise ValueError("not a regular file")
    if path.stat().st_size > MAX_JSON_BYTES:
        raise ValueError(f"{path.stat().st_size} bytes, over {MAX_JSON_BYTES}")
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise ValueError("not UTF-8 text") from None
    except RecursionError:
        raise ValueError("nested too deeply") from None


def foreign_folder(folder: Path, what: str) -> str | None:
    """Why `folder` cannot take `what`: its manifest says it holds
    something else (a run's outputs, a gate's baselines), or None."""
    try:
        held = read_small_json(Path(folder) / MANIFEST).get("what")
    except (OSError, ValueError, AttributeError):
        return None  # no manifest (or none of ours): nothing there to overwrite by mistake
    if held and held != what:
        return f"{folder} holds a {held.removeprefix('harness ')} folder ({MANIFEST}), not a {what.removeprefix('harness ')} one: choose another folder"
    return None


class FolderBusy(RuntimeError):
    """Another harness process holds the folder's lock."""


class IncompleteFolder(ValueError):
    """A folder whose manifest is missing, unfinished or contradicted by
    its files, in one line naming the folder."""


class lock_folder:
    """An exclusive lock on `folder` (a POSIX record lock on its LOCK file,
    which holds the holder's pid and command), taken at once or FolderBusy;
    released on exit and by the kernel when the process dies, however it
    dies.  Not flock: its lock belongs to the open file, which every forked
    worker of a gate or report shares, so a worker that outlived an
    interrupted parent kept the folder locked."""

    def __init__(self, folder: Path, what: str = "run"):
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        self._fd = os.open(folder / LOCK, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.lockf(self._fd, fcntl.LOCK_EX | fcntl.LOCK_NB)  # a POSIX lock: a forked worker does not inherit it
        except OSError as exc:
            if exc.errno not in (errno.EACCES, errno.EAGAIN):
                os.close(self._fd)
                raise
            pid, _, command = os.read(self._fd, 64).decode(errors="replace").strip().partition(" ")
            os.close(self._fd)
            raise FolderBusy(f"{folder}: another harness {command or 'command'} (pid {pid or '?'}) is writing there; "
                             "wait for it to finish or choose another folder") from None
        os.ftruncate(self._fd, 0)
        os.write(self._fd, f"{os.getpid()} {what}\n".encode())

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        os.close(self._fd)  # releases the lock; the file stays (removing it would race a waiting opener)


def write_outputs(result, out: Path, recording: bool = True, csv: bool = False) -> list[str]:
    """A result's trajectories, diff.parquet, model_diff.parquet,
    metrics.json and run.rrd into `out` (with `csv`, each flown engine's
    trajectory also as <engine>.csv, the parquet's columns and numbers to
    17 significant digits: every double read back as written); the names
    written, in order.  Every parquet file carries the run's provenance in
    its schema metadata (key "harness", JSON: `read_provenance`).  A
    file an earlier run left there that this one does not write (an engine
    not flown now, run.rrd with recording off) is removed, so the folder
    never mixes two runs."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / MANIFEST).unlink(missing_ok=True)  # first: from here until the new one, the folder is marked unfinished
    for name in OUTPUT_FILES:
        (out / name).unlink(missing_ok=True)
    for stale in out.glob(RECORDED_FILES):
        stale.unlink(missing_ok=True)
    files = []

    def written(name):
        files.append(name)
        return out / name

    provenance = result.provenance
    for name, frame in result.frames.items():
        write_parquet(frame, written(f"{name}.parquet"), provenance)
        if csv:
            atomic_write(written(f"{name}.csv"), lambda tmp, frame=frame: frame.to_csv(tmp, index=False, float_format="%.17g"))
    for name, frame in result.recorded.items():
        write_parquet(frame, written(f"recorded_{name}.parquet"), provenance)
    if result.band is not None:
        write_parquet(result.band, written("band.parquet"), provenance)
    if result.differences:
        write_parquet(compare.wide(result.differences), written("diff.parquet"), provenance)
    if result.model is not None:
        write_parquet(result.model, written("model_diff.parquet"), provenance)
    write_json(result.metrics_json(), written("metrics.json"))
    if recording and result.frames:
        from harness.sinks.recording import write_recording  # rerun is imported only when a recording is asked

        write_recording(written("run.rrd"), result, explanation_document(result, out))
    return files


EXPLAIN_FOLDER = "explain"  # harness explain's default output inside a run's folder (out/<case>/explain)


def explanation_document(result, out: Path) -> str | None:
    """The document (markdown, harness.sinks.explanation.markdown) of the
    explanation `harness explain` left in out/explain/ for this very case
    file (its sha256 matches the run's), for the recording's "explain" tab;
    None where there is none, or it explains another version of the case,
    or it cannot be read or make its document."""
    path = Path(out) / EXPLAIN_FOLDER / "explain.json"
    if not path.is_file():
        return None
    try:
        explanation = read_small_json(path)
    except (OSError, ValueError):
        return None
    if not isinstance(explanation, dict) or explanation.get("case_sha256") != result.provenance.get("case_file_sha256"):
        return None
    from harness.sinks.explanation import markdown

    try:
        document = markdown(explanation, {})
        document.encode("utf-8")  # lone surrogates: JSON holds them, Rerun cannot store them
    except (KeyError, TypeError, ValueError, AttributeError, IndexError, ArithmeticError):  # ArithmeticError: a 400-digit number
        return None
    return document


def write_manifest(out: Path, result, files, asked: dict, exit_status: int) -> None:
    """A run's manifest.json, its last file: the provenance, what was
    asked, each engine's status and error, every file with bytes and
    sha256, and the exit status the command returns."""
    write_folder_manifest(out, files, what=RUN, case=result.name, provenance=result.provenance, asked=asked,
                          engines=result.engine_status(), exit_status=exit_status)


def write_folder_manifest(folder: Path, files, **fields) -> None:
    """manifest.json in `folder`: `fields`, the finishing time, and every
    one of `files` (names in the folder) with its bytes and sha256."""
    folder = Path(folder)
    write_json({**fields, "finished_utc": datetime.now(timezone.utc).isoformat(timespec="seconds"),
                "files": {name: {"bytes": (folder / name).stat().st_size, "sha256": sha256(folder / name)} for name in files},
                "complete": True}, folder / MANIFEST)


def read_manifest(folder: Path, make_again: str) -> dict:
    """A finished folder's manifest, every file it lists present with its
    sha256; IncompleteFolder (saying how to `make_again`) otherwise."""
    folder = Path(folder)
    path = folder / MANIFEST
    try:
        data = read_small_json(path)
    except FileNotFoundError:
        raise IncompleteFolder(f"{folder}: no {MANIFEST}: the harness did not finish writing it (killed or interrupted), or did not write it; {make_again}") from None
    except (OSError, ValueError) as exc:
        raise IncompleteFolder(f"{path}: not a manifest: {exc}; {make_again}") from None
    files = data.get("files") if isinstance(data, dict) else None
    if not isinstance(files, dict) or data.get("complete") is not True or not all(isinstance(f, dict) and isinstance(f.get("sha256"), str) for f in files.values()):
        raise IncompleteFolder(f"{path}: not a complete manifest; {make_again}")
    for name, entry in files.items():
        if Path(name).name != name:
            raise IncompleteFolder(f"{path}: lists {name!r}, which is not a file of the folder; {make_again}")
        if not (folder / name).is_file():
            raise IncompleteFolder(f"{folder / name}: listed in {MANIFEST} but missing; {make_again}")
        if sha256(folder / name) != entry["sha256"]:
            raise IncompleteFolder(f"{folder / name}: changed since the harness wrote it (its sha256 is not the manifest's); {make_again}")
    return data


def sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def atomic_write(path: Path, write) -> None:
    """Write through `write(tmp_path)` to a temporary file in the same folder,
    then rename it over `path`, so a failure never leaves a partial file."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        write(tmp)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes it private; give it a normal file's mode
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_json(data, path: Path) -> None:
    """JSON, atomically."""
    atomic_write(path, lambda tmp: Path(tmp).write_text(json.dumps(data, indent=1, allow_nan=True) + "\n"))


PROVENANCE_KEY = b"harness"


def write_parquet(frame, path: Path, provenance: dict | None = None) -> None:
    """A DataFrame as parquet, atomically; `provenance` (file hashes,
    versions, git revision: harness.pipeline.provenance) in the schema
    metadata beside pandas' own, so a file carries where it came from."""
    if provenance is None:
        atomic_write(path, lambda tmp: frame.to_parquet(tmp, index=False))
        return
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = pa.Table.from_pandas(frame, preserve_index=False)
    table = table.replace_schema_metadata({**(table.schema.metadata or {}), PROVENANCE_KEY: json.dumps(provenance, sort_keys=True).encode()})
    atomic_write(path, lambda tmp: pq.write_table(table, tmp))


def read_provenance(path) -> dict:
    """The provenance a parquet file of a run carries ({} if none)."""
    import pyarrow.parquet as pq

    raw = (pq.read_schema(path).metadata or {}).get(PROVENANCE_KEY)
    try:
        provenance = json.loads(raw) if raw else {}
    except (ValueError, RecursionError):  # not JSON, not UTF-8, nested without end: no provenance the harness wrote
        return {}
    return provenance if isinstance(provenance, dict) else {}
