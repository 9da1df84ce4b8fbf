"""Hostile input (issue 14): one fault test per defect a hostile session
found, named for it.  Each fails on the code before its fix; the command
line is driven in this process (harness.cli.main), as a user would.
Expected everywhere: exit 2 and one line naming the file and the field,
never a traceback."""

from __future__ import annotations

import contextlib
import os
import re
import signal
from pathlib import Path

import pytest

from harness.cli import main
from harness.sinks.files import read_manifest, write_folder_manifest

pytestmark = pytest.mark.kernel  # refusals before any flight: no JSBSim run, seconds

ROOT = Path(__file__).resolve().parent.parent
SPHERE = (ROOT / "aircraft" / "nesc_sphere" / "nesc_sphere.xml").read_text()


@pytest.fixture
def project(tmp_path):
    """A project with a copy of the sphere (aircraft/sphere) and of case 6
    flying it, 1 s."""
    (tmp_path / "aircraft" / "sphere").mkdir(parents=True)
    (tmp_path / "aircraft" / "sphere" / "sphere.xml").write_text(SPHERE.replace('name="nesc_sphere"', 'name="sphere"'))
    (tmp_path / "cases").mkdir()
    text = (ROOT / "cases" / "nesc_atmos_06.toml").read_text().replace('vehicle = "nesc_sphere"', 'vehicle = "sphere"').replace("duration_s = 30.0", "duration_s = 1.0")
    (tmp_path / "cases" / "c.toml").write_text(text)
    return tmp_path


def _one_line(capsys, *words):
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    for w in words:
        assert w in lines[0], lines[0]
    return lines[0]


def _case(project, old, new):
    path = project / "cases" / "c.toml"
    text = path.read_text()
    assert old in text, old
    path.write_text(text.replace(old, new, 1))
    return str(path)


@pytest.mark.parametrize(
    "old, new, words",
    [
        ("duration_s = 1.0", "duration_s = 1e12", ["case.dt_s", "1e+15 steps", "over the limit of 1e+08"]),
        ("dt_s = 0.001 ", "dt_s = 1e-300 ", ["case.dt_s", "steps, over the limit"]),
    ],
    ids=["duration 1e12 s", "dt 1e-300 s"],
)
def test_defect_2_absurd_sizes_are_refused_in_check(project, capsys, old, new, words):
    assert main(["check", _case(project, old, new)]) == 2
    _one_line(capsys, "c.toml", *words)


def test_defect_2_too_many_output_rows(project, capsys):
    # 2e7 rows of ~75 columns: 12 GB a trajectory
    path = _case(project, "duration_s = 1.0", "duration_s = 2000.0")
    path = _case(project, "dt_s = 0.001 ", "dt_s = 0.0001 ")
    path = _case(project, "output_dt_s = 0.1 ", "output_dt_s = 0.0001 ")
    assert main(["check", path]) == 2
    _one_line(capsys, "case.output_dt_s", "2e+07 output rows, over the limit of 1e+06")


@pytest.mark.parametrize("output_dt", ["0.6", "5.0"])
def test_defect_3_an_output_interval_that_does_not_divide_the_duration(project, capsys, output_dt):
    # 0.6 s in 1.0 s flew to 1.2 s; 5 s in 1.0 s flew nothing: both exit 0
    assert main(["check", _case(project, "output_dt_s = 0.1 ", f"output_dt_s = {output_dt} ")]) == 2
    _one_line(capsys, "case.output_dt_s", "must divide duration_s = 1 s")


def test_defect_4_deep_nesting_in_the_case_and_the_vehicle(project, capsys):
    path = project / "cases" / "c.toml"
    path.write_text(path.read_text() + "\ndeep = " + "[" * 5000 + "]" * 5000 + "\n")
    assert main(["check", str(path)]) == 2
    _one_line(capsys, "c.toml", "nested too deep")
    xml = project / "aircraft" / "sphere" / "sphere.xml"
    deep = "<sum>" * 20000 + "<value>1</value>" + "</sum>" * 20000
    xml.write_text(SPHERE.replace('name="sphere"', 'name="sphere"').replace("</aerodynamics>", f"<function name='aero/deep'>{deep}</function></aerodynamics>"))
    path.write_text((ROOT / "cases" / "nesc_atmos_06.toml").read_text().replace('vehicle = "nesc_sphere"', 'vehicle = "sphere"'))
    assert main(["run", str(path), "--out", str(project / "out")]) == 2
    _one_line(capsys, "sphere.xml", "nested deeper than 200")


def test_defect_10_check_runs_the_harness_reader_too(project, capsys):
    # An internal-entity DOCTYPE: JSBSim expands it and loads the file, the
    # harness refuses it (no entity is ever expanded), so run would refuse
    # what check passed.
    xml = project / "aircraft" / "sphere" / "sphere.xml"
    text = SPHERE.replace('name="nesc_sphere"', 'name="sphere"')
    xml.write_text(text.replace('<?xml version="1.0"?>', '<?xml version="1.0"?>\n<!DOCTYPE fdm_config [ <!ENTITY w "32.174049"> ]>', 1))
    assert main(["check", str(project / "cases" / "c.toml")]) == 2
    _one_line(capsys, "sphere.xml", "DOCTYPE")


