"""A dispersion sweep on Dask: run k of a case with [[dispersions]]
(harness.dispersion) flown through the pipeline on a `dask.distributed`
cluster, one row a run.

    from harness.sweep import sweep
    done = sweep("cases/sweeps/nesc_atmos_09_dispersed.toml", "out/sweep", runs=100)
    done.runs                                   # pandas, one row a run (read_runs)

With no scheduler address, a LocalCluster of worker processes on this
machine (one thread each: a worker flies one run at a time, its JSBSim
child beside it); with one (`tcp://host:8786`, a `dask scheduler` and its
`dask worker`s), that cluster, whose workers must see the case file and
its project folder at the same paths.  A worker keeps its imports, numba's
compiled code, the case read once, the vehicles it has read and one
JSBSim child (harness.engines.jsbsim) from run to run.

The folder holds `sweep.json` (what was asked: the case file's text and
hash, seed, engines; a resumed sweep must ask the same), `parts/` (the
finished runs, a parquet file every few seconds: what an interrupted sweep
keeps, and what `resume` skips), `runs.parquet` (every finished run, in
run order) and `summary.json` (percentiles of every pair's differences,
the inputs that drive them, the worst runs).

A run's row: `run`, `in.<field>` (its draws), `status` ("ok" or "failed")
and `error`, `<engine>.status` and `<engine>.error`, `<pair>.<quantity>.
<metric>` (harness.compare.metrics: max, t_max, final, rms) for every pair
of flown engines and `model.<quantity>.<metric>` for the same-point model
differences, `identity.passed`, `wall_s`, `worker`, `attempts`.  A run
whose engine fails, or whose draws make no valid case, is a failed row and
the sweep goes on; a run whose worker dies (the process, not an engine)
is flown once more on another, and failed if that one dies too.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import socket
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from harness import pipeline
from harness.case import CaseError
from harness.dispersion import DispersedCase
from harness.vehicle import VehicleError

SPEC_FILE = "sweep.json"
PARTS = "parts"
RUNS_FILE = "runs.parquet"
SUMMARY_FILE = "summary.json"
FLUSH_S = 2.0  # a part at least this often while runs finish: what an interruption can lose
PERCENTILES = (50.0, 90.0, 99.0)


class SweepError(ValueError):
    """Unusable input: the case, the engines, the folder, the scheduler."""


# --------------------------------------------------------------------------
# In a worker


_WORKER: dict = {}  # per process: the case read once, the vehicles read


def _dispersed(spec: dict) -> DispersedCase:
    key = (spec["case_path"], spec["case_sha256"])
    if _WORKER.get("key") != key:
        dc = DispersedCase(spec["case_path"], Path(spec["root"]))
        _WORKER.clear()
        _WORKER.update(key=key, case=dc, vehicles={})
    return _WORKER["case"]


def _vehicle(case):
    """The run's vehicle, read once per aircraft file, inputs and mass."""
    from harness.vehicle.loader import vehicle_for

    key = (str(case.vehicle_xml), tuple(s.property for s in case.inputs), case.vehicle_overrides)
    vehicles = _WORKER["vehicles"]
    if key not in vehicles:
        vehicles[key] = vehicle_for(case)
    return vehicles[key]


def fly_run(spec: dict, run: int) -> dict:
    """Run `run` of the sweep `spec` (sweep.json's contents), flown and
    compared: its row.  Never raises for the run's own failure."""
    t0 = time.perf_counter()
    dc = _dispersed(spec)
    row: dict = {"run": run, **{f"in.{k}": v for k, v in dc.draws(run, spec["seed"]).items()}}
    row.update(status="ok", error=None, worker=f"{socket.gethostname()}:{os.getpid()}")
    try:
        case = dc.run(run, spec["seed"])
        vehicle = _vehicle(case)
    except (CaseError, VehicleError) as exc:
        row.update(status="failed", error=str(exc), wall_s=time.perf_counter() - t0)
        return row
    result = pipeline.fly(case, vehicle, spec["engines"])
    pipeline.compare_flown(result, vehicle)
    for engine, status in result.engine_status().items():
        row[f"{engine}.status"] = status["status"]
        row[f"{engine}.error"] = status.get("error")
    if result.failures:
        row.update(status="failed", error="; ".join(f"{e}: {m}" for e, m in result.failures.items()))
    for prefix, metrics in result.metrics.items():
        for quantity, values in metrics.items():
            for metric, value in values.items():
                row[f"{prefix}.{quantity}.{metric}"] = value
    for quantity, values in (result.model_metrics or {}).items():
        for metric, value in values.items():
            row[f"model.{quantity}.{metric}"] = value
    if result.identity is not None:
        row["identity.passed"] = all(r["passed"] for r in result.identity)
    row["wall_s"] = time.perf_counter() - t0
    return row


