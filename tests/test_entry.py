"""Entry utilities (harness.models.entry) against independent calculations: vector
geometry, a numerical optimiser, force balances and Sutton-Graves heating.
Each seed typo is pinned by showing the literal formula fails the same check."""

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from harness.models import entry, rotations
from harness.models.planet import preset

pytestmark = pytest.mark.kernel  # the pure models against their oracles: no JSBSim, seconds

RNG = np.random.default_rng(20261213)
WGS84 = preset("wgs84")


def _unit(v):
    return v / np.linalg.norm(v)


def _lv_axes(r_ecef):
    """North, east, down unit vectors (geocentric) at r."""
    down = -_unit(r_ecef)
    east = _unit(np.cross([0.0, 0.0, 1.0], r_ecef))
    return np.cross(east, down), east, down


# -- load factors and coefficients -----------------------------------------


def test_load_factors_are_the_body_axis_components_of_lift_drag_and_thrust():
    # independent: build the force vector in wind axes, rotate it to the body
    for _ in range(200):
        lift, drag, thrust = RNG.uniform(-5e4, 5e4), RNG.uniform(0.0, 5e4), RNG.uniform(0.0, 3e4)
        alpha = RNG.uniform(-0.6, 0.6)
        weight = RNG.uniform(1e3, 1e5)
        f_wind = np.array([-drag, 0.0, -lift]) + thrust * rotations.rot_y(alpha).T @ [1.0, 0.0, 0.0]
        f_body = rotations.rot_y(alpha) @ f_wind
        seed = entry.load_factors(lift, drag, thrust, alpha, weight)
        body = entry.load_factors_body(f_body, weight)
        # round-off of forces of 1e5 lbf over weights of 1e3 lbf: 1e-12
        np.testing.assert_allclose(seed, body, rtol=0, atol=1e-12 * (1.0 + max(abs(v) for v in seed)))


def test_axial_normal_coefficients_invert_lift_drag_and_the_seed_thrust_term_is_a_typo():
    cl, cd, alpha = 0.8, 0.12, math.radians(12.0)
    ca_coef, cn_coef = entry.axial_normal(cl, cd, alpha)
    # the coefficient vector (-C_D, -C_L) in wind axes is (-C_A, -C_N) in body axes
    body = rotations.rot_y(alpha) @ [-cd, 0.0, -cl]
    assert ca_coef == pytest.approx(-body[0], abs=1e-15)
    assert cn_coef == pytest.approx(-body[2], abs=1e-15)
    assert entry.lift_drag(ca_coef, cn_coef, alpha) == pytest.approx((cl, cd), abs=1e-15)
    # seed 001 literally: C_A = -C_L sin a + C_D cos a - T; with any thrust the
    # seed's own inverse (its C_L, C_D formulas) no longer returns C_L, C_D
    thrust = 5000.0
    ca_seed = -cl * math.sin(alpha) + cd * math.cos(alpha) - thrust
    assert entry.lift_drag(ca_seed, cn_coef, alpha)[1] != pytest.approx(cd, rel=0.1)


# -- drag polar -------------------------------------------------------------


@pytest.mark.parametrize("n", [1.5, 2.0, 2.5, 3.0])
def test_maximum_lift_to_drag_matches_a_numerical_maximum(n):
    cd0, k = 0.02, 0.05
    e_star, cl_star, cd_star = entry.max_lift_to_drag(cd0, k, n)
    best = minimize_scalar(lambda cl: -cl / entry.drag_polar(cl, cd0, k, n), bounds=(1e-4, 10.0), method="bounded", options={"xatol": 1e-12})
    # the optimiser's C_L is good to ~1e-6 (a flat maximum); E itself to 1e-12
    assert cl_star == pytest.approx(best.x, rel=1e-5)
    assert e_star == pytest.approx(-best.fun, rel=1e-10)
    assert cd_star == pytest.approx(entry.drag_polar(cl_star, cd0, k, n), rel=1e-14)


def test_parabolic_polar_closed_forms():
    cd0, k = 0.018, 0.045
    e_star, cl_star, cd_star = entry.max_lift_to_drag(cd0, k, 2.0)
    assert e_star == pytest.approx(1.0 / (2.0 * math.sqrt(k * cd0)), rel=1e-14)
    assert cl_star == pytest.approx(math.sqrt(cd0 / k), rel=1e-14)
    assert cd_star == pytest.approx(2.0 * cd0, rel=1e-14)


def test_a_polar_without_a_maximum_is_refused():
    with pytest.raises(ValueError, match="n > 1"):
        entry.max_lift_to_drag(0.02, 0.05, 1.0)


# -- steady flight ------------------------------------------------------------


