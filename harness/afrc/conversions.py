"""From the case's initial conditions (geodetic position, Euler angles
relative to geodetic NED, Earth-relative velocity, body rates relative to
ECI or ECEF) to the TP's states, and from the TP's states back to the
quantities the trajectories report."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from harness.models import geodesy, rotations
from harness.afrc import state as S
from harness.afrc.derivc import Constants, Params, airmass, h_dot, rates
from harness.jit import njit
from harness.models.air_data import N_AIR, AirData
from harness.models.planet import Planet
from harness.models.rotations import euler_from_quat_scalar, local_level_scalar, mat_t_vec, rot_z_scalar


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
    if rates_frame == "ned":  # relative to the moving geodetic NED frame: add its rate relative to the Earth
        w = w + T_ned2b @ geodesy.ned_rate_ecef_rad_s(lat_gd_rad, alt_gd_ft, v_ned, planet)
    if rates_frame in ("ecef", "ned"):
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


class PhysicalStates(NamedTuple):
    """`physical_states` of n TP states, each stacked along a first axis of n."""

    r_ecef_ft: np.ndarray  # (n, 3)
    v_eci_fps: np.ndarray  # (n, 3), inertial velocity in ECI axes
    v_ecef_rel_fps: np.ndarray  # (n, 3), Earth-relative velocity in ECEF axes
    T_ecef2b: np.ndarray  # (n, 3, 3)
    g_ecef_ftps2: np.ndarray  # (n, 3), gravitation
    earth_angle_rad: np.ndarray  # (n,)
    air: np.ndarray  # (n, the fields of AirData)
    h_dot_fps: np.ndarray  # (n,), eq. (182)
    euler_rates_lv_rad_s: np.ndarray  # (n, 3): phi-dot, theta-dot, psi-dot relative to the lv-frame


def physical_states(X: np.ndarray, c: Constants) -> PhysicalStates:
    """The TP states X (n, harness.afrc.state) in the common frames of
    harness.compare.trajectory.rows (the body rates and time are X's own
    columns).  The forces and moments are the trajectory's to evaluate at
    the air data (harness.vehicle.tape.loads_at); none of these depends on
    them.  Compiled (_physical_states) because a sweep's run spent 0.1 s
    here in Python for NESC case 9's 301 states, more than its flight."""
    r_ecef, v_eci, v_rel, T_lv2b, T_ecef2lv, g_ecef, earth_angle, air, hdot, euler_dot = _physical_states(np.asarray(X, dtype=float), c)
    # [D] (lv -> body) times ECEF -> lv by numpy's matmul, as it always was,
    # so that the trajectories stay bit for bit: the BLAS kernel rounds
    # otherwise than three products summed in order (and by processor:
    # tests/test_afrc_compiled.py's history)
    return PhysicalStates(r_ecef, v_eci, v_rel, T_lv2b @ T_ecef2lv, g_ecef, earth_angle, air, hdot, euler_dot)


@njit
def _physical_states(X, c: Constants):
    """`physical_states`, a row at a time, with T_ecef2b as its two factors."""
    n = X.shape[0]
    r_ecef, v_eci, v_rel, g_ecef = np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 3))
    T_lv2b, T_ecef2lv, earth_angle, air, hdot, euler_dot = np.empty((n, 3, 3)), np.empty((n, 3, 3)), np.empty(n), np.empty((n, N_AIR)), np.empty(n), np.empty((n, 3))
    for i in range(n):
        x = X[i]
        a, geometry = airmass(x, c)
        xdot, (g_north, g_down, _a_xh, _a_yh, _a_zh, p_lv, q_lv, r_lv) = rates(x, c, geometry, _NO_LOADS)
        r_ft, u_lv, v_lv, w_lv, D = geometry[0], geometry[7], geometry[8], geometry[9], geometry[10]
        cl = math.cos(x[S.LAT])
        L = local_level_scalar(x[S.LAT], x[S.LON])  # ECEF -> lv, eq. (103)
        r = mat_t_vec(L, (0.0, 0.0, -r_ft))  # eq. (114): R along -down
        v_inertial = mat_t_vec(L, (u_lv, v_lv, w_lv))
        v_earth = mat_t_vec(L, (u_lv, v_lv - r_ft * cl * c.omega_rad_s, w_lv))  # eq. (14)
        angle = c.omega_rad_s * x[S.T]  # the i-frame is the e-frame at t = 0
        v_i = mat_t_vec(rot_z_scalar(angle), v_inertial)  # ECI <- ECEF, Rz(angle)^T
        g = mat_t_vec(L, (g_north, 0.0, g_down))
        for j in range(3):
            r_ecef[i, j], v_eci[i, j], v_rel[i, j], g_ecef[i, j] = r[j], v_i[j], v_earth[j], g[j]
            for k in range(3):
                T_lv2b[i, j, k], T_ecef2lv[i, j, k] = D[j][k], L[j][k]
        for k in range(N_AIR):
            air[i, k] = a[k]
        earth_angle[i] = angle
        hdot[i] = h_dot(xdot[S.DR], geometry, c)
        # TP eqs. (179)-(181): the Euler-angle rates relative to the lv-frame; singular at theta = +-90 deg
        phi, theta, _psi = euler_from_quat_scalar(x[S.E0], x[S.E1], x[S.E2], x[S.E3])
        theta_dot = q_lv * math.cos(phi) - r_lv * math.sin(phi)  # eq. (179)
        psi_dot = (r_lv * math.cos(phi) + q_lv * math.sin(phi)) / math.cos(theta)  # eq. (180)
        euler_dot[i, 0], euler_dot[i, 1], euler_dot[i, 2] = p_lv + psi_dot * math.sin(theta), theta_dot, psi_dot  # eq. (181)
    return r_ecef, v_eci, v_rel, T_lv2b, T_ecef2lv, g_ecef, earth_angle, air, hdot, euler_dot


def physical_state(x: np.ndarray, p: Params) -> dict:
    """`physical_states` of one state, as a dict of its fields, with its
    time, body rates and air data (an AirData) beside them."""
    one = physical_states(np.asarray(x, dtype=float)[None, :], p.constants())
    out = {name: value[0] for name, value in one._asdict().items()}
    out.update(t_s=float(x[S.T]), w_ib_b_rad_s=np.array(x[S.RATES], dtype=float), air=AirData(*out["air"]))
    return out
