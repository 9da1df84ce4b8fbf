"""A user's own simulator output as a recorded engine, through every
command: a CSV with S-119 names, written here from the JSBSim engine's
trajectory with noise added (at other times than the case's, positions in
metres), flows through run, the recording, gate and report; a CSV with no
`time`, a unit that cannot be converted or too short a span is one line on
stderr and exit 2."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from harness.pipeline import fly_case

from test_recording import Recording

ROOT = Path(__file__).resolve().parent.parent
NOISE_FT = 1e-3  # the user's simulator disagrees with the truth by this much, 1 sigma, on position and altitude
DURATION_S = 3.0


def run_cli(*args, cwd):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "harness", *args], capture_output=True, text=True, cwd=cwd, env=env, timeout=300)


def _case_text(extra: str = "") -> str:
    text = (ROOT / "cases" / "nesc_atmos_06.toml").read_text()
    text = text.replace("duration_s = 30.0", f"duration_s = {DURATION_S}").replace('engines = ["afrc", "reference", "jsbsim"]', 'engines = ["afrc"]')
    head, _, _tolerances = text.partition("[tolerances.")
    return head + extra


@pytest.fixture(scope="module")
def project(tmp_path_factory):
    """A project with the short case and mysim.csv: the truth every 0.047 s
    (not the case's 0.1 s), noise added, the position in metres."""
    folder = tmp_path_factory.mktemp("project")
    (folder / "aircraft").symlink_to(ROOT / "aircraft")
    (folder / "cases").mkdir()
    (folder / "cases" / "short.toml").write_text(_case_text())
    (folder / "cases" / "fine.toml").write_text(_case_text().replace("output_dt_s = 0.1 ", "output_dt_s = 0.001"))
    truth = fly_case(folder / "cases" / "fine.toml", engines=["jsbsim"]).frames["jsbsim"]  # every 1 ms: resampled linearly, 4e-6 ft off
    assert len(truth) == 3001
    times = np.append(np.arange(0.0, DURATION_S, 0.047), DURATION_S)
    rng = np.random.default_rng(12)
    columns = {"time": times}
    for axis in "XYZ":
        x = np.interp(times, truth["time"], truth[f"gePosition_ft_{axis}"]) + rng.normal(0.0, NOISE_FT, times.size)
        columns[f"gePosition_m_{axis}"] = x * 0.3048
    for name in ("altitudeMsl_ft", "latitude_deg", "longitude_deg", "feVelocity_ft_s_X", "feVelocity_ft_s_Y", "feVelocity_ft_s_Z", "mach"):
        columns[name] = np.interp(times, truth["time"], truth[name])
    columns["altitudeMsl_ft"] += rng.normal(0.0, NOISE_FT, times.size)
    columns["myFlag"] = np.ones(times.size)  # not a trajectory quantity: ignored
    pd.DataFrame(columns).to_csv(folder / "mysim.csv", index=False, float_format="%.15g")
    return folder


def test_run_with_a_recorded_csv(project, tmp_path):
    out = tmp_path / "out"
    proc = run_cli("run", "cases/short.toml", "--recorded", "mysim=mysim.csv", "--out", str(out), cwd=project)
    assert proc.returncode == 0, proc.stderr
    assert (out / "recorded_mysim.parquet").exists() and "afrc-mysim max" in proc.stdout
    metrics = json.loads((out / "metrics.json").read_text())
    pair = metrics["pairs"]["afrc-mysim"]
    # the noise is 1e-3 ft (1 sigma); the truth was resampled linearly from
    # 1 ms (g/8 (1 ms)^2 = 4e-6 ft) and played back cubically from 0.047 s
    assert 1e-4 < pair["altitude_ft"]["max"] < 6.0 * NOISE_FT
    assert pair["position_error_ft"]["max"] < 6.0 * NOISE_FT * 3**0.5
    # what the file has not got is not there: no attitude, no gravity
    assert "attitude_error_rad" not in pair and "euler_deg_Roll" not in pair and "gravity_magnitude_ftps2" not in pair
    assert metrics["recorded"]["mysim"]["ignored"] == ["myFlag"]
    line = next(ln for ln in proc.stdout.splitlines() if ln.strip().startswith("attitude_error_rad"))
    assert line.split()[-1] == "n/a"  # the afrc-mysim column
    played = pd.read_parquet(out / "recorded_mysim.parquet")
    assert np.allclose(played["time"], np.arange(31) * 0.1) and "gePosition_ft_X" in played.columns
    rec = Recording(out / "run.rrd")
    assert {"/recorded/mysim/altitude/altitudeMsl_ft", "/diff/afrc-mysim/altitude_ft", "/band/nesc/altitude_ft"} <= rec.entities
    _, band = rec.scalars("/band/nesc/altitude_ft")
    assert band.shape == (31, 2) and np.all(band[:, 0] <= 0.0) and np.all(band[:, 1] >= 0.0)  # lower and upper about the median
    assert "/recorded/mysim/attitude/eulerAngle_deg" not in rec.entities


@pytest.mark.slow  # end to end through the command line; CI runs it (pytest -m slow)
def test_gate_and_report_with_a_recorded_engine(project, tmp_path):
    recorded = '\n[[recorded]]\nname = "mysim"\npath = "../mysim.csv"\nlabel = "my simulator"\n'
    tolerances = ('\n[tolerances.mysim_altitude]\npair = "afrc-mysim"\nquantity = "altitude_ft"\nlimit = LIMIT\n'
                  'reason = "the user simulator\'s 1e-3 ft noise"\n'
                  '\n[tolerances.afrc_inside_nesc]\npair = "afrc-nesc"\nquantity = "altitude_ft"\nmetric = "band_ratio"\nlimit = 1.0\n'
                  'reason = "inside the NESC band"\n')  # fmt: skip
    folder = project / "gated"
    folder.mkdir(exist_ok=True)
    good, bad = folder / "good.toml", folder / "bad.toml"
    good.write_text(_case_text(recorded + tolerances.replace("LIMIT", "0.006")).replace('name = "nesc_atmos_06"', 'name = "good"'))
    bad.write_text(_case_text(recorded + tolerances.replace("LIMIT", "1e-9")).replace('name = "nesc_atmos_06"', 'name = "bad"'))
    gate = run_cli("gate", str(folder), cwd=project)
    assert gate.returncode == 1, gate.stdout + gate.stderr  # the bad case's limit is below the noise
    verdicts = {tuple(line.split()[:2]): line.split()[-1] for line in gate.stdout.splitlines() if line.startswith(("good ", "bad "))}
    assert verdicts[("good", "mysim_altitude")] == "ok" and verdicts[("good", "afrc_inside_nesc")] == "ok"
    assert verdicts[("bad", "afrc_inside_nesc")] == "ok" and verdicts[("bad", "mysim_altitude")] != "ok"
    proc = run_cli("report", str(good), "--out", str(tmp_path / "report"), cwd=project)
    assert proc.returncode == 0, proc.stderr
    html = (tmp_path / "report" / "report.html").read_text()
    assert "<th>afrc-mysim: quantity</th>" in html and "Against the band nesc" in html


@pytest.mark.parametrize(
    "text, words",
    [
        ("t,altitudeMsl_ft\n0,1\n3,2\n", ["no time column 'time'"]),
        ("time,altitudeMsl_furlong\n0,1\n3,2\n", ["'furlong'", "cannot be converted to ft"]),
        ("time,altitudeMsl_ft\n0,30000\n1.5,29990\n", ["spans [0, 1.5] s", "the case needs [0, 3] s"]),
    ],
    ids=["no time", "unknown unit", "too short"],
)
def test_an_unusable_recorded_file_is_one_line_and_exit_2(project, tmp_path, capsys, text, words):
    from harness.cli import main  # in this process: the refusal comes before any flight

    path = tmp_path / "theirs.csv"
    path.write_text(text)
    status = main(["run", str(project / "cases" / "short.toml"), "--recorded", f"theirs={path}", "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert status == 2 and "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and str(path) in lines[0] and "'theirs'" in lines[0], err
    for w in words:
        assert w in lines[0], lines[0]
    assert not (tmp_path / "out").exists()  # nothing flown, nothing written
