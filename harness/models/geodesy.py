"""Geodetic and geocentric coordinates on the planet's ellipsoid.

Three ways from ECEF to geodetic latitude and height above the ellipsoid:

* "tp"        -- NASA/TP-2016-218956 section 5.2, eqs. (32)-(57): the nearest
                 point on the ellipsoid from the smallest real root of the
                 quartic P_g(alpha), eq. (48).  Exact.
* "fukushima" -- replica of JSBSim 1.3 FGLocation (Fukushima 2006, one Halley
                 step).  Not exact: see tests/test_geodesy.py for its error.
* "series"    -- seed 001 "Conversion of geocentric radius and declination to
                 geodetic altitude and latitude", second order in flattening.
* "bisection" -- the nearest point by bisection (Eberly 2013): slow, robust,
                 and independent of the other three; the harness's oracle for
                 the same-point geodesy differences (harness.compare).

Inside the ellipsoid's evolute (|w| < e^2 a, |z| < (a^2 - b^2)/b, within about
140,000 ft of the centre for the Earth) a point has several normals to the
ellipsoid.  The TP defines h_gd as the minimum distance (eqs. (32)-(40)), so
"tp" returns the nearest point; Fukushima's iteration follows the normal
nearest its starting guess, which there is another normal.  On the
equatorial plane inside the evolute the nearest point is not unique (two
mirror points); every method then returns the equatorial normal: latitude 0,
height |w| - a.  At the exact centre: latitude 0, height -a (as JSBSim).
"""

from __future__ import annotations

import math

import numpy as np

from harness.jit import njit, shared
from harness.models.planet import Planet

METHODS = ("tp", "fukushima", "series", "bisection")

_NEWTON_MAX_ITER = 60


def geodetic_to_ecef(lat_gd_rad, lon_rad, alt_gd_ft, planet: Planet):
    """ECEF position (..., 3), ft, of a geodetic latitude, longitude and height.

    Seed 001 "Conversion of geocentric radius and declination": (c + h) cos(phi)
    = r cos(delta), (s + h) sin(phi) = r sin(delta), with c = a / sqrt(1 -
    (2f - f^2) sin^2 phi) and s = c (1 - f)^2.
    """
    lat = np.asarray(lat_gd_rad, dtype=float)
    lon = np.asarray(lon_rad, dtype=float)
    h = np.asarray(alt_gd_ft, dtype=float)
    f = planet.flattening
    sin_lat = np.sin(lat)
    c = planet.semimajor_ft / np.sqrt(1.0 - (2.0 * f - f * f) * sin_lat**2)
    s = c * (1.0 - f) ** 2
    w = (c + h) * np.cos(lat)
    return np.stack([w * np.cos(lon), w * np.sin(lon), (s + h) * sin_lat], axis=-1)


def radii_of_curvature_ft(lat_gd_rad, planet: Planet) -> tuple[float, float]:
    """(M, N), ft: the ellipsoid's meridian and prime-vertical radii of
    curvature at geodetic latitude phi.  N is seed 001's c = a / sqrt(1 - (2f
    - f^2) sin^2 phi) ("Conversion of geocentric radius and declination");
    M = N (1 - e^2) / (1 - e^2 sin^2 phi), e^2 = 2f - f^2, the radius of the
    meridian ellipse (c cos phi, s sin phi): |d/dphi| of that point.  A
    vehicle at height h moving north at v_N turns the geodetic NED frame at
    v_N / (M + h) about east, east at v_E at v_E / (N + h) about north."""
    f = planet.flattening
    e2 = 2.0 * f - f * f
    w2 = 1.0 - e2 * math.sin(lat_gd_rad) ** 2
    n = planet.semimajor_ft / math.sqrt(w2)
    return n * (1.0 - e2) / w2, n


def ned_rate_ecef_rad_s(lat_gd_rad: float, alt_gd_ft: float, v_ned_fps, planet: Planet) -> np.ndarray:
    """The angular velocity of the geodetic NED frame relative to the Earth,
    NED axes, rad/s, at a point moving at the Earth-relative `v_ned_fps`: the
    latitude turns at v_N / (M + h), the longitude at v_E / ((N + h) cos phi)
    (`radii_of_curvature_ft`), and the frame turns with the longitude about
    the Earth's axis (cos phi north, -sin phi down) and with the latitude
    about west: [v_E / (N + h), -v_N / (M + h), -v_E tan(phi) / (N + h)]."""
    m, n = radii_of_curvature_ft(lat_gd_rad, planet)
    v_n, v_e = float(v_ned_fps[0]), float(v_ned_fps[1])
    return np.array([v_e / (n + alt_gd_ft), -v_n / (m + alt_gd_ft), -v_e * math.tan(lat_gd_rad) / (n + alt_gd_ft)])


