"""The AFRC kernel (harness.afrc) against independent references: analytic
Kepler orbits, the ECI reference engine (a formulation that shares none of
its equations of motion), conservation laws, and numpy's linear algebra for
the rotational equations."""

from __future__ import annotations

import math

import numpy as np
import pytest

from harness.models import geodesy, gravity, planet, rotations
from harness.engines import reference
from harness.compare import trajectory
from harness.afrc import conversions, derivc, integrator, state as S
from harness.models.air_data import N_AIR_PLAIN

pytestmark = pytest.mark.kernel  # the pure models against their oracles: no JSBSim, seconds

WGS84 = planet.preset("wgs84")
ROUND = WGS84.replace(semiminor_ft=WGS84.semimajor_ft, rotation_rad_s=0.0)
CALM = (0.0, 0.0, 0.0)  # no wind, no shear (ft/s, (ft/s)/ft)


def no_forces(air):
    return (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


def params(pl, zonal=(), inertia=(1.0, 2.0, 3.0, 0.0, 0.0, 0.0), mass=1.0, force_model=no_forces):
    return derivc.Params(pl.semimajor_ft, pl.semiminor_ft, pl.gm_ft3_s2, pl.rotation_rad_s, tuple(zonal), mass, *inertia, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), force_model)


def inertia_matrix(ixx, iyy, izz, ixy, ixz, iyz):
    return np.array([[ixx, -ixy, -ixz], [-ixy, iyy, -iyz], [-ixz, -iyz, izz]])  # TP eq. (156)


def fly(x0, p, dt, n, method):
    integ = integrator.Integrator(p, dt, method)
    x = x0.copy()
    for _ in range(n):
        x = integ.step(x)
    return x, integ


# -- circular Kepler orbit ----------------------------------------------------

R0_FT = ROUND.semimajor_ft + 1.0e6
V_CIRC = math.sqrt(ROUND.gm_ft3_s2 / R0_FT)
PERIOD_S = 2 * math.pi * math.sqrt(R0_FT**3 / ROUND.gm_ft3_s2)
INCLINATION = math.radians(51.6)


def kepler_start(p):
    # Over the equator at lon 0, 1e6 ft up, heading 51.6 deg from north.
    v_ned = (V_CIRC * math.cos(INCLINATION), V_CIRC * math.sin(INCLINATION), 0.0)
    return conversions.initial_state(0.0, 0.0, 1.0e6, (0.0, 0.0, 0.0), "ned", v_ned, "eci", (0.0, 0.0, 0.0), ROUND, p)


def analytic_position(t):
    # r(t) = R (cos nt e1 + sin nt e2): e1 toward lon 0, e2 along the start velocity
    e1 = np.array([1.0, 0.0, 0.0])
    e2 = np.array([0.0, math.sin(INCLINATION), math.cos(INCLINATION)])
    n = 2 * math.pi / PERIOD_S
    return R0_FT * (math.cos(n * t) * e1 + math.sin(n * t) * e2)


def _orbit_errors(method: str) -> tuple[list[float], list[int]]:
    """|r - analytic| after one orbit at 2719, 5437 and 10874 steps of
    `method`, and the derivative evaluations each took."""
    p = params(ROUND)
    x0 = kepler_start(p)
    errors, evaluations = [], []
    for n in (2719, 5437, 10874):
        x, integ = fly(x0, p, PERIOD_S / n, n, method)
        evaluations.append(integ.evaluations)
        errors.append(np.linalg.norm(conversions.physical_state(x, p)["r_ecef_ft"] - analytic_position(PERIOD_S)))
    return errors, evaluations


def test_kepler_orbit_second_order_convergence_of_the_tp_integrator():
    # The TP's modified RK2 over one orbit (point gravity, no atmosphere):
    # the error against the analytic orbit must fall 4x when dt halves.
    # Measured: 122.7, 30.7, 7.67 ft at 2719, 5437, 10874 steps.
    errors, evaluations = _orbit_errors("tp_rk2")
    assert evaluations == [n + 1 for n in (2719, 5437, 10874)]  # one DERIVC call a step, plus the seed
    assert 3.8 < errors[0] / errors[1] < 4.2 and 3.8 < errors[1] / errors[2] < 4.2
    assert errors[1] < 40.0  # ft after 26 million ft of flight at dt = 1 s


