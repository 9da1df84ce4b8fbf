"""The [trim] of a case (harness.trim): solved by the ECI truth equations
before any engine flies, held in JSBSim by the t = 0 identity check.
Independent references: the NESC data (SIM 05's row 0 and the trims
implied by it, harness/nesc_data/f16 and CASES_11_17 section 5) and
JSBSim's own accelerations at t = 0."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from harness import pipeline, trim
from harness.case import CaseError, load_case
from harness.engines.recorded import read
from harness.vehicle.loader import vehicle_for

ROOT = Path(__file__).resolve().parent.parent
CASE_11 = ROOT / "cases" / "nesc_atmos_11.toml"
CASE_12 = ROOT / "cases" / "nesc_atmos_12.toml"


def _sim05_row0(number: int) -> dict:
    rec = read("sim05", ROOT / "harness" / "nesc_data" / "f16" / f"Atmos_{number}_sim_05.csv.gz")
    return {c: float(rec.frame[c].iloc[0]) for c in rec.frame.columns}


@pytest.mark.parametrize("path, number, pwr_pct", [(CASE_11, 11, 13.874), (CASE_12, 12, 91.07)])
def test_the_level_trim_is_the_nesc_sims(path, number, pwr_pct):
    """Pitch = angle of attack within 2e-5 deg of SIM 05's row 0 (2.638926,
    -0.741576 deg; SIM 04's: 2.638726, -0.741575), and the power lever at
    the value the SIMs' thrust implies through F16_prop held at Mach 1
    (CASES_11_17 section 5: 13.874 % and, supersonic, 91.07 %: the SIMs
    held the thrust table at its edge, as S-119's extrapolate="neither"
    says).  Residuals at round-off of accelerations of order g."""
    case = load_case(path)
    solved = trim.trimmed(case, vehicle_for(case))
    values = dict(solved.trim.solved)
    assert values["pitch_deg"] == pytest.approx(_sim05_row0(number)["eulerAngle_deg_Pitch"], abs=2e-5)
    assert solved.initial.pitch_deg == values["pitch_deg"]
    assert values["daveml/F16_prop/input/PWR"] == pytest.approx(pwr_pct, abs=0.01)
    assert [s.property for s in solved.inputs][-2:] == ["daveml/F16_aero/input/el", "daveml/F16_prop/input/PWR"]
    assert all(abs(value) < 1e-12 for _name, value, _unit in solved.trim.residuals)


def test_an_untrimmed_start_is_not_level():
    """The residuals measure something: at the case's guess (pitch 2.65
    deg, elevator and power lever 0) the F-16 decelerates and pitches."""
    case = load_case(CASE_11)
    residuals = trim.level_residuals(case, vehicle_for(case))
    assert residuals[0] < -0.5 and abs(residuals[2]) > 1e-3


@pytest.mark.jsbsim
def test_identity_holds_jsbsim_to_the_trim_and_fails_it_off_trim():
    """JSBSim's own accelerations at t = 0 (its child reads FGAccelerations
    after run_ic) in the identity rows: within LEVEL_LIMITS at the trim
    (measured 4e-13, 1.1e-11 ft/s^2 and 1e-15 rad/s^2), and failing when the
    elevator moves 0.1 deg off it."""
    case, vehicle, _ = pipeline.load(CASE_11)
    short = replace(case, duration_s=0.1, recorded=(), band=None, tolerances=())
    rows = {r["quantity"]: r for r in pipeline.fly_loaded(short, vehicle, ["afrc", "jsbsim"]).identity}
    for q in ("trim_speed_rate", "trim_vertical_speed_rate", "trim_pitch_acceleration"):
        assert rows[q]["passed"] and rows[q]["difference"] < 1e-10, rows[q]
    inputs = tuple(replace(s, value=(s.value[0] + 0.1,)) if s.property.endswith("/el") else s for s in short.inputs)
    off = pipeline.fly_loaded(replace(short, inputs=inputs), vehicle, ["afrc", "jsbsim"]).identity
    failed = {r["quantity"] for r in off if not r["passed"]}
    assert failed == {"trim_speed_rate", "trim_vertical_speed_rate", "trim_pitch_acceleration"}, off  # the elevator's drag too


def test_a_free_control_the_vehicle_does_not_declare_is_refused(tmp_path):
    text = CASE_11.read_text().replace('"daveml/F16_prop/input/PWR"]', '"daveml/F16_prop/input/PLA"]')
    path = tmp_path / "c.toml"
    path.write_text(text)
    case = load_case(path, root=ROOT)
    with pytest.raises(CaseError, match=r"trim.free\[2\].*'daveml/F16_prop/input/PLA' is not a property f16 declares"):
        trim.trimmed(case, vehicle_for(case))


@pytest.mark.parametrize("old, new, words", [
    ('free = ["pitch_deg", ', 'free = ["roll_deg", ', "frees 'pitch_deg' and two controls"),
    ('free = ["pitch_deg", ', 'free = [', "needs at least 3 entries"),
    ('target = "level"', 'target = "turn"', "turn"),
    ("\n[trim]\n", '\n[[inputs]]\nproperty = "daveml/F16_aero/input/el"\ntime_s = [0.0]\nvalue = [-3.0]\n\n[trim]\n', "also has an [[inputs]] schedule"),
    ("low = [-10.0, -25.0, 0.0]", "low = [-10.0, 25.0, 0.0]", "is not above low = 25"),
])
def test_a_trim_table_that_cannot_be_solved_is_refused_in_one_line(tmp_path, old, new, words):
    text = CASE_11.read_text()
    assert old in text
    path = tmp_path / "c.toml"
    path.write_text(text.replace(old, new, 1))
    with pytest.raises(CaseError, match="trim") as err:
        load_case(path, root=ROOT)
    assert words in str(err.value) and "\n" not in str(err.value)


def test_no_trim_found_is_an_error_naming_what_remains(tmp_path):
    """At 60,000 ft and 141 ft/s no power lever within 0-100 % and no angle
    of attack within the tables holds the F-16 level (unbounded, the solver
    would take the thrust formula's straight line to 1,000 %): the error
    names the bounds and the residuals left."""
    text = CASE_11.read_text().replace("alt_gd_ft = 10013.0", "alt_gd_ft = 60000.0").replace("v_north_fps = 400.0", "v_north_fps = 100.0") \
        .replace("v_east_fps = 400.0", "v_east_fps = 100.0")
    path = tmp_path / "c.toml"
    path.write_text(text)
    case = load_case(path, root=ROOT)
    with pytest.raises(CaseError, match="no level trim found") as err:
        trim.trimmed(case, vehicle_for(case))
    assert "remain" in str(err.value)