def local_radius(lat_gc_rad, planet: Planet):
    """Radius of the ellipsoid at geocentric latitude lambda, ft.  TP eq. (6)."""
    return local_radius_ft(lat_gc_rad, planet.semimajor_ft, planet.semiminor_ft)


@shared
def local_radius_ft(lat_gc_rad, semimajor_ft, semiminor_ft):
    """`local_radius` of the ellipsoid's axes (floats, or arrays of
    latitudes): the compiled engines' form and the array form, one source."""
    ratio2 = (semiminor_ft / semimajor_ft) ** 2
    return semiminor_ft / np.sqrt(1.0 - (1.0 - ratio2) * np.cos(lat_gc_rad) ** 2)


def geocentric_altitude(r_ft, lat_gc_rad, planet: Planet):
    """The TP's altitude h = R - R_local, along the radius, ft.  TP eq. (8).
    (JSBSim's h-sl-ft is the same quantity.)"""
    return np.asarray(r_ft, dtype=float) - local_radius(lat_gc_rad, planet)


def geocentric(r_ecef_ft):
    """(R ft, geocentric latitude rad, longitude rad) of ECEF positions."""
    r = np.asarray(r_ecef_ft, dtype=float)
    x, y, z = r[..., 0], r[..., 1], r[..., 2]
    w = np.hypot(x, y)
    return np.sqrt(w * w + z * z), np.arctan2(z, w), np.arctan2(y, x)


@njit
def tp_geodetic_scalar(r_ft: float, lat_gc_rad: float, semimajor_ft: float, semiminor_ft: float) -> tuple[float, float, float]:
    """TP section 5.2 for one position given by the TP's own states R and
    lambda: returns (lat_gd_rad, alt_gd_ft, lat_gc_pierce_rad), the geodetic
    latitude, the height above the ellipsoid along its normal, and the
    geocentric latitude of the piercing point (eq. (53)).

    Eqs. (34)-(39) scale by R; the root alpha_g of eq. (48) (eq. (49)) is
    found as u = b_g^2 - alpha_g > 0 by Newton's method on the constraint
    eq. (45) with eqs. (46)-(47) substituted,
        F(u) = (W0 a_g)^2 / (a_g^2 - b_g^2 + u)^2 + (Z0 b_g)^2 / u^2 - 1 = 0.
    F is convex and decreasing for u > 0, so its one positive root is the
    quartic's smallest real root (every other real root exceeds b_g^2), and
    Newton started where F >= 0 converges to it monotonically.  Working in u
    rather than alpha keeps the digits that alpha = b_g^2 - u would lose near
    the centre of the planet, where a_g, b_g grow without bound.
    Plain floats and math, compiled (harness.jit): the AFRC kernel's form.
    """
    if r_ft == 0.0:
        return 0.0, -semimajor_ft, 0.0  # the centre (module docstring)
    w0 = math.cos(lat_gc_rad)  # eq. (38)
    z0 = math.sin(lat_gc_rad)  # eq. (39)
    if z0 == 0.0:
        # On the equatorial plane F has no positive root inside the evolute;
        # the equatorial normal is taken there (module docstring).
        return 0.0, r_ft * abs(w0) - semimajor_ft, 0.0
    a_g = semimajor_ft / r_ft  # eq. (34)
    b_g = semiminor_ft / r_ft  # eq. (35)
    a2, b2 = a_g * a_g, b_g * b_g
    gap = a2 - b2  # a_g^2 - b_g^2 >= 0
    wa2 = (w0 * a_g) ** 2
    zb2 = (z0 * b_g) ** 2
    # Start where one term of F equals 1, so F >= 0: left of the root.
    u = max(abs(z0) * b_g, abs(w0) * a_g - gap)
    for _ in range(_NEWTON_MAX_ITER):
        d = gap + u
        f = wa2 / (d * d) + zb2 / (u * u) - 1.0
        df = -2.0 * wa2 / (d * d * d) - 2.0 * zb2 / (u * u * u)
        step = f / df
        u -= step
        if abs(step) <= 4e-16 * u:
            break
    w_pierce = r_ft * w0 * a2 / (gap + u)  # eq. (50)
    z_pierce = r_ft * z0 * b2 / u  # eq. (51)
    w_g, z_g = r_ft * w0, r_ft * z0  # eqs. (36), (37)
    alpha_g = b2 - u
    # eq. (52); footnote 7: alpha_g < 0 above the ellipsoid.
    alt = -math.copysign(1.0, alpha_g) * math.hypot(w_pierce - w_g, z_pierce - z_g)
    lat_gc_pierce = math.atan2(z_pierce, w_pierce)  # eq. (53)
    lat_gd = math.atan2(a2 * z_pierce, b2 * w_pierce)  # eq. (57)
    return lat_gd, alt, lat_gc_pierce


