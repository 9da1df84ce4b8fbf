"""Geodesy against independent references.

The oracle (tests/oracles.py) finds the nearest point of the ellipsoid by
bisection in 50-digit arithmetic; it is itself checked against the exact
closed-form forward conversion.  JSBSim's replica is held against the wheel.
Accuracy goals (the issue): the exact method to 1e-6 ft and 1e-12 rad.
"""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import oracles
from harness.models import geodesy, planet

pytestmark = pytest.mark.kernel  # the pure models against their oracles: no JSBSim, seconds

WGS84 = planet.preset("wgs84")
JSB = planet.preset("jsbsim")
A_FT, B_FT = WGS84.semimajor_ft, WGS84.semiminor_ft

LATS_DEG = [-90.0, -89.999999, -60.0, -35.0, -1e-9, 0.0, 1e-9, 10.0, 45.0, 80.0, 89.9, 89.999999, 90.0]
ALTS_FT = [-10000.0, -1000.0, 0.0, 1.0, 30000.0, 3e5, 1e6, 1e7]


def _outside_grid():
    """ECEF points of a geodetic grid (equator, poles and |lat| -> 90 deg,
    -10,000 ft to 10^7 ft), each with its exact latitude and height."""
    pts, truth = [], []
    for k, lat in enumerate(LATS_DEG):
        for h in ALTS_FT:
            lon = -3.0 + 0.77 * k
            xyz = oracles.geodetic_to_ecef_exact(math.radians(lat), lon, h, A_FT, B_FT)
            pts.append([float(v) for v in xyz])
            truth.append((lat, h))
    return np.array(pts), truth


def _centre_grid():
    """Points within 10^7 ft of the centre, inside the evolute among them,
    at geocentric latitudes from the equatorial plane to the pole."""
    pts = []
    for r_ft in [1e-3, 1.0, 1e3, 1e5, 3e5, 1e6, 1e7]:
        for lat_gc_deg in [0.0, 1e-9, 1e-6, 0.3, 30.0, 60.0, 89.99, 90.0]:
            lam = math.radians(lat_gc_deg)
            pts.append([r_ft * math.cos(lam) * math.cos(0.4), r_ft * math.cos(lam) * math.sin(0.4), r_ft * math.sin(lam)])
    return np.array(pts)


def _oracle(points):
    out = [oracles.nearest_point_geodetic(*p, A_FT, B_FT) for p in points]
    return np.array([float(o[0]) for o in out]), np.array([float(o[1]) for o in out])


OUTSIDE, OUTSIDE_TRUTH = _outside_grid()
CENTRE = _centre_grid()
OUTSIDE_LAT, OUTSIDE_ALT = _oracle(OUTSIDE)
CENTRE_LAT, CENTRE_ALT = _oracle(CENTRE)


def test_oracle_recovers_the_exact_forward_conversion():
    # The oracle inverts the closed form: its only error is the rounding of
    # the ECEF input to float64 (3.7e-9 ft at 2e7 ft, 1.9e-9 ft at 1e7 ft).
    for (lat, h), lat_o, h_o, p in zip(OUTSIDE_TRUTH, OUTSIDE_LAT, OUTSIDE_ALT, OUTSIDE):
        ulp_ft = np.spacing(np.abs(p).max())
        assert abs(lat_o - math.radians(lat)) * A_FT < 2 * ulp_ft
        assert abs(h_o - h) < 2 * ulp_ft


def test_tp_quartic_reaches_the_oracle_everywhere():
    # The exact method must reach 1e-6 ft and 1e-12 rad over the whole grid,
    # the poles, the equator and the centre of the planet included.  It does
    # better: measured 3.8e-14 rad and 7.5e-9 ft, i.e. round-off (one ulp of
    # a 2e7 ft coordinate is 3.7e-9 ft).  Bounds: 1e-13 rad and 8 ulp.
    for pts, lat_o, h_o in [(OUTSIDE, OUTSIDE_LAT, OUTSIDE_ALT), (CENTRE, CENTRE_LAT, CENTRE_ALT)]:
        lat, _, h = geodesy.ecef_to_geodetic(pts, WGS84, "tp")
        assert np.max(np.abs(lat - lat_o)) < 1e-13
        assert np.max(np.abs(h - h_o)) < 8 * np.spacing(A_FT)


