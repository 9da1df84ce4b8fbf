"""Steady, level flight over the ellipsoid: the three accelerations a level
trim makes zero (harness.trim solves them; the t = 0 identity check holds
JSBSim to them, harness.compare.identity).

  dV/dt      = v . a / V                                 (speed)
  d(v_D)/dt  = a_D - v_N^2 / (M + h) - v_E^2 / (N + h)   (vertical speed over the ellipsoid)
  dq/dt                                                  (pitch acceleration, inertial)

with v the Earth-relative velocity and a its rate in the Earth-fixed frame,
both in geodetic NED axes, and M, N the radii of curvature
(harness.models.geodesy.radii_of_curvature_ft).  v_D = v . d with d the
down direction; d turns as the vehicle moves over the ellipsoid, at
v_N / (M + h) about east and v_E / (N + h) about north, so
v . dd/dt = -(v_N^2 / (M + h) + v_E^2 / (N + h)): level flight over the
curved Earth accelerates downward at about V^2 / R.
"""

from __future__ import annotations

import math

import numpy as np

from harness.models.geodesy import radii_of_curvature_ft
from harness.models.planet import Planet

# (name, unit) of each residual, in `level_residuals`' order
LEVEL_RESIDUALS = (("speed_rate", "ft/s^2"), ("vertical_speed_rate", "ft/s^2"), ("pitch_acceleration", "rad/s^2"))
# What a trimmed start may leave: the identity check's 1e-9 relative on the
# forces and moments, on accelerations of order g (32 ft/s^2) and, for the
# pitch, of order W b / Iyy (the F-16: 20,500 lbf x 30 ft / 55,814 slug ft^2
# = 11 rad/s^2): 3e-8 ft/s^2 and 1e-8 rad/s^2, rounded up.
LEVEL_LIMITS = (1e-7, 1e-7, 1e-8)


def level_residuals(v_ned_fps, a_ned_fps2, q_dot_rad_s2: float, lat_gd_rad: float, alt_gd_ft: float, planet: Planet) -> np.ndarray:
    """(dV/dt ft/s^2, d(v_D)/dt ft/s^2, dq/dt rad/s^2)."""
    v, a = np.asarray(v_ned_fps, dtype=float), np.asarray(a_ned_fps2, dtype=float)
    m, n = radii_of_curvature_ft(lat_gd_rad, planet)
    return np.array([float(v @ a) / math.sqrt(float(v @ v)),
                     float(a[2] - v[0] ** 2 / (m + alt_gd_ft) - v[1] ** 2 / (n + alt_gd_ft)),
                     float(q_dot_rad_s2)])


def level_residuals_body(T_ned2b, uvw_fps, uvw_dot_fps2, pqr_eb_rad_s, q_dot_rad_s2: float, lat_gd_rad: float, alt_gd_ft: float,
                         planet: Planet) -> np.ndarray:
    """The same from body-axis quantities as JSBSim keeps them: the
    Earth-relative body velocity, its body-frame derivative (vUVWdot) and
    the body rate relative to the Earth; the Earth-frame derivative is
    vUVWdot + w_eb x v (the transport theorem)."""
    T = np.asarray(T_ned2b, dtype=float)
    v_b = np.asarray(uvw_fps, dtype=float)
    a_b = np.asarray(uvw_dot_fps2, dtype=float) + np.cross(np.asarray(pqr_eb_rad_s, dtype=float), v_b)
    return level_residuals(T.T @ v_b, T.T @ a_b, q_dot_rad_s2, lat_gd_rad, alt_gd_ft, planet)