@pytest.mark.parametrize(
    "old, new, words",
    [
        ('<emptywt unit="LBS"> 32.174049 </emptywt>', '<emptywt unit="LBS"> -32.174049 </emptywt>', ["mass is -1 slug"]),
        ('<ixx unit="SLUG*FT2"> 3.6 </ixx>', '<ixx unit="SLUG*FT2"> 0.0 </ixx>', ["not positive definite"]),
        ('<ixx unit="SLUG*FT2"> 3.6 </ixx>', '<ixx unit="SLUG*FT2"> 8.0 </ixx>', ["triangle inequality", "3.6 + 3.6 < 8"]),
    ],
    ids=["negative mass", "zero inertia", "triangle inequality"],
)
def test_defect_11_a_vehicle_that_is_no_rigid_body(project, capsys, old, new, words):
    xml = project / "aircraft" / "sphere" / "sphere.xml"
    text = xml.read_text()
    assert old in text
    xml.write_text(text.replace(old, new))
    assert main(["run", str(project / "cases" / "c.toml"), "--out", str(project / "out")]) == 2
    _one_line(capsys, "sphere.xml", "<mass_balance>", *words)


@pytest.mark.parametrize("engines, words", [(",", ["an empty engine name"]), ("afrc,afrc", ["afrc named twice"])])
def test_defect_12_engines_that_name_nothing_or_twice(project, capsys, engines, words):
    out = project / "out"
    out.mkdir()
    (out / "afrc.parquet").write_text("an earlier run")
    assert main(["run", str(project / "cases" / "c.toml"), "--engines", engines, "--out", str(out)]) == 2
    _one_line(capsys, "--engines", *words)
    assert (out / "afrc.parquet").read_text() == "an earlier run"  # the earlier run is not deleted


@pytest.mark.parametrize("repeat", ["0", "-3", "99999999999999999999999"])
def test_defect_12_bench_repeat_outside_its_range(project, capsys, repeat):
    # 0 printed "nan %", -3 --json emitted NaN; a re-test found 1e22 ran until killed.
    assert main(["bench", str(project / "cases" / "c.toml"), "--repeat", repeat, "--json"]) == 2
    _one_line(capsys, "harness bench: argument --repeat", "is outside 1..1000")


@pytest.mark.parametrize("command", ["gate", "report", "explain"])
@pytest.mark.parametrize("workers, words", [("0", "outside 1..256"), ("-3", "outside 1..256"), ("100000", "outside 1..256"), ("x", "'x' is not a whole number")])
def test_retest_workers_outside_their_range(project, capsys, command, workers, words):
    # The re-test: --workers 100000 started 4,350 processes and exhausted 24 GB; 0 and -3 were taken silently;
    # 'x' printed argparse's usage over three lines.
    extra = ["--out", str(project / "r")] if command == "report" else []
    assert main([command, str(project / "cases" / "c.toml"), "--workers", workers, *extra]) == 2
    _one_line(capsys, f"harness {command}: argument --workers", words)


def test_retest_never_more_workers_than_cases(project, monkeypatch):
    from harness import pipeline

    started = []
    monkeypatch.setattr(pipeline, "worker_pool", lambda n: started.append(n) or (_ for _ in ()).throw(SystemExit))
    with pytest.raises(SystemExit):
        pipeline.fly_cases([str(project / "cases" / "c.toml")] * 3, workers=256)
    assert started == [3]


@pytest.mark.parametrize("where", ["empty", "name too long"])
def test_retest_an_output_path_the_file_system_refuses(project, capsys, where):
    # --out "" wrote into the current folder; a 300-character name raised OSError ENAMETOOLONG from output_problem.
    out = "" if where == "empty" else str(project / ("a" * 300))
    assert main(["run", str(project / "cases" / "c.toml"), "--engines", "afrc", "--out", out]) == 2
    _one_line(capsys, "harness run: --out", "an empty path" if where == "empty" else "File name too long")


def test_retest_a_case_name_too_long_for_a_folder(project, capsys):
    assert main(["check", _case(project, 'name = "nesc_atmos_06"', f'name = "{"a" * 5000}"')]) == 2
    _one_line(capsys, "case.name", "characters")


def test_retest_a_tolerance_on_no_quantity_is_refused_in_check(project, capsys):
    # check and run took quantity = "nope" and ignored it; gate refused it only after flying.
    path = _case(project, 'quantity = "position_error_ft"', 'quantity = "nope"')
    assert main(["check", path]) == 2
    _one_line(capsys, "tolerances.", ".quantity", "nope")


@pytest.mark.parametrize("field, old", [("case.name", 'name = "nesc_atmos_06"'), ("case.vehicle", 'vehicle = "sphere"')])
def test_defect_13_a_final_newline_is_no_name(project, capsys, field, old):
    key, _, value = old.partition(" = ")
    path = _case(project, old, f'{key} = "{value.strip(chr(34))}\\n"')
    assert main(["check", path]) == 2
    _one_line(capsys, field)


def test_defect_1_a_nan_stops_every_engine_naming_the_quantity_and_time(project):
    # A drag of 0/0 (the reproduction): every engine hung (the
    # bisection geodesy on NaN, scipy's step control on NaN derivatives).
    # Now each stops at the first non-finite state or derivative, the others
    # still fly, and the run exits 1 in seconds.
    import subprocess
    import sys

    xml = project / "aircraft" / "sphere" / "sphere.xml"
    xml.write_text(xml.read_text().replace("<value> 0.1 </value>", "<quotient><value>0</value><value>0</value></quotient>"))
    env = {"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"}
    proc = subprocess.run([sys.executable, "-m", "harness", "run", str(project / "cases" / "c.toml"), "--out", str(project / "out"), "--no-recording"],
                          capture_output=True, text=True, timeout=120, env=env)
    assert proc.returncode == 1 and "Traceback" not in proc.stdout + proc.stderr
    for engine, words in (("afrc", "position ecef ft is not finite at t = 0.1 s"), ("reference", "the derivative of the velocity eci fps is not finite at t = 0 s"),
                          ("jsbsim", "JSBSim's")):
        line = next(ln for ln in proc.stdout.splitlines() if ln.startswith(f"nesc_atmos_06: {engine} ..."))
        assert "FAILED:" in line and "NonFiniteState" in line and words in line, line