def test_tp_root_is_the_smallest_real_root_of_eq48():
    # Eq. (49) literally: all four roots of P_g (numpy's companion matrix),
    # the smallest real one; the harness finds it by Newton in u = b_g^2 - alpha.
    for p in OUTSIDE[::7]:
        r_ft, lat_gc, _ = geodesy.geocentric(p)
        a, b = A_FT / r_ft, B_FT / r_ft
        w0, z0 = math.cos(lat_gc), math.sin(lat_gc)
        ab = a * a * b * b
        coeffs = [
            1.0,
            -2 * ab * (1 / a**2 + 1 / b**2),
            ab * (4 + (a / b) ** 2 + (b / a) ** 2 - (w0 / b) ** 2 - (z0 / a) ** 2),
            2 * ab * (w0**2 + z0**2 - a**2 - b**2),
            ab * (ab - w0**2 * b**2 - z0**2 * a**2),
        ]
        roots = np.roots(coeffs)
        alpha_eq49 = min(r.real for r in roots if abs(r.imag) < 1e-9)
        _, h_ft, _ = geodesy.tp_geodetic(r_ft, lat_gc, WGS84)
        # The companion-matrix root is only good to ~1e-16 of the largest
        # coefficient: compare the heights each root gives by eqs. (50)-(52).
        w_p = r_ft * w0 * a * a / (a * a - alpha_eq49)
        z_p = r_ft * z0 * b * b / (b * b - alpha_eq49)
        h_eq52 = -np.sign(alpha_eq49) * math.hypot(w_p - r_ft * w0, z_p - r_ft * z0)
        assert abs(h_eq52 - h_ft) < 1e-6


@pytest.mark.parametrize(
    "band_ft, lat_bound_rad, alt_bound_ft",
    [
        # Fukushima's single Halley step: its error grows with height.
        # Measured (tools/accuracy_report.py): 2.2e-16, 2.1e-14, 5.2e-12 rad;
        # heights 4.2e-9 ft everywhere (1 ulp of the radius).
        (1e5, 1e-15, 1e-8),
        (1e6, 1e-13, 1e-8),
        (1e7, 1e-11, 1e-8),
    ],
)
def test_fukushima_accuracy_by_height(band_ft, lat_bound_rad, alt_bound_ft):
    sel = np.abs(OUTSIDE_ALT) <= band_ft * 1.0001
    lat, _, h = geodesy.ecef_to_geodetic(OUTSIDE[sel], WGS84, "fukushima")
    assert np.max(np.abs(lat - OUTSIDE_LAT[sel])) < lat_bound_rad
    assert np.max(np.abs(h - OUTSIDE_ALT[sel])) < alt_bound_ft


def test_fukushima_follows_another_normal_inside_the_evolute():
    # Within ~140,000 ft of the centre a point has several normals; the TP
    # takes the nearest point, Fukushima's start leads to another one.
    lat, _, _ = geodesy.ecef_to_geodetic(CENTRE, WGS84, "fukushima")
    inside_evolute = np.linalg.norm(CENTRE, axis=1) < 1e5
    assert np.max(np.abs(lat - CENTRE_LAT)[inside_evolute]) > 1.0  # rad: a different normal


def test_series_is_second_order_in_flattening():
    # The truncation error is O(f^3): a f^3 = 0.79 ft, f^3 = 3.8e-8 rad.
    # Measured over -10,000 ft .. 1e7 ft: 0.21 ft and 3.7e-8 rad.
    lat, _, h = geodesy.ecef_to_geodetic(OUTSIDE, WGS84, "series")
    f3 = WGS84.flattening**3
    assert np.max(np.abs(lat - OUTSIDE_LAT)) < f3
    assert np.max(np.abs(h - OUTSIDE_ALT)) < A_FT * f3
    # and not first order: an error in an f^2 term would show ~ a f^2 = 235 ft
    assert np.max(np.abs(h - OUTSIDE_ALT)) > 1e-3


def test_series_error_shrinks_as_f_cubed():
    # Halving the flattening must cut the error ~8x (third order).
    errors = []
    for scale in (1.0, 0.5):
        b = A_FT * (1 - WGS84.flattening * scale)
        pl = WGS84.replace(semiminor_ft=b)
        xyz = np.array([[float(v) for v in oracles.geodetic_to_ecef_exact(math.radians(35.0), 0.0, 30000.0, A_FT, b)]])
        _, _, h = geodesy.ecef_to_geodetic(xyz, pl, "series")
        errors.append(abs(h[0] - 30000.0))
    assert 6.0 < errors[0] / errors[1] < 10.0


