"""Rotations: DCM, quaternion and Euler forms of TP section 6 checked against
each other and against independent constructions (the product of eq. (58),
the DCM kinematics, the ellipsoid normal, the jsbsim wheel)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from harness.models import geodesy, planet, rotations as R

pytestmark = pytest.mark.kernel  # the pure models against their oracles: no JSBSim, seconds

EPS = np.finfo(float).eps
WGS84 = planet.preset("wgs84")

angles = st.tuples(
    st.floats(-math.pi, math.pi),
    st.one_of(st.floats(-math.pi / 2, math.pi / 2), st.floats(math.pi / 2 - 1e-6, math.pi / 2), st.floats(-math.pi / 2, -math.pi / 2 + 1e-6)),
    st.floats(-math.pi, math.pi),
)
unit_quats = st.tuples(*[st.floats(-1, 1)] * 4).filter(lambda q: 0.1 < np.linalg.norm(q)).map(lambda q: np.array(q) / np.linalg.norm(q))


@settings(max_examples=300, deadline=None)
@given(angles)
def test_euler_dcm_is_orthonormal_and_equals_eq58_product(e):
    phi, theta, psi = e
    D = R.dcm_from_euler(phi, theta, psi)
    np.testing.assert_allclose(D @ D.T, np.eye(3), rtol=0, atol=8 * EPS)
    assert np.linalg.det(D) == pytest.approx(1.0, abs=8 * EPS)
    np.testing.assert_allclose(D, R.rot_x(phi) @ R.rot_y(theta) @ R.rot_z(psi), rtol=0, atol=8 * EPS)  # eq. (58)


@settings(max_examples=200, deadline=None)
@given(angles, st.tuples(*[st.floats(-1e4, 1e4)] * 3))
def test_the_scalar_forms_are_the_array_forms(e, v):
    # The kernels' tuple forms (TP eq. (60), T v, T^T v) against the array
    # ones, whose eq. (58) and kinematics the other tests hold: the same
    # matrix from a quaternion of the Euler angles, the same products
    # (numpy's to 4 ulp of the largest term: its summation order is its own)
    q = R.quat_from_euler(*e)
    T = R.dcm_from_quat_scalar(*(float(c) for c in q))
    np.testing.assert_array_equal(np.array(T), R.dcm_from_quat(q))
    np.testing.assert_allclose(np.array(T), R.dcm_from_euler(*e), rtol=0, atol=8 * EPS)
    scale = 4 * EPS * max(1.0, max(abs(c) for c in v))
    np.testing.assert_allclose(R.mat_vec(T, v), np.array(T) @ np.array(v), rtol=0, atol=scale)
    np.testing.assert_allclose(R.mat_t_vec(T, v), np.array(T).T @ np.array(v), rtol=0, atol=scale)
    np.testing.assert_allclose(R.mat_t_vec(T, R.mat_vec(T, v)), v, rtol=0, atol=2 * scale)  # a rotation: T^T T = I


@settings(max_examples=200, deadline=None)
@given(st.floats(-math.pi / 2, math.pi / 2), st.floats(-math.pi, math.pi))
def test_the_scalar_frame_rotations_are_the_array_ones(lat, lon):
    # The kernels' tuple forms of eq. (103) and of Rz against the array
    # ones, which eq. (102)'s product and the wheel test hold: equal to
    # 2 ulp of 1 (math's sin and cos against numpy's, each within an ulp)
    np.testing.assert_allclose(np.array(R.local_level_scalar(lat, lon)), R.T_ecef2lv(lat, lon), rtol=0, atol=2 * EPS)
    np.testing.assert_allclose(np.array(R.rot_z_scalar(lon)), R.T_eci2ecef(lon), rtol=0, atol=2 * EPS)


@settings(max_examples=300, deadline=None)
@given(angles)
def test_quaternion_of_euler_gives_the_same_dcm(e):
    q = R.quat_from_euler(*e)  # eq. (63)
    assert np.linalg.norm(q) == pytest.approx(1.0, abs=4 * EPS)
    np.testing.assert_allclose(R.dcm_from_quat(q), R.dcm_from_euler(*e), rtol=0, atol=8 * EPS)  # eq. (60) vs (59)


@settings(max_examples=300, deadline=None)
@given(angles)
def test_euler_extraction_round_trip_including_gimbal_lock(e):
    q = R.quat_from_euler(*e)
    phi, theta, psi = R.euler_from_quat(q)
    assert R.euler_from_quat_scalar(*(float(c) for c in q)) == (float(phi), float(theta), float(psi))  # the kernels' form
    # the attitude is recovered everywhere, pitch -> +-90 deg included
    np.testing.assert_allclose(R.dcm_from_euler(phi, theta, psi), R.dcm_from_quat(q), rtol=0, atol=1e-7)
    assert abs(theta - e[1]) < 1e-7
    if math.cos(e[1]) > 1e-3:  # away from the lock the angles themselves return
        assert abs(math.remainder(phi - e[0], 2 * math.pi)) < 1e-11
        assert abs(math.remainder(psi - e[2], 2 * math.pi)) < 1e-11


@pytest.mark.parametrize("theta", [math.pi / 2, -math.pi / 2])
@pytest.mark.parametrize("phi_minus_psi", [0.0, 0.7, -2.5, math.pi])
def test_exact_gimbal_lock_branch_eqs_70_72(theta, phi_minus_psi):
    # At theta = +-90 deg only phi - psi (theta > 0) or phi + psi (theta < 0)
    # is defined; the TP sets psi = 0 and solves phi by eq. (72).  With the
    # TP's rule for theta < 0 (both arguments negated) this test fails by pi:
    # the typo is documented in rotations.euler_from_quat.
    psi = 0.3
    phi = phi_minus_psi + psi if theta > 0 else phi_minus_psi - psi
    q = R.quat_from_euler(phi, theta, psi)
    phi_x, theta_x, psi_x = R.euler_from_quat(q)
    assert theta_x == theta and psi_x == 0.0
    np.testing.assert_allclose(R.dcm_from_euler(phi_x, theta_x, psi_x), R.dcm_from_quat(q), rtol=0, atol=1e-15)
    # the kernels' scalar form (the AFRC engine's Euler rates, eqs. (179)-(181)) takes the same branch
    scalar = R.euler_from_quat_scalar(*(float(c) for c in q))
    assert scalar == (float(phi_x), float(theta_x), float(psi_x))
    np.testing.assert_allclose(R.dcm_from_euler(*scalar), R.dcm_from_quat(q), rtol=0, atol=1e-15)


@settings(max_examples=300, deadline=None)
@given(unit_quats)
def test_quaternion_dcm_round_trip(q):
    T = R.dcm_from_quat(q)
    np.testing.assert_allclose(T @ T.T, np.eye(3), rtol=0, atol=8 * EPS)
    q_back = R.quat_from_dcm(T)
    assert min(np.abs(q_back - q).max(), np.abs(q_back + q).max()) < 8 * EPS
    assert q_back[0] >= 0.0


@settings(max_examples=200, deadline=None)
@given(unit_quats, st.tuples(*[st.floats(-3, 3)] * 3))
def test_quaternion_rates_eq64_obey_the_dcm_kinematics(q, w):
    # Independent check of eq. (64): the body frame turning at w relative to
    # the reference gives dT/dt = -[w x] T (Poisson), T = dcm(q).
    w = np.array(w)
    qdot = R.quat_rates(q, w)
    h = 1e-6
    T_dot = (R.dcm_from_quat(q + h * qdot) - R.dcm_from_quat(q - h * qdot)) / (2 * h)
    wx = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    np.testing.assert_allclose(T_dot, -wx @ R.dcm_from_quat(q), rtol=0, atol=1e-8 * (1 + np.abs(w).max()))
    assert abs(np.dot(q, qdot)) < 8 * EPS * (1 + np.abs(w).max())  # keeps |q| = 1


@settings(max_examples=200, deadline=None)
@given(unit_quats, unit_quats)
def test_composition_convention(q_a2b, q_b2c):
    # q_a2c = q_a2b (x) q_b2c  <=>  T_a2c = T_b2c T_a2b
    T = R.dcm_from_quat(R.quat_multiply(q_a2b, q_b2c))
    np.testing.assert_allclose(T, R.dcm_from_quat(q_b2c) @ R.dcm_from_quat(q_a2b), rtol=0, atol=16 * EPS)


def test_attitude_error_is_sign_invariant_and_accurate_when_tiny():
    q = R.quat_from_euler(0.3, -0.2, 1.1)
    for angle in [1e-14, 1e-12, 1e-9, 1e-3, 1.0, 3.0]:
        axis = np.array([1.0, -2.0, 0.5]) / np.linalg.norm([1.0, -2.0, 0.5])
        dq = np.concatenate([[math.cos(angle / 2)], math.sin(angle / 2) * axis])
        q2 = R.quat_multiply(q, dq)
        assert R.attitude_error_rad(q, q2) == pytest.approx(angle, rel=1e-9, abs=1e-16)
        assert R.attitude_error_rad(q, -q2) == pytest.approx(angle, rel=1e-9, abs=1e-16)


def test_lv_frame_eq103_is_the_product_eq102_and_points_down_the_radius():
    for lat_gc, lon in [(0.0, 0.0), (0.6, -2.0), (-1.2, 3.0), (math.pi / 2, 0.4)]:
        T = R.T_ecef2lv(lat_gc, lon)
        product = R.rot_y(-math.pi / 2) @ R.rot_y(-lat_gc) @ R.rot_z(lon)
        np.testing.assert_allclose(T, product, rtol=0, atol=4 * EPS)
        r_hat = np.array([math.cos(lat_gc) * math.cos(lon), math.cos(lat_gc) * math.sin(lon), math.sin(lat_gc)])
        np.testing.assert_allclose(T[2], -r_hat, rtol=0, atol=4 * EPS)  # lv down = -R


def test_ned_down_is_the_ellipsoid_normal():
    # Independent: the outward normal of x^2/a^2 + y^2/a^2 + z^2/b^2 = 1 at the
    # surface point of a geodetic latitude is -down of the geodetic NED frame.
    for lat_gd in np.radians([-89.0, -30.0, 0.0, 35.0, 80.0]):
        p = geodesy.geodetic_to_ecef(lat_gd, 0.9, 0.0, WGS84)
        normal = p / np.array([WGS84.semimajor_ft**2, WGS84.semimajor_ft**2, WGS84.semiminor_ft**2])
        normal /= np.linalg.norm(normal)
        np.testing.assert_allclose(R.T_ecef2ned(lat_gd, 0.9)[2], -normal, rtol=0, atol=4 * EPS)


def test_ned_to_lv_is_a_rotation_about_east_by_the_latitude_difference():
    for lat_gd_deg in [-80.0, -35.0, 0.0, 20.0, 45.0, 89.0]:
        for alt_ft in [0.0, 30000.0, 1e6]:
            lat_gd = math.radians(lat_gd_deg)
            p = geodesy.geodetic_to_ecef(lat_gd, 1.0, alt_ft, WGS84)
            _, lat_gc, lon = geodesy.geocentric(p)
            T = R.T_ecef2lv(lat_gc, lon) @ R.T_ecef2ned(lat_gd, lon).T
            np.testing.assert_allclose(T, R.T_ned2lv(lat_gd, lat_gc), rtol=0, atol=8 * EPS)
            assert T[1, 1] == pytest.approx(1.0, abs=4 * EPS)  # east is the axis
            angle = math.atan2(T[0, 2], T[0, 0])
            assert angle == pytest.approx(-(lat_gd - lat_gc), abs=4 * EPS)
            assert abs(lat_gd - lat_gc) < math.radians(0.2)  # at most ~0.19 deg


def test_h_frame_eq30_takes_the_velocity_onto_x():
    # Eqs. (10)-(12): (U cos psi_h, U sin psi_h, W) in lv is (U, 0, W) in h.
    u_h, w_h, psi_h = 1234.5, -67.8, 2.2
    v_lv = np.array([u_h * math.cos(psi_h), u_h * math.sin(psi_h), w_h])
    np.testing.assert_allclose(R.T_lv2h(psi_h) @ v_lv, [u_h, 0.0, w_h], rtol=0, atol=1e-12)


def test_eci_ecef_rotation_against_the_wheel(jsbsim_point):
    # ECI -> ECEF is Rz(epa) (docs/jsbsim.md), checked after JSBSim has
    # turned the Earth for 2 s.
    fdm = jsbsim_point.place(35.0, 20.0, 30000.0).fdm
    fdm.set_dt(0.01)
    for _ in range(200):
        fdm.run()
    epa = fdm["position/epa-rad"]
    assert epa > 1e-4
    eci = np.array([fdm[f"position/eci-{k}-ft"] for k in "xyz"])
    ecef = np.array([fdm[f"position/ecef-{k}-ft"] for k in "xyz"])
    np.testing.assert_allclose(R.T_eci2ecef(epa) @ eci, ecef, rtol=0, atol=1e-7)  # ft: 30 ulp at 2e7 ft
    # and the NED attitude: JSBSim's Tl2b = dcm(Euler) and Tec2b = Tl2b T_ecef2ned.
    # JSBSim builds Tl2b from its quaternion without normalizing it, and
    # rect-Euler on qdot = q w / 2 grows |q|^2 by (w dt / 2)^2 a step (the
    # body turns with the Earth: w = the Earth rate, epa / t): after 200
    # steps Tl2b = (1 + 200 (w dt / 2)^2) dcm = (1 + 2.66e-11) dcm.  (This
    # test once said 1e-13 and passed on numpy's hidden rtol = 1e-7.)
    T_l2b = np.asarray(fdm.get_propagate().get_Tl2b())
    D = R.dcm_from_euler(fdm["attitude/phi-rad"], fdm["attitude/theta-rad"], fdm["attitude/psi-rad"])
    w_rad_s = epa / 2.0
    growth = 200 * (w_rad_s * 0.01 / 2.0) ** 2
    assert 2.6e-11 < growth < 2.7e-11
    np.testing.assert_allclose(T_l2b, D * (1.0 + growth), rtol=0, atol=1e-15)  # round-off of the Euler angles' trigonometry
    T_ned = R.T_ecef2ned(fdm["position/lat-geod-rad"], fdm["position/long-gc-rad"])
    np.testing.assert_allclose(T_l2b @ T_ned, np.asarray(fdm.get_propagate().get_Tec2b()), rtol=0, atol=1e-13)