# --------------------------------------------------------------------------
# The folder


def read_spec(folder) -> dict | None:
    path = Path(folder) / SPEC_FILE
    if not path.is_file():
        return None
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise SweepError(f"{path}: unreadable ({exc})") from None


def is_sweep(folder) -> bool:
    return (Path(folder) / SPEC_FILE).is_file()


def read_runs(folder) -> pd.DataFrame:
    """Every finished run of the sweep in `folder`, from its parts (the
    consolidated runs.parquet is the same table, written at the end), one
    row a run in run order (a run flown twice, by a resumed sweep racing
    an old part, counts once)."""
    parts = sorted((Path(folder) / PARTS).glob("part-*.parquet"))
    if not parts:
        return pd.DataFrame({"run": pd.Series(dtype="int64")})
    frame = pd.concat([pd.read_parquet(p) for p in parts], ignore_index=True, sort=False)
    return frame.drop_duplicates("run", keep="first").sort_values("run", kind="stable").reset_index(drop=True)


def _write_part(folder: Path, rows: list[dict]) -> None:
    parts = folder / PARTS
    taken = [int(p.stem.split("-")[1]) for p in parts.glob("part-*.parquet")]
    n = max(taken, default=-1) + 1
    tmp = parts / f".part-{n:06d}.tmp"
    pd.DataFrame(rows).to_parquet(tmp, index=False)
    os.replace(tmp, parts / f"part-{n:06d}.parquet")  # a part is whole or absent


def _spec(dc: DispersedCase, runs: int, seed: int, engines: list[str]) -> dict:
    text = dc.path.read_bytes()
    return {
        "case_path": str(dc.path.resolve()),
        "case_sha256": hashlib.sha256(text).hexdigest(),
        "case_text": text.decode("utf-8-sig"),
        "root": str(dc.case.root),
        "case": dc.case.name,
        "vehicle": dc.case.vehicle,
        "runs": runs,
        "seed": seed,
        "engines": list(engines),
        "fields": [d.field for d in dc.case.dispersions],
        "sweep": {"worst": dc.case.sweep.worst, "worst_quantity": dc.case.sweep.worst_quantity, "worst_metric": dc.case.sweep.worst_metric},
    }


def _same_sweep(old: dict, new: dict) -> str | None:
    """Why a resumed sweep is not the one in the folder, or None."""
    for key in ("case_sha256", "seed", "engines", "fields"):
        if old.get(key) != new[key]:
            return f"its {key} differs ({old.get(key)!r} in the folder, {new[key]!r} now)"
    return None


# --------------------------------------------------------------------------
# The cluster


def _client(scheduler: str | None, workers: int | None):
    """A dask.distributed client: of the cluster at `scheduler`, or of a new
    LocalCluster of `workers` processes (one thread each)."""
    import dask
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            return Client(scheduler, timeout="10s"), None
        except (OSError, TimeoutError) as exc:
            raise SweepError(f"--scheduler {scheduler}: no Dask scheduler answers ({exc})") from None
    # A worker that dies fails its task at once (KilledWorker); the sweep
    # flies that run once more itself, the same on any cluster.  A worker
    # holds one run at a time (worker-saturation 1.0 of its one thread; by
    # default it queues a second), so a death counts against the run that
    # killed it alone.
    dask.config.set({"distributed.scheduler.allowed-failures": 0, "distributed.scheduler.worker-saturation": 1.0})
    n = workers or os.cpu_count() or 1
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=40, worker_class="distributed.Nanny")
    return Client(cluster), cluster