def test_kepler_orbit_second_order_convergence_of_the_midpoint_rk2():
    # The true midpoint RK2 (eqs. (235)-(237)), two derivatives a step, on
    # the same orbit: its error falls 4x when dt halves, and it differs from
    # the TP's modified RK2 (which shares its order but not its constant).
    # Measured: 81.78, 20.45, 5.11 ft at 2719, 5437, 10874 steps.
    errors, evaluations = _orbit_errors("rk2")
    assert evaluations == [2 * n for n in (2719, 5437, 10874)]
    assert 3.9 < errors[0] / errors[1] < 4.1 and 3.9 < errors[1] / errors[2] < 4.1
    assert 20.0 < errors[1] < 21.0  # ft: the TP's modified RK2 makes 30.7 ft here


def test_kepler_orbit_rk4_and_reference_close_the_orbit():
    # RK4 at dt = 1 s: (n dt)^4 R ~ 3e-5 ft per radian; measured 2e-6 ft.
    # The reference (DOP853, rtol 1e-12): measured 6e-5 ft.
    p = params(ROUND)
    x0 = kepler_start(p)
    n = 5437
    x, _ = fly(x0, p, PERIOD_S / n, n, "rk4")
    assert np.linalg.norm(conversions.physical_state(x, p)["r_ecef_ft"] - analytic_position(PERIOD_S)) < 1e-4
    ps0 = conversions.physical_state(x0, p)
    model = reference.ReferenceModel(ROUND, "point", 1.0, np.diag([1.0, 2.0, 3.0]), no_forces, CALM, CALM)
    y0 = reference.initial_state(ps0["r_ecef_ft"], ps0["v_ecef_rel_fps"], ps0["T_ecef2b"], ps0["w_ib_b_rad_s"], ROUND)
    times = [0.0, PERIOD_S / 4, PERIOD_S / 2, PERIOD_S]
    for t, y in zip(times, reference.integrate(model, y0, times, 1e-12, 1e-9)):
        assert np.linalg.norm(y[0:3] - analytic_position(t)) < 1e-3  # ft
        assert abs(np.linalg.norm(y[3:6]) - V_CIRC) < 1e-9 * V_CIRC


def test_j8_orbit_afrc_against_the_reference():
    # The full TP gravity (J2..J8 with dJ2) on the rotating ellipsoid, one
    # orbit, AFRC RK4 at dt = 1 s vs the ECI reference: the equations agree
    # to the integrators' error (measured 6.2e-5 ft over 2.6e7 ft flown).
    p = params(WGS84, zonal=gravity.zonal_for(WGS84, "J8"))
    v_ned = (V_CIRC * math.cos(INCLINATION), V_CIRC * math.sin(INCLINATION) - (WGS84.semimajor_ft + 1e6) * WGS84.rotation_rad_s, 0.0)
    x0 = conversions.initial_state(0.0, 0.0, 1.0e6, (0.0, 0.0, 0.0), "ned", v_ned, "eci", (0.0, 0.0, 0.0), WGS84, p)
    ps0 = conversions.physical_state(x0, p)
    model = reference.ReferenceModel(WGS84, "J8", 1.0, np.diag([1.0, 2.0, 3.0]), no_forces, CALM, CALM)
    y0 = reference.initial_state(ps0["r_ecef_ft"], ps0["v_ecef_rel_fps"], ps0["T_ecef2b"], ps0["w_ib_b_rad_s"], WGS84)
    n = 5400
    x, _ = fly(x0, p, 1.0, n, "rk4")
    (y,) = reference.integrate(model, y0, [0.0, float(n)], 1e-12, 1e-9)[1:]
    ps = conversions.physical_state(x, p)
    T_eci2ecef = rotations.T_eci2ecef(WGS84.rotation_rad_s * n)
    assert np.linalg.norm(ps["r_ecef_ft"] - T_eci2ecef @ y[0:3]) < 2e-4
    # the attitude (held fixed in ECI by zero inertial rates) rides along
    # with the turning lv-frame in the AFRC states: it must stay put in ECI
    q_eci2b = rotations.quat_from_dcm(ps["T_ecef2b"] @ T_eci2ecef)
    assert rotations.attitude_error_rad(q_eci2b, y[6:10]) < 1e-10
    r_afrc = ps["r_ecef_ft"]
    # and J8 matters: the point-mass orbit ends miles away
    assert np.linalg.norm(r_afrc - rotations.T_eci2ecef(WGS84.rotation_rad_s * n) @ analytic_position(n)) > 1e4


