"""Gravitation against independent references: the 50-digit gradient of the
zonal potential built on mpmath's Legendre polynomials, the seed-001 and
Miele forms, and the jsbsim wheel for the JSBSim replica."""

from __future__ import annotations

import math

import numpy as np
import pytest

import oracles
from harness.models import geodesy, gravity, planet, rotations

pytestmark = pytest.mark.kernel  # the pure models against their oracles: no JSBSim, seconds

WGS84 = planet.preset("wgs84")
JSB = planet.preset("jsbsim")


def _points():
    """Positions from 1,000 ft below the surface to 5 Earth radii, at
    latitudes from pole to pole, on and off the x = 0 meridian (where TP
    eq. (97) divides by zero)."""
    pts = []
    for radius in [WGS84.semiminor_ft - 1000.0, WGS84.semimajor_ft + 30000.0, 1.3 * WGS84.semimajor_ft, 5.0 * WGS84.semimajor_ft]:
        for lat_deg in [-90.0, -63.0, -20.0, 0.0, 7.0, 45.0, 80.0, 90.0]:
            for lon_deg in [0.0, 90.0, -135.0]:
                lat, lon = math.radians(lat_deg), math.radians(lon_deg)
                pts.append([radius * math.cos(lat) * math.cos(lon), radius * math.cos(lat) * math.sin(lon), radius * math.sin(lat)])
    return np.array(pts)


POINTS = _points()


def _j_by_degree(pl, degree):
    return {n: jn for n, jn in zip(range(2, degree + 1), pl.zonal(degree))}


@pytest.mark.parametrize("model, degree", [("point", 1), ("J2", 2), ("J4", 4), ("J8", 8)])
def test_tp_gravity_is_the_gradient_of_the_potential(model, degree):
    # Gradient of U = mu/r (1 - sum J_n (a/r)^n P_n) by 50-digit central
    # differences.  The float64 formula is good to ~1e-15 of |g|: bound 1e-13.
    g = gravity.gravity_ecef(POINTS, WGS84, model)
    for p, gp in zip(POINTS, g):
        ref = oracles.potential_gradient(*p, WGS84.gm_ft3_s2, WGS84.semimajor_ft, _j_by_degree(WGS84, degree) if degree > 1 else {})
        ref = np.array([float(v) for v in ref])
        assert np.max(np.abs(gp - ref)) < 1e-13 * np.linalg.norm(ref)


def test_every_zonal_term_of_eqs_96_98():
    # J3..J8 are 1e-6 of g: check each degree's own contribution, g(J_n) -
    # g(J_{n-1} truncation), against the 50-digit gradient of that one term,
    # to 1e-9 of the term (float64 cancellation of the full sum).
    for n in range(3, 9):
        jn = WGS84.j[n - 2]
        for p in POINTS[::5]:
            only_n = oracles.potential_gradient(*p, WGS84.gm_ft3_s2, WGS84.semimajor_ft, {n: jn})
            central = oracles.potential_gradient(*p, WGS84.gm_ft3_s2, WGS84.semimajor_ft, {})
            term = np.array([float(a - b) for a, b in zip(only_n, central)])
            hi = WGS84.replace(j=tuple(v if k <= n - 2 else 0.0 for k, v in enumerate(WGS84.j)))
            lo = WGS84.replace(j=tuple(v if k < n - 2 else 0.0 for k, v in enumerate(WGS84.j)))
            mine = gravity.gravity_ecef(p, hi, "J8") - gravity.gravity_ecef(p, lo, "J8")
            assert np.max(np.abs(mine - term)) < 1e-9 * np.linalg.norm(term) + 1e-15 * 32.2


def test_tp_eq73_as_written_has_the_sign_of_a_potential_energy():
    # Documented typo: with phi of TP eq. (73), +grad(phi) (eq. (76)) points
    # away from the Earth; the acceleration is -grad(phi) = +grad(U).
    p = POINTS[9]
    grad_u = np.array([float(v) for v in oracles.potential_gradient(*p, WGS84.gm_ft3_s2, WGS84.semimajor_ft, _j_by_degree(WGS84, 8))])
    grad_phi_eq73 = -grad_u  # phi_73 = -U
    assert np.dot(grad_phi_eq73, p) > 0  # outward: not gravity
    g = gravity.gravity_ecef(p, WGS84, "J8")
    assert np.dot(g, p) < 0
    np.testing.assert_allclose(g, -grad_phi_eq73, rtol=1e-13)


