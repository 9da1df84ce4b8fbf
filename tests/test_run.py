"""`harness run` and `harness bench`: the trajectory contract on disk."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from harness.engines import common as flight
from harness import vehicle
from harness.models.air_data import AIR_PROPERTIES, AirData
from harness.sinks.files import read_manifest, write_parquet

pytestmark = pytest.mark.jsbsim  # these run JSBSim

ROOT = Path(__file__).resolve().parent.parent


def run_cli(*args, cwd=ROOT):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "harness", *args], capture_output=True, text=True, cwd=cwd, env=env, timeout=600)


def test_run_writes_the_trajectories(tmp_path):
    proc = run_cli("run", "cases/nesc_atmos_06.toml", "--engines", "afrc,reference", "--out", str(tmp_path))
    assert proc.returncode == 0, proc.stderr
    frames = {e: pd.read_parquet(tmp_path / f"{e}.parquet") for e in ("afrc", "reference")}
    for name, frame in frames.items():
        assert len(frame) == 301
        np.testing.assert_allclose(frame["time"], np.arange(301) * 0.1, rtol=0, atol=1e-12)
        for col in ("gePosition_ft_X", "eiPosition_ft_Z", "feVelocity_ft_s_Z", "altitudeMsl_ft", "latitude_deg", "longitude_deg",
                    "localGravity_ft_s2", "eulerAngle_deg_Yaw", "eulerAngleLv_deg_Pitch", "bodyAngularRateWrtEi_deg_s_Roll",
                    "airDensity_slug_ft3", "speedOfSound_ft_s", "mach", "dynamicPressure_lbf_ft2", "aero_bodyForce_lbf_X",
                    "aero_bodyMoment_ftlbf_N", "latitudeGeocentric_deg", "radius_ft", "quatEcefToBody_0", "gravityEcef_ft_s2_Z"):
            assert col in frame.columns, (name, col)
            assert frame[col].notna().all()
        assert (tmp_path / f"{name}.parquet").stat().st_mode & 0o044  # readable like any file
    assert "tp_RUh" in frames["afrc"].columns and "tp_RUh" not in frames["reference"].columns
    assert set(frames["reference"].columns) <= set(frames["afrc"].columns)
    # the drop: both end 13,715 ft lower, inside the published band of NESC
    # SIMs 04-06 at t = 30 s (16284.4438 to 16284.4544 ft; the run plays
    # them back into recorded_simNN.parquet), within 1e-5 ft of each other
    sims = [pd.read_parquet(tmp_path / f"recorded_sim{k:02d}.parquet")["altitudeMsl_ft"].iloc[-1] for k in (4, 5, 6)]
    for frame in frames.values():
        assert min(sims) <= frame["altitudeMsl_ft"].iloc[-1] <= max(sims), (frame["altitudeMsl_ft"].iloc[-1], sims)
    assert abs(frames["afrc"]["altitudeMsl_ft"].iloc[-1] - frames["reference"]["altitudeMsl_ft"].iloc[-1]) < 1e-5
    assert list(tmp_path.glob(".*tmp")) == []
    # the comparison sinks
    diff = pd.read_parquet(tmp_path / "diff.parquet")
    assert "afrc-reference/position_error_ft" in diff.columns and len(diff) == 301
    model = pd.read_parquet(tmp_path / "model_diff.parquet")
    assert "gravity/J8-J2_ftps2" in model.columns and "geodesy/fukushima_lat_error_rad" in model.columns
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert metrics["pairs"]["afrc-reference"]["position_error_ft"]["max"] == pytest.approx(diff["afrc-reference/position_error_ft"].abs().max())
    assert (tmp_path / "run.rrd").stat().st_size > 0
    # a second run into the folder leaves nothing of the first behind
    (tmp_path / "notes.txt").write_text("the user's own")
    proc = run_cli("run", "cases/nesc_atmos_06.toml", "--engines", "afrc", "--out", str(tmp_path), "--no-recording")
    assert proc.returncode == 0, proc.stderr
    # (the case's recorded engines, the NESC SIMs, still differ from afrc)
    recorded = [f"recorded_sim{k:02d}.parquet" for k in range(1, 7)]
    assert sorted(p.name for p in tmp_path.iterdir()) == [".harness.lock", "afrc.parquet", "band.parquet", "diff.parquet", "manifest.json", "metrics.json",
                                                         "model_diff.parquet", "notes.txt", *recorded]
    assert f"wrote afrc.parquet, {', '.join(recorded)}, band.parquet, diff.parquet, model_diff.parquet, metrics.json and manifest.json in" in proc.stdout
    manifest = read_manifest(tmp_path, "")  # every file it lists there, with its sha256
    assert sorted(manifest["files"]) == ["afrc.parquet", "band.parquet", "diff.parquet", "metrics.json", "model_diff.parquet", *recorded]
    assert manifest["exit_status"] == 0 and manifest["engines"] == {"afrc": {"status": "ok"}} and manifest["asked"]["recording"] is False
    assert manifest["provenance"]["case_file"].endswith("nesc_atmos_06.toml") and len(manifest["provenance"]["case_file_sha256"]) == 64


def test_run_bad_case_exits_2(tmp_path):
    bad = tmp_path / "cases" / "bad.toml"
    bad.parent.mkdir()
    (tmp_path / "aircraft").symlink_to(ROOT / "aircraft")
    bad.write_text((ROOT / "cases" / "nesc_atmos_06.toml").read_text().replace("lat_gd_deg = 0.0", "lat_gd_deg = 91.0"))
    proc = run_cli("run", str(bad), "--out", str(tmp_path / "out"))
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1 and "Traceback" not in proc.stderr
    assert "initial.lat_gd_deg" in proc.stderr
    proc = run_cli("run", "cases/nesc_atmos_06.toml", "--engines", "afrc,warp", "--out", str(tmp_path / "out"))
    assert proc.returncode == 2 and "warp" in proc.stderr


def test_engine_failure_is_reported_and_the_others_run(tmp_path):
    # From 89.89 deg north at 30,000 ft/s: past the TP's 89.9 deg limit
    # (footnote 16) after 0.12 s.  (A start beyond it is refused by check.)
    polar = tmp_path / "cases" / "polar.toml"
    polar.parent.mkdir()
    (tmp_path / "aircraft").symlink_to(ROOT / "aircraft")
    text = (ROOT / "cases" / "nesc_atmos_06.toml").read_text().replace("lat_gd_deg = 0.0", "lat_gd_deg = 89.89").replace("duration_s = 30.0", "duration_s = 0.2")
    text = text.replace("v_north_fps = 0.0", "v_north_fps = 30000.0")
    polar.write_text(text)
    proc = run_cli("run", str(polar), "--engines", "afrc,reference", "--out", str(tmp_path / "out"))
    assert proc.returncode == 1
    assert "afrc ... FAILED: LatitudeLimitError" in proc.stdout and "89.9 deg" in proc.stdout
    assert not (tmp_path / "out" / "afrc.parquet").exists()
    assert (tmp_path / "out" / "reference.parquet").exists()
    # and the folder says so (issue 14, defect 8: metrics.json did not)
    metrics = json.loads((tmp_path / "out" / "metrics.json").read_text())
    manifest = read_manifest(tmp_path / "out", "")
    for record in (metrics, manifest):
        assert record["engines"]["reference"] == {"status": "ok"}
        assert record["engines"]["afrc"]["status"] == "failed" and "LatitudeLimitError" in record["engines"]["afrc"]["error"]
    assert manifest["exit_status"] == 1


def test_bench_json():
    proc = run_cli("bench", "cases/nesc_atmos_06.toml", "--engines", "afrc", "--repeat", "1", "--json")
    assert proc.returncode == 0, proc.stderr
    result = json.loads(proc.stdout)
    assert result["case"] == "nesc_atmos_06" and result["steps"] == 30000
    simulated_s = sum(e["seconds"] for e in result["engines"].values())
    assert result["overhead_seconds"] > 0.0 and result["overhead_fraction"] == pytest.approx(result["overhead_seconds"] / simulated_s, rel=1e-12)
    assert result["engines"]["afrc"]["evaluations"] == 30001  # one DERIVC call a step, plus the seed
    assert 0.0 < result["engines"]["afrc"]["us_per_step"] < 1e4
    # the first run as `harness run` pays it: every phase, each engine's wall time holding its integration
    phases = result["phases_s"]
    assert list(phases) == ["import", "load", "engine afrc", "compare", "files", "recording"]
    assert all(seconds > 0.0 for seconds in phases.values()), phases
    assert phases["engine afrc"] >= result["engines"]["afrc"]["seconds"]


def test_bench_of_a_folder_is_a_json_line_a_case(tmp_path):
    (tmp_path / "aircraft").symlink_to(ROOT / "aircraft")
    (tmp_path / "cases").mkdir()
    for name in ("nesc_atmos_06", "nesc_atmos_01"):
        text = (ROOT / "cases" / f"{name}.toml").read_text().replace("duration_s = 30.0", "duration_s = 0.5")
        assert "duration_s = 0.5" in text
        (tmp_path / "cases" / f"{name}.toml").write_text(text)
    proc = run_cli("bench", str(tmp_path / "cases"), "--engines", "afrc,reference", "--repeat", "1", "--json", "--no-recording")
    assert proc.returncode == 0, proc.stderr
    reports = [json.loads(line) for line in proc.stdout.splitlines()]
    assert [r["case"] for r in reports] == ["nesc_atmos_01", "nesc_atmos_06"]  # the folder's files in order
    assert [r["steps"] for r in reports] == [500, 500]
    # the process's imports are the first case's; each case has its own load, engines and sinks
    assert "import" in reports[0]["phases_s"] and "import" not in reports[1]["phases_s"]
    for r in reports:
        assert set(r["engines"]) == {"afrc", "reference"}
        assert {"load", "engine afrc", "engine reference", "compare", "files", "recording"} <= set(r["phases_s"])
    empty = tmp_path / "empty"
    empty.mkdir()
    proc = run_cli("bench", str(empty))
    assert proc.returncode == 2 and proc.stderr.strip() == f"harness bench: {empty}: no case files (*.toml) there"


def test_atomic_write_leaves_nothing_on_failure(tmp_path):
    frame = pd.DataFrame({"time": [0.0], "bad": [object()]})  # pyarrow cannot write an object
    with pytest.raises(ValueError):  # pyarrow's ArrowInvalid
        write_parquet(frame, tmp_path / "x.parquet")
    assert list(tmp_path.iterdir()) == []


def test_every_air_data_field_is_supplied_to_exactly_one_property():
    """The one list of air-data properties (harness.models.air_data) maps
    each field of AirData once: a field no property carries, or two
    properties on one field, would feed the vehicle a wrong value."""
    probe = AirData(*range(len(AirData._fields)))
    assert sorted(get(probe) for get in AIR_PROPERTIES.values()) == list(range(len(AirData._fields)))
    assert vehicle.ENGINE_PROPERTIES == tuple(AIR_PROPERTIES)


def test_view_without_a_display_is_a_clear_error(tmp_path):
    missing = run_cli("view", str(tmp_path / "none.rrd"))
    assert missing.returncode == 2 and "no such recording" in missing.stderr
    (tmp_path / "x.rrd").write_bytes(b"RRF2")  # looks like a recording: the display is what is missing
    env_run = subprocess.run(
        [sys.executable, "-m", "harness", "view", str(tmp_path / "x.rrd")],
        capture_output=True, text=True, cwd=ROOT, timeout=120,
        env={k: v for k, v in dict(os.environ, PYTHONPATH=str(ROOT)).items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")},
    )
    assert env_run.returncode == 1 and "Traceback" not in env_run.stderr and env_run.stderr.strip()


def test_every_engine_a_case_may_name_exists():
    from harness import case as case_mod
    from harness.engines import ENGINES

    assert set(case_mod.ENGINES) == set(ENGINES)


def test_a_point_mass_case_refuses_the_six_dof_engines_on_the_command_line(tmp_path):
    proc = run_cli("run", str(ROOT / "cases" / "afe_entry.toml"), "--engines", "flightpath,afrc", "--out", str(tmp_path / "o"))
    assert proc.returncode == 2
    assert "prescribes the attitude of a point mass" in proc.stderr and "afrc cannot" in proc.stderr
    assert "Traceback" not in proc.stderr and not (tmp_path / "o").exists()


@pytest.mark.parametrize("name", ["afrc", "reference", "flightpath"])
def test_engines_hand_out_their_rows_while_they_fly(monkeypatch, name):
    """What a live viewer gets mid-flight (harness.engines.common.RowStream) are the
    finished trajectory's rows, in order, and streaming changes no value."""
    from harness.case import load_case
    from harness.engines import ENGINES

    monkeypatch.setattr(flight, "STREAM_INTERVAL_S", 0.0)  # hand over every row
    case = load_case(ROOT / "cases" / "nesc_atmos_09.toml")
    case = type(case)(**{**case.__dict__, "duration_s": 1.0})
    vehicle_ = vehicle.load_vehicle(case.root, case.vehicle)
    handed = []
    streamed = ENGINES[name](case, vehicle_, None, on_rows=lambda first, rows: handed.append((first, rows)))
    plain = ENGINES[name](case, vehicle_)
    # each hand-over starts where the last ended; with no interval the last one holds the last row
    ends = np.cumsum([len(rows) for _, rows in handed])
    assert [first for first, _ in handed] == [0, *ends[:-1]] and ends[-1] == len(plain)
    pd.testing.assert_frame_equal(streamed, plain, check_exact=True)
    for first, rows in handed:
        for k, row in enumerate(rows):
            assert row["altitudeMsl_ft"] == plain["altitudeMsl_ft"].iloc[first + k]