@settings(max_examples=300, deadline=None)
@given(
    lat_deg=st.one_of(st.floats(-90, 90), st.floats(89.99, 90.0), st.floats(-90.0, -89.99)),
    lon_deg=st.floats(-180, 180),
    alt_ft=st.floats(-10000, 1e7),
)
def test_round_trip_geodetic_ecef_geodetic(lat_deg, lon_deg, alt_ft):
    r = geodesy.geodetic_to_ecef(math.radians(lat_deg), math.radians(lon_deg), alt_ft, WGS84)
    lat, lon, alt = geodesy.ecef_to_geodetic(r, WGS84, "tp")
    assert abs(lat - math.radians(lat_deg)) < 1e-12
    assert abs(alt - alt_ft) < 1e-6
    if abs(lat_deg) < 90.0 - 1e-9:  # longitude is undefined on the axis
        assert abs(math.remainder(lon - math.radians(lon_deg), 2 * math.pi)) * math.cos(math.radians(lat_deg)) < 1e-12


def test_geodetic_to_ecef_against_exact_forward():
    for lat in LATS_DEG:
        r = geodesy.geodetic_to_ecef(math.radians(lat), 0.5, 12345.0, WGS84)
        exact = oracles.geodetic_to_ecef_exact(math.radians(lat), 0.5, 12345.0, A_FT, B_FT)
        assert np.max(np.abs(r - np.array([float(v) for v in exact]))) < 1e-8  # ft, 3 ulp at 2e7 ft


def test_local_radius_eq6_is_on_the_ellipse():
    # TP eq. (6): (R cos lam / a)^2 + (R sin lam / b)^2 = 1 (eq. (4)), in 50 digits.
    for lat_gc in np.radians([-90, -45, 0, 12.5, 60, 89.9, 90]):
        r_local = mp.mpf(float(geodesy.local_radius(lat_gc, WGS84)))
        lam = mp.mpf(float(lat_gc))
        on_ellipse = (r_local * mp.cos(lam) / A_FT) ** 2 + (r_local * mp.sin(lam) / B_FT) ** 2
        assert abs(on_ellipse - 1) < 4e-16


def test_piercing_point_geocentric_latitude_eq53():
    # Eq. (53): geocentric latitude of the foot of the normal; the foot from
    # the oracle's geodetic latitude is the surface point of that normal.
    for (lat, _), p in zip(OUTSIDE_TRUTH, OUTSIDE):
        r_ft, lat_gc, _ = geodesy.geocentric(p)
        _, _, lat_gc_pierce = geodesy.tp_geodetic(r_ft, lat_gc, WGS84)
        foot = oracles.geodetic_to_ecef_exact(math.radians(lat), 0.0, 0.0, A_FT, B_FT)
        expected = float(mp.atan2(foot[2], foot[0]))
        assert abs(lat_gc_pierce - expected) < 1e-12


@pytest.mark.parametrize("lat_deg", [-89.9, -60.0, -35.0, -1e-7, 0.0, 1e-7, 10.0, 35.0, 45.0, 80.0, 89.9, 89.99])
def test_jsbsim_replicas_against_the_wheel(jsbsim_point, lat_deg):
    # The JSBSim replica at JSBSim's own ECEF position, against
    # position/lat-geod-rad and position/geod-alt-ft of the jsbsim wheel.
    # Up to 10^6 ft the replica meets the 1e-12 goal (measured: 2e-14 rad;
    # height within 2 ulp of the radius).  Above, JSBSim's Halley correction
    # differs from this replica's by an O(e^2) factor not yet identified
    # (measured 1.1e-11 rad at 2e7 ft), pinned here so that it cannot grow.
    for k, alt_ft in enumerate([-5000.0, 0.0, 10.0, 30000.0, 1e5, 4e5, 1e6, 5e6, 2e7]):
        p = jsbsim_point.place(lat_deg, -170.0 + 37.0 * k, alt_ft)
        r = p.r_ecef_ft
        lat, lon, alt = geodesy.ecef_to_geodetic(r, JSB, "fukushima")
        lat_bound = 1e-12 if alt_ft <= 1e6 else 2e-11
        assert abs(lat - p["position/lat-geod-rad"]) < lat_bound
        assert abs(alt - p["position/geod-alt-ft"]) < 2 * np.spacing(np.linalg.norm(r)) + 1e-12 * abs(alt_ft)
        assert abs(lon - p["position/long-gc-rad"]) < 1e-15
        # The TP's geocentric quantities against JSBSim's: h-sl-ft is the
        # radial height of eq. (8), lat-gc-rad the geocentric latitude.
        r_ft, lat_gc, _ = geodesy.geocentric(r)
        assert abs(r_ft - p["position/radius-to-vehicle-ft"]) < 2 * np.spacing(r_ft)
        assert abs(lat_gc - p["position/lat-gc-rad"]) < 1e-15
        assert abs(geodesy.geocentric_altitude(r_ft, lat_gc, JSB) - p["position/h-sl-ft"]) < 4 * np.spacing(r_ft)