def test_defect_1_the_bisection_oracle_is_bounded():
    import math

    from harness.models import geodesy

    assert all(math.isnan(v) for v in geodesy.nearest_point_bisection(math.nan, 1.0, 2.09e7, 2.08e7))
    assert all(math.isnan(v) for v in geodesy.nearest_point_bisection(2.09e7, 1.0e3, 2.09e7, 1e-300))  # b^2 underflows: no ellipse


def test_defect_1_a_planet_of_no_thickness_is_refused(project, capsys):
    assert main(["check", _case(project, 'preset = "nesc"', 'preset = "nesc"\nsemiminor_ft = 1e-300')]) == 2
    _one_line(capsys, "planet.semiminor_ft", "under 0.5 of the semimajor axis")


@pytest.mark.parametrize("where", ["a file", "under a file", "run.rrd a folder", "not writable"])
def test_defect_5_an_output_folder_that_cannot_take_the_run(project, capsys, where):
    # Each ended in a traceback after every engine had flown.
    out = project / "out"
    if where == "a file":
        out.write_text("mine")
    elif where == "under a file":
        (project / "blocker").write_text("mine")
        out = project / "blocker" / "out"
    elif where == "run.rrd a folder":
        (out / "run.rrd").mkdir(parents=True)
    else:
        out = Path("/proc/harness-out")  # not even root may make a folder there
    assert main(["run", str(project / "cases" / "c.toml"), "--engines", "afrc", "--out", str(out)]) == 2
    _one_line(capsys, "--out")


def test_defect_5_report_and_gate_outputs_are_checked_first(project, capsys):
    (project / "taken").write_text("mine")
    case = str(project / "cases" / "c.toml")
    assert main(["report", case, "--out", str(project / "taken")]) == 2
    _one_line(capsys, "--out", "is a file")
    assert main(["gate", case, "--junit", str(project / "cases")]) == 2
    _one_line(capsys, "--junit", "is a folder, not a file")
    assert main(["gate", case, "--update-baseline", str(project / "taken" / "b")]) == 2
    _one_line(capsys, "--update-baseline", "is a file")


@pytest.mark.parametrize(
    "content, words",
    [
        (None, ["no baseline for case nesc_atmos_06"]),
        (b"\x00\xff\x13binary", ["not a baseline"]),
        (b'{"case": "nesc_atmos_06", "pairs": [1, 2]}', ["not a baseline: expected"]),
        (b'{"case": "nesc_atmos_06", "pairs": {"afrc-jsbsim": {"altitude_ft": {"max": "big"}}}}', ["not a baseline: expected"]),
        (b'{"case": "hl10_boost", "pairs": {}}', ["the baseline of case 'hl10_boost', not of 'nesc_atmos_06'"]),
    ],
    ids=["missing", "binary", "wrong shape", "not a number", "another case"],
)
def test_defect_6_a_baseline_is_checked_before_anything_flies(project, capsys, content, words):
    baseline = project / "baseline"
    baseline.mkdir()
    if content is not None:
        (baseline / "nesc_atmos_06.json").write_bytes(content)
    write_folder_manifest(baseline, [p.name for p in baseline.iterdir()])  # complete as a gate would leave it: the content is what is wrong
    assert main(["gate", str(project / "cases" / "c.toml"), "--baseline", str(baseline)]) == 2
    _one_line(capsys, *words)


def test_defect_6_a_missing_baseline_folder_is_an_error(project, capsys):
    # It was ignored: the gate exited 0 as if it had compared.
    assert main(["gate", str(project / "cases" / "c.toml"), "--baseline", str(project / "nowhere")]) == 2
    _one_line(capsys, "--baseline", "no such folder")


def test_defect_14_a_report_of_nothing_keeps_the_earlier_report(project, capsys):
    out = project / "report"
    out.mkdir()
    (out / "report.html").write_text("the earlier report")
    assert main(["report", str(project / "nosuchdir"), "--out", str(out)]) == 2
    _one_line(capsys, "nosuchdir", "no such file or folder")
    assert (out / "report.html").read_text() == "the earlier report"


def test_defect_14_check_refuses_a_start_afrc_cannot_fly(project, capsys):
    assert main(["check", _case(project, "lat_gd_deg = 0.0", "lat_gd_deg = 90.0")]) == 2
    _one_line(capsys, "initial.lat_gd_deg", "singular at the poles", "89.9")


def _children_named(parent_pid: int, text: str) -> list[int]:
    """The live processes whose parent is `parent_pid` and whose command line holds `text` (Linux /proc)."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            status = (entry / "status").read_text()
            cmdline = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
        except OSError:
            continue
        ppid = int(next(ln.split()[1] for ln in status.splitlines() if ln.startswith("PPid:")))
        state = next(ln.split()[1] for ln in status.splitlines() if ln.startswith("State:"))
        if ppid == parent_pid and text in cmdline and state != "Z":
            found.append(int(entry.name))
    return found


def _long_jsbsim_run(project):
    """`harness run` of a JSBSim flight of a few seconds, started; the
    process and its JSBSim child's pid once the child flies."""
    import subprocess
    import sys
    import time

    # its own file: c.toml stays the short case the test flies afterwards
    text = (project / "cases" / "c.toml").read_text()
    assert "duration_s = 1.0" in text and "dt_s = 0.001 " in text
    path = project / "cases" / "long.toml"
    path.write_text(text.replace("duration_s = 1.0", "duration_s = 30.0", 1).replace("dt_s = 0.001 ", "dt_s = 0.000001 ", 1))  # 3e7 steps: over a minute of JSBSim
    env = {"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"}
    proc = subprocess.Popen([sys.executable, "-m", "harness", "run", str(path), "--engines", "jsbsim", "--out", str(project / "out")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    deadline = time.monotonic() + 60.0
    while time.monotonic() < deadline:
        children = _children_named(proc.pid, "harness.engines.jsbsim")
        if children:
            time.sleep(1.0)  # well into its flight
            return proc, children[0]
        time.sleep(0.05)
    proc.kill()
    pytest.fail("the JSBSim child never started")


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="reads /proc")
def test_defect_9_a_killed_harness_leaves_no_jsbsim_behind(project):
    import os
    import signal
    import time

    proc, child = _long_jsbsim_run(project)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=10)
    deadline = time.monotonic() + 5.0  # the flight itself would take a minute more
    while Path(f"/proc/{child}").exists() and "zombie" not in Path(f"/proc/{child}/status").read_text() and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not Path(f"/proc/{child}").exists() or "zombie" in Path(f"/proc/{child}/status").read_text(), "the JSBSim child outlived the harness"


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="reads /proc")
@pytest.mark.parametrize("how", ["SIGINT", "SIGTERM"])
def test_defect_8_an_interrupt_is_one_line(project, how):
    import os
    import signal

    proc, child = _long_jsbsim_run(project)
    os.kill(proc.pid, getattr(signal, how))
    _out, err = proc.communicate(timeout=30)
    assert proc.returncode == 130 and "Traceback" not in err, err
    assert err.strip().splitlines() == ["harness run: interrupted"], err
    import time

    deadline = time.monotonic() + 5.0  # the kill reaches it when it is next scheduled: on a loaded machine, not at once
    while _alive(child) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not _alive(child), "the JSBSim child outlived the interrupted harness"


