"""From the case's initial conditions (geodetic position, Euler angles
relative to geodetic NED, Earth-relative velocity, body rates relative to
ECI or ECEF) to the TP's states, and from the TP's states back to the
quantities the trajectories report."""

from __future__ import annotations

import math

import numpy as np

from harness.models import geodesy, rotations
from harness.afrc import state as S
from harness.afrc.derivc import Params, derivc
from harness.models.planet import Planet


def initial_state(
    lat_gd_rad: float,
    lon_rad: float,
    alt_gd_ft: float,
    euler_ned_rad: tuple[float, float, float],
    velocity_frame: str,
    v_earth_fps: tuple[float, float, float],
    rates_frame: str,
    rates_rad_s: tuple[float, float, float],
    planet: Planet,
    p: Params,
) -> np.ndarray:
    """The TP state at t = 0 (`planet` and `p` describe the same planet)."""
    # position: geodetic -> ECEF -> R, lambda, theta
    r_ecef = geodesy.geodetic_to_ecef(lat_gd_rad, lon_rad, alt_gd_ft, planet)
    r_ft, lat_gc, lon = (float(v) for v in geodesy.geocentric(r_ecef))
    # attitude: q_lv2b from T_lv2b = T_ned2b T_ned2lv^T
    T_ned2b = rotations.dcm_from_euler(*euler_ned_rad)
    T_ned2lv = rotations.T_ned2lv(lat_gd_rad, lat_gc)
    T_lv2b = T_ned2b @ T_ned2lv.T
    q_lv2b = rotations.quat_from_dcm(T_lv2b)
    # velocity: Earth-relative -> lv, plus the Earth's rotation (inverse of eq. (14))
    v = np.asarray(v_earth_fps, dtype=float)
    v_ned = T_ned2b.T @ v if velocity_frame == "body" else v
    u_lv, v_lv, w_lv = T_ned2lv @ v_ned
    v_lv += r_ft * math.cos(lat_gc) * p.omega_rad_s
    u_h = math.hypot(u_lv, v_lv)
    psi_h = math.atan2(v_lv, u_lv)  # eqs. (10)-(11)
    # body rates relative to inertial space
    w = np.asarray(rates_rad_s, dtype=float)
    if rates_frame == "ecef":
        w = w + T_lv2b @ np.array([p.omega_rad_s * math.cos(lat_gc), 0.0, -p.omega_rad_s * math.sin(lat_gc)])  # eq. (175)
    x = np.zeros(S.N_STATES)
    x[S.RATES] = w
    x[S.RUH] = r_ft * u_h
    x[S.PSIH] = psi_h
    x[S.WH] = w_lv
    x[S.QUAT] = q_lv2b
    x[S.DR] = r_ft - p.semimajor_ft
    x[S.LAT] = lat_gc
    x[S.LON] = lon
    return x


_NO_LOADS = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


def physical_state(x: np.ndarray, p: Params, c=None) -> dict:
    """The state in the common frames of harness.compare.trajectory.rows: ECEF
    position, inertial velocity (ECI axes), Earth-relative velocity (ECEF
    axes), ECEF->body matrix, inertial body rates, gravitation (ECEF), Earth
    angle and air data (`c`: p.constants(), when the caller has them).  The
    forces and moments are the trajectory's to evaluate (at the air data:
    harness.engines.common.Outputs); none of these depends on them."""
    out: dict = {}
    derivc(x.tolist(), p, out, c, _NO_LOADS)
    r_ft, lat_gc, lon = out["r_ft"], x[S.LAT], x[S.LON]
    T_ecef2lv = rotations.T_ecef2lv(lat_gc, lon)
    r_ecef = T_ecef2lv.T @ np.array([0.0, 0.0, -r_ft])  # eq. (114): R along -down
    u_lv, v_lv, w_lv = out["v_lv_fps"]
    earth_angle = p.omega_rad_s * x[S.T]  # the i-frame is the e-frame at t = 0
    v_inertial_ecef = T_ecef2lv.T @ np.array([u_lv, v_lv, w_lv])
    v_earth_ecef = T_ecef2lv.T @ np.array([u_lv, v_lv - r_ft * math.cos(lat_gc) * p.omega_rad_s, w_lv])  # eq. (14)
    return {
        "t_s": float(x[S.T]),
        "r_ecef_ft": r_ecef,
        "v_eci_fps": rotations.T_eci2ecef(earth_angle).T @ v_inertial_ecef,
        "v_ecef_rel_fps": v_earth_ecef,
        "T_ecef2b": rotations.dcm_from_quat(x[S.QUAT]) @ T_ecef2lv,
        "w_ib_b_rad_s": x[S.RATES].copy(),
        "g_ecef_ftps2": T_ecef2lv.T @ np.array(out["g_lv_ftps2"]),
        "earth_angle_rad": earth_angle,
        "air": out["air"],
        "h_dot_fps": out["h_dot_fps"],
        "euler_rates_lv_rad_s": euler_rates(x[S.QUAT], out["rates_lv_rad_s"]),
    }


def euler_rates(q_lv2b, rates_lv_rad_s):
    """(phi-dot, theta-dot, psi-dot) of the Euler angles relative to the lv-frame
    from the body rates relative to it.  TP eqs. (179)-(181); singular at
    theta = +-90 deg."""
    phi, theta, _ = rotations.euler_from_quat(q_lv2b)
    p_lv, q_lv, r_lv = rates_lv_rad_s
    theta_dot = q_lv * math.cos(phi) - r_lv * math.sin(phi)  # eq. (179)
    psi_dot = (r_lv * math.cos(phi) + q_lv * math.sin(phi)) / math.cos(theta)  # eq. (180)
    phi_dot = p_lv + psi_dot * math.sin(theta)  # eq. (181)
    return phi_dot, theta_dot, psi_dot
