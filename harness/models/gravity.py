"""Zonal gravitation of an oblate planet (no centrifugal term).

The production form is the TP's (NASA/TP-2016-218956 section 7): ECEF
components of the gradient of the zonal potential, eqs. (96)-(98), and their
lv-frame components, eqs. (104)-(110).  Two independent forms from the other
sources serve as cross-checks and as the point-mass engine's gravity:
seed 001 (Legendre gradient, g_r and g_phi) and Miele, Zhao and Lee 1989
(seed 002 eqs. (38)-(39), g and f).

Sign conventions (pinned by tests/test_gravity.py against a finite-difference
gradient of the potential):

* TP eq. (73) writes the potential as phi = -mu/R (1 - sum ...) and eq. (76)
  takes the acceleration as +grad(phi).  With that phi, +grad(phi) points
  away from the Earth: eq. (73) has the sign of a potential energy, so
  eq. (76) should read a = -grad(phi).  The TP's expanded eqs. (96) and (98)
  are right (they point inward): they are the gradient of
  U = +mu/R (1 - sum J_n (R_e/R)^n P_n(Z/R)).  `potential` returns this U.
* Seed 001 uses the same U = +mu/r (1 - sum ...), F_G = +grad(U), with
  g_phi = (1/r) dU/dphi northward and g_r = -dU/dr downward: consistent.
* Miele (seed 002 eq. (37)) uses the potential energy U = -(mu/r)(1 + sum J_n
  (r_e/r)^n H_n), H_n = -P_n, and g = dU/dr (downward), f = (1/r) dU/dphi
  along j_h, which points SOUTH: consistent too, with f = -g_phi.
All three agree once each is read with its own sign and axis.
"""

from __future__ import annotations

import math

import numpy as np

from harness.jit import njit, shared
from harness.models.planet import Planet

MODELS = ("point", "J2", "J4", "J8", "jsbsim")
_DEGREE = {"point": 1, "J2": 2, "J4": 4, "J8": 8}

# TP eq. (96): dphi/dX = -(mu/R^2)(X/R)(1 + sum_n k_n J_n (R_e/R)^n p_n(Z/R)),
# eq. (97): dphi/dY likewise with Y/R, eq. (98): dphi/dZ = -(mu/R^2)(Z/R +
# sum_n k_n' J_n (R_e/R)^n p_n'(Z/R)).  Each entry: (k_n, coefficients of p_n in
# ascending powers of Z/R), copied term by term from the TP.
_TP_EQ96_XY = {
    2: (3 / 2, (1, 0, -5)),
    3: (5 / 2, (0, 3, 0, -7)),
    4: (15 / 8, (-1, 0, 14, 0, -21)),
    5: (21 / 8, (0, -5, 0, 30, 0, -33)),
    6: (7 / 16, (5, 0, -135, 0, 495, 0, -429)),
    7: (9 / 16, (0, 35, 0, -385, 0, 1001, 0, -715)),
    8: (45 / 128, (-7, 0, 308, 0, -2002, 0, 4004, 0, -2431)),
}
_TP_EQ98_Z = {
    2: (3 / 2, (0, 3, 0, -5)),
    3: (1 / 2, (-3, 0, 30, 0, -35)),
    4: (5 / 8, (0, -15, 0, 70, 0, -63)),
    5: (3 / 8, (5, 0, -105, 0, 315, 0, -231)),
    6: (7 / 16, (0, 35, 0, -315, 0, 693, 0, -429)),
    7: (1 / 16, (-35, 0, 1260, 0, -6930, 0, 12012, 0, -6435)),
    8: (9 / 128, (0, -315, 0, 4620, 0, -18018, 0, 25740, 0, -12155)),
}


def _check_model(model: str) -> None:
    if model not in MODELS:
        raise ValueError(f"unknown gravity model {model!r}; expected one of {', '.join(MODELS)}")


def _table(eq: dict):
    """An equation's table as arrays numba can read: k_n, and the
    coefficients of p_n zero-padded, row n - 2, with their count."""
    k = np.array([eq[n][0] for n in sorted(eq)])
    width = max(len(eq[n][1]) for n in eq)
    coeffs = np.array([eq[n][1] + (0,) * (width - len(eq[n][1])) for n in sorted(eq)], dtype=float)
    counts = np.array([len(eq[n][1]) for n in sorted(eq)])
    return k, coeffs, counts


_K_XY, _C_XY, _N_XY = _table(_TP_EQ96_XY)
_K_Z, _C_Z, _N_Z = _table(_TP_EQ98_Z)


@shared
def _horner(coeffs, s, count=-1):
    """Polynomial with ascending coefficients at s (float or array); the
    first `count` coefficients (all by default)."""
    total = 0.0
    for i in range((len(coeffs) if count < 0 else count) - 1, -1, -1):
        total = total * s + coeffs[i]
    return total


