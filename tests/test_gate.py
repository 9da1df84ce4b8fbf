"""The gate: exit 0 when every tolerance holds, 1 when one fails or a
baseline regresses, 2 for unusable input; it bites."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from harness.sinks.files import write_folder_manifest
from projects import short_project

pytestmark = pytest.mark.jsbsim  # these run JSBSim

ROOT = Path(__file__).resolve().parent.parent


def run_cli(*args):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "harness", *args], capture_output=True, text=True, cwd=ROOT, env=env, timeout=600)


@pytest.fixture
def project(tmp_path):
    """Two shipped cases, shortened to 2 s, in a scratch project."""
    return short_project(tmp_path, ("nesc_atmos_01", "nesc_atmos_09"), 2.0)


def test_gate_passes_and_writes_junit_and_the_report_of_the_same_flights(project):
    """With --report the gate's table and the report come from one flight
    of each case (harness.pipeline.fly_cases, the report's sections drawn
    in the workers): every check the gate passed is in the report, passed."""
    junit, out = project / "gate.xml", project / "report"
    proc = run_cli("gate", str(project / "cases"), "--junit", str(junit), "--report", str(out))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "2 cases, 13 checks, 0 failed" in proc.stdout
    suites = ET.parse(junit).getroot().findall("testsuite")
    assert [s.get("name") for s in suites] == ["nesc_atmos_01", "nesc_atmos_09"]
    assert all(s.get("failures") == "0" for s in suites) and sum(len(s.findall("testcase")) for s in suites) == 13 + 2  # and a flight each
    assert all(int(s.get("tests")) == len(s.findall("testcase")) for s in suites)
    md = (out / "report.md").read_text()
    checks = re.findall(r"^nesc_atmos_\d\d\s+(\S+)\s+.*\sok$", proc.stdout, flags=re.M)
    assert len(checks) == 13, proc.stdout
    for check in checks:
        assert f"Tolerance {check} (" in md
    assert len(re.findall(r"\| \w+ <= [^|]+ \| pass \|", md)) == 13  # the tolerance rows, each passed (2 in the band tables)


def test_a_tightened_tolerance_fails(project):
    path = project / "cases" / "nesc_atmos_09.toml"
    text = path.read_text()
    # below the real difference (the TP RK2 against the truth: ~1e-7 ft in 2 s)
    text = re.sub(r'(\[tolerances\.afrc_vs_truth_position\][^\[]*?limit = )[0-9.e+-]+', r"\g<1>1e-12", text, flags=re.S)
    path.write_text(text)
    junit = project / "gate.xml"
    proc = run_cli("gate", str(project / "cases"), "--junit", str(junit))
    assert proc.returncode == 1
    assert "afrc_vs_truth_position" in proc.stdout and "exceeds the limit 1e-12" in proc.stdout
    failures = [t for t in ET.parse(junit).getroot().iter("testcase") if t.find("failure") is not None]
    assert [t.get("name") for t in failures] == ["afrc_vs_truth_position"]


@pytest.mark.slow  # end to end through the command line; CI runs it (pytest -m slow)
def test_a_baseline_regression_fails(project, tmp_path):
    baseline = tmp_path / "baseline"
    proc = run_cli("gate", str(project / "cases"), "--update-baseline", str(baseline))
    assert proc.returncode == 0 and (baseline / "nesc_atmos_09.json").is_file()
    assert run_cli("gate", str(project / "cases"), "--baseline", str(baseline)).returncode == 0  # the same run: no regression
    # an earlier run that was 10x better: today's result is a regression
    stored = json.loads((baseline / "nesc_atmos_09.json").read_text())
    stored["pairs"]["afrc-jsbsim"]["position_error_ft"]["max"] /= 10.0
    (baseline / "nesc_atmos_09.json").write_text(json.dumps(stored))
    proc = run_cli("gate", str(project / "cases"), "--baseline", str(baseline))
    assert proc.returncode == 2 and "nesc_atmos_09.json: changed since the harness wrote it" in proc.stderr  # edited after its manifest
    write_folder_manifest(baseline, [p.name for p in baseline.glob("*.json") if p.name != "manifest.json"])  # as a gate of that run would have
    proc = run_cli("gate", str(project / "cases"), "--baseline", str(baseline))
    assert proc.returncode == 1
    assert "afrc_vs_jsbsim_position" in proc.stdout and "grew from the baseline" in proc.stdout


def test_unusable_input_exits_2_and_the_other_cases_still_run(project):
    (project / "cases" / "bad.toml").write_text("[case\n")
    proc = run_cli("gate", str(project / "cases"))
    assert proc.returncode == 2
    assert "bad.toml" in proc.stderr and "not valid TOML" in proc.stderr and "Traceback" not in proc.stderr
    assert "nesc_atmos_01" in proc.stdout and "nesc_atmos_09" in proc.stdout  # judged all the same


def test_an_unknown_tolerance_quantity_is_unusable_input(project):
    path = project / "cases" / "nesc_atmos_01.toml"
    path.write_text(path.read_text().replace('quantity = "position_error_ft"', 'quantity = "position_err_ft"', 1))
    proc = run_cli("gate", str(path))
    assert proc.returncode == 2 and "quantity: 'position_err_ft' is no difference quantity" in proc.stderr

