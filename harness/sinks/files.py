"""The files of a run: each engine's trajectory (`<engine>.parquet`), each
recorded engine's at the output times (`recorded_<name>.parquet`) and the
band of them (`band.parquet`), the pairs' differences (`diff.parquet`), the
same-point model differences (`model_diff.parquet`), `metrics.json` and the
Rerun recording (`run.rrd`), each written atomically (a failure never
leaves a partial file)."""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

from harness import compare
from harness.engines import ENGINES

# Every file a run may write into its folder (and RECORDED_FILES).
OUTPUT_FILES = (*(f"{e}.parquet" for e in ENGINES), "band.parquet", "diff.parquet", "model_diff.parquet", "metrics.json", "run.rrd")
RECORDED_FILES = "recorded_*.parquet"


def write_outputs(result, out: Path, recording: bool = True) -> list[str]:
    """A result's trajectories, diff.parquet, model_diff.parquet,
    metrics.json and run.rrd into `out`; the names written, in order.  A
    file an earlier run left there that this one does not write (an engine
    not flown now, run.rrd with recording off) is removed, so the folder
    never mixes two runs."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    for name in OUTPUT_FILES:
        (out / name).unlink(missing_ok=True)
    for stale in out.glob(RECORDED_FILES):
        stale.unlink(missing_ok=True)
    files = []

    def written(name):
        files.append(name)
        return out / name

    for name, frame in result.frames.items():
        write_parquet(frame, written(f"{name}.parquet"))
    for name, frame in result.recorded.items():
        write_parquet(frame, written(f"recorded_{name}.parquet"))
    if result.band is not None:
        write_parquet(result.band, written("band.parquet"))
    if result.differences:
        write_parquet(compare.wide(result.differences), written("diff.parquet"))
    if result.model is not None:
        write_parquet(result.model, written("model_diff.parquet"))
    write_json(result.metrics_json(), written("metrics.json"))
    if recording and result.frames:
        from harness.sinks.recording import write_recording  # rerun is imported only when a recording is asked

        write_recording(written("run.rrd"), result)
    return files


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


def write_parquet(frame, path: Path) -> None:
    """A DataFrame as parquet, atomically."""
    atomic_write(path, lambda tmp: frame.to_parquet(tmp, index=False))