@shared
def tp_brackets(s, rho, zonal):
    """The brackets of TP eqs. (96) and (98) at s = Z/R, rho = R_e/R:
    (1 + sum_n k_n J_n rho^n p_n(s),  s + sum_n k_n' J_n rho^n p_n'(s)),
    with zonal = (J2 + dJ2, J3, ...).  Plain arithmetic, so it serves floats
    (the AFRC kernel, compiled) and arrays alike."""
    sum_xy = 1.0
    sum_z = s
    rho_n = rho
    for i in range(len(zonal)):  # degree n = i + 2
        jn = zonal[i]
        rho_n = rho_n * rho
        sum_xy = sum_xy + _K_XY[i] * jn * rho_n * _horner(_C_XY[i], s, _N_XY[i])
        sum_z = sum_z + _K_Z[i] * jn * rho_n * _horner(_C_Z[i], s, _N_Z[i])
    return sum_xy, sum_z


def zonal_for(planet: Planet, model: str) -> tuple[float, ...]:
    """(J2 + dJ2, J3, ... J_degree) of a gravity model; () for "point"."""
    _check_model(model)
    if model == "jsbsim":
        raise ValueError("the JSBSim replica has its own formula; it has no TP zonal series")
    degree = _DEGREE[model]
    return planet.zonal(degree) if degree >= 2 else ()


def gravity_ecef(r_ecef_ft, planet: Planet, model: str):
    """Gravitational acceleration in ECEF, ft/s^2, at ECEF position(s) (..., 3).

    model "point": -mu/R^2 R_hat; "J2" / "J4" / "J8": TP eqs. (96)-(98)
    truncated at that degree, with J2 + dJ2; "jsbsim": the replica of JSBSim's
    FGInertial::GetGravityJ2 (J2 only, no dJ2).
    """
    _check_model(model)
    if model == "jsbsim":
        return gravity_ecef_jsbsim(r_ecef_ft, planet)
    r = np.asarray(r_ecef_ft, dtype=float)
    g = gravity_ecef_xyz(r[..., 0], r[..., 1], r[..., 2], planet.gm_ft3_s2, planet.semimajor_ft, zonal_for(planet, model))
    return np.stack(np.broadcast_arrays(*g), axis=-1)


@shared
def gravity_ecef_xyz(x, y, z, gm_ft3_s2, semimajor_ft, zonal):
    """`gravity_ecef`'s TP eqs. (96)-(98) on the components (floats, or
    arrays of one shape) with `zonal` = (J2 + dJ2, J3, ...): the reference
    engine's compiled form and the array form, one source."""
    r_ft = np.sqrt(x * x + y * y + z * z)
    s = z / r_ft  # Z/R, TP eq. (101)
    mu_r2 = gm_ft3_s2 / (r_ft * r_ft)
    sum_xy, sum_z = tp_brackets(s, semimajor_ft / r_ft, zonal)
    # eq. (97) reads dphi/dY = dphi/dX * Y/X, which divides by zero on the
    # X = 0 meridian; the common factor -(mu/R^2) sum_xy / R is used instead.
    g_xy = -mu_r2 * sum_xy / r_ft
    return g_xy * x, g_xy * y, -mu_r2 * sum_z


@njit
def gravity_lv_kernel(r_ft: float, lat_gc_rad: float, gm_ft3_s2: float, semimajor_ft: float, zonal: np.ndarray) -> tuple[float, float]:
    """(north, down) gravitational acceleration in the geocentric lv-frame,
    ft/s^2, for one position given by R and the geocentric latitude: TP eqs.
    (96)-(101) substituted into (108) and (110) (east is 0, eq. (109)).
    With X/R = cos(lam) cos(theta), Y/R = cos(lam) sin(theta), Z/R = sin(lam),
    the meridian component of eqs. (108)/(110) is -(mu/R^2) cos(lam) sum_xy.
    Plain floats and math, compiled (harness.jit): the AFRC kernel's form;
    `zonal` a float array (gravity_lv_scalar takes any sequence)."""
    s = math.sin(lat_gc_rad)
    c = math.cos(lat_gc_rad)
    sum_xy, sum_z = tp_brackets(s, semimajor_ft / r_ft, zonal)
    mu_r2 = gm_ft3_s2 / (r_ft * r_ft)
    north = mu_r2 * (c * s * sum_xy - c * sum_z)  # eq. (108)
    down = mu_r2 * (c * c * sum_xy + s * sum_z)  # eq. (110)
    return north, down