def test_defect_1_gate_fails_a_case_past_its_wall_time_limit_and_runs_the_others(project, capsys):
    import time

    slow = project / "cases" / "slow.toml"
    text = (project / "cases" / "c.toml").read_text().replace('name = "nesc_atmos_06"', 'name = "slow"')
    text = text.replace("duration_s = 1.0", "duration_s = 30.0").replace("dt_s = 0.001 ", "dt_s = 0.000001 ")
    text = text.replace('engines = ["afrc", "reference", "jsbsim"]', 'engines = ["afrc", "jsbsim"]\nwall_time_limit_s = 2.0')
    slow.write_text(text[: text.index("[tolerances.")])  # 3e7 steps of afrc and JSBSim: two minutes; no tolerances on the reference
    t0 = time.perf_counter()
    assert main(["gate", str(project / "cases"), "--workers", "2"]) == 1
    assert time.perf_counter() - t0 < 60.0
    out = capsys.readouterr().out
    assert "exceeded its wall-time limit of 2 s (wall_time_limit_s)" in out
    import re

    assert re.search(r"^nesc_atmos_06\s+afrc_vs_truth_position\s.*\sok$", out, flags=re.M)  # the other case judged, passed


def test_defect_14_view_checks_the_file_before_starting_a_viewer(tmp_path, capsys):
    junk = tmp_path / "junk.rrd"
    junk.write_bytes(bytes(range(256)) * 4)  # random bytes behaved like a recording
    assert main(["view", str(junk)]) == 2
    _one_line(capsys, "junk.rrd", "not a Rerun recording")


def test_defect_14_the_viewer_listens_on_this_machine_only(tmp_path, monkeypatch):
    # The viewer's default bind is 0.0.0.0: `harness view` served the
    # recording to every network the machine is on.  The viewer reports its
    # own listening address; headless, it needs no display.
    import socket
    import subprocess
    import time

    from harness.sinks import recording

    exe = recording._rerun_executable()
    if exe is None:
        pytest.skip("no rerun executable")
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    monkeypatch.setattr(recording, "VIEWER_PORT", port)
    rrd = tmp_path / "x.rrd"
    rrd.write_bytes(b"RRF2")
    log = tmp_path / "viewer.log"
    with open(log, "wb") as f:
        # its own process group: the `rerun` script runs the viewer binary as a child, which a kill of
        # the script alone leaves running (where Vulkan lets a headless viewer start, it never ends)
        proc = subprocess.Popen([*recording.viewer_command(exe, str(rrd)), "--headless"], stdout=f, stderr=subprocess.STDOUT,
                                env=recording._viewer_environment(), start_new_session=True)
    try:
        deadline = time.monotonic() + 30.0
        while "Listening for gRPC connections on" not in log.read_text(errors="replace") and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.05)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    text = log.read_text(errors="replace")
    assert f"Listening for gRPC connections on 127.0.0.1:{port}." in text, text[-2000:]


def _run_afrc(project, out, *more):
    return main(["run", str(project / "cases" / "c.toml"), "--engines", "afrc", "--out", str(out), "--no-recording", *more])


@contextlib.contextmanager
def _held_elsewhere(folder):
    """`folder`'s lock held by another process for the duration; its pid."""
    import subprocess
    import sys

    code = f"from harness.sinks.files import lock_folder; l = lock_folder({str(folder)!r}); print('held', flush=True); input()"
    proc = subprocess.Popen([sys.executable, "-c", code], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, env={"PYTHONPATH": str(ROOT)})
    try:
        assert proc.stdout.readline().strip() == "held"
        yield proc.pid
    finally:
        proc.kill()
        proc.wait()


