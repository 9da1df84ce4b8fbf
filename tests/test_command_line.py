"""The command line as a user meets it: help, version and exit statuses on
every command, folders where a case is asked for, -q and -v, progress that
knows a terminal from a log, the gate's --engines, its refusal of a case
with nothing to judge and of two cases with one name, JUnit that carries
values and times, CSV and provenance in the files, and --spawn where no
viewer can start."""

from __future__ import annotations

import json
import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import pandas as pd
import pytest

from harness.cli import EXIT_CODES, build_parser, main
from harness.engines import ENGINES
from projects import short_project

ROOT = Path(__file__).resolve().parent.parent
COMMANDS = tuple(EXIT_CODES)


@pytest.fixture
def project(tmp_path):
    """Cases 1 and 9 shortened to 1 s, in a scratch project."""
    return short_project(tmp_path, ("nesc_atmos_01", "nesc_atmos_09"), 1.0)


def _without_tolerances(text: str) -> str:
    return "".join(table for table in re.split(r"(?m)^(?=\[)", text) if not table.startswith("[tolerances."))


def test_bare_harness_prints_its_commands_and_exits_0(capsys):
    assert main([]) == 0
    out = capsys.readouterr().out
    assert out.startswith("usage: harness") and all(c in out for c in COMMANDS)


def test_version_names_harness_and_jsbsim(capsys):
    with pytest.raises(SystemExit) as exc:
        build_parser().parse_args(["--version"])
    assert exc.value.code == 0
    from importlib import metadata

    assert re.match(rf"harness {re.escape(metadata.version('harness'))} \(JSBSim {re.escape(metadata.version('jsbsim'))}, ", capsys.readouterr().out)


