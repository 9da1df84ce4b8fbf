"""Entry utilities: seed 001 ("Load Factors" to "UTILITY TRANSFORMATIONS")
and seed 002 section 9 (Miele, Zhao and Lee 1989), as pure functions.
Downrange and crossrange are in harness.models.ground_track.

Angles in rad; forces in any one unit (lbf here); speeds ft/s.  The flight
azimuth psi is clockwise from north (seed 001); Miele's heading chi is from
east toward SOUTH (seed 002 eqs. (5a), (40)), so cos chi = sin psi and
sin chi = -cos psi: chi = psi - pi/2 (`miele_heading`).

Typos and conventions found in the seeds (each pinned by tests/test_entry.py
against an independent calculation):
* seed 001 "Axial and Normal Coefficients": C_A = -C_L sin a + C_D cos a - T
  subtracts a force from coefficients.  Thrust is not part of the
  aerodynamic coefficients: C_A = -C_L sin a + C_D cos a (the inverse of the
  seed's own C_L, C_D formulas, which are right).
* seed 001 "Maximum Lift-to-Drag Ratio" writes E* = dE/dC_L = ... = 0: that
  is the condition for E*, not E*; C_L*, C_D* and E* that follow are right.
* seed 001 ADBARV: beta = acos(r.v / |r.v|) is +-1 always; the conjugate
  flight-path angle is acos(r.v / (|r| |v|)).  Computed here as
  atan2(|r x v|, r.v), exact near 0 and pi where acos loses digits.
* seed 001 ADBARV -> ECI: v_z = v (cos A cos d sin b + cos b cos d); the
  radial part of v_z is v cos b sin d (the z component of r_hat).
* seed 001 inertial flight-path angle and azimuth use cos psi where the
  east component, sin psi, belongs (they are written for an azimuth
  measured from east); the inertial azimuth is also given by its cosine
  alone, which cannot tell east from west.  Here: the horizontal inertial
  components (north v cos g cos psi, east v cos g sin psi + omega r cos d),
  as in Miele eqs. (70)-(71) (whose forms are right), with atan2.
"""

from __future__ import annotations

import math

import numpy as np

# seed 001 "Chapman's Stagnation Point Heat Rate Equation": 17,600 BTU/ft^2/s
# for a 1 ft nose at circular speed through sea-level air.
CHAPMAN_BTU_FT2_S = 17600.0
CHAPMAN_SPEED_EXPONENT = 3.15


def miele_heading(psi_rad):
    """Miele's heading chi (from east toward south) of the azimuth psi."""
    return np.asarray(psi_rad) - 0.5 * math.pi


def load_factors(lift, drag, thrust, alpha_rad, weight):
    """(total, axial, normal) load factors, seed 001 "Load Factors": total in
    wind axes, axial (positive aft) and normal (positive up) in body axes,
    the thrust along the body x axis."""
    sa, ca = np.sin(alpha_rad), np.cos(alpha_rad)
    total = np.hypot(lift + thrust * sa, drag - thrust * ca) / weight
    axial = (-lift * sa + drag * ca - thrust) / weight
    normal = (lift * ca + drag * sa) / weight
    return total, axial, normal


def load_factors_body(force_body, weight):
    """(total, axial, normal) from the aerodynamic-plus-thrust force in body
    axes (x forward, z down): |F|/W, -F_x/W, -F_z/W -- what load_factors is
    once L, D and T are resolved on the body axes."""
    f = np.asarray(force_body, dtype=float)
    return np.linalg.norm(f, axis=-1) / weight, -f[..., 0] / weight, -f[..., 2] / weight


def axial_normal(cl, cd, alpha_rad):
    """(C_A, C_N) from (C_L, C_D): seed 001 "Axial and Normal Coefficients"
    without its '- T' (module docstring)."""
    sa, ca = np.sin(alpha_rad), np.cos(alpha_rad)
    return -cl * sa + cd * ca, cl * ca + cd * sa


def lift_drag(ca_coef, cn_coef, alpha_rad):
    """(C_L, C_D) from (C_A, C_N): seed 001 "Lift and Drag Coefficients"."""
    sa, ca = np.sin(alpha_rad), np.cos(alpha_rad)
    return -ca_coef * sa + cn_coef * ca, ca_coef * ca + cn_coef * sa


def drag_polar(cl, cd0, k, n=2.0):
    """C_D = C_D0 + k |C_L|^n, seed 001 "General Form of Drag Polar"."""
    return cd0 + k * np.abs(cl) ** n


def max_lift_to_drag(cd0, k, n=2.0):
    """(E*, C_L*, C_D*) of the polar C_D0 + k C_L^n, seed 001 "Maximum
    Lift-to-Drag Ratio": C_L* = (C_D0 / (k (n - 1)))^(1/n),
    C_D* = n C_D0 / (n - 1), E* = (n-1)^((n-1)/n) / (n (k C_D0^(n-1))^(1/n))."""
    if n <= 1.0 or cd0 <= 0.0 or k <= 0.0:
        raise ValueError(f"the polar needs n > 1, C_D0 > 0 and k > 0 for a maximum L/D (n={n}, C_D0={cd0}, k={k})")
    cl_star = (cd0 / (k * (n - 1.0))) ** (1.0 / n)
    cd_star = n * cd0 / (n - 1.0)
    e_star = (n - 1.0) ** ((n - 1.0) / n) / (n * (k * cd0 ** (n - 1.0)) ** (1.0 / n))
    return e_star, cl_star, cd_star