def test_steady_flight_balances_the_forces_along_and_across_the_path():
    drag, weight, gamma, alpha = 1200.0, 20000.0, math.radians(3.0), math.radians(6.0)
    thrust, lift = entry.steady_flight(drag, weight, gamma, alpha)
    # independent: the vector sum in the vertical plane (x along the path, z up)
    path = np.array([math.cos(gamma), math.sin(gamma)])
    normal = np.array([-math.sin(gamma), math.cos(gamma)])
    thrust_dir = math.cos(alpha) * path + math.sin(alpha) * normal
    total = thrust * thrust_dir - drag * path + lift * normal + np.array([0.0, -weight])
    # lbf: round-off of 2e4 lbf
    assert np.max(np.abs(total)) < 1e-10


# -- heating ---------------------------------------------------------------


def test_chapman_heat_rate_anchor_and_scalings():
    mu, re, rho0 = WGS84.gm_ft3_s2, WGS84.semimajor_ft, 0.0023769
    v0 = math.sqrt(mu / re)
    # at circular speed through sea-level air, a 1 ft nose: exactly 17,600
    assert entry.chapman_heat_rate(v0, rho0, 1.0, rho0, mu, re) == pytest.approx(17600.0, rel=1e-15)
    q = entry.chapman_heat_rate(20000.0, 1e-7, 2.0, rho0, mu, re)
    assert entry.chapman_heat_rate(40000.0, 1e-7, 2.0, rho0, mu, re) / q == pytest.approx(2.0**3.15, rel=1e-14)
    assert entry.chapman_heat_rate(20000.0, 4e-7, 2.0, rho0, mu, re) / q == pytest.approx(2.0, rel=1e-14)
    assert entry.chapman_heat_rate(20000.0, 1e-7, 8.0, rho0, mu, re) / q == pytest.approx(0.5, rel=1e-14)


@pytest.mark.parametrize("v_mps", [6000.0, 8000.0, 10000.0, 11000.0])
def test_chapman_agrees_with_sutton_graves_within_their_modelling_spread(v_mps):
    # Sutton & Graves (1971), Earth air: q = 1.7415e-4 sqrt(rho / R_N) V^3,
    # SI (W/m^2); an independent correlation.  Chapman's V^3.15 and
    # Sutton-Graves's V^3 differ by (V / 7.9 km/s)^0.15 and in their
    # constants: they agree to 25 % over 6-11 km/s.
    rho_kgm3, rn_m = 1e-4, 1.0
    q_sg_btu = 1.7415e-4 * math.sqrt(rho_kgm3 / rn_m) * v_mps**3 / 11356.53  # W/m^2 per BTU/(ft^2 s)
    rho_slug = rho_kgm3 / 515.378818
    q_chapman = entry.chapman_heat_rate(v_mps / 0.3048, rho_slug, rn_m / 0.3048, 0.0023769, WGS84.gm_ft3_s2, WGS84.semimajor_ft)
    assert q_chapman == pytest.approx(q_sg_btu, rel=0.25)


# -- ADBARV -----------------------------------------------------------------


def _random_states(n):
    for _ in range(n):
        r = RNG.normal(size=3)
        r = r / np.linalg.norm(r) * RNG.uniform(2.0e7, 1.0e8)
        v = RNG.normal(size=3) * RNG.uniform(100.0, 3.0e4)
        yield r, v


BETA_TOL_RAD = 4e-15  # 8 ulp of pi; measured 4.4e-16 (2 ulp) over the 300 states


def test_adbarv_against_vector_geometry_and_round_trip():
    for r, v in _random_states(300):
        alpha, delta, beta, az, rr, vv = entry.eci_to_adbarv(r, v)
        north, east, down = _lv_axes(r)
        # beta: the angle from r to v; A: clockwise from north, of v's horizontal part
        # (atan2 of |r x v| and r.v: acos of the cosine loses half the digits near 0 and pi, which the
        # 1e-7 rad once written here allowed for; this oracle is good to a few ulp everywhere)
        assert beta == pytest.approx(math.atan2(np.linalg.norm(np.cross(r, v)), np.dot(r, v)), abs=BETA_TOL_RAD)
        assert az == pytest.approx(math.atan2(np.dot(v, east), np.dot(v, north)), abs=1e-12)
        assert delta == pytest.approx(math.asin(r[2] / np.linalg.norm(r)), abs=1e-12)
        r2, v2 = entry.adbarv_to_eci(alpha, delta, beta, az, rr, vv)
        # round trip: 1e-15 relative of the magnitudes, a few ulp
        np.testing.assert_allclose(r2, r, rtol=0, atol=1e-14 * np.linalg.norm(r))
        np.testing.assert_allclose(v2, v, rtol=0, atol=1e-14 * np.linalg.norm(v))


