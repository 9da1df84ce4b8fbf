"""harness.pipeline, the Python API: one function flies, compares and
judges a case, and the command line writes exactly what it returns."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from harness.pipeline import fly_case

pytestmark = pytest.mark.jsbsim

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def short_case(tmp_path_factory):
    """NESC case 6 shortened to 2 s, in a scratch project."""
    project = tmp_path_factory.mktemp("project")
    (project / "aircraft").symlink_to(ROOT / "aircraft")
    (project / "cases").mkdir()
    text = (ROOT / "cases" / "nesc_atmos_06.toml").read_text().replace("duration_s = 30.0", "duration_s = 2.0")
    path = project / "cases" / "nesc_atmos_06.toml"
    path.write_text(text)
    return path


def test_the_command_line_writes_what_the_api_returns(short_case, tmp_path):
    result = fly_case(short_case)
    assert result.error is None and not result.failures
    assert set(result.frames) == {"afrc", "reference", "jsbsim"}
    flown = ["afrc-jsbsim", "afrc-reference", "jsbsim-reference"]
    against_sims = [f"{e}-sim{k:02d}" for k in range(1, 7) for e in ("afrc", "reference", "jsbsim")]
    assert list(result.differences) == flown + against_sims + ["afrc-nesc", "reference-nesc", "jsbsim-nesc"]
    assert result.identity is not None and all(r["passed"] for r in result.identity)
    assert result.checks and all(c.passed for c in result.checks)
    out = tmp_path / "run"
    done = subprocess.run([sys.executable, "-m", "harness", "run", str(short_case), "--out", str(out), "--no-recording"],
                          capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    # every engine is deterministic: the same flight, the same metrics to the bit
    assert json.loads((out / "metrics.json").read_text()) == json.loads(json.dumps(result.metrics_json()))


def test_unusable_input_is_a_result_with_its_error_not_an_exception(tmp_path):
    bad = tmp_path / "cases" / "bad.toml"
    bad.parent.mkdir()
    bad.write_text("[case]\nname = 'bad'\n")
    result = fly_case(bad)
    assert result.error is not None and str(bad) in result.error
    assert not result.frames and result.case is None


def test_the_readme_example_runs():
    """The five lines of the README's "Python API" section, as written."""
    text = (ROOT / "README.md").read_text()
    block = re.search(r"## Python API\n.*?\n\n((?:    [^\n]*\n)+)", text, flags=re.S).group(1)
    code = "\n".join(line[4:] for line in block.splitlines())
    assert "fly_case" in code
    import matplotlib

    matplotlib.use("Agg")
    import os

    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        namespace: dict = {}
        exec(compile(code, "README.md", "exec"), namespace)
    finally:
        os.chdir(cwd)
    # the case's own afrc_vs_jsbsim_position limit, 5e-6 ft (measured 2.7e-6 ft)
    assert namespace["diff"]["altitude_ft"].abs().max() < 5e-6