def steady_flight(drag, weight, gamma_rad, alpha_rad):
    """(thrust, lift) that hold the flight path: seed 001 "Steady-State
    Flight Conditions", T cos a - D - W sin g = 0 and T sin a + L - W cos g = 0,
    solved for T and L."""
    thrust = (drag + weight * np.sin(gamma_rad)) / np.cos(alpha_rad)
    return thrust, weight * np.cos(gamma_rad) - thrust * np.sin(alpha_rad)


def chapman_heat_rate(v_rel_fps, rho_slug_ft3, nose_radius_ft, rho0_slug_ft3, gm_ft3_s2, radius_ft):
    """Stagnation-point heat rate, BTU/(ft^2 s): seed 001 "Chapman's
    Stagnation Point Heat Rate Equation",
    q = 17600 / sqrt(R_N) (v / v_0)^3.15 sqrt(rho / rho_0), v_0 = sqrt(mu / r_e)."""
    v0 = math.sqrt(gm_ft3_s2 / radius_ft)
    v = np.abs(np.asarray(v_rel_fps, dtype=float))
    return CHAPMAN_BTU_FT2_S / math.sqrt(nose_radius_ft) * (v / v0) ** CHAPMAN_SPEED_EXPONENT * np.sqrt(np.asarray(rho_slug_ft3) / rho0_slug_ft3)


def eci_to_adbarv(r_eci, v_eci):
    """(alpha right ascension, delta declination, beta conjugate flight-path
    angle, A azimuth, r, v) of an ECI state: seed 001 "Conversion of ECI
    state vector to spherical (ADBARV) coordinates", beta corrected (module
    docstring)."""
    r_eci, v_eci = np.asarray(r_eci, dtype=float), np.asarray(v_eci, dtype=float)
    rx, ry, rz = r_eci[..., 0], r_eci[..., 1], r_eci[..., 2]
    vx, vy, vz = v_eci[..., 0], v_eci[..., 1], v_eci[..., 2]
    r = np.linalg.norm(r_eci, axis=-1)
    v = np.linalg.norm(v_eci, axis=-1)
    alpha = np.arctan2(ry, rx)
    delta = np.arctan2(rz, np.hypot(rx, ry))
    beta = np.arctan2(np.linalg.norm(np.cross(r_eci, v_eci), axis=-1), np.einsum("...i,...i->...", r_eci, v_eci))
    azimuth = np.arctan2(r * (rx * vy - ry * vx), ry * (ry * vz - rz * vy) - rx * (rz * vx - rx * vz))
    return alpha, delta, beta, azimuth, r, v


def adbarv_to_eci(alpha, delta, beta, azimuth, r, v):
    """(r_eci, v_eci) from ADBARV: seed 001 "Conversion of spherical (ADBARV)
    coordinates to ECI state vector", v_z corrected (module docstring)."""
    ca, sa = np.cos(alpha), np.sin(alpha)
    cd, sd = np.cos(delta), np.sin(delta)
    cb, sb = np.cos(beta), np.sin(beta)
    cA, sA = np.cos(azimuth), np.sin(azimuth)
    r_eci = np.stack([r * cd * ca, r * cd * sa, r * sd], axis=-1)
    meridian = -cA * sb * sd + cb * cd
    v_eci = np.stack([v * (ca * meridian - sA * sb * sa), v * (sa * meridian + sA * sb * ca), v * (cA * cd * sb + cb * sd)], axis=-1)
    return r_eci, v_eci


def inertial_from_relative(v_fps, gamma_rad, psi_rad, r_ft, lat_gc_rad, omega_rad_s):
    """(V_i, gamma_i, psi_i): inertial speed, flight-path angle and azimuth
    from the Earth-relative ones, seed 001 "The inertial speed ...": its v_i,
    and its gamma_i and psi_i with sin psi for cos psi and atan2 for the
    bare cosine (module docstring).  The horizontal inertial velocity is the
    relative one plus omega r cos(lat) toward east."""
    north = v_fps * np.cos(gamma_rad) * np.cos(psi_rad)
    east = v_fps * np.cos(gamma_rad) * np.sin(psi_rad) + omega_rad_s * r_ft * np.cos(lat_gc_rad)
    up = v_fps * np.sin(gamma_rad)
    horizontal = np.hypot(north, east)
    return np.hypot(horizontal, up), np.arctan2(up, horizontal), np.arctan2(east, north)


def miele_inertial(v_fps, gamma_rad, chi_rad, r_ft, lat_rad, omega_rad_s):
    """(V_i, gamma_i, chi_i) from the Earth-relative (V, gamma, chi): Miele
    eqs. (71a)-(71c), the tangents taken with atan2.  Eqs. (72), the inverse,
    are the same expressions with -omega: `miele_inertial(V_i, gamma_i,
    chi_i, r, phi, -omega)` gives (V, gamma, chi)."""
    wr = omega_rad_s * r_ft * np.cos(lat_rad)
    vc = v_fps * np.cos(gamma_rad)
    horizontal2 = vc * vc + 2.0 * wr * vc * np.cos(chi_rad) + wr * wr
    v_i = np.sqrt(v_fps * v_fps + 2.0 * wr * vc * np.cos(chi_rad) + wr * wr)  # eq. (71a)
    gamma_i = np.arctan2(v_fps * np.sin(gamma_rad), np.sqrt(horizontal2))  # eq. (71b)
    chi_i = np.arctan2(vc * np.sin(chi_rad), vc * np.cos(chi_rad) + wr)  # eq. (71c)
    return v_i, gamma_i, chi_i
