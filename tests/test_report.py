"""`harness report`: a self-contained HTML report and its markdown twin, on
two shipped cases shortened to 2 s."""

from __future__ import annotations

import hashlib
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from projects import short_project

pytestmark = pytest.mark.jsbsim  # these run JSBSim

ROOT = Path(__file__).resolve().parent.parent
CASES = ("nesc_atmos_01", "nesc_atmos_09")
# figures a case: its story (differences, flight, Euler angles), its same-point
# models (gravitation, geodesy) and five against the NESC band
PLOTS = 3 + 2 + 5


def run_cli(*args):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "harness", *args], capture_output=True, text=True, cwd=ROOT, env=env, timeout=600)


def _project(folder: Path) -> Path:
    return short_project(folder, CASES, 2.0)


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    project = _project(tmp_path_factory.mktemp("project"))
    out = project / "report"
    proc = run_cli("report", str(project / "cases"), "--out", str(out))
    return proc, out


def _section(text: str, name: str) -> str:
    """The HTML of one case's section."""
    start = text.index(f'<h2 id="case-{name}">')
    end = text.find("</section>", start + 1)
    return text[start:] if end < 0 else text[start:end]


def test_the_html_is_written_and_self_contained(report):
    proc, out = report
    assert proc.returncode == 0, proc.stdout + proc.stderr
    text = (out / "report.html").read_text()
    assert 'src="http' not in text and "<script src" not in text and "<link" not in text
    style = text[text.index("<style>"):text.index("</style>")]
    assert "url(" not in style and "@import" not in style  # no external CSS resources either (the browser test sees every request)
    sources = re.findall(r'<img [^>]*src="([^"]*)"', text)
    assert len(sources) == PLOTS * len(CASES)
    assert all(s.startswith("data:image/png;base64,") for s in sources)
    # the zoomable differences: plotly.js inlined once, one figure a case
    assert text.count("<script>") == 1 + len(CASES) and text.count('Plotly.newPlot("interactive-case-') == len(CASES)


def test_the_summary_table_names_both_cases(report):
    _, out = report
    text = (out / "report.html").read_text()
    summary = text[text.index('<table class="summary">'):]
    summary = summary[: summary.index("</table>")]
    for name in CASES:
        assert f'<td><a href="#case-{name}">{name}</a></td>' in summary
    assert "all 6 tolerances pass" in summary and "inside the band nesc: afrc " in summary


def test_the_verdict_comes_first_and_the_band_does_not_contradict_the_gate(report):
    _, out = report
    text = (out / "report.html").read_text()
    banner = text[text.index('<div class="banner'):]
    assert text.index('<div class="banner') < text.index('<h2 id="summary">')
    assert banner.startswith('<div class="banner pass" id="verdict"><strong>2 of 2 cases pass</strong>')
    # the band is shown, not judged: a quantity outside it is a warning beside a passing gate, never a red cell
    summary = text[text.index('<table class="summary">'):]
    summary = summary[: summary.index("</table>")]
    assert 'class="fail"' not in summary
    for row in re.findall(r"<tr>.*?</tr>", summary)[1:]:
        band = re.findall(r"<td( class=\"(\w+)\")?>([^<]*)</td>", row)[-1]
        assert band[1] in ("pass", "warn") and ("(shown, not a tolerance)" in band[2]) == (band[1] == "warn"), row


def test_the_evidence_is_collapsed_and_the_provenance_is_last(report):
    _, out = report
    text = (out / "report.html").read_text()
    for name in CASES:
        section = _section(text, name)
        assert section.index("Verifies:") < section.index('class="verdict pass"') < section.index("interactive-case-") < section.index("<details>")
        summaries = re.findall(r"<details><summary>([^<]*)</summary>", section)
        assert summaries[:3] == ["Engines and settings", "t = 0 identity (afrc - jsbsim)", "Metrics per pair"], summaries
    provenance = text[text.index('<h2 id="provenance">'):]
    for name in CASES:
        digest = hashlib.sha256((out.parent / "cases" / f"{name}.toml").read_bytes()).hexdigest()
        assert f"<td>{name}</td>" in provenance and f"<td>{digest}</td>" in provenance
    assert "<td>version_jsbsim</td>" in provenance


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
    assert "over the case&#39;s output times, 0 to 2 s" in section
    assert "sim05 (NESC SIM 05): time float32 stamps of a 0.1 s grid, snapped to it." in section


