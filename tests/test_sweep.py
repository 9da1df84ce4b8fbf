"""Dispersion sweeps on Dask (harness.sweep, harness.sinks.sweep, `harness
sweep`): a LocalCluster sweep whose rows are the runs flown alone, the same
values from one worker as from two, a worker that dies and its run flown
again, a killed sweep resumed without flying its finished runs again, the
worst runs written as case files that fly again to the same metrics, the
gate on percentiles, and a sweep on a real `dask scheduler` with two
`dask worker` processes on 127.0.0.1."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from harness import pipeline, sweep as sweeps
from harness.case import parse_case
from harness.dispersion import DispersedCase
from harness.sinks import sweep as sweep_sink

pytestmark = pytest.mark.jsbsim

ROOT = Path(__file__).resolve().parent.parent
SHIPPED = ROOT / "cases" / "sweeps" / "nesc_atmos_09_dispersed.toml"
# every column but where and how long a run flew
VOLATILE = ("wall_s", "worker", "attempts")
TIMED = ".integration_s"  # <engine>.integration_s: how long, too


def short_case(folder: Path, runs: int = 6, seconds: float = 2.0) -> Path:
    """The shipped sweep of NESC case 9, cut to `seconds` of flight (the
    same dispersions, seed and tolerances), in `folder` beside a link to
    the project's aircraft."""
    folder.mkdir(parents=True, exist_ok=True)
    if not (folder / "aircraft").exists():
        (folder / "aircraft").symlink_to(ROOT / "aircraft")
    text = SHIPPED.read_text().replace("duration_s = 30.0", f"duration_s = {seconds}").replace("runs = 1000", f"runs = {runs}")
    path = folder / "swept.toml"
    path.write_text(text)
    return path


def values(frame: pd.DataFrame) -> pd.DataFrame:
    return frame.drop(columns=[c for c in frame if c in VOLATILE or c.endswith(TIMED)]).sort_values("run").reset_index(drop=True)


def test_a_local_sweep_gives_each_run_as_flown_alone_from_one_worker_or_two(tmp_path):
    case = short_case(tmp_path / "case")
    two = sweeps.sweep(case, tmp_path / "two", engines=["afrc", "jsbsim"], workers=2)
    assert two.workers == 2 and two.flown == 6 and two.failed == 0
    runs = two.runs
    assert list(runs["run"]) == list(range(6)) and set(runs["status"]) == {"ok"}
    assert len(set(runs["worker"])) == 2  # both flew
    # the row of run 4 is run 4 flown alone, in this process, bit for bit
    dc = DispersedCase(case)
    alone = pipeline.fly_case(dc.run(4), ["afrc", "jsbsim"])
    row = runs[runs["run"] == 4].iloc[0]
    assert row["in.initial.v_east_fps"] == dc.draws(4)["initial.v_east_fps"]
    for q, m in alone.metrics["afrc-jsbsim"].items():
        for metric, v in m.items():
            assert row[f"afrc-jsbsim.{q}.{metric}"] == v or (np.isnan(v) and np.isnan(row[f"afrc-jsbsim.{q}.{metric}"])), (q, metric)
    assert row["identity.passed"]
    one = sweeps.sweep(case, tmp_path / "one", engines=["afrc", "jsbsim"], workers=1)
    pd.testing.assert_frame_equal(values(one.runs), values(runs))
    # the files say the same: runs.parquet is the parts' table, the summary its percentiles
    pd.testing.assert_frame_equal(values(pd.read_parquet(tmp_path / "two" / sweeps.RUNS_FILE)), values(runs))
    summary = json.loads((tmp_path / "two" / sweeps.SUMMARY_FILE).read_text())
    errors = runs["afrc-jsbsim.position_error_ft.max"].to_numpy()
    # p50 never below a run's value: numpy's "higher" (of 6 runs, the 4th smallest)
    assert summary["pairs"]["afrc-jsbsim"]["position_error_ft"]["p50"] == np.sort(errors)[3]
    assert summary["worst"]["afrc-jsbsim"] == list(runs.sort_values("afrc-jsbsim.position_error_ft.max", ascending=False)["run"][:3])


def _dies_on_run_2(spec, run):
    """fly_run, except that run 2 kills its worker the first time (a marker
    file says whether it has)."""
    marker = Path(spec["case_path"]).parent / "died-once"
    if run == 2 and not marker.exists():
        marker.write_text(str(os.getpid()))
        os._exit(3)
    return sweeps.fly_run(spec, run)