@njit
def gravity_lv_jsbsim(r_ft: float, lat_gc_rad: float, gm_ft3_s2: float, semimajor_ft: float, j2: float) -> tuple[float, float]:
    """(north, down) in the geocentric lv-frame of JSBSim's J2 formula
    (FGInertial::GetGravityJ2, as gravity_ecef_jsbsim) at the point of
    radius R and geocentric latitude lam on the meridian through the ECEF
    X axis (a zonal field is the same on every meridian), rotated into lv
    with TP eqs. (108), (110): the AFRC kernel's `gravity_formula =
    "jsbsim"`.  The same field as gravity_lv_kernel with (J2,) in other
    arithmetic: they differ by round-off (tests/test_gravity.py)."""
    s = math.sin(lat_gc_rad)
    c = math.cos(lat_gc_rad)
    x, z = r_ft * c, r_ft * s
    adivr = semimajor_ft / r_ft
    pre_common = 1.5 * j2 * adivr * adivr
    gm_over_r2 = gm_ft3_s2 / (r_ft * r_ft)
    gx = -gm_over_r2 * ((1.0 + pre_common * (1.0 - 5.0 * (s * s))) * x / r_ft)
    gz = -gm_over_r2 * ((1.0 + pre_common * (3.0 - 5.0 * (s * s))) * z / r_ft)
    return -gx * s + gz * c, -gx * c - gz * s


def gravity_lv_scalar(r_ft: float, lat_gc_rad: float, gm_ft3_s2: float, semimajor_ft: float, zonal) -> tuple[float, float]:
    """`gravity_lv_kernel` with `zonal` as any sequence, () for point mass."""
    return gravity_lv_kernel(r_ft, lat_gc_rad, gm_ft3_s2, semimajor_ft, np.asarray(zonal, dtype=float))


def gravity_ecef_jsbsim(r_ecef_ft, planet: Planet):
    """Replica of JSBSim 1.3 FGInertial::GetGravityJ2, operation for operation,
    with J2 = planet.j[0] + planet.dj2 (the J2 the JSBSim engine loads into
    JSBSim for the planet)
    (docs/jsbsim.md: s = sin(geocentric latitude), k = 1.5 J2 (a/r)^2,
    g_xy = -GM/r^2 (1 + k (1 - 5 s^2)) xy/r, g_z = -GM/r^2 (1 + k (3 - 5 s^2)) z/r)."""
    r = np.asarray(r_ecef_ft, dtype=float)
    g = gravity_ecef_jsbsim_xyz(r[..., 0], r[..., 1], r[..., 2], planet.gm_ft3_s2, planet.semimajor_ft, planet.j[0] + planet.dj2)
    return np.stack(g, axis=-1)


@shared
def gravity_ecef_jsbsim_xyz(x, y, z, gm_ft3_s2, semimajor_ft, j2):
    """`gravity_ecef_jsbsim` on the components (floats, or arrays of one
    shape): the reference engine's compiled form and the array form."""
    r_ft = np.sqrt(x * x + y * y + z * z)
    sin_lat = np.sin(np.arctan2(z, np.sqrt(x * x + y * y)))
    adivr = semimajor_ft / r_ft
    pre_common = 1.5 * j2 * adivr * adivr
    xy = 1.0 - 5.0 * (sin_lat * sin_lat)
    zz = 3.0 - 5.0 * (sin_lat * sin_lat)
    gm_over_r2 = gm_ft3_s2 / (r_ft * r_ft)
    return (
        -gm_over_r2 * ((1.0 + pre_common * xy) * x / r_ft),
        -gm_over_r2 * ((1.0 + pre_common * xy) * y / r_ft),
        -gm_over_r2 * ((1.0 + pre_common * zz) * z / r_ft),
    )


def gravity_lv(lat_gc_rad, lon_rad, g_ecef_ftps2):
    """lv-frame (geocentric north, east, down) components of an ECEF
    gravitational acceleration.  TP eqs. (104)-(110); the east component is
    zero for a zonal field (eqs. (107), (109)) and is returned as exactly 0."""
    g = np.asarray(g_ecef_ftps2, dtype=float)
    sl, cl = np.sin(lat_gc_rad), np.cos(lat_gc_rad)
    so, co = np.sin(lon_rad), np.cos(lon_rad)
    g_meridian = g[..., 0] * co + g[..., 1] * so  # dphi/dX cos(theta) + dphi/dY sin(theta)
    north = -g_meridian * sl + g[..., 2] * cl  # eq. (108)
    down = -g_meridian * cl - g[..., 2] * sl  # eq. (110)
    return np.stack([north, np.zeros_like(north), down], axis=-1)


def legendre(n_max: int, s):
    """Legendre polynomials P_0..P_n_max at s by the TP's recursion,
    eqs. (78)-(80); returns a list of arrays."""
    s = np.asarray(s, dtype=float)
    p = [np.ones_like(s), s]
    for n in range(1, n_max):
        p.append(((2 * n + 1) * s * p[n] - n * p[n - 1]) / (n + 1))
    return p[: n_max + 1]


