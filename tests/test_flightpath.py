"""The point-mass flight-path engine: seed 001's rates against Newton's law
in ECEF (an independent formulation) and against Miele's eqs. (59)-(60);
the engine against the ECI reference on the NESC sphere cases and the AFE
entry; and the cases it must refuse."""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from harness.models import entry, gravity, rotations
from harness.engines import flightpath
from harness.case import CaseError, load_case, parse_case
from harness.compare import trajectory_differences
from harness.engines import ENGINES
from harness.engines.common import T_lv2b_point_mass
from harness.models.planet import preset
from harness.compare.trajectory import with_entry_columns
from harness.vehicle import load_vehicle

ROOT = Path(__file__).resolve().parents[1]
RNG = np.random.default_rng(7)
WGS84 = preset("wgs84")


def _cartesian(y):
    """(r_ecef, v_ecef) of the seed-001 state: independent of the engine."""
    r, lon, dec, v, gamma, psi = y
    r_ecef = r * np.array([math.cos(dec) * math.cos(lon), math.cos(dec) * math.sin(lon), math.sin(dec)])
    v_lv = v * np.array([math.cos(gamma) * math.cos(psi), math.cos(gamma) * math.sin(psi), -math.sin(gamma)])
    return np.concatenate([r_ecef, rotations.T_ecef2lv(dec, lon).T @ v_lv])


def _random_state():
    return np.array([
        RNG.uniform(2.08e7, 2.4e7), RNG.uniform(-math.pi, math.pi), RNG.uniform(-1.3, 1.3),
        RNG.uniform(500.0, 3.4e4), RNG.uniform(-1.2, 1.2), RNG.uniform(-math.pi, math.pi),
    ])


def test_seed001_rates_obey_newton_in_the_earth_frame():
    """d/dt (r_ecef, v_ecef) = (v, F/m + g - 2 w x v - w x (w x r)), mapped
    to the seed's state through the central-difference Jacobian of the
    state -> Cartesian map."""
    omega = WGS84.rotation_rad_s
    w = np.array([0.0, 0.0, omega])
    zonal = WGS84.zonal(4)
    mass = 3.0
    steps = np.array([10.0, 1e-6, 1e-6, 1e-2, 1e-6, 1e-6])  # ft, rad, rad, ft/s, rad, rad
    worst = 0.0
    for _ in range(100):
        y = _random_state()
        x_w, y_w, z_w = RNG.uniform(-50.0, 50.0, size=3)
        bank = RNG.uniform(-math.pi, math.pi)
        r, _lon, dec, v, gamma, psi = y
        g_phi, g_r = gravity.gravity_lv_scalar(r, dec, WGS84.gm_ft3_s2, WGS84.semimajor_ft, zonal)
        rates = np.array(flightpath.seed001_rates(r, dec, v, gamma, psi, x_w, y_w, z_w, bank, mass, g_r, g_phi, omega))
        # Newton, in Cartesian ECEF: gravity from the TP's ECEF vector form
        cart = _cartesian(y)
        r_ecef, v_ecef = cart[:3], cart[3:]
        T_ecef2w = T_lv2b_point_mass(gamma, psi, bank, 0.0) @ rotations.T_ecef2lv(dec, y[1])
        a = T_ecef2w.T @ np.array([x_w, y_w, z_w]) / mass + gravity.gravity_ecef(r_ecef, WGS84, "J4")
        a = a - 2.0 * np.cross(w, v_ecef) - np.cross(w, np.cross(w, r_ecef))
        jac = np.column_stack([(_cartesian(y + h * e) - _cartesian(y - h * e)) / (2 * h) for h, e in zip(steps, np.eye(6))])
        want = np.linalg.solve(jac, np.concatenate([v_ecef, a]))
        # each rate against its own scale: V, V/r, the specific force, (g + F/m)/V
        accel = np.linalg.norm(a) + np.linalg.norm(np.cross(w, v_ecef))
        scale = np.array([v, v / r, v / r, accel, accel / v + v / r, accel / v + v / r])
        worst = max(worst, float(np.max(np.abs(rates - want) / scale)))
    # central differences at these steps: truncation ~h^2 (1e-12) and round-off
    # ~1e-9 of each scale.  The smallest Earth-rate term, w^2 r (0.11 ft/s^2),
    # is 3e-3 of g: a wrong sign or factor would show
    assert worst < 1e-7