def _always_dies_on_run_1(spec, run):
    if run == 1:
        os._exit(3)
    return sweeps.fly_run(spec, run)


@pytest.mark.slow  # 9-13 s of a LocalCluster; the default run keeps the determinism and gate sweeps
def test_a_worker_that_dies_is_replaced_and_its_run_flown_once_more(tmp_path):
    import cloudpickle

    cloudpickle.register_pickle_by_value(sys.modules[__name__])  # the workers need not import this test file
    case = short_case(tmp_path / "case", runs=4, seconds=1.0)
    done = sweeps.sweep(case, tmp_path / "out", engines=["afrc", "jsbsim"], workers=2, task=_dies_on_run_2)
    runs = done.runs.set_index("run")
    assert (tmp_path / "case" / "died-once").exists()
    assert set(runs["status"]) == {"ok"} and runs.loc[2, "attempts"] == 2 and set(runs.drop(index=2)["attempts"]) == {1}
    assert str((tmp_path / "case" / "died-once").read_text()) not in runs.loc[2, "worker"]  # flown by the replacement
    done = sweeps.sweep(case, tmp_path / "out2", engines=["afrc", "jsbsim"], workers=2, task=_always_dies_on_run_1)
    runs = done.runs.set_index("run")
    assert runs.loc[1, "status"] == "failed" and "the worker died twice" in runs.loc[1, "error"]
    assert set(runs.drop(index=1)["status"]) == {"ok"} and done.failed == 1  # and the sweep went on


def run_cli(*args, **kw):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "harness", *args], capture_output=True, text=True, env=env, **kw)


@pytest.mark.slow
def test_a_killed_sweep_resumes_without_flying_its_finished_runs_again(tmp_path):
    n = 300
    case = short_case(tmp_path / "case", runs=n, seconds=1.0)
    out = tmp_path / "out"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.Popen([sys.executable, "-m", "harness", "sweep", str(case), "--out", str(out), "--engines", "afrc,jsbsim", "--workers", "2"],
                            env=env, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not list((out / sweeps.PARTS).glob("part-*.parquet")):
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGKILL)  # the command, its cluster and its JSBSim children: nothing writes after this
    proc.wait(timeout=30)
    before = sweeps.read_runs(out)
    assert 0 < len(before) < n, len(before)
    assert not (out / sweeps.RUNS_FILE).exists() and not (out / "manifest.json").exists()
    again = run_cli("sweep", str(case), "--out", str(out), "--engines", "afrc,jsbsim", "--workers", "2", "--resume", "--worst", "0", timeout=300)
    assert again.returncode == 0, again.stderr
    after = pd.read_parquet(out / sweeps.RUNS_FILE)
    assert list(after["run"]) == list(range(n))
    summary = json.loads((out / sweeps.SUMMARY_FILE).read_text())
    assert summary["flown_now"] == n - len(before)  # the finished runs were not flown again
    kept = after.set_index("run").loc[before["run"]]
    assert list(kept["worker"]) == list(before["worker"])  # their rows are the killed sweep's own
    # and the values are those of an uninterrupted sweep (of the first 20
    # runs: a run's draws do not depend on how many follow it)
    fresh = sweeps.sweep(short_case(tmp_path / "case2", runs=20, seconds=1.0), tmp_path / "fresh", engines=["afrc", "jsbsim"], workers=2)
    pd.testing.assert_frame_equal(values(after[after["run"] < 20]), values(fresh.runs))


@pytest.mark.slow  # 9-13 s of a LocalCluster; the default run keeps the determinism and gate sweeps
def test_resume_refuses_another_sweeps_folder_and_leaves_it_as_it_was(tmp_path):
    case = short_case(tmp_path / "case", runs=2, seconds=0.5)
    sweeps.sweep(case, tmp_path / "out", engines=["afrc"], workers=1)
    before = {p: p.read_bytes() for p in (tmp_path / "out").rglob("*") if p.is_file()}
    with pytest.raises(sweeps.SweepError, match="seed differs"):
        sweeps.sweep(case, tmp_path / "out", engines=["afrc"], workers=1, seed=99, resume=True)
    # and a new sweep whose scheduler cannot be reached changes nothing either
    with pytest.raises(sweeps.SweepError, match="no Dask scheduler answers"):
        sweeps.sweep(case, tmp_path / "out", engines=["afrc"], scheduler="tcp://127.0.0.1:1", seed=99)
    assert {p: p.read_bytes() for p in (tmp_path / "out").rglob("*") if p.is_file()} == before
    # nor does a sweep remove a worst/ folder it did not make (--out . in a project)
    mine = tmp_path / "out" / sweep_sink.WORST / "mine.txt"
    mine.parent.mkdir()
    mine.write_text("keep")
    with pytest.raises(sweeps.SweepError, match="not made by a sweep"):
        sweep_sink.reflow_worst(tmp_path / "out")
    assert mine.read_text() == "keep"