def potential(r_ecef_ft, planet: Planet, model: str):
    """Zonal gravitational potential U = mu/R (1 - sum J_n (R_e/R)^n P_n(Z/R)),
    ft^2/s^2, whose gradient is the acceleration of `gravity_ecef` (TP eq. (73)
    with the sign that makes eq. (76) true; see the module docstring)."""
    _check_model(model)
    if model == "jsbsim":
        raise ValueError("the JSBSim replica is a formula for the acceleration; use model 'J2' for its potential")
    r = np.asarray(r_ecef_ft, dtype=float)
    r_ft = np.linalg.norm(r, axis=-1)
    s = r[..., 2] / r_ft
    degree = _DEGREE[model]
    bracket = np.ones_like(r_ft)
    if degree >= 2:
        js = planet.zonal(degree)
        p = legendre(degree, s)
        for n in range(2, degree + 1):
            bracket = bracket - js[n - 2] * (planet.semimajor_ft / r_ft) ** n * p[n]
    return planet.gm_ft3_s2 / r_ft * bracket


# Seed 001 "zonal-only gravity model of order four": P_n0(sin phi) and
# dP_n0/dphi as the seed writes them, as functions of (s, c) = (sin, cos) phi.
_SEED001_P = {
    2: lambda s, c: 0.5 * (3 * s**2 - 1),
    3: lambda s, c: 0.5 * (5 * s**3 - 3 * s),
    4: lambda s, c: (35 * s**4 - 30 * s**2 + 3) / 8,
}
_SEED001_DP_DPHI = {
    2: lambda s, c: 3 * s * c,
    3: lambda s, c: 1.5 * (5 * s**2 - 1) * c,
    4: lambda s, c: 2.5 * (7 * s**2 - 3) * s * c,
}


def _degree_le4(model: str) -> int:
    if model not in ("point", "J2", "J4"):
        raise ValueError(f"this gravity form is written to degree 4; model {model!r} is not available")
    return _DEGREE[model]


def gravity_seed001(r_ft, lat_gc_rad, planet: Planet, model: str):
    """Seed 001 gravity components (g_r downward, g_phi northward), ft/s^2:
    g_r = -dU/dr, g_phi = (1/r) dU/dphi, U = mu/r (1 - sum (r_e/r)^l J_l P_l0(sin phi))."""
    degree = _degree_le4(model)
    r_ft = np.asarray(r_ft, dtype=float)
    s, c = np.sin(lat_gc_rad), np.cos(lat_gc_rad)
    du_dr = -np.ones_like(r_ft)
    du_dphi = np.zeros_like(r_ft)
    if degree >= 2:
        js = planet.zonal(degree)
        for n in range(2, degree + 1):
            ratio = js[n - 2] * (planet.semimajor_ft / r_ft) ** n
            du_dr = du_dr + (n + 1) * ratio * _SEED001_P[n](s, c)
            du_dphi = du_dphi - ratio * _SEED001_DP_DPHI[n](s, c)
    mu_r2 = planet.gm_ft3_s2 / r_ft**2
    return -mu_r2 * du_dr, mu_r2 * du_dphi


# Miele, Zhao and Lee (seed 002) eqs. (38b-d) and (39b-d) as polynomials in
# sin(phi): G_n, and F_n / cos(phi).
_MIELE_G = {2: (3 / 2, 0, -9 / 2), 3: (0, 6, 0, -10), 4: (-15 / 8, 0, 150 / 8, 0, -175 / 8)}
_MIELE_F_OVER_COS = {2: (0, 3), 3: (-3 / 2, 0, 15 / 2), 4: (0, -15 / 2, 0, 35 / 2)}


def gravity_miele(r_ft, lat_gc_rad, planet: Planet, model: str):
    """Miele's radial (g, toward the centre) and latitudinal (f, along j_h,
    i.e. SOUTHWARD) gravity components, ft/s^2.  Seed 002 eqs. (38)-(39)."""
    degree = _degree_le4(model)
    r_ft = np.asarray(r_ft, dtype=float)
    s, c = np.sin(lat_gc_rad), np.cos(lat_gc_rad)
    g_bracket = np.ones_like(r_ft)
    f_bracket = np.zeros_like(r_ft)
    if degree >= 2:
        js = planet.zonal(degree)
        for n in range(2, degree + 1):
            ratio = js[n - 2] * (planet.semimajor_ft / r_ft) ** n
            g_bracket = g_bracket + ratio * _horner(_MIELE_G[n], s)
            f_bracket = f_bracket + ratio * c * _horner(_MIELE_F_OVER_COS[n], s)
    mu_r2 = planet.gm_ft3_s2 / r_ft**2
    return mu_r2 * g_bracket, mu_r2 * f_bracket