# -- torque-free asymmetric body (NESC case 2 style) ---------------------------

BRICK = (0.00189422, 0.006211019, 0.007194665, 0.0, 0.0, 0.0)


def test_torque_free_body_reference_conserves_momentum_and_energy():
    # Inertial angular momentum T_b2eci J w and kinetic energy w.J w / 2 of a
    # free body are constant; DOP853 at rtol 1e-12 holds both to 1e-10.
    J = inertia_matrix(*BRICK)
    model = reference.ReferenceModel(ROUND, "point", 0.155404754, J, no_forces, CALM, CALM)
    w0 = np.radians([10.0, 20.0, 30.0])
    y0 = np.concatenate([[R0_FT, 0, 0], [0, V_CIRC, 0], [1.0, 0, 0, 0], w0])
    times = list(np.linspace(0.0, 30.0, 7))
    h0, e0 = J @ w0, 0.5 * w0 @ J @ w0
    for y in reference.integrate(model, y0, times, 1e-12, 1e-9):
        w = y[10:13]
        h = rotations.dcm_from_quat(y[6:10]).T @ (J @ w)
        assert np.linalg.norm(h - h0) < 1e-10 * np.linalg.norm(h0)
        assert abs(0.5 * w @ J @ w - e0) < 1e-10 * e0


@pytest.mark.parametrize("method, dt, bound_rad", [("rk4", 0.01, 1e-10), ("tp_rk2", 0.001, 2e-6)])
def test_torque_free_body_afrc_attitude_matches_the_reference(method, dt, bound_rad):
    # 30 s of tumbling at 10, 20, 30 deg/s in orbit (no aerodynamics): the
    # AFRC attitude (lv-relative quaternion, rotated to ECI) against the
    # reference.  Measured: RK4 at 0.01 s 2.5e-11 rad; TP RK2 at 0.001 s
    # 7.5e-7 rad (3.0e-6 at 0.002 s: second order again).
    p = params(ROUND, inertia=BRICK, mass=0.155404754)
    v_ned = (0.0, V_CIRC, 0.0)
    x0 = conversions.initial_state(0.3, 0.2, 1.0e6, (0.1, 0.2, 0.3), "ned", v_ned, "eci", tuple(np.radians([10.0, 20.0, 30.0])), ROUND, p)
    ps0 = conversions.physical_state(x0, p)
    model = reference.ReferenceModel(ROUND, "point", 0.155404754, inertia_matrix(*BRICK), no_forces, CALM, CALM)
    y0 = reference.initial_state(ps0["r_ecef_ft"], ps0["v_ecef_rel_fps"], ps0["T_ecef2b"], ps0["w_ib_b_rad_s"], ROUND)
    (y,) = reference.integrate(model, y0, [0.0, 30.0], 1e-12, 1e-9)[1:]
    x, _ = fly(x0, p, dt, round(30.0 / dt), method)
    T_ecef2b = conversions.physical_state(x, p)["T_ecef2b"]
    q_afrc = rotations.quat_from_dcm(T_ecef2b)  # ECI = ECEF on a non-rotating planet
    assert rotations.attitude_error_rad(q_afrc, y[6:10]) < bound_rad
    assert np.max(np.abs(x[S.RATES] - y[10:13])) < bound_rad


def test_rotational_equations_against_linear_algebra():
    # Eqs. (159)-(169) with products of inertia against numpy's solve of
    # I w' = M - w x I w.  With eq. (167)'s denominator (I_yy I_zz - I_xy^2)
    # q' would be off: the TP typo this pins.
    inertia = (3.0, 5.0, 7.0, 0.4, -0.9, 0.6)
    moment = (1.5, -2.0, 0.7)
    p = params(ROUND, inertia=inertia, force_model=lambda air: (0.0, 0.0, 0.0) + moment)
    x = kepler_start(p)
    x[S.RATES] = (0.3, -0.2, 0.5)
    xdot = derivc.derivc(x.tolist(), p)
    J = inertia_matrix(*inertia)
    w = x[S.RATES]
    expected = np.linalg.solve(J, np.array(moment) - np.cross(w, J @ w))
    np.testing.assert_allclose(xdot[S.P : S.R + 1], expected, rtol=1e-13)
    ixx, iyy, izz, ixy, ixz, iyz = inertia
    t2 = J[1] @ expected  # T_2 of eq. (160), rebuilt
    t3 = J[2] @ expected
    q_eq167 = (expected[0] * (ixy * izz + ixz * iyz) + t2 * izz + t3 * iyz) / (iyy * izz - ixy**2)
    assert abs(q_eq167 - expected[1]) > 1e-3