def test_polar_axis_and_centre_conventions():
    for method in geodesy.METHODS[:2]:
        lat, _, alt = geodesy.ecef_to_geodetic(np.array([0.0, 0.0, B_FT + 100.0]), WGS84, method)
        assert lat == pytest.approx(math.pi / 2, abs=1e-15) and alt == pytest.approx(100.0, abs=1e-8)
        lat, _, alt = geodesy.ecef_to_geodetic(np.array([0.0, 0.0, -(B_FT + 100.0)]), WGS84, method)
        assert lat == pytest.approx(-math.pi / 2, abs=1e-15) and alt == pytest.approx(100.0, abs=1e-8)
        lat, _, alt = geodesy.ecef_to_geodetic(np.zeros(3), WGS84, method)
        assert lat == 0.0 and alt == -A_FT


@pytest.mark.parametrize("z_ft", [1e-300, 1e3, B_FT - 1e4, B_FT + 1.0, -(B_FT + 30000.0), 3.0 * B_FT])
def test_the_bisection_oracle_on_the_polar_axis(z_ft):
    # On the axis the nearest point of the ellipse is the pole: the height is
    # |z| - b, one subtraction, to the last bit -- from the centre of the
    # Earth (where the bisection's bracket would hold the equator's point
    # instead, 2.1e7 ft off) to three radii out.
    lat, _, alt = geodesy.ecef_to_geodetic(np.array([0.0, 0.0, z_ft]), WGS84, "bisection")
    assert lat == math.copysign(math.pi / 2, z_ft) and alt == abs(z_ft) - B_FT


def test_unknown_method_is_an_error():
    with pytest.raises(ValueError, match="unknown geodesy method"):
        geodesy.ecef_to_geodetic(np.array([A_FT, 0.0, 0.0]), WGS84, "bowring")


def test_jsbsim_geodetic_ic_places_the_vehicle_exactly(jsbsim_point):
    # ic/terrain-elevation-ft = 0, ic/h-agl-ft, then ic/lat-geod-deg is the
    # exact geodetic IC (docs/jsbsim.md): the oracle, at JSBSim's ECEF point,
    # gives back the requested latitude and height, whatever came before.
    # Measured: 1e-16 rad up to 1e6 ft; 2.7e-13 rad at 2e7 ft, where JSBSim's
    # own conversion is no longer exact.
    for lat_deg, alt_ft in [(10.0, 2e7), (35.0, 30000.0), (-80.0, 0.0), (0.0, 1e6), (89.9, 1e5)]:
        p = jsbsim_point.place(lat_deg, 20.0, alt_ft)
        lat_o, h_o = oracles.nearest_point_geodetic(*p.r_ecef_ft, JSB.semimajor_ft, JSB.semiminor_ft)
        assert abs(float(lat_o) - math.radians(lat_deg)) < (1e-12 if alt_ft > 1e6 else 1e-15)
        # height: measured 1.3e-8 ft (3.4 ulp of the radius) at 80 deg S
        assert abs(float(h_o) - alt_ft) < 10 * np.spacing(np.linalg.norm(p.r_ecef_ft))


def test_jsbsim_ic_trap_latitude_before_height(jsbsim_point):
    # Found 2026-12-13: set in the order latitude, longitude, h-agl, JSBSim
    # keeps the geocentric latitude of the PREVIOUS height when h-agl
    # changes, and the geodetic latitude drifts (4e-12 rad, 8.5e-5 ft on
    # the ground, after a placement at 2e7 ft).  Height first is exact.
    fdm = jsbsim_point.place(10.0, 0.0, 2e7).fdm
    fdm["ic/lat-geod-deg"] = 35.0
    fdm["ic/long-gc-deg"] = 20.0
    fdm["ic/h-agl-ft"] = 30000.0
    fdm.run_ic()
    r = [fdm[f"position/ecef-{k}-ft"] for k in "xyz"]
    lat_o, _ = oracles.nearest_point_geodetic(*r, JSB.semimajor_ft, JSB.semiminor_ft)
    assert abs(float(lat_o) - math.radians(35.0)) > 1e-12