def test_defect_7_a_second_run_into_a_folder_in_use_is_refused(project, capsys):
    # Two runs into one folder both exited 0 and left one's afrc beside the
    # other's jsbsim.  A run holds the folder's lock from before it flies
    # to its manifest; the second is refused at once, naming the holder.
    out = project / "out"
    with _held_elsewhere(out) as holder:  # a run in this folder, still flying (a POSIX lock: another process)
        assert _run_afrc(project, out) == 2
        _one_line(capsys, "--out", str(out), f"another harness run (pid {holder}) is writing there")
        assert not (out / "afrc.parquet").exists()
        assert main(["gate", str(project / "cases" / "c.toml"), "--update-baseline", str(out)]) == 2
        _one_line(capsys, "--update-baseline", "another harness run")
        for command in (["report", str(project / "cases" / "c.toml"), "--out", str(out)], ["gate", str(project / "cases" / "c.toml"), "--report", str(out)],
                        ["explain", str(project / "cases" / "c.toml"), "--cache", str(out)]):
            assert main(command) == 2
            _one_line(capsys, "another harness run")
    assert _run_afrc(project, out) == 0  # released with it
    capsys.readouterr()
    read_manifest(out, "")


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="reads /proc")
def test_defect_7_the_lock_holds_across_processes_and_dies_with_its_holder(project, capsys):
    import os
    import signal

    out = project / "out"
    proc, _child = _long_jsbsim_run(project)  # writing into project/out
    try:
        assert _run_afrc(project, out) == 2
        _one_line(capsys, f"another harness run (pid {proc.pid}) is writing there")
    finally:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=10)
    assert _run_afrc(project, out) == 0  # a killed holder's lock goes with it


def test_defect_8_a_run_cut_short_while_writing_has_no_manifest(project, capsys, monkeypatch):
    # kill -9 while run.rrd was written left every parquet and a full
    # metrics.json, indistinguishable from --no-recording.  The manifest is
    # removed before the first file and written after the last; what reads a
    # folder refuses one without it.
    from harness.sinks import files

    out = project / "out"
    assert _run_afrc(project, out) == 0
    earlier = read_manifest(out, "")

    def cut(*args, **kwargs):
        raise KeyboardInterrupt  # as Ctrl-C, or the last moment before a kill, while the recording is written

    monkeypatch.setattr("harness.sinks.recording.write_recording", cut)
    with pytest.raises(KeyboardInterrupt):
        files.write_outputs(_flown(project), out, recording=True)
    assert (out / "afrc.parquet").exists() and (out / "metrics.json").exists() and not (out / files.MANIFEST).exists()
    with pytest.raises(files.IncompleteFolder, match="no manifest.json: the harness did not finish writing it"):
        read_manifest(out, "run it again")
    assert earlier["complete"]


def _flown(project):
    from harness.pipeline import fly_loaded, load

    return fly_loaded(*load(project / "cases" / "c.toml", ["afrc"]))


def test_defect_8_an_interrupt_in_flight_leaves_the_earlier_run_intact(project, capsys, monkeypatch):
    out = project / "out"
    assert _run_afrc(project, out) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr("harness.pipeline.fly_loaded", interrupted)
    assert main(["run", str(project / "cases" / "c.toml"), "--engines", "afrc", "--out", str(out)]) == 130
    assert capsys.readouterr().err.strip().splitlines() == ["harness run: interrupted"]
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    from harness import interrupts

    interrupts.check()  # forgotten once the command is over: a later flight in this process is not interrupted (CI: seed 3287027431)
    read_manifest(out, "")


@pytest.mark.parametrize("damage", ["no manifest", "a file changed", "a listed file gone", "unfinished"])
def test_defect_8_gate_refuses_a_baseline_folder_without_a_complete_manifest(project, capsys, damage):
    import json

    baseline = project / "baseline"
    baseline.mkdir()
    (baseline / "nesc_atmos_06.json").write_text(json.dumps({"case": "nesc_atmos_06", "pairs": {}}))
    write_folder_manifest(baseline, ["nesc_atmos_06.json"])
    manifest = baseline / "manifest.json"
    words = {"no manifest": "no manifest.json", "a file changed": "changed since the harness wrote it",
             "a listed file gone": "listed in manifest.json but missing", "unfinished": "not a complete manifest"}[damage]
    if damage == "no manifest":
        manifest.unlink()
    elif damage == "a file changed":
        (baseline / "nesc_atmos_06.json").write_text(json.dumps({"case": "nesc_atmos_06", "pairs": {"x": {}}}))
    elif damage == "a listed file gone":
        (baseline / "nesc_atmos_06.json").unlink()
    else:
        manifest.write_text(manifest.read_text().replace('"complete": true', '"complete": false'))
    assert main(["gate", str(project / "cases" / "c.toml"), "--baseline", str(baseline)]) == 2
    _one_line(capsys, "--baseline", words, "--update-baseline")


def test_fuzz_a_control_character_in_a_value_cannot_break_or_colour_the_line(project, capsys):
    # Found by tests/test_hostile_fuzz.py: a path with a carriage return
    # printed as two lines; a terminal escape would have coloured it.
    path = _case(project, 'path = "harness:nesc_data/Atmos_06_sim_01.csv.gz"', 'path = "a\\rb\\u001b[31mc\\u2028d"')
    assert main(["check", path]) == 2
    line = _one_line(capsys, "recorded[0].path", "a\\rb\\x1b[31mc\\u2028d")
    assert "\x1b" not in line and "\r" not in line


def test_fuzz_a_step_too_small_to_count_is_refused(project, capsys):
    # Found by the fuzz: dt_s = 5e-324 made output_dt_s / dt_s infinite and check raised OverflowError.
    assert main(["check", _case(project, "dt_s = 0.001 ", "dt_s = 5e-324 ")]) == 2
    _one_line(capsys, "case.dt_s", "inf steps, over the limit")


