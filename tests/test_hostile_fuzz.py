"""Hostile input (issue 14, "Also"): a property-based fuzz of the shipped
case files.  Hypothesis mutates one line of a shipped case (drops it,
doubles it, retypes its value, puts an out-of-range number, a deeply nested
array, odd Unicode or a hostile path there, or adds an unknown key) and
`harness check` must then either pass cleanly (exit 0, nothing on stderr)
or refuse with exit 2 and one line naming the mutant file: never a
traceback, another exit code, or a hang (each example has a deadline)."""

from __future__ import annotations

import contextlib
import functools
import io
import json
import math
import re
from datetime import timedelta
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from harness import cli

pytestmark = pytest.mark.jsbsim  # check asks JSBSim to load each vehicle once (memoized below)

ROOT = Path(__file__).resolve().parent.parent
CASES = sorted((ROOT / "cases").glob("*.toml"))
KEY_LINE = re.compile(r"^\s*[A-Za-z_][A-Za-z0-9_]*\s*=")
DEADLINE = timedelta(seconds=20)  # a check of an unmutated case takes under 1 s here; a hang is what this catches


@pytest.fixture(scope="module")
def project(tmp_path_factory):
    """A project folder (the shipped aircraft, a cases/ for the mutants),
    with JSBSim's load of a vehicle memoized: the mutants change the case,
    not the aircraft files."""
    root = tmp_path_factory.mktemp("fuzz")
    (root / "aircraft").symlink_to(ROOT / "aircraft")
    (root / "cases").mkdir()
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(cli, "check_loads", functools.cache(cli.check_loads))
        yield root


def _toml_float(x: float) -> str:
    if math.isnan(x):
        return "nan"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return repr(x)


def _toml_string(text: str) -> str:
    return json.dumps(text, ensure_ascii=False)  # JSON's escapes are TOML's; a control character TOML refuses is a parse error, also fine


VALUES = st.one_of(
    st.integers(min_value=-(2**70), max_value=2**70).map(str),  # past int64 too
    st.floats(allow_nan=True, allow_infinity=True).map(_toml_float),
    st.sampled_from(["true", "false", "0", "-0.0", "1e308", "-1e308", "5e-324", "1e-300", "0.0001", "-1", "360.0", "1e12"]),
    st.text(st.characters(codec="utf-8"), max_size=12).map(_toml_string),  # RTL marks, combining, NUL, emoji, ...
    st.sampled_from(['"base\\n"', '""', '"../../etc/passwd"', '"/dev/zero"', '"harness:nesc_data/none.csv.gz"', '"harness:../../pyproject.toml"',
                     '"afrc"', '"jsbsim"', '"J8"', '"eci"', '"rk4"', '"nesc"', '"wgs84"']),
    st.lists(st.one_of(st.integers(-3, 3).map(str), st.sampled_from(['"afrc"', '"jsbsim"', '"reference"', '"flightpath"', '"x"'])),
             max_size=4).map(lambda xs: "[" + ", ".join(xs) + "]"),
    st.integers(1, 6000).map(lambda n: "[" * n + "]" * n),  # deep nesting
    st.sampled_from(["{ a = 1 }", "{}", "[{ name = 1 }]", "1979-05-27T07:32:00Z"]),
)


@st.composite
def mutants(draw):
    """(case file name, mutated text, what was done)."""
    source = draw(st.sampled_from(CASES))
    lines = source.read_text(encoding="utf-8").splitlines()
    keyed = [i for i, line in enumerate(lines) if KEY_LINE.match(line) or line.lstrip().startswith("[")]
    i = draw(st.sampled_from(keyed))
    how = draw(st.sampled_from(["drop", "double", "value", "unknown key", "deep table"]))
    line = lines[i]
    if how == "drop":
        lines[i:i + 1] = []
    elif how == "double":
        lines.insert(i, line)
    elif how == "unknown key":
        lines.insert(i + 1, f"{draw(st.from_regex(r'[a-z_]{1,12}', fullmatch=True))} = {draw(VALUES)}")
    elif how == "deep table":
        lines.insert(i + 1, "[" + ".".join(["t"] * draw(st.integers(1, 3000))) + "]")
    elif KEY_LINE.match(line):
        key = line.split("=", 1)[0]
        lines[i] = f"{key}= {draw(VALUES)}"
    else:  # a table header: a value in its place
        lines[i] = f"{line.strip('[] ')} = {draw(VALUES)}"
    return source.name, "\n".join(lines) + "\n", f"{how} at line {i + 1}: {line!r} -> {lines[i] if i < len(lines) else ''!r}"


@settings(max_examples=200, deadline=DEADLINE, suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(mutant=mutants())
def test_a_mutated_case_passes_or_is_refused_in_one_line(project, mutant):
    name, text, what = mutant
    path = project / "cases" / name
    path.write_text(text, encoding="utf-8")
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = cli.main(["check", str(path)])
    lines = err.getvalue().strip().splitlines()
    assert "Traceback" not in err.getvalue() + out.getvalue(), (what, err.getvalue())
    if code == 0:
        assert lines == [], (what, lines)
    else:
        assert code == 2, (what, code, lines)
        assert len(lines) == 1 and str(path) in lines[0], (what, lines)