@dataclass
class Done:
    """What a sweep did: the folder, its runs and summary, and what this
    call flew."""

    folder: Path
    runs: pd.DataFrame
    summary: dict
    flown: int = 0  # runs flown by this call (a resumed sweep skips the others)
    failed: int = 0
    seconds: float = 0.0
    workers: int = 0
    worst: dict = field(default_factory=dict)  # pair -> the worst runs, worst first


def sweep(path, out, runs: int | None = None, seed: int | None = None, engines=None, scheduler: str | None = None,
          workers: int | None = None, resume: bool = False, progress=None, task=None) -> Done:
    """Fly the sweep of the case at `path` into the folder `out` (see the
    module's docstring).  `progress(done, total, failed)` after each run;
    `task` replaces fly_run (the tests' worker that dies)."""
    t0 = time.perf_counter()
    try:
        dc = DispersedCase(path)
        _, _, names = pipeline.load(dc.case, engines)
    except (CaseError, VehicleError, ValueError) as exc:
        raise SweepError(str(exc)) from None
    runs = dc.case.sweep.runs if runs is None else runs
    seed = dc.case.sweep.seed if seed is None else seed
    if runs < 1 or seed < 0:
        raise SweepError(f"--runs {runs} --seed {seed}: at least one run, and a seed >= 0")
    spec = _spec(dc, runs, seed, names)
    folder = Path(out)
    old = read_spec(folder)
    if resume and old is not None:
        why = _same_sweep(old, spec)
        if why:
            raise SweepError(f"--resume: {folder} holds another sweep: {why}")
    elif (folder / PARTS).exists():
        for p in (*(folder / PARTS).glob("part-*.parquet"), *(folder / PARTS).glob(".part-*.tmp")):  # a new sweep replaces the old one's runs
            p.unlink()
    for name in (RUNS_FILE, SUMMARY_FILE):  # written anew at the end: until then none (a sweep that stops leaves its parts alone)
        (folder / name).unlink(missing_ok=True)
    (folder / PARTS).mkdir(parents=True, exist_ok=True)
    (folder / SPEC_FILE).write_text(json.dumps(spec, indent=1))
    done_runs = set(read_runs(folder)["run"].tolist()) if resume else set()
    todo = [k for k in range(runs) if k not in done_runs]

    client, cluster = _client(scheduler, workers)
    n_workers = len(client.scheduler_info().get("workers", {}))
    flown = failed = 0
    try:
        flown, failed = _fly_all(client, task or fly_run, spec, todo, folder, progress)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    frame = read_runs(folder)
    frame = frame[frame["run"] < runs].reset_index(drop=True)
    tmp = folder / f".{RUNS_FILE}.tmp"
    frame.to_parquet(tmp, index=False)
    os.replace(tmp, folder / RUNS_FILE)
    seconds = time.perf_counter() - t0
    summary = summarize(frame, spec)
    summary.update(wall_s=seconds, flown_now=flown, workers=n_workers, scheduler=scheduler or "LocalCluster",
                   runs_per_s=flown / seconds if seconds > 0 else None)
    (folder / SUMMARY_FILE).write_text(json.dumps(summary, indent=1, default=_json_default))
    return Done(folder, frame, summary, flown, failed, seconds, n_workers, summary["worst"])