def test_seed_adbarv_beta_and_vz_typos():
    r, v = np.array([2.1e7, 3e6, 4e6]), np.array([-1000.0, 24000.0, 5000.0])
    # literal beta = acos(r.v / |r.v|) is 0 or pi whatever the state
    literal = math.acos(np.dot(r, v) / abs(np.dot(r, v)))
    assert literal in (0.0, math.pi)
    alpha, delta, beta, az, rr, vv = entry.eci_to_adbarv(r, v)
    assert 0.1 < beta < math.pi - 0.1
    # literal v_z = v (cos A cos d sin b + cos b cos d) misses v_z
    literal_vz = vv * (math.cos(az) * math.cos(delta) * math.sin(beta) + math.cos(beta) * math.cos(delta))
    assert abs(literal_vz - v[2]) > 100.0
    assert entry.adbarv_to_eci(alpha, delta, beta, az, rr, vv)[1][2] == pytest.approx(v[2], rel=1e-13)


# -- inertial from Earth-relative ----------------------------------------------


def _relative_state(lat, lon, r, v, gamma, psi):
    r_ecef = r * np.array([math.cos(lat) * math.cos(lon), math.cos(lat) * math.sin(lon), math.sin(lat)])
    v_lv = v * np.array([math.cos(gamma) * math.cos(psi), math.cos(gamma) * math.sin(psi), -math.sin(gamma)])
    return r_ecef, rotations.T_ecef2lv(lat, lon).T @ v_lv


def test_inertial_speed_path_angle_and_azimuth_against_vectors_and_miele():
    omega = WGS84.rotation_rad_s
    for _ in range(300):
        lat, lon = RNG.uniform(-1.4, 1.4), RNG.uniform(-math.pi, math.pi)
        r, v = RNG.uniform(2.09e7, 2.2e7), RNG.uniform(50.0, 3.5e4)
        gamma, psi = RNG.uniform(-1.4, 1.4), RNG.uniform(-math.pi, math.pi)
        r_ecef, v_rel = _relative_state(lat, lon, r, v, gamma, psi)
        v_i_vec = v_rel + np.cross([0.0, 0.0, omega], r_ecef)
        north, east, down = _lv_axes(r_ecef)
        want = (np.linalg.norm(v_i_vec), math.atan2(-np.dot(v_i_vec, down), math.hypot(np.dot(v_i_vec, north), np.dot(v_i_vec, east))),
                math.atan2(np.dot(v_i_vec, east), np.dot(v_i_vec, north)))
        got = entry.inertial_from_relative(v, gamma, psi, r, lat, omega)
        # ft/s to 1e-12 of 3.5e4; angles to 1e-12 rad (round-off)
        assert got[0] == pytest.approx(want[0], rel=1e-13)
        assert got[1] == pytest.approx(want[1], abs=1e-12)
        assert rotations.wrap_deg(math.degrees(got[2] - want[2])) == pytest.approx(0.0, abs=1e-10)
        v_i, gamma_i, chi_i = entry.miele_inertial(v, gamma, float(entry.miele_heading(psi)), r, lat, omega)
        assert (v_i, gamma_i) == pytest.approx(got[:2], rel=1e-13, abs=1e-13)
        assert rotations.wrap_deg(math.degrees(chi_i - float(entry.miele_heading(got[2])))) == pytest.approx(0.0, abs=1e-10)
        # eqs. (72): the inverse is eqs. (71) with -omega
        back = entry.miele_inertial(v_i, gamma_i, chi_i, r, lat, -omega)
        assert back[0] == pytest.approx(v, rel=1e-12)
        assert back[1] == pytest.approx(gamma, abs=1e-11)


def test_seed_inertial_path_angle_formula_is_written_for_an_azimuth_from_east():
    omega = WGS84.rotation_rad_s
    v, gamma, psi, r, lat = 20000.0, math.radians(-3.0), math.radians(20.0), 2.1e7, 0.3
    _, gamma_i, _ = entry.inertial_from_relative(v, gamma, psi, r, lat, omega)

    def literal(heading):
        num = v**2 * math.cos(gamma) ** 2 + 2 * v * r * omega * math.cos(gamma) * math.cos(heading) * math.cos(lat) + (r * omega * math.cos(lat)) ** 2
        den = v**2 + 2 * v * r * omega * math.cos(gamma) * math.cos(heading) * math.cos(lat) + (r * omega * math.cos(lat)) ** 2
        return math.acos(math.sqrt(num / den))

    # with the seed's own azimuth (from north) the literal cos(gamma_i) is wrong ...
    assert abs(literal(psi) - abs(gamma_i)) > 1e-4
    # ... with the azimuth measured from east (pi/2 - psi) it is right
    assert literal(math.pi / 2 - psi) == pytest.approx(abs(gamma_i), abs=1e-12)