def test_kernel_gravity_form_matches_the_vectorised_tp_gravity():
    # gravity_lv_scalar (eqs. (108), (110) with (99)-(101)) against
    # gravity_ecef rotated by eq. (103): two code paths, one set of equations.
    for lat_gc in np.radians([-89.0, -45.0, 0.0, 20.0, 70.0]):
        for r_ft in (WGS84.semimajor_ft, 1.5 * WGS84.semimajor_ft):
            r_ecef = r_ft * np.array([math.cos(lat_gc) * math.cos(0.7), math.cos(lat_gc) * math.sin(0.7), math.sin(lat_gc)])
            g_lv = rotations.T_ecef2lv(lat_gc, 0.7) @ gravity.gravity_ecef(r_ecef, WGS84, "J8")
            north, down = gravity.gravity_lv_scalar(r_ft, lat_gc, WGS84.gm_ft3_s2, WGS84.semimajor_ft, gravity.zonal_for(WGS84, "J8"))
            assert abs(north - g_lv[0]) < 1e-14 * abs(down) and abs(down - g_lv[2]) < 1e-14 * abs(down)


# -- initial conditions ----------------------------------------------------------


@pytest.mark.parametrize(
    "lat, lon, alt, euler_deg, frame, vel, rates_frame, rates_deg",
    [
        (35.0, -117.9, 30000.0, (10.0, -5.0, 250.0), "ned", (300.0, -40.0, 12.0), "ecef", (1.0, -2.0, 3.0)),
        (-60.0, 170.0, 1.0e5, (-170.0, 80.0, 10.0), "body", (3000.0, 20.0, -50.0), "eci", (10.0, 20.0, 30.0)),
        (0.0, 0.0, 0.0, (0.0, 0.0, 90.0), "ned", (0.0, 1000.0, -1000.0), "ecef", (0.0, 0.0, 0.0)),
        (89.0, 45.0, 400000.0, (0.0, -89.0, 0.0), "ned", (0.0, 0.0, 0.0), "eci", (0.0, 0.0, 0.0)),
    ],
)
def test_initial_state_round_trip(lat, lon, alt, euler_deg, frame, vel, rates_frame, rates_deg):
    # Case quantities -> TP states -> the trajectory columns: exact to
    # 1e-9 ft, 1e-9 ft/s and 1e-12 rad.
    p = params(WGS84, zonal=gravity.zonal_for(WGS84, "J2"))
    euler = tuple(math.radians(a) for a in euler_deg)
    x0 = conversions.initial_state(math.radians(lat), math.radians(lon), alt, euler, frame, vel, rates_frame, tuple(math.radians(w) for w in rates_deg), WGS84, p)
    ps = conversions.physical_state(x0, p)
    air = {k: [getattr(ps["air"], k)] for k in ("rho_slug_ft3", "sound_fps", "pressure_psf", "temperature_R", "vt_fps", "mach", "qbar_psf", "alpha_rad", "beta_rad")}
    one = lambda key: [ps[key]]  # noqa: E731
    columns = trajectory.rows(one("t_s"), one("r_ecef_ft"), one("v_eci_fps"), one("v_ecef_rel_fps"), one("T_ecef2b"), one("w_ib_b_rad_s"),
                              one("g_ecef_ftps2"), one("earth_angle_rad"), air, [(0, 0, 0)], [(0, 0, 0)], WGS84, [(0, 0, 0)], [(0, 0, 0)])
    out = {k: float(v[0]) for k, v in columns.items()}
    assert abs(math.radians(out["latitude_deg"] - lat)) < 1e-12
    assert abs(math.radians(out["longitude_deg"] - lon)) < 1e-12
    # 1e-9 ft is below what a double holds at the Earth radius: the TP forms
    # R = R_earth + dR (spacing 3.7e-9 ft).  Measured worst 9.4e-9 ft (2.5 ulp).
    assert abs(out["altitudeMsl_ft"] - alt) < 1e-8
    T_ned2b = rotations.dcm_from_euler(*euler)
    q_case = rotations.quat_from_dcm(T_ned2b)
    q_out = rotations.quat_from_euler(*(math.radians(out[f"eulerAngle_deg_{a}"]) for a in ("Roll", "Pitch", "Yaw")))
    assert rotations.attitude_error_rad(q_case, q_out) < 1e-12
    v_ned = np.array([out[f"feVelocity_ft_s_{a}"] for a in "XYZ"])
    expected_v = T_ned2b.T @ np.array(vel) if frame == "body" else np.array(vel)
    assert np.max(np.abs(v_ned - expected_v)) < 1e-9 * max(1.0, np.abs(expected_v).max())
    w_out = np.radians([out[f"bodyAngularRateWrtEi_deg_s_{a}"] for a in ("Roll", "Pitch", "Yaw")])
    w_case = np.radians(rates_deg)
    if rates_frame == "ecef":
        T_ecef2b = T_ned2b @ rotations.T_ecef2ned(math.radians(lat), math.radians(lon))
        w_case = w_case + T_ecef2b @ np.array([0.0, 0.0, WGS84.rotation_rad_s])
    assert np.max(np.abs(w_out - w_case)) < 1e-12


