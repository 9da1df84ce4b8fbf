"""The reference engine's equations of motion, on floats, compiled
(harness.jit): Newton's and Euler's equations in an inertial frame, which
share none of the AFRC engine's equations of motion (the TP's DERIVC).

  y[0:3]   r_eci_ft    position, ECI (= ECEF at t = 0)
  y[3:6]   v_eci_fps   inertial velocity, ECI axes
  y[6:10]  q_eci2b     body attitude relative to ECI, scalar first
  y[10:13] w_ib_b      body rate relative to ECI, body axes, rad/s

  r' = v;  v' = T_b2eci F/m + T_ecef2eci g_ecef(r_ecef);
  q' = 1/2 q (x) [0, w] (TP eq. (64));  I w' = M - w x I w.

A point mass (a case's [point_mass]) has y[0:6] alone, its attitude the
one the case prescribes relative to the air-relative velocity.

The derivative is cut where the forces enter, as DERIVC is: `frames` gives
the air data the vehicle sees (harness.models.air_data.AirData's fields in
order) and the state's frames, `derivative` the state's derivative from the
forces and moments.  `kernel(forces)` joins them around a compiled force
function (the vehicle tape), so scipy's DOP853 calls one compiled function
an evaluation; harness.engines.reference joins them around a Python force
model for its output rows and for the tests' force functions.  A 3x3
matrix is a tuple of its rows.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import NamedTuple

import numpy as np

from harness.case import PointMass
from harness.jit import njit, shared
from harness.models.atmosphere import us1976
from harness.models.attitude import euler_321_wrapped
from harness.models.geodesy import local_radius_ft, tp_geodetic_scalar
from harness.models.gravity import gravity_ecef_jsbsim_xyz, gravity_ecef_xyz, zonal_for
from harness.models.planet import Planet
from harness.models.rotations import dcm_from_quat_scalar, local_level_scalar, mat_t_vec, mat_vec, rot_z_scalar
from harness.models.units import RAD_PER_DEG
from harness.vehicle.frames import cross
from harness.vehicle.tape import one_schedule_at, schedule_array


class Constants(NamedTuple):
    """What the equations read for one case (arrays and floats, as numba takes them)."""

    omega_rad_s: float  # the planet's rotation
    semimajor_ft: float
    semiminor_ft: float
    gm_ft3_s2: float
    gravity_jsbsim: int  # 1: JSBSim's J2 formula (gravity_ecef_jsbsim_xyz) with j2_jsbsim
    zonal: np.ndarray  # (J2 + dJ2, J3, ...) of the TP's series; empty for a point mass
    j2_jsbsim: float
    mass_slug: float
    inertia_slug_ft2: np.ndarray  # (3, 3), the tensor
    inertia_inverse: np.ndarray  # (3, 3), its inverse
    wind_ned_fps: tuple  # steady wind, geodetic NED
    wind_shear_ned_per_s: tuple  # d(wind)/d(alt_gd), (ft/s)/ft
    point_mass: int  # 1: y is y[0:6], the attitude prescribed
    alpha_rad: float  # a point mass's angle of attack
    bank_deg: np.ndarray  # a point mass's bank schedule (harness.vehicle.tape.schedule_array)
    bank_step: int  # 1: the bank is held between breakpoints, 0: linear
    attitude_air: int = 0  # 1: the air data carry the attitude and place (a closed-loop vehicle reads them)


def constants(planet: Planet, gravity_model: str, mass_slug: float, inertia_slug_ft2, wind_ned_fps, wind_shear_ned_per_s,
              point_mass: PointMass | None = None, attitude_air: bool = False) -> Constants:
    """The constants of a vehicle on a planet.  gravity_model: one of
    harness.models.gravity.MODELS ("jsbsim": JSBSim's J2 formula)."""
    J = np.array(inertia_slug_ft2, dtype=float)
    jsbsim = gravity_model == "jsbsim"
    bank_deg, bank_step = schedule_array(point_mass.bank_deg if point_mass is not None else None)
    return Constants(
        float(planet.rotation_rad_s), float(planet.semimajor_ft), float(planet.semiminor_ft), float(planet.gm_ft3_s2),
        int(jsbsim), np.array(() if jsbsim else zonal_for(planet, gravity_model), dtype=float),
        float(planet.j[0] + planet.dj2) if jsbsim else 0.0,
        float(mass_slug), J, np.linalg.inv(J),
        tuple(float(w) for w in wind_ned_fps), tuple(float(s) for s in wind_shear_ned_per_s),
        int(point_mass is not None), float(point_mass.alpha_rad) if point_mass is not None else 0.0,
        bank_deg, bank_step, int(attitude_air),
    )


# -- 3x3 matrices as tuples of rows --------------------------------------

@shared
def _mm(A, B):
    """A B."""
    return (mat_t_vec(B, A[0]), mat_t_vec(B, A[1]), mat_t_vec(B, A[2]))


@shared
def _mmt(A, B):
    """A B^T."""
    return (mat_vec(B, A[0]), mat_vec(B, A[1]), mat_vec(B, A[2]))


@shared
def _rot_x(angle):
    """Frame rotation about x (harness.models.rotations.rot_x)."""
    c, s = math.cos(angle), math.sin(angle)
    return ((1.0, 0.0, 0.0), (0.0, c, s), (0.0, -s, c))


@shared
def _rot_y(angle):
    """Frame rotation about y (harness.models.rotations.rot_y)."""
    c, s = math.cos(angle), math.sin(angle)
    return ((c, 0.0, -s), (0.0, 1.0, 0.0), (s, 0.0, c))


# -- the equations ---------------------------------------------------------

@njit
def frames(t, y, c: Constants):
    """At (t, y): (air, r_ecef_ft, v_ecef_rel_fps, T_eci2ecef, T_ecef2b,
    T_eci2b, w_ib_b_rad_s), `air` the fields of AirData in order; a point
    mass's body rates are NaN (it has none)."""
    T_eci2ecef = rot_z_scalar(c.omega_rad_s * t)
    r_eci = (y[0], y[1], y[2])
    omega_x_r = cross((0.0, 0.0, c.omega_rad_s), r_eci)
    r_ecef = mat_vec(T_eci2ecef, r_eci)
    v_rel_ecef = mat_vec(T_eci2ecef, (y[3] - omega_x_r[0], y[4] - omega_x_r[1], y[5] - omega_x_r[2]))  # v_eci - omega x r
    x, yy, z = r_ecef
    w_ft = math.hypot(x, yy)
    r_ft, lat_gc, lon = math.sqrt(w_ft * w_ft + z * z), math.atan2(z, w_ft), math.atan2(yy, x)
    h_ft = r_ft - local_radius_ft(lat_gc, c.semimajor_ft, c.semiminor_ft)  # TP eqs. (6), (8)
    wind_ecef = (0.0, 0.0, 0.0)
    wn, we, wd = c.wind_ned_fps
    sn, se, sd = c.wind_shear_ned_per_s
    if not wn == we == wd == sn == se == sd == 0.0:
        lat_gd, alt_gd, _ = tp_geodetic_scalar(r_ft, lat_gc, c.semimajor_ft, c.semiminor_ft)
        wind_ecef = mat_t_vec(local_level_scalar(lat_gd, lon), (wn + sn * alt_gd, we + se * alt_gd, wd + sd * alt_gd))
    v_air_ecef = (v_rel_ecef[0] - wind_ecef[0], v_rel_ecef[1] - wind_ecef[1], v_rel_ecef[2] - wind_ecef[2])
    if c.point_mass:
        # The prescribed attitude (harness.engines.common.T_lv2b_point_mass):
        # the air-relative velocity's azimuth psi and flight-path angle gamma
        # (seed 001), then the bank about it and the angle of attack.
        T_ecef2lv = local_level_scalar(lat_gc, lon)
        vn, ve, vd = mat_vec(T_ecef2lv, v_air_ecef)
        horizontal = math.hypot(vn, ve)
        gamma, psi = math.atan2(-vd, horizontal), math.atan2(ve, vn)
        bank = one_schedule_at(t, c.bank_deg, c.bank_step) * RAD_PER_DEG
        T_lv2b = _mm(_rot_y(c.alpha_rad), _mm(_rot_x(bank), _mm(_rot_y(gamma), rot_z_scalar(psi))))
        T_ecef2b = _mm(T_lv2b, T_ecef2lv)
        T_eci2b = _mm(T_ecef2b, T_eci2ecef)
        w_ib_b = (math.nan, math.nan, math.nan)
        w_aero = (0.0, 0.0, 0.0)  # a point mass does not rotate relative to the air
    else:
        norm = math.sqrt(y[6] * y[6] + y[7] * y[7] + y[8] * y[8] + y[9] * y[9])
        T_eci2b = dcm_from_quat_scalar(y[6] / norm, y[7] / norm, y[8] / norm, y[9] / norm)
        T_ecef2b = _mmt(T_eci2b, T_eci2ecef)
        w_ib_b = (y[10], y[11], y[12])
        earth_b = mat_vec(T_eci2b, (0.0, 0.0, c.omega_rad_s))
        w_aero = (w_ib_b[0] - earth_b[0], w_ib_b[1] - earth_b[1], w_ib_b[2] - earth_b[2])  # the air mass turns with the Earth
    u, v, wz = mat_vec(T_ecef2b, v_air_ecef)
    uw2 = u * u + wz * wz
    vt = math.sqrt(uw2 + v * v)
    temperature, pressure, rho, sound = us1976(h_ft)
    alpha = math.atan2(wz, u) if uw2 > 0.0 else 0.0  # TP eq. (19)
    beta = math.atan2(v, math.sqrt(uw2)) if vt > 0.0 else 0.0  # TP eq. (199)
    phi = theta = psi = lat_gd = alt_gd = math.nan
    if c.attitude_air and not c.point_mass:  # the attitude relative to the geodetic NED frame (harness.models.attitude)
        lat_gd, alt_gd, _ = tp_geodetic_scalar(r_ft, lat_gc, c.semimajor_ft, c.semiminor_ft)
        phi, theta, psi = euler_321_wrapped(_mmt(T_ecef2b, local_level_scalar(lat_gd, lon)))
    air = (t, 0.5 * rho * vt * vt, alpha, beta, vt, vt / sound, w_aero[0], w_aero[1], w_aero[2], rho, h_ft, temperature, pressure, sound,
           phi, theta, psi, lat_gd, lon if c.attitude_air else math.nan, alt_gd)
    return air, r_ecef, v_rel_ecef, T_eci2ecef, T_ecef2b, T_eci2b, w_ib_b


@njit
def derivative(y, c: Constants, state_frames, loads):
    """(y', g_ecef_ftps2) from the state, its `frames` and the force model's
    (Fx, Fy, Fz lbf, L, M, N ft lbf), body axes, about the CG."""
    _, r_ecef, _, T_eci2ecef, _, T_eci2b, w = state_frames
    fx, fy, fz, mx, my, mz = loads
    m = c.mass_slug
    if c.gravity_jsbsim:
        g_ecef = gravity_ecef_jsbsim_xyz(r_ecef[0], r_ecef[1], r_ecef[2], c.gm_ft3_s2, c.semimajor_ft, c.j2_jsbsim)
    else:
        g_ecef = gravity_ecef_xyz(r_ecef[0], r_ecef[1], r_ecef[2], c.gm_ft3_s2, c.semimajor_ft, c.zonal)
    f_eci = mat_t_vec(T_eci2b, (fx / m, fy / m, fz / m))
    g_eci = mat_t_vec(T_eci2ecef, g_ecef)
    ydot = np.empty(6 if c.point_mass else 13)
    for k in range(3):
        ydot[k] = y[3 + k]  # r' = v
        ydot[3 + k] = f_eci[k] + g_eci[k]  # Newton in an inertial frame
    if not c.point_mass:
        J, J_inv = c.inertia_slug_ft2, c.inertia_inverse
        Jw = mat_vec(((J[0, 0], J[0, 1], J[0, 2]), (J[1, 0], J[1, 1], J[1, 2]), (J[2, 0], J[2, 1], J[2, 2])), w)
        gyro = cross(w, Jw)
        w_dot = mat_vec(((J_inv[0, 0], J_inv[0, 1], J_inv[0, 2]), (J_inv[1, 0], J_inv[1, 1], J_inv[1, 2]), (J_inv[2, 0], J_inv[2, 1], J_inv[2, 2])),
                    (mx - gyro[0], my - gyro[1], mz - gyro[2]))  # Euler: I w' = M - w x I w
        norm = math.sqrt(y[6] * y[6] + y[7] * y[7] + y[8] * y[8] + y[9] * y[9])
        e0, e1, e2, e3 = y[6] / norm, y[7] / norm, y[8] / norm, y[9] / norm
        p, q, r = w
        ydot[6] = 0.5 * (-e1 * p - e2 * q - e3 * r)  # TP eq. (64)
        ydot[7] = 0.5 * (e0 * p - e3 * q + e2 * r)
        ydot[8] = 0.5 * (e3 * p + e0 * q - e1 * r)
        ydot[9] = 0.5 * (-e2 * p + e1 * q + e0 * r)
        for k in range(3):
            ydot[10 + k] = w_dot[k]
    return ydot, g_ecef


@lru_cache(maxsize=None)
def kernel(forces):
    """rhs(t, y, (constants, vehicle)) -> y', compiled around a jitted
    `forces(air, vehicle) -> (Fx, Fy, Fz, L, M, N)` (harness.vehicle.tape's),
    once per function (numba caches the machine code on disk)."""

    def rhs(t, y, model):
        c, vehicle = model
        state_frames = frames(t, y, c)
        return derivative(y, c, state_frames, forces(state_frames[0], vehicle))[0]

    return njit(rhs)