@pytest.mark.slow  # 9-13 s of a LocalCluster; the default run keeps the determinism and gate sweeps
def test_the_worst_runs_fly_again_from_their_own_case_files_to_the_same_metrics(tmp_path):
    case = short_case(tmp_path / "case", runs=5, seconds=1.0)
    out = tmp_path / "out"
    done = sweeps.sweep(case, out, engines=["afrc", "jsbsim"], workers=2)
    flown = sweep_sink.reflow_worst(out, recording=False)
    worst = done.summary["worst"]["afrc-jsbsim"]
    assert set(flown) == set(worst) and len(worst) == 3
    k = worst[0]
    files = json.loads((flown[k] / "metrics.json").read_text())
    row = done.runs.set_index("run").loc[k]
    assert files["pairs"]["afrc-jsbsim"]["position_error_ft"]["max"] == row["afrc-jsbsim.position_error_ft.max"]
    # the case file flies alone from anywhere: its aircraft is beside it
    toml = out / sweep_sink.WORST / sweep_sink.CASES / f"{flown[k].name}.toml"
    again = run_cli("run", str(toml), "--engines", "afrc", "--no-recording", "--out", str(tmp_path / "alone"), cwd=tmp_path, timeout=300)
    assert again.returncode == 0, again.stderr
    # any run prints as its own case file, the same case as the sweep flew
    printed = run_cli("sweep", str(case), "--print-run", "2", timeout=120)
    assert printed.returncode == 0, printed.stderr
    run2 = DispersedCase(case).run(2)
    assert parse_case(printed.stdout, run2.path, root=run2.root) == run2


def test_the_gate_holds_a_sweeps_percentiles_to_its_tolerances(tmp_path):
    case = short_case(tmp_path / "case", runs=5, seconds=1.0)
    text = case.read_text()
    case.write_text(text + '''
[tolerances.p80_position]
pair = "afrc-jsbsim"
quantity = "position_error_ft"
metric = "max"
percentile = 80
limit = 1.0
reason = "test: holds"

[tolerances.p80_too_tight]
pair = "afrc-jsbsim"
quantity = "position_error_ft"
metric = "max"
percentile = 80
limit = 1e-30
reason = "test: fails"

[tolerances.final_altitude]
pair = "afrc-jsbsim"
quantity = "altitude_ft"
metric = "final"
limit = 1.0
reason = "test: the final difference's magnitude, as a case's gate takes it"

[tolerances.on_reference]
pair = "afrc-reference"
quantity = "position_error_ft"
metric = "max"
limit = 1.0
reason = "test: a pair the sweep does not fly fails, not passes"
''')
    out = tmp_path / "out"
    done = sweeps.sweep(case, out, engines=["afrc", "jsbsim"], workers=1)
    checks, failed = sweep_sink.judge(out)
    by_name = {c.name: c for c in checks}
    p80 = np.percentile(done.runs["afrc-jsbsim.position_error_ft.max"], 80, method="higher")
    assert by_name["p80_position"].passed and by_name["p80_position"].value == p80
    assert not by_name["p80_too_tight"].passed and failed == []
    assert by_name["final_altitude"].value == np.abs(done.runs["afrc-jsbsim.altitude_ft.final"]).max()
    assert not by_name["on_reference"].passed and "not reference" in by_name["on_reference"].why
    # a finished sweep's folder handed on without its parts: runs.parquet is the runs
    import shutil

    kept = out.parent / "kept"
    shutil.copytree(out, kept, ignore=shutil.ignore_patterns(sweeps.PARTS))
    again, failed_again = sweep_sink.judge(kept)
    assert [(c.name, c.value, c.passed) for c in again] == [(c.name, c.value, c.passed) for c in checks] and failed_again == []
    gate = run_cli("gate", str(out), "--junit", str(tmp_path / "gate.xml"), timeout=120)
    assert gate.returncode == 1 and "p80_too_tight" in gate.stdout and "FAILED" in gate.stdout, gate.stdout + gate.stderr
    junit = (tmp_path / "gate.xml").read_text()
    # a failure a failed check (p80_too_tight; on_reference and the shipped case's afrc-reference one: no reference flew)
    assert 'name="p80_too_tight"' in junit and junit.count("<failure") == sum(not c.passed for c in checks) >= 2
    report = run_cli("report", str(out), "--out", str(tmp_path / "report"), timeout=120)
    assert report.returncode == 1, report.stderr  # a check fails
    html = (tmp_path / "report" / "report.html").read_text()
    assert html.count("<img") >= 3 and "p80_too_tight" in html