def _fly_all(client, task, spec: dict, todo: list[int], folder: Path, progress) -> tuple[int, int]:
    from distributed import as_completed

    futures = {client.submit(task, spec, k, key=f"run-{spec['case_sha256'][:8]}-{spec['seed']}-{k}", pure=False): (k, 1) for k in todo}
    rows, last_flush, flown, failed = [], time.monotonic(), 0, 0
    pending = as_completed(futures)
    try:
        for future in pending:
            k, attempt = futures.pop(future)
            try:
                row = future.result()
            except Exception as exc:  # the worker died (KilledWorker), or the task could not run
                if attempt == 1:
                    retry = client.submit(task, spec, k, key=f"run-{spec['case_sha256'][:8]}-{spec['seed']}-{k}-retry", pure=False)
                    futures[retry] = (k, 2)
                    pending.add(retry)
                    continue
                row = {"run": k, "status": "failed", "error": f"the worker died twice ({type(exc).__name__}: {exc})"}
            row["attempts"] = attempt
            rows.append(row)
            flown += 1
            failed += row.get("status") != "ok"
            if progress:
                progress(flown, len(todo), failed)
            if time.monotonic() - last_flush > FLUSH_S:
                _write_part(folder, rows)
                rows, last_flush = [], time.monotonic()
    finally:
        if rows:  # what finished before an interruption is kept
            _write_part(folder, rows)
        for future in futures:
            future.cancel()
    return flown, failed


# --------------------------------------------------------------------------
# The summary


def _json_default(value):
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.floating,)):
        return None if not math.isfinite(value) else float(value)
    raise TypeError(f"not JSON: {value!r}")


def metric_columns(frame: pd.DataFrame, metric: str = "max") -> dict[str, list[str]]:
    """pair -> the quantities that have `<pair>.<quantity>.<metric>` columns."""
    out: dict[str, list[str]] = {}
    for column in frame.columns:
        parts = column.split(".")
        if len(parts) == 3 and parts[2] == metric and parts[0] not in ("in", "model") and "-" in parts[0]:
            out.setdefault(parts[0], []).append(parts[1])
    return out


def summarize(frame: pd.DataFrame, spec: dict) -> dict:
    """Per pair and quantity, the percentiles and max of the runs' metric
    (worst_metric of the sweep); per pair the rank correlation of the worst
    quantity with each input (the input that drives the disagreement), and
    the worst runs."""
    sw = spec["sweep"]
    metric, quantity = sw["worst_metric"], sw["worst_quantity"]
    ok = frame[frame["status"] == "ok"] if "status" in frame else frame
    inputs = [c for c in frame.columns if c.startswith("in.")]
    out = {"case": spec["case"], "runs": spec["runs"], "seed": spec["seed"], "engines": spec["engines"], "fields": spec["fields"],
           "finished": int(len(frame)), "ok": int(len(ok)), "failed": int(len(frame) - len(ok)), "metric": metric,
           "pairs": {}, "drivers": {}, "worst": {}, "worst_by": f"{quantity}.{metric}",
           "failures": {str(int(r.run)): r.error for r in frame[frame.get("status", "ok") != "ok"].itertuples()} if len(frame) else {}}
    for pair, quantities in metric_columns(ok, metric).items():
        table = {}
        for q in quantities:
            v = ok[f"{pair}.{q}.{metric}"].to_numpy(dtype=float)
            v = v[np.isfinite(v)]
            if not len(v):
                continue
            table[q] = {**{f"p{p:g}": float(np.percentile(v, p)) for p in PERCENTILES}, "max": float(v.max()),
                        "run_of_max": int(ok["run"].to_numpy()[np.nanargmax(ok[f"{pair}.{q}.{metric}"].to_numpy(dtype=float))])}
        out["pairs"][pair] = table
        column = f"{pair}.{quantity}.{metric}"
        if column not in ok or not len(ok):
            continue
        ranked = ok.sort_values(column, ascending=False, kind="stable")
        out["worst"][pair] = [int(r) for r in ranked["run"].head(sw["worst"])]
        drivers = {}
        for c in inputs:
            x, y = ok[c].to_numpy(dtype=float), ok[column].to_numpy(dtype=float)
            good = np.isfinite(x) & np.isfinite(y)
            if good.sum() >= 3 and np.ptp(x[good]) > 0 and np.ptp(y[good]) > 0:
                drivers[c[3:]] = float(pd.Series(x[good]).corr(pd.Series(y[good]), method="spearman"))
        out["drivers"][pair] = dict(sorted(drivers.items(), key=lambda kv: -abs(kv[1])))
    return out