def test_retest_an_interrupt_a_compile_swallowed_still_interrupts(project, capsys, monkeypatch):
    # The re-test: Ctrl-C or SIGTERM during numba's compile landed in
    # llvmlite's ctypes callback ("Exception ignored ... KeyboardInterrupt"),
    # afrc failed, jsbsim flew on and a complete manifest (exit 1) replaced
    # the earlier run.  Now the interrupt is remembered and acted on.
    import importlib
    import signal

    from harness.engines import ENGINES

    out = project / "out"
    assert _run_afrc(project, out) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    module, function = ENGINES["afrc"].runner.split(":")

    def compiling(*args, **kwargs):
        try:
            signal.raise_signal(signal.SIGINT)  # the real signal, through the harness's handler ...
        except KeyboardInterrupt:
            pass  # ... landing in a callback that swallows it
        raise RuntimeError("no compiled object yet for <derivative>")  # and the compile then fails

    monkeypatch.setattr(importlib.import_module(module), function, compiling)
    assert main(["run", str(project / "cases" / "c.toml"), "--engines", "afrc", "--out", str(out)]) == 130
    assert capsys.readouterr().err.strip().splitlines() == ["harness run: interrupted"]
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    from harness import interrupts

    interrupts.check()  # forgotten once the command is over: a later flight in this process is not interrupted (CI: seed 3287027431)


# --------------------------------------------------------------------------
# The second hostile re-test (about 190 tries): what it found, each held.


def _slow_gate_case(project, limit_s=None):
    text = (project / "cases" / "c.toml").read_text().replace('name = "nesc_atmos_06"', 'name = "slow"')
    text = text.replace("duration_s = 1.0", "duration_s = 30.0").replace("dt_s = 0.001 ", "dt_s = 0.000001 ")
    engines = 'engines = ["afrc", "jsbsim"]' + (f"\nwall_time_limit_s = {limit_s}" if limit_s else "")
    text = text.replace('engines = ["afrc", "reference", "jsbsim"]', engines)
    path = project / "cases" / "slow_file.toml"  # named "slow": a stem that is not its name
    path.write_text(text[: text.index("[tolerances.")])
    return path


def _descendants(pid: int) -> set[int]:
    children = {int(p.name) for p in Path("/proc").iterdir() if p.name.isdigit() and _ppid(p) == pid}
    return children.union(*(_descendants(c) for c in children)) if children else set()


def _ppid(proc_dir: Path) -> int | None:
    try:
        return int(next(ln.split()[1] for ln in (proc_dir / "status").read_text().splitlines() if ln.startswith("PPid:")))
    except (OSError, StopIteration):
        return None


