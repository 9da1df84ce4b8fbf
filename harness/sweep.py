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
differences, `identity.passed`, `<engine>.integration_s` (the seconds
of its integration, as `harness bench` counts them), `wall_s`, `worker`,
`attempts`.  A run
whose engine fails, or whose draws make no valid case, is a failed row and
the sweep goes on; a run whose worker dies (the process, not an engine)
is flown once more on another, and failed if that one dies too.
"""

from __future__ import annotations

import hashlib
import json
import logging
import math
import os
import signal
import socket
import time
import uuid
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from harness import pipeline
from harness.case import MAX_NAME_CHARS, CaseError
from harness.dispersion import DispersedCase, run_name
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
VEHICLES_KEPT = 8  # a sweep of the mass reads a vehicle a run (115 kB each): the last few are kept


def _dispersed(spec: dict) -> DispersedCase:
    """The sweep's case, from the text the sweep read (sweep.json), once a process."""
    key = (spec["case_path"], spec["case_sha256"])
    if _WORKER.get("key") != key:
        dc = DispersedCase(spec["case_path"], Path(spec["root"]), spec["case_text"])
        _WORKER.clear()
        _WORKER.update(key=key, case=dc, vehicles={})
    return _WORKER["case"]


def _vehicle(case):
    """The run's vehicle, read once per aircraft file, inputs and mass."""
    from harness.vehicle.loader import vehicle_for

    key = (str(case.vehicle_xml), tuple(s.property for s in case.inputs), case.vehicle_overrides)
    vehicles = _WORKER["vehicles"]
    if key not in vehicles:
        if len(vehicles) >= VEHICLES_KEPT:
            del vehicles[next(iter(vehicles))]
        vehicles[key] = vehicle_for(case)
    return vehicles[key]


def fly_run(spec: dict, run: int) -> dict:
    """Run `run` of the sweep `spec` (sweep.json's contents), flown and
    compared: its row.  Never raises for the run's own failure: an invalid
    draw, an engine's failure, anything else it raises is a failed row."""
    import warnings

    t0 = time.perf_counter()
    row: dict = {"run": run, "status": "ok", "error": None, "worker": f"{socket.gethostname()}:{os.getpid()}"}
    try:
        with warnings.catch_warnings():
            # numpy's overflow and invalid-value warnings are not for the
            # user: a state they make non-finite fails its engine, named
            warnings.simplefilter("ignore", RuntimeWarning)
            _fly_into(row, spec, run)
    except Exception as exc:
        row.update(status="failed", error=str(exc) if isinstance(exc, (CaseError, VehicleError)) else f"{type(exc).__name__}: {exc}")
    row["wall_s"] = time.perf_counter() - t0
    return row


def _fly_into(row: dict, spec: dict, run: int) -> None:
    from harness.compare import identity

    dc = _dispersed(spec)
    row.update({f"in.{k}": v for k, v in dc.draws(run, spec["seed"]).items()})
    case = dc.run(run, spec["seed"])
    vehicle = _vehicle(case)
    result = pipeline.fly(case, vehicle, spec["engines"])
    pipeline.compare_flown(result, vehicle)
    for engine, status in result.engine_status().items():
        row[f"{engine}.status"] = status["status"]
        row[f"{engine}.error"] = status.get("error")
    for engine, timing in result.timings.items():
        row[f"{engine}.integration_s"] = timing.cpu_seconds  # its CPU time: the sweep's own ideal (harness bench)
    if result.failures:
        row.update(status="failed", error=result.failure)
    for prefix, metrics in result.metrics.items():
        for quantity, values in metrics.items():
            for metric, value in values.items():
                row[f"{prefix}.{quantity}.{metric}"] = value
    for quantity, values in (result.model_metrics or {}).items():
        for metric, value in values.items():
            row[f"model.{quantity}.{metric}"] = value
    if result.identity is not None:
        bad = identity.failures(result.identity)  # the case's [identity] reasons honoured
        row["identity.passed"] = not bad
        if bad and row["status"] == "ok":  # harness run fails on it: so does the run
            row.update(status="failed", error=f"the t=0 identity check fails ({identity.describe(bad)})")