def _dask(*args, **kw):
    return subprocess.Popen([str(Path(sys.executable).parent / "dask"), *args], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            start_new_session=True, env=dict(os.environ, PYTHONPATH=str(ROOT)), **kw)


@pytest.mark.slow
def test_a_sweep_on_a_dask_scheduler_and_two_workers_started_from_the_command_line(tmp_path):
    file = tmp_path / "scheduler.json"
    procs = [_dask("scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard", "--scheduler-file", str(file))]
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not file.exists():
            time.sleep(0.2)
        address = json.loads(file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        procs += [_dask("worker", address, "--nthreads", "1", "--host", "127.0.0.1", "--no-dashboard") for _ in range(2)]
        from distributed import Client

        with Client(address, timeout="20s") as client:
            client.wait_for_workers(2, timeout=60)
        case = short_case(tmp_path / "case", runs=8, seconds=1.0)
        out = tmp_path / "out"
        done = run_cli("sweep", str(case), "--scheduler", address, "--out", str(out), "--engines", "afrc,jsbsim", "--worst", "0", timeout=300)
        assert done.returncode == 0, done.stderr
        assert "on 2 workers" in done.stdout
        runs = pd.read_parquet(out / sweeps.RUNS_FILE)
        assert list(runs["run"]) == list(range(8)) and set(runs["status"]) == {"ok"}
        local = sweeps.sweep(case, tmp_path / "local", engines=["afrc", "jsbsim"], workers=1)
        pd.testing.assert_frame_equal(values(runs), values(local.runs))  # the cluster's values are this machine's
    finally:
        for p in reversed(procs):
            os.killpg(p.pid, signal.SIGTERM)
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)


@pytest.mark.kernel
def test_a_distribution_flat_but_for_round_off_is_drawn_as_one_bar():
    # 6.6466832e-12 rad in every run but for the last bits: numpy's
    # histogram has no 30 bins in that range ("Too many bins")
    values = 6.6466832e-12 * (1.0 + np.array([0.0, 1.0, 2.0, 3.0]) * 2.2e-16)
    png = sweep_sink._distribution("afrc-jsbsim", "attitude_error_rad", "max", values)
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    # and a spread of a few subnormal steps
    assert sweep_sink._distribution("a-b", "q", "max", np.array([5e-324, 1e-323, 1.5e-323]))[:4] == b"\x89PNG"


@pytest.mark.slow
def test_bench_measures_a_sweeps_rate_against_its_ideal(tmp_path):
    case = short_case(tmp_path / "case", runs=4, seconds=1.0)
    out = run_cli("bench", str(case), "--engines", "afrc,jsbsim", "--repeat", "1", "--no-recording", "--sweep", "6", "--workers", "1", "--json",
                  timeout=300)
    assert out.returncode == 0, out.stderr
    swept = json.loads(out.stdout.strip().splitlines()[-1])["sweep"]
    assert swept["runs"] == 6 and swept["workers"] == 1 and swept["failed"] == 0
    engines = json.loads(out.stdout.strip().splitlines()[-1])["engines"]
    # the ideal: one worker flying the two engines' integration alone, back to back
    assert swept["ideal_runs_per_s"] == pytest.approx(1.0 / sum(e["seconds"] for e in engines.values()))
    assert 0.0 < swept["fraction_of_ideal"] < 1.0 and swept["steady_runs_per_s"] > 0.0
    # and against the integration the sweep's own runs timed: each run's
    # engines' seconds, which no rate of runs can beat on one worker
    assert swept["ideal_in_sweep_runs_per_s"] == pytest.approx(1.0 / swept["integration_in_sweep_s"])
    assert 0.0 < swept["fraction_of_ideal_in_sweep"] < 1.0