def _alive(pid: int) -> bool:
    try:
        return "zombie" not in Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return False


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="reads /proc")
@pytest.mark.parametrize("how", ["SIGINT", "SIGTERM"])
def test_retest2_an_interrupted_gate_leaves_no_worker_and_no_lock(project, how):
    # An interrupted gate (report, explain) left a worker alive, parent 1,
    # holding the --update-baseline folder's flock: the next run was refused
    # naming a dead pid.
    import os
    import signal
    import subprocess
    import sys
    import time

    path = _slow_gate_case(project)
    baseline = project / "baseline"
    proc = subprocess.Popen([sys.executable, "-m", "harness", "gate", str(path), "--update-baseline", str(baseline), "--workers", "1"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})
    deadline = time.monotonic() + 60.0
    while not _descendants(proc.pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(2.0)  # the worker flies
    workers = _descendants(proc.pid)
    assert workers
    os.kill(proc.pid, getattr(signal, how))
    _out, err = proc.communicate(timeout=30)
    assert proc.returncode == 130 and err.strip().splitlines() == ["harness gate: interrupted"], err
    deadline = time.monotonic() + 10.0
    while any(_alive(w) for w in workers) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not any(_alive(w) for w in workers), "a worker outlived the gate"
    free = subprocess.run([sys.executable, "-c", f"from harness.sinks.files import lock_folder; lock_folder({str(baseline)!r})"],
                          capture_output=True, text=True, env={"PYTHONPATH": str(ROOT)})
    assert free.returncode == 0, free.stderr


@pytest.mark.parametrize("how", ["SIGINT", "SIGTERM"])
def test_retest2_an_interrupt_while_the_command_line_imports_is_one_line(project, how):
    # 0.2-0.6 s after start, SIGINT printed a 25-43 line KeyboardInterrupt
    # traceback from the imports, SIGTERM ended the run without a word.
    import os
    import signal
    import subprocess
    import sys
    import time

    proc = subprocess.Popen([sys.executable, "-m", "harness", "run", str(project / "cases" / "c.toml"), "--out", str(project / "out")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})
    time.sleep(0.3)
    os.kill(proc.pid, getattr(signal, how))
    _out, err = proc.communicate(timeout=30)
    assert proc.returncode == 130 and len(err.strip().splitlines()) == 1 and err.strip().endswith(": interrupted"), (proc.returncode, err)


def test_retest2_a_swallowed_interrupt_is_not_printed():
    # llvmlite's ctypes callback reported the KeyboardInterrupt it swallowed
    # in 9 lines of "Exception ignored ...": remembered, not printed.
    import io
    import sys
    import types

    from harness import interrupts

    err = io.StringIO()
    with contextlib.redirect_stderr(err), interrupts.handled():
        sys.unraisablehook(types.SimpleNamespace(exc_type=KeyboardInterrupt, exc_value=KeyboardInterrupt(), exc_traceback=None,
                                                 err_msg="Exception ignored on calling ctypes callback function", object=None))
    assert err.getvalue() == ""


def test_retest2_an_output_folder_deeper_than_python_recurses(project, capsys):
    # A --out 1,000 folders deep raised RecursionError in pathlib.mkdir (6,948 lines).
    out = project.joinpath(*(["b"] * 1990))
    assert _run_afrc(project, out) == 2
    _one_line(capsys, "harness run: --out", "folders deep")


def test_retest2_a_full_disk_is_one_line_and_no_manifest(project, capsys, monkeypatch):
    # ENOSPC while writing a parquet: a 42-line traceback.  (Simulated: a
    # test mounts no file system.)
    import errno

    from harness.sinks import files

    def full(frame, path, provenance=None):
        raise OSError(errno.ENOSPC, "No space left on device", str(path))

    monkeypatch.setattr(files, "write_parquet", full)
    out = project / "out"
    assert _run_afrc(project, out) == 1
    _one_line(capsys, "cannot write the outputs", "No space left on device", "the folder has no manifest")
    assert not (out / "manifest.json").exists()


@pytest.mark.parametrize("where", ["/dev/zero", "big"])
def test_retest2_a_case_file_that_is_no_case_file(project, capsys, where):
    # `run /dev/zero` read until 12.9 GB; a 300 MB file took 22.5 s to refuse.
    path = where
    if where == "big":
        path = str(project / "cases" / "big.toml")
        Path(path).write_text("# " + "x" * (2 << 20) + "\n")
    assert main(["check", path]) == 2
    _one_line(capsys, path, "not a regular file" if where == "/dev/zero" else "over the limit")


def test_retest2_report_of_a_case_past_its_wall_time(project, capsys):
    # report raised KeyError 'settings' on a case that never came back.
    path = _slow_gate_case(project, limit_s=1)
    out = project / "report"
    assert main(["report", str(path), "--out", str(out)]) == 1
    assert "fails: not flown: case: exceeded its wall-time limit of 1 s" in (out / "report.md").read_text()
    assert '<h2 id="case-slow">slow</h2>' in (out / "report.html").read_text()  # by its name, not its file's stem
    # and the gate's table and JUnit: its name, so CI's history of the case does not change when it times out
    import xml.etree.ElementTree as ET

    capsys.readouterr()
    assert main(["gate", str(path), "--junit", str(project / "gate.xml")]) == 1
    assert re.search(r"^slow\s+flight\s.*FAILED: case: exceeded its wall-time limit", capsys.readouterr().out, flags=re.M)
    assert [s.get("name") for s in ET.parse(project / "gate.xml").getroot().findall("testsuite")] == ["slow"]


def test_retest2_folders_keep_to_their_kind(project, capsys):
    # --junit onto a baseline's .json, --update-baseline into a run's folder:
    # each overwrote the other's file or manifest.
    import json

    run_folder = project / "out"
    assert _run_afrc(project, run_folder) == 0
    capsys.readouterr()
    case = str(project / "cases" / "c.toml")
    assert main(["gate", case, "--update-baseline", str(run_folder)]) == 2
    _one_line(capsys, "--update-baseline", "holds a run folder", "not a gate baselines one")
    baseline = project / "baseline"
    baseline.mkdir()
    (baseline / "manifest.json").write_text(json.dumps({"what": "harness gate baselines", "files": {}, "complete": True}))
    assert _run_afrc(project, baseline) == 2
    _one_line(capsys, "--out", "holds a gate baselines folder")
    assert main(["gate", case, "--junit", str(baseline / "nesc_atmos_06.json")]) == 2
    _one_line(capsys, "--junit", "ends in .xml")


def test_retest2_an_unknown_command_names_the_program_once(capsys):
    assert main(["frob"]) == 2
    line = _one_line(capsys, "invalid choice")
    assert line.startswith("harness: ") and not line.startswith("harness harness")


def test_retest2_an_input_the_aircraft_reads_nowhere(tmp_path, capsys):
    # hl10_boost with its thrust schedule on fcs/no-such: check and run
    # exited 0 and the vehicle flew without thrust.
    (tmp_path / "aircraft").symlink_to(ROOT / "aircraft")
    (tmp_path / "cases").mkdir()
    path = tmp_path / "cases" / "hl10.toml"
    text = (ROOT / "cases" / "hl10_boost.toml").read_text()
    assert 'property = "fcs/thrust-lbs"' in text
    path.write_text(text.replace('property = "fcs/thrust-lbs"', 'property = "fcs/no-such"', 1))
    assert main(["check", str(path)]) == 2
    _one_line(capsys, "inputs[0].property", "'fcs/no-such' is read by nothing in aircraft/hl10_rocket/hl10_rocket.xml")


# --------------------------------------------------------------------------
# The third hostile re-test (186 tries: 0 hangs, 0 folders that look
# complete): its five tracebacks and the rest, each held.


def test_retest3_a_recorded_file_too_large_to_interpolate(project, capsys):
    # altitudeMsl_ft alternating +-1e308: CubicSpline's ValueError as a
    # 46-line traceback in run, 9 lines of warnings in check.
    import gzip

    source = ROOT / "harness" / "nesc_data" / "Atmos_06_sim_01.csv.gz"
    lines = gzip.decompress(source.read_bytes()).decode().splitlines()
    header = lines[0].split(",")
    k = header.index("altitudeMsl_ft")
    rows = [ln.split(",") for ln in lines[1:]]
    for i, row in enumerate(rows):
        row[k] = "1e308" if i % 2 else "-1e308"
    bad = project / "huge.csv"
    bad.write_text("\n".join([lines[0], *(",".join(r) for r in rows)]) + "\n")
    path = _case(project, 'path = "harness:nesc_data/Atmos_06_sim_01.csv.gz"', f'path = "{bad}"')
    assert main(["check", path]) == 2
    _one_line(capsys, "recorded[0] 'sim01'", "column 'altitudeMsl_ft'", "finite")


@pytest.mark.parametrize("manifest", ["deep", "/dev/zero"])
def test_retest3_a_run_folder_with_a_hostile_manifest_is_written_anew(project, capsys, manifest):
    # manifest.json nested 100,000 deep: RecursionError; a link to /dev/zero: MemoryError.
    out = project / "out"
    out.mkdir()
    if manifest == "deep":
        (out / "manifest.json").write_text("[" * 100000 + "]" * 100000)
    else:
        (out / "manifest.json").symlink_to("/dev/zero")
    assert _run_afrc(project, out) == 0
    assert read_manifest(out, "")["complete"]


def test_retest3_baselines_that_cannot_judge(project, capsys):
    # A NaN metric passed every regression check ("value > NaN" is never
    # true), and a NaN value every limit; a run folder given as --baseline was advised to be made with
    # --update-baseline, which then refuses it.
    import json

    baseline = project / "baseline"
    baseline.mkdir()
    (baseline / "nesc_atmos_06.json").write_text(json.dumps({"case": "nesc_atmos_06", "pairs": {"afrc-jsbsim": {"position_error_ft": {"max": float("nan")}}}}))
    write_folder_manifest(baseline, ["nesc_atmos_06.json"], what="harness gate baselines")
    case = str(project / "cases" / "c.toml")
    assert main(["gate", case, "--baseline", str(baseline)]) == 1  # (a NaN where no tolerance looks is a quantity the pair has not got)
    out = capsys.readouterr().out
    assert "afrc_vs_jsbsim_position" in out and "the baseline's value is nan: make the baseline again" in out
    run_folder = project / "out"
    assert _run_afrc(project, run_folder) == 0
    capsys.readouterr()
    assert main(["gate", case, "--baseline", str(run_folder)]) == 2
    _one_line(capsys, "--baseline", "holds a run folder")
    assert main(["report", case, "--out", str(run_folder)]) == 2
    _one_line(capsys, "--out", "holds a run folder")


def test_retest3_a_case_file_with_a_byte_order_mark(project, capsys):
    path = project / "cases" / "c.toml"
    path.write_bytes(b"\xef\xbb\xbf" + path.read_bytes())
    assert main(["check", str(path)]) == 0


def test_retest3_a_signal_during_the_shutdown_keeps_the_status():
    # After "wrote ...": SIGTERM ended the process with 143, SIGINT without a line.
    import subprocess
    import sys

    # (from another thread too: a mask held for the main thread only, and the
    # fourth re-test's signals landed on numba's or pyarrow's threads)
    code = ("import os, signal, threading; from harness import interrupts; interrupts.finished(); "
            "t = threading.Thread(target=lambda: (os.kill(os.getpid(), signal.SIGTERM), os.kill(os.getpid(), signal.SIGINT))); t.start(); t.join()")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env={"PYTHONPATH": str(ROOT)}, timeout=60)
    assert proc.returncode == 0 and proc.stderr == "", (proc.returncode, proc.stderr)