@pytest.mark.parametrize("argv", [["--help"], ["check", "cases/hl10_boost.toml"]], ids=["help", "check"])
def test_help_and_check_import_no_numerics_or_viewer(argv):
    """`harness --help` and `harness check` of a case with no recorded files
    (reading one takes pandas) answer without numba, scipy, pandas or
    rerun (0.15-0.6 s each to import); the vehicle reader's `shared`
    functions wait for numba's first use (harness.jit)."""
    forbidden = ("numba", "scipy", "pandas", "rerun")
    code = (
        "import sys, contextlib, io\nfrom harness import cli\n"
        f"with contextlib.redirect_stdout(io.StringIO()): code = cli.main({argv!r})\n"
        f"print(code, ','.join(m for m in {forbidden!r} if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT,
                         env=dict(os.environ, PYTHONPATH=str(ROOT))).stdout.split()
    assert out[0] == "0" and out[1:] == [], f"harness {' '.join(argv)} exits {out[0]} and imports {','.join(out[1:])}"


@pytest.mark.parametrize("given, expected", [(None, "1"), ("3", "3")])
def test_the_command_line_asks_openblas_for_one_thread_unless_told(given, expected):
    # before numpy loads: its idle workers would spin on the core the
    # JSBSim child and the other gate worker fly on (harness/__main__.py)
    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
    if given is not None:
        env["OPENBLAS_NUM_THREADS"] = given
    code = "import sys, os, harness.__main__; print(os.environ['OPENBLAS_NUM_THREADS'], 'numpy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT,
                         env=dict(env, PYTHONPATH=str(ROOT))).stdout.split()
    assert out == [expected, "False"]