# -- range limits, TP section 14 ---------------------------------------------------


def test_range_limits():
    x = np.zeros(S.N_STATES)
    x[S.RUH], x[S.PSIH] = -5.0, 3.0
    x[S.QUAT] = (2.0, 0.0, 0.0, 0.0)
    x[S.LON] = math.radians(181.0)
    integrator.apply_range_limits(x)
    assert x[S.RUH] == 5.0 and x[S.PSIH] == pytest.approx(3.0 + math.pi - 2 * math.pi)
    assert x[S.LON] == pytest.approx(math.radians(-179.0)) and np.linalg.norm(x[S.QUAT]) == 1.0
    x[S.LAT] = math.radians(89.95)
    with pytest.raises(integrator.LatitudeLimitError, match="89.9 deg"):
        integrator.apply_range_limits(x)
    x[S.LAT], x[S.LON], x[S.PSIH] = math.radians(90.5), 0.0, 0.0
    with pytest.warns(RuntimeWarning, match="89.9 deg"):
        integrator.apply_range_limits(x, latitude_guard="warn")
    # over the pole: reflected latitude, longitude and heading turned by pi
    assert x[S.LAT] == pytest.approx(math.radians(89.5)) and x[S.LON] == pytest.approx(-math.pi) and x[S.PSIH] == pytest.approx(-math.pi)


def test_range_limits_leave_an_angle_in_range_untouched():
    # The longitude of NESC case 1 after one step of its Coriolis drift
    # (dt 0.001 s, 1.1e-13 t^2 rad per step): 1e-19 rad.  Wrapping by
    # (theta + pi) % 2 pi - pi would make it 0.0 (the nearest multiple of
    # ulp(pi) = 4.4e-16 rad); it must stay bit for bit, as psi_h must.
    x = np.zeros(S.N_STATES)
    x[S.RUH], x[S.QUAT] = 1.0, (1.0, 0.0, 0.0, 0.0)
    for theta in (1.1e-19, -3.7e-14, 1.0 + 1e-15, math.pi - 1e-15, -math.pi):
        x[S.LON], x[S.PSIH] = theta, 0.5 * theta
        integrator.apply_range_limits(x)
        assert x[S.LON] == theta and x[S.PSIH] == 0.5 * theta


def test_unknown_integrator():
    with pytest.raises(ValueError, match="unknown AFRC integrator"):
        integrator.Integrator(params(ROUND), 0.01, "euler")