def test_retest3_a_nan_metric_fails_its_tolerance(project):
    # NaN > limit is false: a NaN metric passed every tolerance.
    from harness.case import load_case
    from harness.compare import tolerances

    case = load_case(project / "cases" / "c.toml")
    metrics = {}
    for t in case.tolerances:
        metrics.setdefault("-".join(t.pair), {})[t.quantity] = {"max": 0.0, "final": 0.0, "rms": 0.0, "band_ratio": 0.0}
    t = case.tolerances[0]
    metrics["-".join(t.pair)][t.quantity][t.metric] = float("nan")
    checks = tolerances.judge(case, metrics)
    assert [c.name for c in checks if not c.passed] == [t.name] and "no limit can judge it" in checks[0].why


# The fourth re-test (134 tries: 0 hangs, 0 tracebacks, 0 folders that look
# complete, 0 orphans), its other findings held.


def test_retest4_a_recorded_name_too_long_is_refused_before_flying(project, capsys):
    assert main(["run", str(project / "cases" / "c.toml"), "--engines", "afrc", "--out", str(project / "out"),
                 "--recorded", f"{'a' * 300}={ROOT / 'harness' / 'nesc_data' / 'Atmos_06_sim_01.csv.gz'}"]) == 2
    _one_line(capsys, "--recorded", "300 characters, over the limit of 100")
    assert not (project / "out" / "afrc.parquet").exists()


def test_retest4_a_recorded_header_with_a_column_twice(project, capsys):
    import gzip

    text = gzip.decompress((ROOT / "harness" / "nesc_data" / "Atmos_06_sim_01.csv.gz").read_bytes()).decode()
    header, rest = text.split("\n", 1)
    bad = project / "twice.csv"
    bad.write_text(header.replace("latitude_deg", "altitudeMsl_ft", 1) + "\n" + rest)
    path = _case(project, 'path = "harness:nesc_data/Atmos_06_sim_01.csv.gz"', f'path = "{bad}"')
    assert main(["check", path]) == 2
    _one_line(capsys, "column 'altitudeMsl_ft' appears 2 times")


def test_retest4_a_baseline_of_negative_magnitudes(project, capsys):
    import json

    baseline = project / "baseline"
    baseline.mkdir()
    (baseline / "nesc_atmos_06.json").write_text(json.dumps({"case": "nesc_atmos_06", "pairs": {"afrc-jsbsim": {"position_error_ft": {"max": -1.0}}}}))
    write_folder_manifest(baseline, ["nesc_atmos_06.json"], what="harness gate baselines")
    assert main(["gate", str(project / "cases" / "c.toml"), "--baseline", str(baseline)]) == 2
    _one_line(capsys, "not a baseline")


def test_retest4_jsbsims_geodesy_failing_inside_the_earth_fails_the_engine(project):
    # alt -999,999 ft at 99,999 ft/s down: JSBSim's altitude came out NaN and
    # the run exited 0 with jsbsim "ok".
    import subprocess
    import sys

    path = _case(project, "alt_gd_ft = 30000.0", "alt_gd_ft = -999999.0")
    path = _case(project, "v_down_fps = 0.0", "v_down_fps = 99999.0")
    proc = subprocess.run([sys.executable, "-m", "harness", "run", path, "--engines", "jsbsim", "--out", str(project / "out"), "--no-recording"],
                          capture_output=True, text=True, timeout=300, env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})
    assert proc.returncode == 1 and "Traceback" not in proc.stdout + proc.stderr, proc.stdout + proc.stderr
    assert "NonFiniteState: JSBSim's geodetic" in proc.stdout, proc.stdout