# --------------------------------------------------------------------------
# The folder


def read_spec(folder) -> dict | None:
    path = Path(folder) / SPEC_FILE
    if not path.is_file():
        return None
    try:
        spec = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise SweepError(f"{path}: unreadable ({exc})") from None
    missing = [k for k in SPEC_KEYS if not isinstance(spec, dict) or k not in spec]
    if missing:
        raise SweepError(f"{path}: not a sweep's record (no {', '.join(missing)})")
    return spec


def is_sweep(folder) -> bool:
    return (Path(folder) / SPEC_FILE).is_file()


def read_runs(folder) -> pd.DataFrame:
    """Every finished run of the sweep in `folder`, from its parts (the
    consolidated runs.parquet is the same table, written at the end), one
    row a run in run order (a run flown twice, by a resumed sweep racing
    an old part, counts once)."""
    parts = sorted((Path(folder) / PARTS).glob("part-*.parquet"))
    if not parts and (Path(folder) / RUNS_FILE).is_file():  # a finished sweep's folder handed on without its parts
        parts = [Path(folder) / RUNS_FILE]
    if not parts:
        return pd.DataFrame({"run": pd.Series(dtype="int64"), "status": pd.Series(dtype="object")})
    frames = []
    for p in parts:
        try:
            frames.append(pd.read_parquet(p))
        except Exception as exc:  # pyarrow's errors of a damaged file are of several kinds
            raise SweepError(f"{p}: not a readable part ({type(exc).__name__}: {exc}); remove it and --resume flies its runs again") from None
    frame = pd.concat(frames, ignore_index=True, sort=False)
    return frame.drop_duplicates("run", keep="first").sort_values("run", kind="stable").reset_index(drop=True)


def _write_part(folder: Path, rows: list[dict]) -> None:
    parts = folder / PARTS
    taken = [int(p.stem.split("-")[1]) for p in parts.glob("part-*.parquet")]
    n = max(taken, default=-1) + 1
    tmp = parts / f".part-{n:06d}.tmp"
    pd.DataFrame(rows).to_parquet(tmp, index=False)
    os.replace(tmp, parts / f"part-{n:06d}.parquet")  # a part is whole or absent


SPEC_KEYS = ("case_path", "case_sha256", "case_text", "root", "case", "runs", "seed", "engines", "fields", "sweep")


def _spec(dc: DispersedCase, runs: int, seed: int, engines: list[str]) -> dict:
    return {
        "case_path": str(dc.path.resolve()),
        "case_sha256": hashlib.sha256(dc.text.encode("utf-8")).hexdigest(),
        "case_text": dc.text,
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
        if workers is not None:
            raise SweepError("--workers: the cluster at --scheduler has its own workers (--workers sizes a LocalCluster)")
        try:
            return Client(scheduler, timeout="10s"), None
        except (OSError, TimeoutError, ValueError, TypeError) as exc:  # refused, no answer, not an address
            raise SweepError(f"--scheduler {scheduler}: no Dask scheduler answers there ({type(exc).__name__}: {exc})") from None
    # A worker that dies fails its task at once (KilledWorker); the sweep
    # flies that run once more itself, the same on any cluster.
    dask.config.set({"distributed.scheduler.allowed-failures": 0})
    n = workers or os.cpu_count() or 1
    # Its processes ignore Ctrl-C, which reaches the whole process group:
    # the sweep stops them (a worker's KeyboardInterrupt is a traceback on
    # the terminal).  An ignored signal stays ignored in the processes they
    # start in turn.
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0",
                               silence_logs=logging.CRITICAL, worker_class="distributed.Nanny")
    finally:
        signal.signal(signal.SIGINT, previous)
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
          workers: int | None = None, resume: bool = False, progress=None, task=None, prepare=None) -> Done:
    """Fly the sweep of the case at `path` into the folder `out` (see the
    module's docstring).  Everything is checked, and the cluster reached,
    before the folder changes; then `prepare()` (the command line removes
    what the sweep's sinks wrote there), the folder's own files.
    `progress(done, total, failed)` after each run; `task` replaces
    fly_run (the tests' worker that dies)."""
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
    if len(run_name(dc.case.name, runs - 1)) > MAX_NAME_CHARS:
        raise SweepError(f"{path}: case.name: its runs' names ({run_name(dc.case.name, runs - 1)}) are over the limit of {MAX_NAME_CHARS} characters")
    spec = _spec(dc, runs, seed, names)
    folder = Path(out)
    old = read_spec(folder)
    if resume and old is not None:
        why = _same_sweep(old, spec)
        if why:
            raise SweepError(f"--resume: {folder} holds another sweep: {why}")
    done_runs = set(read_runs(folder)["run"].tolist()) if resume else set()
    todo = [k for k in range(runs) if k not in done_runs]

    client, cluster = _client(scheduler, workers)  # everything asked is usable: the folder is changed from here on
    try:
        if prepare is not None:
            prepare()
        if not resume and (folder / PARTS).exists():
            for p in (*(folder / PARTS).glob("part-*.parquet"), *(folder / PARTS).glob(".part-*.tmp")):  # a new sweep replaces the old one's runs
                p.unlink()
        for name in (RUNS_FILE, SUMMARY_FILE):  # written anew at the end: until then none (a sweep that stops leaves its parts alone)
            (folder / name).unlink(missing_ok=True)
        (folder / PARTS).mkdir(parents=True, exist_ok=True)
        (folder / SPEC_FILE).write_text(json.dumps(spec, indent=1))
        n_workers = len(client.scheduler_info().get("workers", {}))
        flown = failed = 0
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


