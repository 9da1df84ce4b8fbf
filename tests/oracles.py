"""Independent references for the model tests, in arbitrary precision
(mpmath, 50 significant digits).  Nothing here imports the harness: these
are the truths the harness is measured against, written from first
principles rather than from the TP's formulas.
"""

from __future__ import annotations

import mpmath as mp

mp.mp.dps = 50


def geodetic_to_ecef_exact(lat_gd_rad, lon_rad, alt_ft, a_ft, b_ft):
    """ECEF point of a geodetic latitude / longitude / height: the surface
    point with that normal, plus alt along the normal (closed form, exact)."""
    lat, lon, h = mp.mpf(lat_gd_rad), mp.mpf(lon_rad), mp.mpf(alt_ft)
    a, b = mp.mpf(a_ft), mp.mpf(b_ft)
    e2 = 1 - (b / a) ** 2
    n = a / mp.sqrt(1 - e2 * mp.sin(lat) ** 2)
    w = (n + h) * mp.cos(lat)
    return (w * mp.cos(lon), w * mp.sin(lon), (n * (1 - e2) + h) * mp.sin(lat))


def nearest_point_geodetic(x_ft, y_ft, z_ft, a_ft, b_ft):
    """(lat_gd_rad, alt_ft) of the nearest point of the ellipsoid to (x, y, z),
    as mpf: minimum distance by bisection (D. Eberly, "Distance from a Point
    to an Ellipse, an Ellipsoid, or a Hyperellipsoid", 2013, section 2.9) on
        G(t) = (a w / (t + a^2))^2 + (b |z| / (t + b^2))^2 - 1,
    whose one root in (-b^2 + b |z|, -b^2 + sqrt(a^2 w^2 + b^2 z^2)) gives the
    nearest point (a^2 w / (t + a^2), b^2 |z| / (t + b^2)).

    On the equatorial plane the convention of the harness applies (latitude
    0, height w - a; see harness/models/geodesy.py): inside the evolute there the
    nearest point is not unique."""
    x, y, z = mp.mpf(x_ft), mp.mpf(y_ft), mp.mpf(z_ft)
    a, b = mp.mpf(a_ft), mp.mpf(b_ft)
    w = mp.sqrt(x * x + y * y)
    zabs = abs(z)
    sign = -1 if z < 0 else 1
    if zabs == 0:
        return mp.mpf(0), w - a
    if w == 0:
        return sign * mp.pi / 2, zabs - b

    def g(t):
        return (a * w / (t + a * a)) ** 2 + (b * zabs / (t + b * b)) ** 2 - 1

    lo = -b * b + b * zabs
    hi = -b * b + mp.sqrt(a * a * w * w + b * b * zabs * zabs)
    for _ in range(400):  # G decreases on the bracket: plain bisection
        mid = (lo + hi) / 2
        if g(mid) > 0:
            lo = mid
        else:
            hi = mid
        if hi - lo <= mp.mpf(10) ** (-45) * (abs(hi) + 1):
            break
    t = (lo + hi) / 2
    w_foot = a * a * w / (t + a * a)
    z_foot = b * b * zabs / (t + b * b)
    dist = mp.sqrt((w - w_foot) ** 2 + (zabs - z_foot) ** 2)
    inside = (w / a) ** 2 + (zabs / b) ** 2 < 1
    lat = mp.atan2(z_foot / (b * b), w_foot / (a * a))  # direction of the normal
    return sign * lat, -dist if inside else dist


def zonal_potential(x_ft, y_ft, z_ft, gm, a_ft, j_by_degree: dict[int, float]):
    """U = mu/r (1 - sum_n J_n (a/r)^n P_n(z/r)), mpf, from mpmath's own
    Legendre polynomials."""
    x, y, z = mp.mpf(x_ft), mp.mpf(y_ft), mp.mpf(z_ft)
    r = mp.sqrt(x * x + y * y + z * z)
    s = z / r
    total = mp.mpf(1)
    for n, jn in j_by_degree.items():
        total -= mp.mpf(jn) * (mp.mpf(a_ft) / r) ** n * mp.legendre(n, s)
    return mp.mpf(gm) / r * total


def potential_gradient(x_ft, y_ft, z_ft, gm, a_ft, j_by_degree, step_ft=1e-6):
    """Central-difference gradient of `zonal_potential`, ft/s^2.  At 50 digits
    the truncation error (~ g * (step/r)^2) and the rounding error are both
    below 1e-20 ft/s^2."""
    h = mp.mpf(step_ft)
    point = [mp.mpf(x_ft), mp.mpf(y_ft), mp.mpf(z_ft)]
    grad = []
    for k in range(3):
        plus, minus = list(point), list(point)
        plus[k] += h
        minus[k] -= h
        grad.append((zonal_potential(*plus, gm, a_ft, j_by_degree) - zonal_potential(*minus, gm, a_ft, j_by_degree)) / (2 * h))
    return grad