def test_potential_matches_the_oracle():
    for p in POINTS[::3]:
        u = gravity.potential(p, WGS84, "J8")
        ref = oracles.zonal_potential(*p, WGS84.gm_ft3_s2, WGS84.semimajor_ft, _j_by_degree(WGS84, 8))
        assert abs(u - float(ref)) < 1e-15 * abs(float(ref)) * 4


@pytest.mark.parametrize("model", ["point", "J2", "J4"])
def test_seed001_and_miele_forms_agree_with_the_tp(model):
    # Seed 001: (g_phi north, g_r down); Miele: (f SOUTH, g down).  Both,
    # rotated from the geocentric lv-frame to ECEF, against TP eqs. (96)-(98):
    # three forms, three sign conventions, one field; agreement to 1e-14 |g|.
    r_ft, lat_gc, lon = geodesy.geocentric(POINTS)
    g_r, g_phi = gravity.gravity_seed001(r_ft, lat_gc, WGS84, model)
    g_m, f_m = gravity.gravity_miele(r_ft, lat_gc, WGS84, model)
    T_lv2ecef = np.swapaxes(rotations.T_ecef2lv(lat_gc, lon), -1, -2)
    seed001 = np.einsum("nij,nj->ni", T_lv2ecef, np.stack([g_phi, 0 * g_r, g_r], axis=-1))
    miele = np.einsum("nij,nj->ni", T_lv2ecef, np.stack([-f_m, 0 * g_m, g_m], axis=-1))
    tp = gravity.gravity_ecef(POINTS, WGS84, model)
    scale = np.linalg.norm(tp, axis=-1, keepdims=True)
    assert np.max(np.abs(seed001 - tp) / scale) < 1e-14
    assert np.max(np.abs(miele - tp) / scale) < 1e-14


def test_lv_components_eqs_104_110():
    # Eqs. (104)-(110) against the ECEF vector rotated by eq. (103); the east
    # component of a zonal field is zero (eq. (107)): computed, it is round-off.
    r_ft, lat_gc, lon = geodesy.geocentric(POINTS)
    g = gravity.gravity_ecef(POINTS, WGS84, "J8")
    g_lv = gravity.gravity_lv(lat_gc, lon, g)
    rotated = np.einsum("nij,nj->ni", rotations.T_ecef2lv(lat_gc, lon), g)
    scale = np.linalg.norm(g, axis=-1)
    assert np.max(np.abs(rotated[:, 1]) / scale) < 1e-15
    assert np.all(g_lv[:, 1] == 0.0)
    assert np.max(np.abs(g_lv - rotated * [1, 0, 1]) / scale[:, None]) < 1e-15


@pytest.mark.parametrize("model", ["J2", "J8", "jsbsim"])
def test_the_afrc_kernel_lv_forms_against_the_potential_gradient(model):
    # The forms the AFRC derivative calls (gravity_lv_kernel: TP eqs.
    # (96)-(101) into (108) and (110); gravity_lv_jsbsim: JSBSim's J2
    # formula), from R and the geocentric latitude alone, against the
    # oracle's ECEF gradient rotated into the geocentric lv-frame (eq. (103)),
    # at every point of _points (the poles and the equator included).  Bound
    # 1e-13 of |g|, as for the ECEF form; east is 0 by eq. (109).
    pl = JSB if model == "jsbsim" else WGS84
    degree = 2 if model == "jsbsim" else int(model[1:])
    r_ft, lat_gc, lon = geodesy.geocentric(POINTS)
    for p, r, lam, mu in zip(POINTS, r_ft, lat_gc, lon):
        if model == "jsbsim":
            north, down = gravity.gravity_lv_jsbsim(float(r), float(lam), pl.gm_ft3_s2, pl.semimajor_ft, pl.zonal(2)[0])
        else:
            north, down = gravity.gravity_lv_scalar(float(r), float(lam), pl.gm_ft3_s2, pl.semimajor_ft, pl.zonal(degree))
        ref = np.array([float(v) for v in oracles.potential_gradient(*p, pl.gm_ft3_s2, pl.semimajor_ft, _j_by_degree(pl, degree))])
        ref_lv = rotations.T_ecef2lv(float(lam), float(mu)) @ ref
        scale = np.linalg.norm(ref)
        assert abs(north - ref_lv[0]) < 1e-13 * scale and abs(down - ref_lv[2]) < 1e-13 * scale, (model, p)