_tp_geodetic_vec = np.vectorize(tp_geodetic_scalar, otypes=[float, float, float])


def tp_geodetic(r_ft, lat_gc_rad, planet: Planet):
    """`tp_geodetic_scalar` over arrays of R and lambda."""
    lat_gd, alt, lat_gc_pierce = _tp_geodetic_vec(r_ft, lat_gc_rad, planet.semimajor_ft, planet.semiminor_ft)
    return (lat_gd, alt, lat_gc_pierce) if np.ndim(lat_gd) else (float(lat_gd), float(alt), float(lat_gc_pierce))


def _fukushima_jsbsim(r_ecef_ft, planet: Planet):
    """Replica of JSBSim 1.3 FGLocation::ComputeDerivedUnconditional:
    Fukushima T. (2006), "Transformation from Cartesian to geodetic
    coordinates accelerated by Halley's method", J. Geodesy 79:689-693, one
    Halley step, in JSBSim's operation order (ec = b/a, e2 = 1 - ec^2,
    c = a e2), with Fukushima's correction B0 = 1.5 c S0 C0^2 f(S0, C0).

    Against the jsbsim wheel (tests/test_geodesy.py): within 2e-14 rad and
    2 ulp of the radius up to 10^6 ft; above that the wheel's Halley
    correction differs from this one by an O(e^2) factor (1.1e-11 rad at
    2e7 ft), not yet identified.  On the polar axis, where the step is 0/0,
    the exact answer is returned (the wheel cannot be placed there)."""
    r = np.asarray(r_ecef_ft, dtype=float)
    a = planet.semimajor_ft
    ec = planet.semiminor_ft / a
    ec2 = ec * ec
    c = a * (1.0 - ec2)
    rxy = np.hypot(r[..., 0], r[..., 1])
    z = r[..., 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        s0 = np.abs(z)
        zc = ec * s0
        c0 = ec * rxy
        c02 = c0 * c0
        s02 = s0 * s0
        a02 = c02 + s02
        a0 = np.sqrt(a02)
        a03 = a02 * a0
        d0 = zc * a03 + c * s02 * s0
        f0 = rxy * a03 - c * c02 * c0
        b0 = 1.5 * c * s0 * c02 * ((rxy * s0 - zc * c0) * a0 - c * s0 * c0)
        s1 = d0 * f0 - b0 * s0
        cc = ec * (f0 * f0 - b0 * c0)
        lat_gd = np.where(z < 0.0, -1.0, 1.0) * np.arctan(s1 / cc)
        s12 = s1 * s1
        cc2 = cc * cc
        alt = (rxy * cc + s0 * s1 - a * np.sqrt(ec2 * s12 + cc2)) / np.sqrt(s12 + cc2)
    axis = rxy == 0.0
    lat_gd = np.where(axis, np.where(z < 0.0, -0.5 * np.pi, 0.5 * np.pi), lat_gd)
    alt = np.where(axis, s0 - planet.semiminor_ft, alt)
    centre = axis & (z == 0.0)
    return np.where(centre, 0.0, lat_gd), np.where(centre, -a, alt)


def _series_seed001(r_ft, lat_gc_rad, planet: Planet):
    """Seed 001 series, second order in the flattening f:
        phi = delta + (sin 2delta / rho) f + ((1/rho^2 - 1/(4 rho)) sin 4delta) f^2
        h/r_eq = (rho - 1) + ((1 - cos 2delta)/2) f
                 + ((1/(4 rho) - 1/16)(1 - cos 4delta)) f^2
    where rho is the geocentric distance normalised by r_eq (the seed names
    it both rho and r_hat; only the normalised value makes the terms
    dimensionless)."""
    f = planet.flattening
    rho = np.asarray(r_ft, dtype=float) / planet.semimajor_ft
    d = np.asarray(lat_gc_rad, dtype=float)
    lat_gd = d + (np.sin(2 * d) / rho) * f + ((1 / rho**2 - 1 / (4 * rho)) * np.sin(4 * d)) * f**2
    h_hat = (rho - 1) + ((1 - np.cos(2 * d)) / 2) * f + ((1 / (4 * rho) - 1 / 16) * (1 - np.cos(4 * d))) * f**2
    return lat_gd, h_hat * planet.semimajor_ft


# Halving a positive interval of doubles reaches adjacent doubles in at most
# about 2 x 1075 steps (the exponent range, then the 53 bits); a NaN or a
# degenerate ellipse (b**2 underflowing) must not bisect for ever.
_MAX_BISECTIONS = 2200


@shared
def nearest_point_bisection(w_ft: float, z_ft: float, semimajor_ft: float, semiminor_ft: float) -> tuple[float, float]:
    """(lat_gd_rad, alt_gd_ft) of the nearest point of the ellipse to the
    meridian-plane point (w >= 0, z): D. Eberly, "Distance from a Point to an
    Ellipse, an Ellipsoid, or a Hyperellipsoid" (2013), section 2.9: the
    root of G(t) = (a w/(t + a^2))^2 + (b |z|/(t + b^2))^2 - 1 in
    (-b^2 + b|z|, -b^2 + sqrt(a^2 w^2 + b^2 z^2)), where G decreases, by
    bisection to the last bit.  Bisected in s = t + b^2, which keeps the
    digits near the centre where t -> -b^2.  The foot (a^2 w/(s + a^2 - b^2),
    b^2 |z|/s), the latitude of its normal, the signed distance."""
    a, b = semimajor_ft, semiminor_ft
    if not (math.isfinite(w_ft) and math.isfinite(z_ft) and b * b > 0.0):
        return math.nan, math.nan  # no point, or no ellipse: no nearest point (and no bisection that never ends)
    zabs = abs(z_ft)
    if zabs == 0.0:
        return 0.0, w_ft - a  # the equatorial normal (module docstring)
    if w_ft == 0.0:
        return math.copysign(0.5 * math.pi, z_ft), zabs - b
    gap = a * a - b * b
    lo = b * zabs
    hi = math.sqrt(a * a * w_ft * w_ft + b * b * zabs * zabs)
    for _ in range(_MAX_BISECTIONS):
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            break
        g = (a * w_ft / (mid + gap)) ** 2 + (b * zabs / mid) ** 2 - 1.0
        if g > 0.0:
            lo = mid
        else:
            hi = mid
    s_root = 0.5 * (lo + hi)
    w_foot = a * a * w_ft / (s_root + gap)
    z_foot = b * b * zabs / s_root
    dist = math.hypot(w_ft - w_foot, zabs - z_foot)
    inside = (w_ft / a) ** 2 + (zabs / b) ** 2 < 1.0
    lat = math.atan2(z_foot / (b * b), w_foot / (a * a))
    return math.copysign(lat, z_ft), -dist if inside else dist


@njit
def _bisection_all(w_ft, z_ft, semimajor_ft, semiminor_ft):
    """nearest_point_bisection of every point (1-D w, z), compiled: 301
    points took a sweep's run 8 ms in Python."""
    lat, alt = np.empty(w_ft.size), np.empty(w_ft.size)
    for i in range(w_ft.size):
        lat[i], alt[i] = nearest_point_bisection(w_ft[i], z_ft[i], semimajor_ft, semiminor_ft)
    return lat, alt


def ecef_to_geodetic(r_ecef_ft, planet: Planet, method: str = "tp"):
    """(lat_gd_rad, lon_rad, alt_gd_ft) of ECEF position(s) (..., 3), ft."""
    if method not in METHODS:
        raise ValueError(f"unknown geodesy method {method!r}; expected one of {', '.join(METHODS)}")
    r_ft, lat_gc, lon = geocentric(r_ecef_ft)
    if method == "tp":
        lat_gd, alt, _ = tp_geodetic(r_ft, lat_gc, planet)
    elif method == "fukushima":
        lat_gd, alt = _fukushima_jsbsim(r_ecef_ft, planet)
    elif method == "bisection":
        r = np.asarray(r_ecef_ft, dtype=float)
        w = np.hypot(r[..., 0], r[..., 1])
        lat_gd, alt = (v.reshape(w.shape) for v in _bisection_all(w.ravel(), np.ascontiguousarray(r[..., 2]).ravel(),
                                                                   planet.semimajor_ft, planet.semiminor_ft))
    else:
        lat_gd, alt = _series_seed001(r_ft, lat_gc, planet)
    return lat_gd, lon, alt