BATCH_MAX = 8  # runs a task: a task's round trip through the scheduler, paid once for them


def _fly_batch(task, spec: dict, runs: list[int]) -> list[dict]:
    """One task: `task(spec, k)` for each run k, in a worker."""
    return [task(spec, k) for k in runs]


def _fly_all(client, task, spec: dict, todo: list[int], folder: Path, progress) -> tuple[int, int]:
    """Fly the runs `todo` in tasks of up to BATCH_MAX runs, as many tasks
    at once as the cluster has threads: a worker holds the task it flies
    and no other (submitted all at once, tasks are spread over the workers
    ahead, and a worker that dies fails every task it holds).  A task whose
    worker dies is flown again a run a task, so the run that killed it
    dies alone, on its second worker, and the others fly."""
    from distributed import KilledWorker, as_completed

    token = uuid.uuid4().hex[:12]  # this sweep's own keys: two sweeps of one case on one scheduler do not share results
    waiting = list(reversed(todo))  # popped from the end: run order
    retries: list[int] = []
    futures: dict = {}
    pending = as_completed()
    threads, threads_at, n_tasks = 1, -math.inf, 0

    def top_up():
        nonlocal threads, threads_at, n_tasks
        if time.monotonic() - threads_at > FLUSH_S:  # workers may join or leave
            threads, threads_at = max(1, sum(client.nthreads().values())), time.monotonic()
        while (waiting or retries) and len(futures) < threads:
            if retries:
                batch, attempt = [retries.pop()], 2
            else:  # smaller tasks towards the end, so the workers finish together
                size = max(1, min(BATCH_MAX, len(waiting) // (4 * threads)))
                batch, attempt = [waiting.pop() for _ in range(min(size, len(waiting)))], 1
            future = client.submit(_fly_batch, task, spec, batch, key=f"runs-{token}-{n_tasks}", pure=False)
            n_tasks += 1
            futures[future] = (batch, attempt)
            pending.add(future)

    rows, last_flush, flown, failed = [], time.monotonic(), 0, 0
    try:
        top_up()
        for future in pending:
            batch, attempt = futures.pop(future)
            try:
                done = future.result()
            except KilledWorker as exc:  # the worker died flying it
                if attempt == 1:
                    retries.extend(reversed(batch))
                    top_up()
                    continue
                done = [{"run": batch[0], "status": "failed", "error": f"the worker died twice ({exc})"}]
            except Exception as exc:  # the task could not run at all (a worker without the harness, ...)
                done = [{"run": k, "status": "failed", "error": f"{type(exc).__name__}: {exc}"} for k in batch]
            top_up()
            for row in done:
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


def metric_values(frame: pd.DataFrame, column: str) -> np.ndarray:
    """The runs' values of a `<pair>.<quantity>.<metric>` column as the
    gate judges one run (harness.compare.tolerances.metric_value): `final`
    as its magnitude."""
    v = frame[column].to_numpy(dtype=float)
    return np.abs(v) if column.endswith(".final") else v


def percentile(values: np.ndarray, p: float) -> float:
    """The p-th percentile of the runs' values, never below the value of a
    run: numpy's "higher" method, so p99 of 10 runs is their worst (the
    linear default would pass a limit one run in ten exceeds)."""
    return float(np.percentile(values, p, method="higher"))


def metric_columns(frame: pd.DataFrame, metric: str = "max") -> dict[str, list[str]]:
    """pair -> the quantities that have `<pair>.<quantity>.<metric>` columns."""
    out: dict[str, list[str]] = {}
    for column in frame.columns:
        parts = column.split(".")
        if len(parts) == 3 and parts[2] == metric and parts[0] not in ("in", "model") and "-" in parts[0]:
            out.setdefault(parts[0], []).append(parts[1])
    return out


def summary_of(folder) -> dict:
    """summary.json of the sweep in `folder`, or, for a sweep that did not
    finish, the summary of the runs it has."""
    folder = Path(folder)
    path = folder / SUMMARY_FILE
    if path.is_file():
        try:
            return json.loads(path.read_text())
        except (OSError, ValueError) as exc:
            raise SweepError(f"{path}: unreadable ({exc})") from None
    spec = read_spec(folder)
    if spec is None:
        raise SweepError(f"{folder}: no {SPEC_FILE}: not a sweep's folder")
    frame = read_runs(folder)
    return summarize(frame[frame["run"] < spec["runs"]], spec)


def summarize(frame: pd.DataFrame, spec: dict) -> dict:
    """Per pair and quantity, the percentiles and max of the runs' metric
    (worst_metric of the sweep); per pair the rank correlation of the worst
    quantity with each input (the input that drives the disagreement), and
    the worst runs."""
    sw = spec["sweep"]
    metric, quantity = sw["worst_metric"], sw["worst_quantity"]
    ok = frame[frame["status"] == "ok"]
    inputs = [c for c in frame.columns if c.startswith("in.")]
    out = {"case": spec["case"], "runs": spec["runs"], "seed": spec["seed"], "engines": spec["engines"], "fields": spec["fields"],
           "finished": int(len(frame)), "ok": int(len(ok)), "failed": int(len(frame) - len(ok)), "metric": metric,
           "pairs": {}, "drivers": {}, "worst": {}, "worst_by": f"{quantity}.{metric}",
           "failures": {str(int(r.run)): r.error for r in frame[frame["status"] != "ok"].itertuples()}}
    for pair, quantities in metric_columns(ok, metric).items():
        table = {}
        for q in quantities:
            all_v = metric_values(ok, f"{pair}.{q}.{metric}")
            v = all_v[np.isfinite(all_v)]
            if not len(v):
                continue
            table[q] = {**{f"p{p:g}": percentile(v, p) for p in PERCENTILES}, "max": float(v.max()),
                        "run_of_max": int(ok["run"].to_numpy()[np.nanargmax(all_v)])}
        out["pairs"][pair] = table
        column = f"{pair}.{quantity}.{metric}"
        if column not in ok or not len(ok) or not sw["worst"]:
            continue
        y_all = metric_values(ok, column)
        order = np.argsort(-np.where(np.isfinite(y_all), y_all, -np.inf), kind="stable")  # worst first, NaN last
        out["worst"][pair] = [int(r) for r in ok["run"].to_numpy()[order[: sw["worst"]]]]
        drivers = {}
        for c in inputs:
            x, y = ok[c].to_numpy(dtype=float), y_all
            good = np.isfinite(x) & np.isfinite(y)
            if good.sum() >= 3 and np.ptp(x[good]) > 0 and np.ptp(y[good]) > 0:
                drivers[c[3:]] = float(pd.Series(x[good]).corr(pd.Series(y[good]), method="spearman"))
        out["drivers"][pair] = dict(sorted(drivers.items(), key=lambda kv: -abs(kv[1])))
    return out
