"""`harness report`: a self-contained HTML report and its markdown twin, on
two shipped cases shortened to 2 s."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.jsbsim  # these run JSBSim

ROOT = Path(__file__).resolve().parent.parent
CASES = ("nesc_atmos_01", "nesc_atmos_09")


def run_cli(*args):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "harness", *args], capture_output=True, text=True, cwd=ROOT, env=env, timeout=600)


def _project(folder: Path) -> Path:
    (folder / "aircraft").symlink_to(ROOT / "aircraft")
    (folder / "cases").mkdir()
    for name in CASES:
        text = (ROOT / "cases" / f"{name}.toml").read_text().replace("duration_s = 30.0", "duration_s = 2.0")
        (folder / "cases" / f"{name}.toml").write_text(text)
    return folder


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    project = _project(tmp_path_factory.mktemp("project"))
    out = project / "report"
    proc = run_cli("report", str(project / "cases"), "--out", str(out))
    return proc, out


def _section(text: str, name: str) -> str:
    """The HTML of one case's section."""
    start = text.index(f'<h2 id="case-{name}">')
    end = text.find("<h2 ", start + 1)
    return text[start:] if end < 0 else text[start:end]


def test_the_html_is_written_and_self_contained(report):
    proc, out = report
    assert proc.returncode == 0, proc.stdout + proc.stderr
    text = (out / "report.html").read_text()
    assert 'src="http' not in text and "<script src" not in text and "<link" not in text
    assert "url(" not in text  # no external CSS resources either
    sources = re.findall(r'<img [^>]*src="([^"]*)"', text)
    assert len(sources) == (7 + 5) * len(CASES)  # seven figures per case, five against the NESC band
    assert all(s.startswith("data:image/png;base64,") for s in sources)


def test_the_summary_table_names_both_cases(report):
    _, out = report
    text = (out / "report.html").read_text()
    summary = text[text.index('<table class="summary">'):]
    summary = summary[: summary.index("</table>")]
    for name in CASES:
        assert f"<td>{name}</td>" in summary
    assert "all 6 tolerances pass" in summary and "inside the band nesc: afrc " in summary


def test_each_case_has_its_identity_metrics_and_settings(report):
    _, out = report
    text = (out / "report.html").read_text()
    for name in CASES:
        section = _section(text, name)
        assert "t = 0 identity" in section and "<td>external_moment</td>" in section
        assert "<th>afrc-jsbsim: quantity</th>" in section and "<th>afrc-reference: quantity</th>" in section
        # the tolerance on afrc-jsbsim position_error_ft, judged by the gate
        row = re.search(r"<tr><td>position_error_ft</td>.*?</tr>", section).group(0)
        assert re.search(r"<td>max &lt;= [0-9.e+-]+</td><td class=\"pass\">pass</td>", row), row
        assert "TP method tp_rk2" in section and "<td>gravity model</td><td>J2</td>" in section


def test_a_band_table_for_case_1(report):
    _, out = report
    section = _section((out / "report.html").read_text(), "nesc_atmos_01")
    assert "Against the band nesc (NESC SIMs 04, 05, 06)" in section
    assert "<th>afrc: quantity</th><th>band spread</th><th>floor</th><th>distance from median</th><th>ratio</th>" in section
    assert "<th>vs sim04</th>" in section and "<td>altitude_ft</td>" in section
    assert "over the case&#x27;s output times, 0 to 2 s" in section
    assert "sim05 (NESC SIM 05): time float32 stamps of a 0.1 s grid, snapped to it." in section


def test_the_markdown_has_the_same_sections_and_its_plots(report):
    _, out = report
    md = (out / "report.md").read_text()
    assert "## Summary" in md and all(f"## {name}" in md for name in CASES)
    assert md.count("### t = 0 identity") == len(CASES) and "| afrc-jsbsim: quantity |" in md
    assert "### Against the band nesc" in md and "| afrc: quantity | band spread | floor | distance from median | ratio |" in md
    links = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", md)
    assert len(links) == (7 + 5) * len(CASES)
    for link in links:
        assert link.startswith("plots/") and (out / link).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.slow  # end to end through the command line; CI runs it (pytest -m slow)
def test_a_bad_case_is_named_and_the_others_still_reported(tmp_path):
    project = _project(tmp_path)
    (project / "cases" / "nesc_atmos_09.toml").unlink()  # one good case is enough here
    (project / "cases" / "bad.toml").write_text("[case\n")
    out = project / "report"
    proc = run_cli("report", str(project / "cases"), "--out", str(out))
    assert proc.returncode == 2
    lines = [l for l in proc.stderr.splitlines() if l.startswith("harness report:")]
    assert len(lines) == 1 and "bad.toml" in lines[0] and "not valid TOML" in lines[0]
    assert "Traceback" not in proc.stderr
    text = (out / "report.html").read_text()
    assert '<h2 id="case-nesc_atmos_01">' in text and "unusable input" in text


@pytest.mark.slow  # end to end through the command line; CI runs it (pytest -m slow)
def test_an_entry_case_shows_heating_and_loads(tmp_path):
    (tmp_path / "aircraft").symlink_to(ROOT / "aircraft")
    (tmp_path / "cases").mkdir()
    text = (ROOT / "cases" / "afe_entry.toml").read_text()
    assert "duration_s = 340.0" in text
    (tmp_path / "cases" / "afe_entry.toml").write_text(text.replace("duration_s = 340.0", "duration_s = 100.0"))
    out = tmp_path / "report"
    proc = run_cli("report", str(tmp_path / "cases"), "--out", str(out))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    section = _section((out / "report.html").read_text(), "afe_entry")
    assert "Entry: heating and loads" in section and "Entry: heat rate and load factors" in section
    rows = re.findall(r"<tr><td>(flightpath|reference)</td><td>([0-9.e+-]+)</td>", section)
    assert {engine for engine, _ in rows} == {"flightpath", "reference"}
    # 100 s into the pass: tens of BTU/(ft^2 s), the same from both engines to 4 digits
    peaks = {engine: float(v) for engine, v in rows}
    assert 10.0 < peaks["flightpath"] < 200.0 and peaks["flightpath"] == peaks["reference"]
    assert "t = 0 identity" in section and "does not fly both afrc and jsbsim" in section