@pytest.mark.slow  # flights at several steps (8 s); CI runs it (pytest -m slow)
def test_derived_rates_against_finite_differences_of_the_trajectory(root):
    # h-dot (eqs. (182), (184)) and the lv Euler-angle rates (eqs. (179)-(181))
    # against a five-point central difference of the flown h and Euler
    # angles, output every 10 ms for 1 s of NESC cases 9 (climbing
    # cannonball) and 2 (tumbling brick).  The stencil's truncation (h^4/30
    # f^(5)) is negligible; its noise is the quantisation of h, formed from
    # R ~ 2.09e7 ft (3.7e-9 ft): 1.5 x 3.7e-9 / 0.01 = 6e-7 ft/s.  Bounds:
    # 2e-6 ft/s and 1e-9 rad/s.  Flown with RK4: the slope of a TP-RK2
    # solution departs from f(x) by its own error rate, ~ (w dt)^2 w = 2e-8
    # rad/s for the brick, which would hide the equations under test.
    import dataclasses

    from harness import engines
    from harness.case import load_case
    from harness.vehicle import load_vehicle

    checks = [(9, "altitudeRadial_ft", "tp_hdot_ft_s", 2e-6), (2, "eulerAngleLv_deg_Pitch", "tp_thetadot_rad_s", 1e-9), (2, "eulerAngleLv_deg_Roll", "tp_phidot_rad_s", 1e-9), (2, "eulerAngleLv_deg_Yaw", "tp_psidot_rad_s", 1e-9)]
    for number, column, rate, bound in checks:
        case = load_case(root / "cases" / f"nesc_atmos_{number:02d}.toml")
        case = dataclasses.replace(case, duration_s=1.0, output_dt_s=0.01, integrators=dataclasses.replace(case.integrators, afrc_method="rk4"))
        frame = engines.ENGINES["afrc"](case, load_vehicle(case.root, case.vehicle))
        f = frame[column].to_numpy()
        if column.startswith("euler"):
            f = np.unwrap(np.radians(f))
        h = case.output_dt_s
        five_point = (-f[4:] + 8 * f[3:-1] - 8 * f[1:-3] + f[:-4]) / (12 * h)
        assert np.max(np.abs(five_point - frame[rate].to_numpy()[2:-2])) < bound, column


@pytest.mark.parametrize("wind, shear", [((0.0, 0.0, 0.0), (0.0, 0.0, 0.0)), ((-1e-3,) * 3, (-1e-3,) * 3), ((0.0, 20.0, 0.0), (0.0, 3e-3, 0.0)),
                                         ((10.0, 10.0, 0.0), (0.0, 0.0, 0.0)), ((0.0, 0.0, 5.0), (0.0, 0.0, 0.0))])
def test_the_wind_is_zero_only_when_the_case_has_none(wind, shear):
    # wind_lv skips its geodesy when every component and shear is zero; any
    # other wind (six equal negative numbers included) is the geodetic NED
    # wind at the geodetic height, rotated into the lv-frame about east: a
    # rotation, so its east component and its length are kept.
    pl = planet.preset("wgs84")
    p = derivc.Params(pl.semimajor_ft, pl.semiminor_ft, pl.gm_ft3_s2, pl.rotation_rad_s, (), 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0, wind, shear, no_forces)
    r_ecef = geodesy.geodetic_to_ecef(math.radians(40.0), 0.3, 10_000.0, pl)
    r_ft, lat_gc, _ = (float(v) for v in geodesy.geocentric(r_ecef))
    alt_gd_ft = float(geodesy.ecef_to_geodetic(r_ecef, pl, "bisection")[2])
    ned = np.asarray(wind) + np.asarray(shear) * alt_gd_ft
    lv = np.array(derivc.wind_lv(lat_gc, r_ft, p.constants()))
    assert abs(lv[1] - ned[1]) <= 1e-12 * (1.0 + abs(ned[1]))  # ft/s: round-off of the height
    assert abs(np.linalg.norm(lv) - np.linalg.norm(ned)) <= 1e-12 * (1.0 + np.linalg.norm(ned))
    assert (np.linalg.norm(lv) == 0.0) == (not any(wind) and not any(shear))


@pytest.mark.parametrize("lat, lon, alt, euler_deg", [
    (36.0191666667, -75.6744444444, 10013.0, (0.0, 2.638914, 45.0)),
    (-60.0, 179.99, 30000.0, (-28.1, -12.0, 359.99)),  # psi just short of 360, the longitude at the date line
    (0.0, -179.95, 10000.0, (5.0, 2.6, 0.001)),
    (89.5, 10.0, 5000.0, (30.0, 80.0, 181.0)),
])
def test_the_attitude_air_data_are_the_states_euler_angles_from_the_geodetic_ned(lat, lon, alt, euler_deg):
    """What a control law reads (derivc.airmass with attitude_air): the
    Euler angles, latitude, longitude and height the state was made from,
    as JSBSim keeps them (psi in [0, 360) deg, longitude in (-180, 180]),
    to 1e-12 rad and 1e-8 ft (the spacing of a double at the Earth radius,
    as test_initial_state_round_trip)."""
    p = params(WGS84)._replace(attitude_air=1)
    euler = tuple(math.radians(a) for a in euler_deg)
    x = conversions.initial_state(math.radians(lat), math.radians(lon), alt, euler, "ned", (300.0, 200.0, -10.0), "ecef", (0.0, 0.0, 0.0),
                                  WGS84, p)
    x[S.LON] += 2.0 * math.pi  # an unwrapped longitude state (TP section 14) reads wrapped
    air = derivc.AirData(*derivc.airmass(x, p.constants())[0])
    assert abs(air.phi_rad - euler[0]) < 1e-12 and abs(air.theta_rad - euler[1]) < 1e-12
    assert abs(air.psi_rad - euler[2] % (2.0 * math.pi)) < 1e-12
    assert abs(air.lat_gd_rad - math.radians(lat)) < 1e-12 and abs(air.lon_rad - math.radians(lon)) < 1e-12
    assert abs(air.alt_gd_ft - alt) < 1e-8
    assert derivc.AirData._fields[N_AIR_PLAIN:] == ("phi_rad", "theta_rad", "psi_rad", "lat_gd_rad", "lon_rad", "alt_gd_ft")
    plain = derivc.AirData(*derivc.airmass(x, params(WGS84).constants())[0])
    assert math.isnan(plain.phi_rad) and math.isnan(plain.alt_gd_ft)  # not asked for: not computed
    assert plain[:14] == air[:14]  # and nothing else changes


