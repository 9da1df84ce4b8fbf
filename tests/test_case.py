"""Case files: the shipped NESC cases against the NESC data, the resolved
form, and every kind of malformed input (exit 2, one line, no traceback)."""

from __future__ import annotations

import csv
import dataclasses
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from harness import case as case_mod
from harness.models import rotations
from harness.case import CaseError, load_case, parse_case, render_case
from harness.models.units import DEG_PER_RAD
from harness.vehicle.check import check_loads

pytestmark = pytest.mark.jsbsim  # these run JSBSim

ROOT = Path(__file__).resolve().parent.parent
CASES = sorted((ROOT / "cases").glob("nesc_atmos_*.toml"))
ALL_CASES = sorted((ROOT / "cases").rglob("*.toml"))  # the sweeps in cases/sweeps/ too
DATA = Path(__file__).resolve().parent / "data"


def run_cli(*args, cwd=ROOT):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "harness", *args], capture_output=True, text=True, cwd=cwd, env=env, timeout=120)


def test_the_nesc_cases_ship():
    assert [p.stem for p in CASES] == [f"nesc_atmos_{n:02d}" for n in range(1, 13)] + ["nesc_atmos_13p1", "nesc_atmos_13p2", "nesc_atmos_13p3", "nesc_atmos_13p4", "nesc_atmos_15", "nesc_atmos_16"]


@pytest.mark.parametrize("path", ALL_CASES, ids=lambda p: p.stem)
def test_shipped_case_resolves_and_round_trips(path):
    case = load_case(path)
    assert case.name == path.stem
    text = render_case(case)
    again = parse_case(text, path, root=case.root)
    assert again == case  # every value survives the resolved form exactly


# The NESC vehicles (DAVE-ML sources: cannonball_inertia.dml, brick_inertia.dml).
VEHICLES = {
    "nesc_sphere": (1.0, (3.6, 3.6, 3.6)),
    "nesc_sphere_cd0": (1.0, (3.6, 3.6, 3.6)),
    "nesc_brick": (0.155404754, (0.00189422, 0.006211019, 0.007194665)),
    "nesc_brick_damped": (0.155404754, (0.00189422, 0.006211019, 0.007194665)),
}


@pytest.mark.parametrize("name", VEHICLES)
def test_jsbsim_loads_each_vehicle_with_the_nesc_mass_properties(name):
    loaded = check_loads(ROOT, name)
    mass, inertia = VEHICLES[name]
    assert loaded.mass_slug == pytest.approx(mass, rel=1e-15)
    for i in range(3):
        assert loaded.inertia_slug_ft2[i][i] == pytest.approx(inertia[i], rel=1e-15)
        assert all(loaded.inertia_slug_ft2[i][j] == 0.0 for j in range(3) if j != i)


def _nesc_rows():
    with open(DATA / "nesc_initial_rows.csv") as fh:
        return list(csv.DictReader(fh))


@pytest.mark.parametrize("number", [1, 2, 3, 6, 9])
def test_case_initial_state_matches_the_nesc_data(number):
    # Against SIMs 4, 5, 6 (the TM's closest trio): position, attitude,
    # velocity, and the inertial body rates the data record, which for an
    # "ecef" case include the Earth rate projected on the body axes.
    case = load_case(ROOT / "cases" / f"nesc_atmos_{number:02d}.toml")
    ini = case.initial
    T_ned2b = rotations.dcm_from_euler(*ini.euler_ned_rad)
    T_ecef2b = T_ned2b @ rotations.T_ecef2ned(ini.lat_gd_rad, ini.lon_rad)
    rates = np.array(ini.rates_deg_s)
    if ini.rates_frame == "ecef":
        rates = rates + DEG_PER_RAD * T_ecef2b @ np.array([0.0, 0.0, case.planet.rotation_rad_s])
    assert ini.velocity_frame == "ned"
    rows = [r for r in _nesc_rows() if int(r["case"]) == number and int(r["sim"]) in (4, 5, 6)]
    assert len(rows) == 3
    for row in rows:
        assert abs(float(row["altitudeMsl_ft"]) - ini.alt_gd_ft) < 1e-6  # SIM 06 logs 30000.000000003725
        assert float(row["latitude_deg"]) == ini.lat_gd_deg
        assert float(row["longitude_deg"]) == ini.lon_deg
        assert abs(math.remainder(float(row["eulerAngle_deg_Yaw"]) - ini.yaw_deg, 360.0)) < 1e-12
        assert abs(float(row["eulerAngle_deg_Pitch"]) - ini.pitch_deg) < 1e-12
        assert abs(float(row["eulerAngle_deg_Roll"]) - ini.roll_deg) < 1e-12
        for axis, v in zip("XYZ", ini.velocity_fps):
            assert abs(float(row[f"feVelocity_ft_s_{axis}"]) - v) < 1e-9
        for axis, w in zip(("Roll", "Pitch", "Yaw"), rates):
            # SIM 04 prints 5 digits of the Earth rate (-0.00417807): 1e-8 deg/s
            assert abs(float(row[f"bodyAngularRateWrtEi_deg_s_{axis}"]) - w) < 1e-8