def test_table1_coefficients():
    # TP eq. (75) on Table 1's C_n0 reproduces Table 1's printed J_n (9 digits).
    printed = [1.08262999e-3, -2.53215307e-6, -1.61098761e-6, -2.35785649e-7, 5.43169846e-7, -3.32376398e-7, -1.77210399e-7]
    for jn, pj in zip(WGS84.j, printed):
        assert abs(jn - pj) <= 5e-9 * abs(pj)


def test_seed001_legendre_coefficient_formula_has_a_typo():
    # A document check first (it calls no harness code; issue 19 asked that
    # it say so): seed 001 writes T_jt = (-1)^t (2j-2t)! / 2t! (j-t)! (j-2t)!;
    # the Legendre coefficients (numpy's, independent) need 2^j t! in the
    # denominator: read as (2t)!, P_20 would be 6 s^2 - ... instead of 1.5 s^2.
    # So the harness takes the TP's recursion, eqs. (78)-(80), instead; the
    # end of the test holds that to numpy's polynomials.
    from numpy.polynomial import legendre

    for j in range(2, 9):
        coeffs = legendre.leg2poly([0] * j + [1])  # ascending powers of s
        for t in range(j // 2 + 1):
            right = (-1) ** t * math.factorial(2 * j - 2 * t) / (2**j * math.factorial(t) * math.factorial(j - t) * math.factorial(j - 2 * t))
            assert right == pytest.approx(coeffs[j - 2 * t], rel=1e-14)
    as_printed = math.factorial(4) / (math.factorial(0) * math.factorial(2) * math.factorial(2))
    assert as_printed != pytest.approx(legendre.leg2poly([0, 0, 1])[2])
    s = np.linspace(-1.0, 1.0, 201)
    for j, p_j in enumerate(gravity.legendre(8, s)):
        np.testing.assert_allclose(p_j, legendre.legval(s, [0] * j + [1]), rtol=0, atol=4e-15)  # |P_j| <= 1: a few ulp


def test_jsbsim_replica_equals_tp_j2_for_jsbsim_constants():
    # Same physics, two formulas: JSBSim's s = sin(atan2(z, rxy)) vs the TP's Z/R.
    g_tp = gravity.gravity_ecef(POINTS, JSB, "J2")
    g_js = gravity.gravity_ecef(POINTS, JSB, "jsbsim")
    assert np.max(np.abs(g_tp - g_js) / np.linalg.norm(g_tp, axis=-1, keepdims=True)) < 1e-14


@pytest.mark.parametrize("lat_deg", [-89.9, -60.0, -35.0, 0.0, 1e-7, 10.0, 45.0, 80.0, 89.99])
def test_jsbsim_replica_against_the_wheel(jsbsim_point, lat_deg):
    # JSBSim exposes no gravity vector, but forces/fb{x,y,z}-weight-lbs is
    # m T_ecef2b g_ecef (docs/jsbsim.md): g_ecef = T_ecef2b^T weight / m.
    for k, alt_ft in enumerate([-5000.0, 0.0, 30000.0, 4e5, 5e6]):
        p = jsbsim_point.place(lat_deg, 11.0 + 47.0 * k, alt_ft, euler_deg=(10.0 * k, 5.0 - 3.0 * k, 40.0 * k))
        weight = np.array([p[f"forces/fb{a}-weight-lbs"] for a in "xyz"])
        g_wheel = p.T_ecef2b.T @ (weight / p["inertia/mass-slugs"])
        g_replica = gravity.gravity_ecef(p.r_ecef_ft, JSB, "jsbsim")
        assert np.linalg.norm(g_replica - g_wheel) < 1e-12 * np.linalg.norm(g_wheel)
        assert abs(np.linalg.norm(g_replica) - p["accelerations/gravity-ft_sec2"]) < 1e-12 * np.linalg.norm(g_wheel)


def test_point_gravity_and_unknown_model():
    p = np.array([0.0, 0.0, 2.5e7])
    np.testing.assert_allclose(gravity.gravity_ecef(p, WGS84, "point"), [0.0, 0.0, -WGS84.gm_ft3_s2 / 2.5e7**2], rtol=1e-15)
    with pytest.raises(ValueError, match="unknown gravity model"):
        gravity.gravity_ecef(p, WGS84, "J3")
    with pytest.raises(ValueError, match="degree 4"):
        gravity.gravity_miele(2.5e7, 0.1, WGS84, "J8")