def test_miele_rates_equal_seed001_rates_after_the_conventions():
    omega = WGS84.rotation_rad_s
    mass = 115.0
    for _ in range(500):
        r, _lon, phi, v, gamma, psi = _random_state()
        x_w, y_w, z_w = RNG.uniform(-3e4, 3e4, size=3)
        bank = RNG.uniform(-math.pi, math.pi)
        g_r, g_phi = gravity.gravity_seed001(r, phi, WGS84, "J4")
        g, f = gravity.gravity_miele(r, phi, WGS84, "J4")
        seed = flightpath.seed001_rates(r, phi, v, gamma, psi, x_w, y_w, z_w, bank, mass, float(g_r), float(g_phi), omega)
        chi = float(entry.miele_heading(psi))
        # Miele: D, Q, L = -X_w, -Y_w, -Z_w; his own g and f (eqs. (63)-(64))
        theta_dot, phi_dot, r_dot, v_dot, gamma_dot, chi_dot = flightpath.miele_rates(
            r, phi, v, gamma, chi, -x_w, -y_w, -z_w, bank, mass, float(g), float(f), omega)
        miele = (r_dot, theta_dot, phi_dot, v_dot, gamma_dot, chi_dot)
        scale = np.array([v, v / r, v / r, 30.0, 1e-3, 1e-3]) + np.abs(seed)
        # round-off: the two forms sum their terms in different orders
        assert np.max(np.abs(np.array(seed) - np.array(miele)) / scale) < 1e-12


def _fly(case, engines=("flightpath", "reference")):
    vehicle = load_vehicle(case.root, case.vehicle, [s.property for s in case.inputs])
    return {name: ENGINES[name](case, vehicle) for name in engines}, vehicle


@pytest.mark.parametrize("name, limit_ft", [("nesc_atmos_09", 1e-5), ("nesc_atmos_10", 1e-5)])
def test_flightpath_flies_the_nesc_sphere_cases_like_the_reference(name, limit_ft):
    case = load_case(ROOT / "cases" / f"{name}.toml")
    frames, _ = _fly(case)
    d = trajectory_differences(frames["flightpath"], frames["reference"], case.planet)
    # measured 2.0e-7 ft (case 9) and 4.4e-7 ft (case 10) over 30 s at dt = 1 ms:
    # RK4 truncation plus round-off; the target is 1e-3 ft
    assert d["position_error_ft"].max() < limit_ft
    assert np.abs(d[["velocity_ned_fps_N", "velocity_ned_fps_E", "velocity_ned_fps_D"]].to_numpy()).max() < 1e-8
    # a point mass has no attitude: NaN, not a made-up one
    assert frames["flightpath"]["quatEcefToBody_0"].isna().all()


@pytest.mark.slow  # the whole 340 s pass, both engines (7.6 s here)
def test_afe_entry_flightpath_vs_reference_and_the_sensitivity_of_the_pass():
    case = load_case(ROOT / "cases" / "afe_entry.toml")
    frames, vehicle = _fly(case)
    err = trajectory_differences(frames["flightpath"], frames["reference"], case.planet)["position_error_ft"]
    # before the atmosphere acts (t <= 50 s, qbar < 1 psf) the two agree to
    # round-off of 2e7 ft; over the whole pass, measured 4.4e-4 ft
    assert err[:51].max() < 1e-6
    assert err.max() < 1e-3
    # why it grows: the pass amplifies any difference ~100x (the density
    # gradient at perigee); 1e-6 ft of initial altitude ends as ~1e-4 ft.  So
    # the 4.4e-4 ft is amplified round-off and truncation, not a model gap
    # (halving dt does not remove it: at dt 0.05 s RK4's truncation is
    # already below round-off)
    raised = dataclasses.replace(case, initial=dataclasses.replace(case.initial, alt_gd_ft=case.initial.alt_gd_ft + 1e-6))
    moved = trajectory_differences(ENGINES["flightpath"](raised, vehicle), frames["flightpath"], case.planet)["position_error_ft"]
    assert moved.max() > 30.0 * 1e-6