def test_nesc_case4_is_round_nonrotating_point_gravity():
    case = load_case(ROOT / "cases" / "nesc_atmos_04.toml")
    assert case.planet.semimajor_ft == case.planet.semiminor_ft == 20902254.5305
    assert case.planet.rotation_rad_s == 0.0 and case.gravity == "point"


def test_nesc_case8_shear():
    wind = load_case(ROOT / "cases" / "nesc_atmos_08.toml").wind
    assert wind.ned_fps(30000.0) == pytest.approx((0.0, 70.0, 0.0))  # 0.003 * 30000 - 20, toward the east
    assert wind.ned_fps(0.0) == pytest.approx((0.0, -20.0, 0.0))


def test_check_prints_the_resolved_case():
    proc = run_cli("check", "cases/nesc_atmos_06.toml")
    assert proc.returncode == 0, proc.stderr
    assert 'preset         = "nesc"' in proc.stdout
    assert "semimajor_ft   = 20925646.325459316" in proc.stdout
    assert "vehicle check: JSBSim 1.3" in proc.stdout and "mass 1 slug" in proc.stdout
    assert parse_case(proc.stdout, ROOT / "cases" / "nesc_atmos_06.toml", root=ROOT) == load_case(ROOT / "cases" / "nesc_atmos_06.toml")


def test_check_every_shipped_case_at_once():
    proc = run_cli("check", *[str(p.relative_to(ROOT)) for p in CASES])
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.count("# vehicle check: JSBSim") == len(CASES)


# -- malformed input --------------------------------------------------------

BASE = (ROOT / "cases" / "nesc_atmos_06.toml").read_text()


@pytest.fixture
def scratch(tmp_path):
    """A project folder whose aircraft/ is the real one."""
    (tmp_path / "aircraft").symlink_to(ROOT / "aircraft")
    (tmp_path / "cases").mkdir()
    return tmp_path


def _write(scratch, text, name="bad.toml"):
    path = scratch / "cases" / name
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    "text, field, words",
    [
        ("[case\nname = 1", None, "not valid TOML"),
        (BASE.replace("alt_gd_ft = 30000.0", "alt_gd_ft = 30000.0\naltitude = 3"), "initial.altitude", "unknown field"),
        (BASE.replace("alt_gd_ft = 30000.0", "alt_gd_m = 9144.0"), "initial.alt_gd_m", "wrong unit"),
        (BASE.replace("lat_gd_deg = 0.0", "lat_gd_deg = 91.0"), "initial.lat_gd_deg", "outside [-90, 90]"),
        (BASE.replace('vehicle = "nesc_sphere"', 'vehicle = "../x"'), "case.vehicle", "directly under aircraft/"),
    ],
    ids=["bad-toml", "unknown-field", "wrong-unit", "latitude-91", "vehicle-escapes"],
)
def test_malformed_case_exits_2_with_one_line(scratch, text, field, words):
    path = _write(scratch, text)
    proc = run_cli("check", str(path))
    assert proc.returncode == 2
    assert proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr
    assert str(path) in lines[0] and words in lines[0]
    if field:
        assert f": {field}: " in lines[0]


@pytest.mark.parametrize(
    "old, new, field, words",
    [
        ("v_down_fps = 0.0", "v_down_fps = 0.0\nu_fps = 1.0", "initial.u_fps", "not both"),
        ("output_dt_s = 0.1", "output_dt_s = 0.0015", "case.output_dt_s", "whole multiple"),
        ('\nrates_frame = "eci"', "\n", "initial.rates_frame", "missing"),
        ('preset = "nesc"', 'preset = "mars"', "planet.preset", "not one of"),
        ('gravity = "J2"', 'gravity = "J2"\nsemiminor_ft = 3e7', "planet.semiminor_ft", "exceeds the semimajor"),
        ('vehicle = "nesc_sphere"', 'vehicle = "nope"', "case.vehicle", "no aircraft file"),
        ('engines = ["afrc", "reference", "jsbsim"]', 'engines = ["afrc", "x-plane"]', "case.engines[1]", "not one of"),
        ('engines = ["afrc", "reference", "jsbsim"]', "engines = []", "case.engines", "at least 1"),
        ("duration_s = 30.0", 'duration_s = "30"', "case.duration_s", "expected a number"),
        ("duration_s = 30.0", "duration_s = 30.0005", "case.duration_s", "whole number of steps"),
        ("[case]", "[cases]\n[case]", "cases", "unknown section"),
        ("lon_deg = 0.0", "lon_deg = nan", "initial.lon_deg", "not finite"),
    ],
)
def test_malformed_fields(scratch, old, new, field, words):
    assert old in BASE
    path = _write(scratch, BASE.replace(old, new, 1))
    with pytest.raises(CaseError) as err:
        load_case(path)
    assert err.value.field == field and words in err.value.message, str(err.value)