@pytest.mark.parametrize("lat_deg, heading_deg", [(36.0, 45.0), (-60.0, 200.0), (80.0, 0.0)])
def test_h_dot_is_the_radius_rate_less_the_local_radius_rate(lat_deg, heading_deg):
    """Eqs. (182), (184) against the local radius differentiated by central
    differences (1e-5 rad, TP eq. (6)) times the latitude rate of the
    derivative, at mid-latitudes where the local radius moves (it does not
    on the equator or straight up, where the slow test of these rates flies):
    measured 2e-11 to 4e-9 ft/s (the difference's round-off, and eq. (184)'s
    simplification of eq. (183)); limit 1e-7 ft/s, far below the 0.6-1.5
    ft/s the local radius moves."""
    p = params(WGS84)
    x = conversions.initial_state(math.radians(lat_deg), 0.3, 10000.0, (0.0, 0.05, math.radians(heading_deg)), "ned",
                                  (565.0 * math.cos(math.radians(heading_deg)), 565.0 * math.sin(math.radians(heading_deg)), -20.0),
                                  "ecef", (0.0, 0.0, 0.0), WGS84, p)
    c = p.constants()
    _air, geometry = derivc.airmass(x, c)
    xdot = derivc.derivc(x, p)
    lam, eps = x[S.LAT], 1e-5
    d_local = (geodesy.local_radius(lam + eps, WGS84) - geodesy.local_radius(lam - eps, WGS84)) / (2 * eps)
    expected = xdot[S.DR] - float(d_local) * xdot[S.LAT]
    got = derivc.h_dot(xdot[S.DR], geometry, c)
    assert abs(got - expected) < 1e-7
    assert abs(float(d_local) * xdot[S.LAT]) > 0.1  # the local radius moves by more than 0.1 ft/s here


@pytest.mark.parametrize("lat_deg", [36.0, -71.0])
def test_the_wind_in_the_lv_frame_is_the_ned_wind_rotated_by_the_latitude_difference(lat_deg):
    """derivc.wind_lv against rotations.T_ned2lv (lv = R_y(lat_gd - lat_gc)
    ned), at the geodetic latitude and height of the point (TP exact
    conversion): 1e-12 ft/s."""
    wind, shear = (12.0, -7.0, 2.5), (1e-3, -2e-3, 5e-4)
    p = derivc.Params(WGS84.semimajor_ft, WGS84.semiminor_ft, WGS84.gm_ft3_s2, WGS84.rotation_rad_s, (), 1.0, 1.0, 2.0, 3.0, 0.0, 0.0, 0.0,
                      wind, shear, no_forces)
    r_ecef = geodesy.geodetic_to_ecef(math.radians(lat_deg), 0.2, 20000.0, WGS84)
    r_ft, lat_gc, _lon = (float(v) for v in geodesy.geocentric(r_ecef))
    lat_gd, _lon2, alt = (float(v) for v in geodesy.ecef_to_geodetic(r_ecef, WGS84))
    ned = np.array(wind) + np.array(shear) * alt
    expected = rotations.T_ned2lv(lat_gd, lat_gc) @ ned
    assert np.max(np.abs(np.array(derivc.wind_lv(lat_gc, r_ft, p.constants())) - expected)) < 1e-12