def test_the_markdown_has_the_same_sections_and_its_plots(report):
    _, out = report
    md = (out / "report.md").read_text()
    assert "## Summary" in md and all(f"## {name}" in md for name in CASES)
    assert md.count("### t = 0 identity") == len(CASES) and "| afrc-jsbsim: quantity |" in md
    assert "### Against the band nesc" in md and "| afrc: quantity | band spread | floor | distance from median | ratio |" in md
    links = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", md)
    assert len(links) == PLOTS * len(CASES)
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


# --------------------------------------------------------------------------
# The report in a real browser: Debian's chromium driven by Playwright (no
# browser download; .ci/run installs chromium and sets HARNESS_BROWSER_REQUIRED,
# so in CI a missing browser fails instead of skipping).

BROWSER_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update", "--disable-sync",
                "--no-first-run", "--disable-quic"]  # fmt: skip  (this machine's closed network: no background connections)


@pytest.fixture(scope="module")
def page(report):
    import shutil

    executable = os.environ.get("HARNESS_CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser")
    if executable is None:
        if os.environ.get("HARNESS_BROWSER_REQUIRED"):
            pytest.fail("no chromium on PATH, and HARNESS_BROWSER_REQUIRED is set")
        pytest.skip("no chromium on PATH (Debian: apt-get install chromium); .ci/run installs it")
    sync_api = pytest.importorskip("playwright.sync_api")
    _, out = report
    errors = []
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=executable, args=BROWSER_ARGS)
        tab = browser.new_page(viewport={"width": 1400, "height": 1000})
        tab.on("console", lambda m: errors.append(f"console {m.type}: {m.text}") if m.type in ("error", "warning") else None)
        tab.on("pageerror", lambda e: errors.append(f"page error: {e}"))
        tab.on("requestfailed", lambda r: errors.append(f"request failed: {r.url}"))
        # self-contained: the page asks for nothing but itself and its data: URIs
        tab.on("request", lambda r: None if r.url.startswith(("file://", "data:")) else errors.append(f"request: {r.url}"))
        tab.goto((out / "report.html").as_uri(), wait_until="load")
        tab.wait_for_function(f"document.querySelectorAll('.js-plotly-plot').length === {len(CASES)}", timeout=30_000)
        yield tab, errors, out
        browser.close()


def test_the_report_renders_in_a_browser_without_errors(page):
    tab, errors, out = page
    assert errors == []
    tab.evaluate("window.scrollTo(0, 0)")  # the page is shared: another test may have scrolled it
    tab.wait_for_function("window.scrollY === 0")
    shot = out / "screenshot.png"
    tab.screenshot(path=str(shot))
    import matplotlib.image

    pixels = matplotlib.image.imread(shot)
    assert pixels.shape[:2] == (1000, 1400) and float(pixels[..., :3].std()) > 0.05  # a page drawn, not a blank one
    # what a reader sees first: the title, then the verdict banner, above the fold
    top = tab.evaluate("document.getElementById('verdict').getBoundingClientRect().top")
    assert 0 < top < 300
    assert tab.inner_text("#verdict").startswith("2 of 2 cases pass")


def test_every_plot_is_drawn_and_every_link_resolves(page):
    tab, _, _ = page
    images = tab.evaluate("[...document.images].map(i => [i.complete, i.naturalWidth, i.naturalHeight])")
    assert len(images) == PLOTS * len(CASES) and all(done and w > 200 and h > 100 for done, w, h in images), images
    # each interactive figure drew one trace per pair and quantity, as SVG
    traces = tab.evaluate("[...document.querySelectorAll('.js-plotly-plot')].map(d => [d.data.length, d.querySelectorAll('g.trace').length])")
    assert all(n > 0 and drawn == n for n, drawn in traces), traces
    links = tab.evaluate("[...document.querySelectorAll('a[href]')].map(a => a.getAttribute('href'))")
    assert len(links) >= 2 * len(CASES) + 2
    missing = tab.evaluate("[...document.querySelectorAll('a[href^=\"#\"]')].map(a => a.getAttribute('href').slice(1)).filter(id => !document.getElementById(id))")
    assert missing == [] and all(h.startswith("#") for h in links)  # self-contained: no link leaves the page
    # the evidence is collapsed until asked for
    assert tab.evaluate("document.querySelectorAll('details[open]').length") == 0
    assert tab.evaluate("document.querySelectorAll('details').length") >= 5 * len(CASES)