@pytest.mark.parametrize("command", COMMANDS)
def test_every_command_states_its_exit_statuses_and_explains_its_arguments(command, capsys):
    assert main([command, "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())  # argparse wraps lines
    assert f"exit status: {EXIT_CODES[command]}; 130 interrupted." in text
    assert "-q, --quiet" in text and "-v, --verbose" in text
    parser = build_parser()._subparsers._group_actions[0].choices[command]
    for action in parser._actions:
        assert action.help, f"harness {command}: {action.dest} has no help"
        if action.dest == "engines":
            assert all(e in action.help for e in ENGINES)


def test_check_takes_a_folder_and_closes_with_a_count(capsys):
    assert main(["check", str(ROOT / "cases")]) == 0
    out = capsys.readouterr().out
    n = len(list((ROOT / "cases").glob("*.toml")))
    assert out.rstrip().endswith(f"# {n} case files checked: all valid") and out.count("# vehicle check: JSBSim") == n
    assert main(["check", "-q", str(ROOT / "cases")]) == 0
    assert capsys.readouterr().out == f"# {n} case files checked: all valid\n"


def test_check_refuses_a_tolerance_on_an_unknown_quantity(project, capsys):
    path = project / "cases" / "nesc_atmos_01.toml"
    text = path.read_text()
    assert 'quantity = "position_error_ft"' in text
    path.write_text(text.replace('quantity = "position_error_ft"', 'quantity = "position_eror_ft"', 1))
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert "position_eror_ft" in err and err.count("\n") == 1


@pytest.mark.parametrize("command", ("check", "gate", "report", "run"))
def test_two_case_files_with_one_name_are_refused_before_anything_flies(project, command, capsys):
    (project / "cases" / "copy.toml").write_text((project / "cases" / "nesc_atmos_01.toml").read_text())
    args = [command, str(project / "cases")] + (["--out", str(project / "out")] if command in ("report", "run") else [])
    assert main(args) == 2
    err = capsys.readouterr().err
    assert "case name 'nesc_atmos_01' is also the name of" in err and "Traceback" not in err
    assert not (project / "out").exists() or not any((project / "out").iterdir())


@pytest.mark.jsbsim
def test_gate_engines_skips_the_tolerances_of_engines_left_out_and_says_so(project, capsys):
    junit = project / "gate.xml"
    assert main(["gate", str(project / "cases"), "--engines", "afrc,jsbsim", "--junit", str(junit)]) == 0
    out = capsys.readouterr().out
    assert re.search(r"afrc_vs_truth_position\s+afrc-reference .* skipped: reference not flown in this run", out)
    assert re.search(r"flightpath_vs_truth_position .* skipped: flightpath and reference not flown in this run", out)
    assert "2 cases, 13 checks, 0 failed, 5 skipped, 0 cases in error" in out
    suites = ET.parse(junit).getroot().findall("testsuite")
    assert [s.get("skipped") for s in suites] == ["2", "3"]
    for suite in suites:
        flight, *cases = suite.findall("testcase")
        assert int(suite.get("tests")) == 1 + len(cases)
        # the flight is a test case of its own, with the case's time; a tolerance is judged in none
        assert flight.get("name") == "flight" and float(flight.get("time")) == float(suite.get("time")) > 0.0
        assert all(float(case.get("time")) == 0.0 for case in cases)
        for case in cases:
            props = {p.get("name"): p.get("value") for p in case.find("properties")}
            if case.find("skipped") is not None:
                assert "value" not in props and "not flown" in case.find("skipped").get("message")
            else:  # a passing check carries its value, below its limit
                assert case.find("failure") is None and float(props["value"]) <= float(props["limit"])
                assert f"= {props['value']} <= {props['limit']}" in case.find("system-out").text


@pytest.mark.jsbsim
def test_gate_fails_a_case_with_nothing_to_judge(project, capsys):
    path = project / "cases" / "nesc_atmos_01.toml"
    path.write_text(_without_tolerances(path.read_text()))
    junit = project / "gate.xml"
    assert main(["gate", str(path), "--engines", "afrc", "--junit", str(junit)]) == 1
    out = capsys.readouterr().out
    assert "FAILED: nothing judged: the case has no tolerances" in out and "1 cases with nothing judged" in out
    suite = ET.parse(junit).getroot().find("testsuite")
    assert suite.get("failures") == "1" and suite.find("testcase/failure").get("message").startswith("nothing judged")
    assert int(suite.get("tests")) == len(suite.findall("testcase")) == 2  # the flight, and the verdict that nothing was judged
    capsys.readouterr()
    # quiet: what failed and the closing line, not the table of every check
    assert main(["gate", str(path), "--engines", "afrc", "-q"]) == 1
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 3 and lines[0].startswith("case ") and "FAILED: nothing judged" in lines[1] and lines[2].startswith("1 cases, 0 checks")


@pytest.mark.jsbsim
def test_run_a_folder_quietly_with_csv_and_provenance_in_every_file(project, capsys):
    from harness.sinks.files import read_provenance

    out = project / "out"
    assert main(["run", str(project / "cases"), "--engines", "afrc,jsbsim", "--out", str(out), "--csv", "--no-recording", "-q"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split(":")[0] for line in lines] == ["nesc_atmos_01", "nesc_atmos_09"] and all(": wrote " in line for line in lines)
    for name in ("nesc_atmos_01", "nesc_atmos_09"):
        folder = out / name
        manifest = json.loads((folder / "manifest.json").read_text())
        metrics = json.loads((folder / "metrics.json").read_text())
        assert metrics["provenance"] == manifest["provenance"] and "largest |value|" in metrics["metric_definitions"]["max"]
        for parquet in folder.glob("*.parquet"):
            assert read_provenance(parquet) == manifest["provenance"], parquet
        assert manifest["provenance"]["case_file"] == str((project / "cases" / f"{name}.toml").resolve())
        for engine in ("afrc", "jsbsim"):
            parquet, csv = pd.read_parquet(folder / f"{engine}.parquet"), pd.read_csv(folder / f"{engine}.csv")
            assert list(csv.columns) == list(parquet.columns)
            # every double read back as written (17 significant digits)
            for column in parquet.columns:
                a, b = parquet[column].to_numpy(dtype=float), csv[column].to_numpy(dtype=float)
                assert all(x == y or (math.isnan(x) and math.isnan(y)) for x, y in zip(a, b)), column
            assert manifest["files"][f"{engine}.csv"]["bytes"] == (folder / f"{engine}.csv").stat().st_size


@pytest.mark.jsbsim
def test_spawn_without_a_display_warns_and_still_exits_0(project, capsys, monkeypatch):
    for variable in ("DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET"):
        monkeypatch.delenv(variable, raising=False)
    out = project / "out"
    assert main(["run", str(project / "cases" / "nesc_atmos_01.toml"), "--engines", "afrc", "--out", str(out), "--spawn"]) == 0
    err = capsys.readouterr().err
    assert err.startswith("harness run: warning: nesc_atmos_01: cannot open a Rerun viewer") and (out / "run.rrd").is_file()
    assert json.loads((out / "manifest.json").read_text())["exit_status"] == 0


@pytest.mark.jsbsim
def test_progress_in_a_log_is_plain_lines_with_v_and_nothing_without(project, capsys):
    cases = str(project / "cases")
    assert main(["gate", cases, "--engines", "afrc,jsbsim"]) == 0
    plain = capsys.readouterr().err
    assert main(["gate", cases, "--engines", "afrc,jsbsim", "-v"]) == 0
    verbose = capsys.readouterr().err
    for text in (plain, verbose):
        assert "\r" not in text and "\x1b" not in text  # capsys is not a terminal: no bar's carriage returns or escapes
    lines = verbose.splitlines()
    assert plain == "" and [line[:6] for line in lines] == ["[1/2] ", "[2/2] "], verbose
    assert sorted(line[6:] for line in lines) == ["nesc_atmos_01: flown", "nesc_atmos_09: flown"]


def test_root_names_the_project_of_a_case_that_lives_elsewhere(project, tmp_path_factory, capsys, monkeypatch):
    from harness.case import ROOT_VARIABLE

    monkeypatch.setenv(ROOT_VARIABLE, "")  # main sets it for its workers; restored after the test
    elsewhere = tmp_path_factory.mktemp("elsewhere") / "case.toml"
    elsewhere.write_text((project / "cases" / "nesc_atmos_01.toml").read_text())
    assert main(["check", str(elsewhere)]) == 2
    assert "name the project folder with --root DIR" in capsys.readouterr().err
    assert main(["check", str(elsewhere), "--root", str(project)]) == 0
    assert f"project root {project.resolve()}" in capsys.readouterr().out
    # JSBSim's own catalogue: found, and what the harness's reader cannot model is named, not dropped
    elsewhere.write_text(elsewhere.read_text().replace('vehicle = "nesc_sphere_cd0"', 'vehicle = "ball"'))
    assert main(["check", str(elsewhere), "--root", "jsbsim"]) == 2
    assert "aircraft/ball/ball.xml:" in capsys.readouterr().err


@pytest.mark.parametrize("args", (["check", ""], ["run", ""], ["gate", "", "x.toml"], ["report", "", "--out", "r"], ["view", " "]))
def test_an_empty_path_is_refused_not_taken_for_this_folder(args, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(args) == 2
    assert "an empty path" in capsys.readouterr().err and not list(tmp_path.iterdir())


@pytest.mark.parametrize("engines, words", (("afrc,,jsbsim", "an empty engine name"), ("jsbsim,bogus", "bogus not available"), ("afrc,afrc", "afrc named twice")))
def test_engines_are_checked_once_before_any_case_is_read(project, engines, words, capsys):
    assert main(["gate", str(project / "cases"), "--engines", engines]) == 2
    captured = capsys.readouterr()
    assert captured.err.count("\n") == 1 and words in captured.err and captured.out == ""


def test_an_unreadable_file_is_no_duplicate_of_the_case_whose_name_its_stem_is(project, capsys, tmp_path_factory):
    other = tmp_path_factory.mktemp("other") / "nesc_atmos_01.toml"
    other.write_text("x = 1\n")
    assert main(["check", str(project / "cases" / "nesc_atmos_01.toml"), str(other)]) == 2
    err = capsys.readouterr().err
    assert "is also the name of" not in err and err.count("\n") == 1 and str(other) in err


def test_provenance_that_is_not_the_harness_s_reads_as_none(tmp_path):
    import pyarrow as pa
    import pyarrow.parquet as pq

    from harness.sinks.files import PROVENANCE_KEY, read_provenance

    for raw in (b"[1, 2]", b"{bad", b"\xff\xfe", b"[" * 100_000, b"null"):
        table = pa.table({"time": [0.0]}).replace_schema_metadata({PROVENANCE_KEY: raw})
        pq.write_table(table, tmp_path / "x.parquet")
        assert read_provenance(tmp_path / "x.parquet") == {}, raw[:10]


@pytest.mark.parametrize("command", ["check", "run"])
def test_a_vehicle_the_cases_inputs_no_longer_supply_is_refused_naming_the_case(command, tmp_path, capsys):
    """hl10_boost with its elevator input renamed (found by the hostile
    fuzz test): the aircraft file then reads a property no one supplies.
    The refusal is one line that names the case, which is what was
    edited, before the aircraft file and its line (in `check cases/` it
    was the only way to tell which case)."""
    root = Path(__file__).resolve().parent.parent
    (tmp_path / "aircraft").symlink_to(root / "aircraft")
    (tmp_path / "cases").mkdir()
    case = tmp_path / "cases" / "hl10_boost.toml"
    text = (root / "cases" / "hl10_boost.toml").read_text()
    assert 'property = "fcs/elevator-pos-rad"' in text
    case.write_text(text.replace('property = "fcs/elevator-pos-rad"', 'property = "afrc"'))
    args = [command, str(case)] + (["--out", str(tmp_path / "out"), "--no-recording"] if command == "run" else [])
    assert main(args) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"harness {command}: {case}: case.vehicle: "), lines
    assert "hl10_rocket.xml:" in lines[0] and "reads 'fcs/elevator-pos-rad', which no one supplies" in lines[0]
