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
CASE_13P1 = ROOT / "cases" / "nesc_atmos_13p1.toml"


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
    assert 100.0 * values["daveml/F16_control/input/throttleTrim"] == pytest.approx(pwr_pct, abs=0.01)  # PWR = 100 throttle
    assert [s.property for s in solved.inputs][-2:] == ["daveml/F16_control/input/longStkTrim", "daveml/F16_control/input/throttleTrim"]
    assert all(abs(value) < 1e-12 for _name, value, _unit in solved.trim.residuals)


def test_an_untrimmed_start_is_not_level():
    """The residuals measure something: at the case's guess (pitch 2.65
    deg, F16_control's default trim stick and throttle, the README's trim in
    constant gravity) the F-16 is 1e5 times the limits off level."""
    from harness.models import steady

    case = load_case(CASE_11)
    residuals = trim.level_residuals(case, vehicle_for(case))
    assert max(abs(r) / limit for r, limit in zip(residuals, steady.LEVEL_LIMITS)) > 1e5


@pytest.mark.jsbsim
def test_identity_holds_jsbsim_to_the_trim_and_fails_it_off_trim():
    """JSBSim's own accelerations at t = 0 (its child reads FGAccelerations
    after run_ic) in the identity rows: within LEVEL_LIMITS at the trim
    (measured 4e-13, 1.1e-11 ft/s^2 and 1e-15 rad/s^2), and failing when the
    trim stick moves 0.004 off it (0.1 deg of elevator)."""
    case, vehicle, _ = pipeline.load(CASE_11)
    short = replace(case, duration_s=0.1, recorded=(), band=None, tolerances=())
    rows = {r["quantity"]: r for r in pipeline.fly_loaded(short, vehicle, ["afrc", "jsbsim"]).identity}
    for q in ("trim_speed_rate", "trim_vertical_speed_rate", "trim_pitch_acceleration"):
        assert rows[q]["passed"] and rows[q]["difference"] < 1e-10, rows[q]
    inputs = tuple(replace(s, value=(s.value[0] + 0.004,)) if s.property.endswith("/longStkTrim") else s for s in short.inputs)
    off = pipeline.fly_loaded(replace(short, inputs=inputs), vehicle, ["afrc", "jsbsim"]).identity
    failed = {r["quantity"] for r in off if not r["passed"]}
    assert failed == {"trim_speed_rate", "trim_vertical_speed_rate", "trim_pitch_acceleration"}, off  # the elevator's drag too


def test_a_free_control_the_vehicle_does_not_declare_is_refused(tmp_path):
    text = CASE_11.read_text().replace('"daveml/F16_control/input/throttleTrim"]', '"daveml/F16_control/input/throttle_trim"]')
    path = tmp_path / "c.toml"
    path.write_text(text)
    case = load_case(path, root=ROOT)
    with pytest.raises(CaseError, match=r"trim.free\[2\].*'daveml/F16_control/input/throttle_trim' is not a property f16 declares"):
        trim.trimmed(case, vehicle_for(case))


@pytest.mark.parametrize("path, old, new, words", [
    (CASE_11, 'free = ["pitch_deg", ', 'free = ["roll_deg", ', "frees 'pitch_deg' and two controls"),
    (CASE_11, 'free = ["pitch_deg", ', 'free = [', "needs at least 3 entries"),
    (CASE_11, 'target = "level"', 'target = "turn"', "turn"),
    (CASE_11, "\n[trim]\n", '\n[[inputs]]\nproperty = "daveml/F16_control/input/longStkTrim"\ntime_s = [0.0]\nvalue = [0.1]\n\n[trim]\n',
     "also has an [[inputs]] schedule"),
    (CASE_11, "low = [-10.0, -1.0, 0.0]", "low = [-10.0, 1.0, 0.0]", "is not above low = 1"),
    (CASE_13P1, '"daveml/F16_control/input/sasOn" = 0.0', '"daveml/F16_control/input/sasOn" = "off"', "expected a number, got str 'off'"),
    (CASE_13P1, '"daveml/F16_control/input/trimmedTheta" = "pitch_deg"', '"daveml/F16_control/input/trimmedTheta" = "theta_deg"',
     "'theta_deg' is not one of 'pitch_deg', 'alpha_deg'"),
    (CASE_13P1, '"daveml/F16_control/input/trimmedTheta" = "pitch_deg"', '"daveml/F16_control/input/apOn" = "pitch_deg"',
     "is also free or scheduled"),
], ids=lambda v: v.name if isinstance(v, Path) else None)
def test_a_trim_table_that_cannot_be_solved_is_refused_in_one_line(tmp_path, path, old, new, words):
    text = path.read_text()
    assert old in text
    edited = tmp_path / "c.toml"
    edited.write_text(text.replace(old, new, 1))
    with pytest.raises(CaseError, match="trim") as err:
        load_case(edited, root=ROOT)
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



def test_the_autopilot_case_is_trimmed_with_its_controllers_off_and_its_references_set():
    """[trim.settings] hold the switches off while solving: case 13.1's trim
    is case 11's to round-off; [trim.set] hands the solved pitch and angle of
    attack to the control laws' references, so the autopilot engages at
    t = 0 nearly at rest (measured 0.0073, 0.0062 ft/s^2 and 0.0012 rad/s^2),
    where the file's own references (the README's trim in constant gravity)
    pitch it up at 0.22 rad/s^2."""
    c11, c13 = load_case(CASE_11), load_case(CASE_13P1)
    t11 = trim.trimmed(c11, vehicle_for(c11))
    t13 = trim.trimmed(c13, vehicle_for(c13))
    for (name, a), (_n, b) in zip(t11.trim.solved, t13.trim.solved):
        assert a == pytest.approx(b, rel=1e-12, abs=1e-14), name
    held = {s.property: s.value for s in t13.inputs}
    assert held["daveml/F16_control/input/trimmedTheta"] == (t13.initial.pitch_deg,)
    assert held["daveml/F16_control/input/trimmedAlpha"][0] == pytest.approx(t13.initial.pitch_deg, abs=1e-12)  # level, still air
    assert held["daveml/F16_control/input/apOn"] == (1.0,)  # the case's own schedule flies
    start = [value for _name, value, _unit in t13.trim.start]
    assert abs(start[0]) < 0.02 and abs(start[1]) < 0.02 and abs(start[2]) < 3e-3
    without = trim.trimmed(replace(c13, trim=replace(c13.trim, set=())), vehicle_for(c13))
    assert without.trim.start[2][1] > 0.1  # nose up: the references 0.015 deg above the trim


@pytest.mark.jsbsim
def test_identity_holds_jsbsim_to_the_truths_accelerations_of_the_case_as_flown():
    """With the autopilot on at t = 0 the accelerations are not zero; JSBSim's
    are held to the truth's of the case as flown (`start`)."""
    case, vehicle, _ = pipeline.load(CASE_13P1)
    short = replace(case, duration_s=0.1, recorded=(), band=None, tolerances=())
    rows = {r["quantity"]: r for r in pipeline.fly_loaded(short, vehicle, ["afrc", "jsbsim"]).identity}
    for q in ("trim_speed_rate", "trim_vertical_speed_rate", "trim_pitch_acceleration"):
        assert rows[q]["passed"], rows[q]