@pytest.mark.parametrize(
    "extra, field, words",
    [
        ("[integrator.jsbsim]\nrate_rotational = \"buss1\"\n", "integrator.jsbsim.rate_rotational", "only available"),
        ("[integrator.afrc]\nmethod = \"euler\"\n", "integrator.afrc.method", "not one of"),
        ("[integrator.gpu]\n", "integrator.gpu", "unknown engine"),
        ("[tolerances.pos]\npair = \"afrc-flightpath\"\nquantity = \"position_error_ft\"\nlimit = 1.0\nreason = \"r\"\n", "tolerances.pos.pair", "must name an engine of this case"),
        ("[tolerances.pos]\npair = \"afrc-jsbsim\"\nquantity = \"position_error_ft\"\nlimit = 1.0\n", "tolerances.pos.reason", "missing"),
        ("[[inputs]]\nproperty = \"fcs/x\"\ntime_s = [0.0, 2.0, 1.0]\nvalue = [0.0, 1.0, 2.0]\n", "inputs[0].time_s", "increase strictly"),
        ("[[inputs]]\nproperty = \"fcs/x\"\ntime_s = [0.0, 1.0]\nvalue = [0.0]\n", "inputs[0].value", "has 1 entries"),
        ("[[inputs]]\nproperty = \"fcs/x\"\ntime_s = [0.0]\nvalue = [0.0]\n[[inputs]]\nproperty = \"fcs/x\"\ntime_s = [0.0]\nvalue = [1.0]\n", "inputs[1].property", "already has a schedule"),
    ],
)
def test_malformed_tables(scratch, extra, field, words):
    path = _write(scratch, BASE + "\n" + extra)
    with pytest.raises(CaseError) as err:
        load_case(path)
    assert err.value.field == field and words in err.value.message, str(err.value)


def test_valid_extras_resolve(scratch):
    extra = (
        "[integrator.jsbsim]\nrate_rotational = \"ab4\"\nposition_rotational = \"buss1\"\n"
        "[integrator.afrc]\nmethod = \"rk4\"\n"
        "[tolerances.pos]\npair = \"afrc-jsbsim\"\nquantity = \"position_error_ft\"\nmetric = \"final\"\nlimit = 0.01\nreason = \"measured\"\n"
        "[[inputs]]\nproperty = \"fcs/throttle-cmd-norm\"\ntime_s = [1.0, 3.0]\nvalue = [0.0, 1.0]\ninterpolation = \"step\"\n"
    )
    case = load_case(_write(scratch, BASE + "\n" + extra))
    assert case.integrators.jsbsim["rate_rotational"] == "ab4" and case.integrators.jsbsim["rate_translational"] == "ab2"
    assert case.integrators.afrc_method == "rk4"
    assert next(t for t in case.tolerances if t.name == "pos").pair == ("afrc", "jsbsim")
    assert parse_case(render_case(case), case.path, root=case.root) == case


def test_malformed_aircraft_file_is_an_error_not_a_crash(tmp_path):
    (tmp_path / "aircraft" / "broken").mkdir(parents=True)
    (tmp_path / "aircraft" / "broken" / "broken.xml").write_text("<fdm_config name='broken'><metrics>")
    (tmp_path / "cases").mkdir()
    path = _write(tmp_path, BASE.replace('vehicle = "nesc_sphere"', 'vehicle = "broken"'))
    proc = run_cli("check", str(path))
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr
    assert "case.vehicle" in lines[0] and "JSBSim" in lines[0]


def test_missing_case_file():
    proc = run_cli("check", "cases/does_not_exist.toml")
    assert proc.returncode == 2 and "cannot read" in proc.stderr


def test_input_schedule_interpolation():
    lin = case_mod.InputSchedule("p", (1.0, 3.0, 4.0), (0.0, 10.0, -2.0), "linear")
    step = dataclasses.replace(lin, interpolation="step")
    assert [lin.at(t) for t in (0.0, 1.0, 2.0, 3.0, 3.5, 4.0, 9.0)] == [0.0, 0.0, 5.0, 10.0, 4.0, -2.0, -2.0]
    assert [step.at(t) for t in (0.0, 1.0, 2.0, 3.0, 3.5, 4.0, 9.0)] == [0.0, 0.0, 0.0, 10.0, 10.0, -2.0, -2.0]