def test_bisection_oracle_reaches_the_50_digit_oracle():
    # The product's own oracle (for harness.compare): float64 bisection to
    # the last bit.  Measured against the mpmath oracle: round-off.
    for pts, lat_o, h_o in [(OUTSIDE, OUTSIDE_LAT, OUTSIDE_ALT), (CENTRE, CENTRE_LAT, CENTRE_ALT)]:
        lat, _, h = geodesy.ecef_to_geodetic(pts, WGS84, "bisection")
        assert np.max(np.abs(lat - lat_o)) < 1e-13
        assert np.max(np.abs(h - h_o)) < 8 * np.spacing(A_FT)


@pytest.mark.parametrize("lat_deg", [0.0, 17.0, 36.019, 45.0, 71.5, 89.95])
def test_radii_of_curvature_are_the_lengths_along_the_ellipsoid(lat_deg):
    """M and N against 50-digit derivatives of the geodetic -> ECEF point
    (h = 0): |dr/dphi| = M along the meridian, |dr/dlambda| = N cos(phi)
    along the parallel.  Central differences of 1e-12 rad in mpmath at 50
    digits: their truncation, ~(1e-12)^2 relative, is far below the 1e-14
    asked."""
    with mp.workdps(50):
        a, f = mp.mpf(WGS84.semimajor_ft), mp.mpf(WGS84.flattening)
        e2 = 2 * f - f * f

        def point(phi, lam):
            c = a / mp.sqrt(1 - e2 * mp.sin(phi) ** 2)
            s = c * (1 - f) ** 2
            return mp.matrix([c * mp.cos(phi) * mp.cos(lam), c * mp.cos(phi) * mp.sin(lam), s * mp.sin(phi)])

        phi, d = mp.radians(lat_deg), mp.mpf("1e-12")
        m_exact = float(mp.norm(point(phi + d, 0) - point(phi - d, 0)) / (2 * d))
        n_cos_exact = float(mp.norm(point(phi, d) - point(phi, -d)) / (2 * d))
    m, n = geodesy.radii_of_curvature_ft(math.radians(lat_deg), WGS84)
    assert m == pytest.approx(m_exact, rel=1e-14)
    assert n * math.cos(math.radians(lat_deg)) == pytest.approx(n_cos_exact, rel=1e-14, abs=1e-6)
    assert m < n  # the meridian is flatter, short of the pole


@pytest.mark.parametrize("lat_deg, v_ned", [(36.0191666667, (400.0, 400.0, 0.0)), (0.0, (563.6, 0.0, 0.0)), (-60.0, (-120.0, 900.0, 30.0)),
                                            (89.95, (0.0, 563.6428, 0.0))])
def test_ned_rate_is_how_the_geodetic_frame_turns_along_the_motion(lat_deg, v_ned):
    """Against the frame itself: T_ecef2ned at the geodetic points (the TP's
    exact conversion) of r -+ v dt, dT/dt = -[w x] T by central differences
    of 0.01 s; their truncation (dt^2 times the frame's rate of change) and
    round-off (1e-16 / (w dt)) are both below 1e-7 of w."""
    from harness.models import rotations

    lat, lon, h, dt = math.radians(lat_deg), math.radians(-75.0), 10013.0, 0.01
    T0 = rotations.T_ecef2ned(lat, lon)
    r0 = geodesy.geodetic_to_ecef(lat, lon, h, WGS84)
    v_ecef = T0.T @ np.array(v_ned)

    def frame(r):
        lat_gd, lon_gd, _h = (float(x) for x in geodesy.ecef_to_geodetic(r, WGS84))
        return rotations.T_ecef2ned(lat_gd, lon_gd)

    dT = (frame(r0 + v_ecef * dt) - frame(r0 - v_ecef * dt)) / (2 * dt)
    skew = -dT @ T0.T
    w_fd = np.array([skew[2, 1], skew[0, 2], skew[1, 0]])
    w = geodesy.ned_rate_ecef_rad_s(lat, h, v_ned, WGS84)
    assert np.max(np.abs(w - w_fd)) <= 1e-7 * np.max(np.abs(w)), (w, w_fd)