def test_afe_load_factors_and_heat_rate_columns():
    case = load_case(ROOT / "cases" / "afe_entry.toml")
    vehicle = load_vehicle(case.root, case.vehicle)
    frame = with_entry_columns(ENGINES["flightpath"](case, vehicle), case, vehicle.mass_slug)
    # seed 001's wind-axis load factors from the AFE's own coefficients (Miele eq. (67))
    qs = frame["dynamicPressure_lbf_ft2"].to_numpy() * vehicle.wingarea_ft2
    weight = vehicle.mass_slug * 32.174049
    total, axial, normal = entry.load_factors(-0.370696 * qs, 1.31452 * qs, 0.0, math.radians(17.0), weight)
    np.testing.assert_allclose(frame["loadFactor_total"], total, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(frame["loadFactor_axial"], axial, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(frame["loadFactor_normal"], normal, rtol=1e-12, atol=1e-15)
    # the pass (measured): 3.5 g at 134 s with the dynamic pressure; the heat
    # rate (V^3.15 sqrt(rho), faster air weighs more) peaks 11 s earlier
    k = int(frame["loadFactor_total"].idxmax())
    assert k == int(frame["dynamicPressure_lbf_ft2"].idxmax())
    assert 3.0 < frame["loadFactor_total"][k] < 4.0
    assert 0 < k - int(frame["heatRateChapman_BTU_ft2_s"].idxmax()) < 20
    # downrange and crossrange against the angle between the start and end
    # position vectors (spherical trigonometry: cos(angle) = cos(mu) cos(nu))
    r = frame[["gePosition_ft_X", "gePosition_ft_Y", "gePosition_ft_Z"]].to_numpy()
    angle = math.acos(np.dot(r[0], r[-1]) / (np.linalg.norm(r[0]) * np.linalg.norm(r[-1])))
    mu = frame["downrange_ft"].iloc[-1] / case.planet.semimajor_ft
    nu = frame["crossrange_ft"].iloc[-1] / case.planet.semimajor_ft
    assert math.cos(mu) * math.cos(nu) == pytest.approx(math.cos(angle), abs=1e-13)
    assert 9.0e6 < frame["downrange_ft"].iloc[-1] < 1.0e7  # 340 s at 24,000-33,000 ft/s


def test_a_right_bank_turns_right():
    # AFE lift is negative: at bank +90 deg it points LEFT, so psi falls;
    # the wind z axis at bank +90 points west for a northbound path
    T = T_lv2b_point_mass(0.0, 0.0, math.radians(90.0), 0.0)
    np.testing.assert_allclose(T[2], [0.0, -1.0, 0.0], rtol=0, atol=1e-15)
    r, dec, v = 2.1e7, 0.0, 25000.0
    turn = flightpath.seed001_rates(r, dec, v, 0.0, 0.0, 0.0, 0.0, -100.0, math.radians(90.0), 1.0, 32.0, 0.0, 0.0)[5]
    assert turn > 0.0  # lift up (Z_w < 0) at bank +90 turns a northbound vehicle east


CASE_TEXT = (ROOT / "cases" / "afe_entry.toml").read_text()


def test_point_mass_cases_refuse_the_six_dof_engines():
    text = CASE_TEXT.replace('engines = ["flightpath", "reference"]', 'engines = ["flightpath", "reference", "afrc"]')
    with pytest.raises(CaseError, match="point_mass.*only reference and flightpath"):
        parse_case(text, ROOT / "cases" / "x.toml")


def test_bank_schedule_is_validated():
    text = CASE_TEXT.replace("bank_deg = [180.0, 180.0, 45.0, 45.0, 180.0]", "bank_deg = [180.0, 45.0]")
    with pytest.raises(CaseError, match="point_mass.bank_deg: has 2 entries but bank_time_s has 5"):
        parse_case(text, ROOT / "cases" / "x.toml")


@pytest.mark.parametrize("name, message", [
    ("nesc_atmos_06", "divide by V and cos"),
    ("nesc_atmos_07", "at rest relative to the Earth; this case has wind"),
    ("hl10_boost", "not a point mass for translation"),
])
def test_cases_the_flight_path_equations_cannot_fly(name, message):
    case = load_case(ROOT / "cases" / f"{name}.toml")
    vehicle = load_vehicle(case.root, case.vehicle, [s.property for s in case.inputs])
    with pytest.raises(flightpath.FlightPathError, match=message):
        ENGINES["flightpath"](case, vehicle)


@pytest.mark.parametrize("name", ["afe_entry", "nesc_atmos_09"])
def test_the_compiled_steps_are_the_python_ones(name):
    # The engine flies the RK4 steps compiled around the vehicle tape; the
    # Python model (its outputs, the tests above) must be the same bits:
    # afe_entry's bank schedule and J4, case 9's sphere without a bank.
    case = load_case(ROOT / "cases" / f"{name}.toml")
    vehicle = load_vehicle(case.root, case.vehicle, [s.property for s in case.inputs])
    from harness.vehicle import tape as vehicle_tape

    model = flightpath.FlightPathModel(case, vehicle)
    advance = flightpath.kernel(vehicle_tape.forces)
    compiled = (flightpath.constants(model), vehicle_tape.compile_vehicle(case, vehicle).tape)
    y = y_python = flightpath.initial_state(case)
    for step in range(0, 40, 8):
        y, failed = advance(y, step, 8, case.dt_s, compiled)
        for k in range(step, step + 8):
            y_python = flightpath.rk4_step(model, k * case.dt_s, y_python, case.dt_s)
        assert failed == -1
        np.testing.assert_array_equal(y, y_python)