def test_a_summary_link_scrolls_to_its_case_and_a_drag_zooms_its_differences(page):
    tab, _, _ = page
    name = CASES[1]
    tab.click(f"table.summary a[href='#case-{name}']")
    tab.wait_for_function(f"Math.abs(document.getElementById('case-{name}').getBoundingClientRect().top) < 5")
    div = f"#interactive-case-{name}"
    before = tab.evaluate(f"document.querySelector('{div}')._fullLayout.xaxis.range.slice()")
    box = tab.locator(f"{div} .nsewdrag").first.bounding_box()
    y = box["y"] + box["height"] / 2
    tab.mouse.move(box["x"] + 0.2 * box["width"], y)
    tab.mouse.down()
    tab.mouse.move(box["x"] + 0.5 * box["width"], y + 2, steps=8)
    tab.mouse.up()
    tab.wait_for_function(f"document.querySelector('{div}')._fullLayout.xaxis.range[1] < {before[1]} * 0.9")
    after = tab.evaluate(f"document.querySelector('{div}')._fullLayout.xaxis.range")
    # the box dragged over 20-50 % of the axis is what the axis now spans, within 3 % of the span: the drag is in
    # whole pixels of a ~1000 px plot area (0.1 % of it); the test holds the zoom, not plotly's pixel arithmetic
    span = before[1] - before[0]
    assert after[0] == pytest.approx(before[0] + 0.2 * span, abs=0.03 * span) and after[1] == pytest.approx(before[0] + 0.5 * span, abs=0.03 * span)



def test_names_that_differ_only_in_punctuation_get_their_own_anchors():
    from harness.sinks.report import _anchor, _anchors

    names = ["h.a", "h-a", "h_a", "h~2e~a", "hé", "h e"]
    anchors = [_anchor(n) for n in names]
    assert len(set(anchors)) == len(names) and anchors[1] == "case-h-a" and all(" " not in a for a in anchors)
    # one name twice (two unreadable files of one stem): still one anchor each
    assert _anchors([{"name": "x"}, {"name": "x"}, {"name": "x~2"}]) == ["case-x", "case-x~2", "case-x~7e~2"]


def test_text_from_a_case_file_cannot_make_markdown_of_its_own():
    from harness.sinks.report import render

    hostile = "T </script><script>alert(1)</script> | [x](javascript:alert(2)) <img src=x onerror=alert(3)>\n# heading *b* `c`"
    md = render("sweep.md.j2", True, title="t", items=[("h3", hostile), ("p", hostile), ("table", ("", ["a"], [[(hostile, False)]])),
                                                      ("links", [(hostile, [(hostile, "x.html")])])])
    assert "<script" not in md and "<img" not in md and "\n# heading" not in md
    assert not re.search(r"(?<!\\)\]\(javascript", md)  # the bracket escaped: no link
    # a block's first character, emphasis, strike-through and entities: shown as typed
    lead = render("sweep.md.j2", True, title="t", items=[("p", "# not a heading _u_ ~~s~~ &amp; x_y"), ("p", "1. not a list"), ("p", "> no quote")])
    assert "\\# not a heading \\_u\\_ \\~\\~s\\~\\~ &amp;amp; x_y" in lead and "\n1\\. not a list" in lead and "\n\\> no quote" in lead
    # each of the five: shown, escaped (h3, p, the table cell, the link's text and its label)
    assert md.count("&lt;script>") == md.count("&lt;img") == md.count("\\[x\\]") == 5 and md.count("&lt;/script>") == 10
