"""DERIVC: the derivative of the AFRC state, NASA/TP-2016-218956 sections 4-11.

A pure kernel on floats, compiled with numba (harness.jit): the state is the
flat array of harness.afrc.state, the constants a `Constants`.  DERIVC is
cut where the forces enter: `airmass` gives the air data of eqs. (1)-(26)
that the vehicle's force model sees, `rates` the derivative from the forces
and moments.  `derivc` joins them around a Python force model (a `Params`
callable); harness.afrc.compiled joins them around the compiled vehicle.

TP typos met here (each pinned by tests/test_afrc.py):
* eq. (167) divides by (I_yy I_zz - I_xy^2); the inverse of the 2x2 matrix
  of eq. (166) has determinant I_yy I_zz - I_yz^2, as eq. (168) has it.
* eq. (174) writes the Earth-rate direction as i_e; it is the polar axis
  k_e, whose lv components are eq. (175) (cos lambda, 0, -sin lambda).
* eq. (176) writes v_lv for the unit vector i_lv.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from harness.models.atmosphere import us1976
from harness.models.attitude import euler_321_wrapped, wrap_pi
from harness.models.geodesy import tp_geodetic_scalar
from harness.models.gravity import gravity_lv_jsbsim, gravity_lv_kernel
from harness.models.rotations import dcm_from_quat_scalar, mat_t_vec, mat_vec
from harness.jit import njit
from harness.models.air_data import AirData, ForceFunction


class Params(NamedTuple):
    """Constants of one run.  Inertia as TP eq. (156): the tensor is
    [[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]]."""

    semimajor_ft: float  # R_earth
    semiminor_ft: float  # R_p
    gm_ft3_s2: float  # mu
    omega_rad_s: float  # Omega_earth
    zonal: tuple  # (J2 + dJ2, J3, ...) of the gravity model; () for point mass
    mass_slug: float
    ixx: float
    iyy: float
    izz: float
    ixy: float
    ixz: float
    iyz: float
    wind_ned_fps: tuple  # steady wind, geodetic NED
    wind_shear_ned_per_s: tuple  # d(wind)/d(alt_gd), (ft/s)/ft
    force_model: ForceFunction
    # The model switches of a case's [models] (harness.case.Models), as the
    # compiled kernel reads them; the defaults are the TP's.
    gravity_jsbsim: int = 0  # 1: JSBSim's J2 formula (gravity_lv_jsbsim), J2 alone
    atmosphere_geodetic: int = 0  # 1: the atmosphere at the geodetic height, not the TP's h
    wind_geocentric: int = 0  # 1: the NED wind taken as lv components (the TP's simplification)
    hold_dt_s: float = 0.0  # > 0: the force model sees the time of the last multiple of it (held inputs)
    attitude_air: int = 0  # 1: the air data carry the attitude and place (a closed-loop vehicle reads them)

    def constants(self) -> "Constants":
        """As the compiled kernel takes them: zonal a float array, the wind
        two 3-tuples of floats, no force model."""
        values = self._asdict()
        del values["force_model"]
        values["zonal"] = np.asarray(self.zonal, dtype=float)
        for key in ("wind_ned_fps", "wind_shear_ned_per_s"):
            values[key] = tuple(float(w) for w in values[key])
        return Constants(**values)


# `Params` without the force model: what the compiled kernel reads.
Constants = NamedTuple("Constants", [(f, Params.__annotations__[f]) for f in Params._fields if f != "force_model"])


@njit
def wind_lv(lat_gc: float, r_ft: float, c: Constants) -> tuple[float, float, float]:
    """The case's wind (geodetic NED, with its shear in geodetic height) in
    the lv-frame (X_w, Y_w, Z_w of eqs. (13)-(15)).  The two frames differ
    by a rotation about east by (lat_gd - lat_gc); the TP takes them as one.
    Zero wind costs nothing."""
    wn, we, wd = c.wind_ned_fps
    sn, se, sd = c.wind_shear_ned_per_s
    if wn == we == wd == sn == se == sd == 0.0:
        return 0.0, 0.0, 0.0
    lat_gd, alt_gd, _ = tp_geodetic_scalar(r_ft, lat_gc, c.semimajor_ft, c.semiminor_ft)
    wn, we, wd = wn + sn * alt_gd, we + se * alt_gd, wd + sd * alt_gd
    if c.wind_geocentric:
        return wn, we, wd
    delta = lat_gd - lat_gc
    cos_d, sin_d = math.cos(delta), math.sin(delta)
    # lv = R_y(delta) ned (harness.models.rotations.T_ned2lv)
    return cos_d * wn - sin_d * wd, we, sin_d * wn + cos_d * wd


@njit
def airmass(x, c: Constants):
    """TP section 5.1 for the state x: the air data (the fields of `AirData`,
    in order) and the geometry `rates` takes on from here (R, R_local,
    cos/sin lambda, U_h, cos/sin psi_h, u/v/w_lv, [D])."""
    t, pb, qb, rb, ruh, psih, wh = x[0], x[1], x[2], x[3], x[4], x[5], x[6]
    e0, e1, e2, e3, dr, lam = x[7], x[8], x[9], x[10], x[11], x[12]

    # -- Airmass parameters, TP section 5.1 ------------------------------
    r_ft = c.semimajor_ft + dr  # eq. (7)
    cos_lam, sin_lam = math.cos(lam), math.sin(lam)
    ratio2 = (c.semiminor_ft / c.semimajor_ft) ** 2
    r_local = c.semiminor_ft / math.sqrt(1.0 - (1.0 - ratio2) * cos_lam * cos_lam)  # eq. (6)
    h_ft = r_ft - r_local  # eq. (8)
    u_h = ruh / r_ft  # eq. (9)
    cos_psih, sin_psih = math.cos(psih), math.sin(psih)
    u_lv = u_h * cos_psih  # eq. (10)
    v_lv = u_h * sin_psih  # eq. (11)
    w_lv = wh  # eq. (12)
    xw, yw, zw = wind_lv(lam, r_ft, c)
    # eqs. (13)-(15): the atmosphere rotates with the Earth
    v_lv_ra = (u_lv - xw, v_lv - yw - r_ft * cos_lam * c.omega_rad_s, w_lv - zw)
    D = dcm_from_quat_scalar(e0, e1, e2, e3)  # [D], lv -> body, eq. (60)
    ub, vb, wb = mat_vec(D, v_lv_ra)  # eqs. (16)-(17), no gusts
    uw2 = ub * ub + wb * wb
    vt = math.sqrt(uw2 + vb * vb)  # eq. (18)
    alpha = math.atan2(wb, ub) if uw2 > 0.0 else 0.0  # eq. (19)
    beta = math.atan2(vb, math.sqrt(uw2)) if vt > 0.0 else 0.0  # eq. (199), the atan2 form of eq. (20)
    h_atmosphere = tp_geodetic_scalar(r_ft, lam, c.semimajor_ft, c.semiminor_ft)[1] if c.atmosphere_geodetic else h_ft
    temperature, pressure, rho, sound = us1976(h_atmosphere)
    mach = vt / sound  # eq. (22)
    qbar = 0.5 * rho * vt * vt  # eq. (23)
    # Body rate relative to the air mass (which turns with the Earth): the
    # inertial rate less the Earth rate, whose lv components are eq. (175).
    we_b = mat_vec(D, (c.omega_rad_s * cos_lam, 0.0, -c.omega_rad_s * sin_lam))
    # held inputs: the force model's clock stops at the last multiple of
    # hold_dt_s (1e-6 of a step absorbs the round-off of the summed time)
    t_forces = c.hold_dt_s * math.floor(t / c.hold_dt_s + 1e-6) if c.hold_dt_s > 0.0 else t
    phi = theta = psi = lat_gd = lon = alt_gd = math.nan
    if c.attitude_air:
        # the attitude relative to the geodetic NED frame (harness.models.attitude):
        # [D] after NED -> lv, a rotation about east by lat_gd - lambda (rotations.T_ned2lv)
        lat_gd, alt_gd, _ = tp_geodetic_scalar(r_ft, lam, c.semimajor_ft, c.semiminor_ft)
        cd, sd = math.cos(lat_gd - lam), math.sin(lat_gd - lam)
        T = ((D[0][0] * cd + D[0][2] * sd, D[0][1], D[0][2] * cd - D[0][0] * sd),
             (D[1][0] * cd + D[1][2] * sd, D[1][1], D[1][2] * cd - D[1][0] * sd),
             (D[2][0] * cd + D[2][2] * sd, D[2][1], D[2][2] * cd - D[2][0] * sd))
        phi, theta, psi = euler_321_wrapped(T)
        lon = wrap_pi(x[13])  # the state's longitude, S.LON
    air = (t_forces, qbar, alpha, beta, vt, mach, pb - we_b[0], qb - we_b[1], rb - we_b[2], rho, h_ft, temperature, pressure, sound,
           phi, theta, psi, lat_gd, lon, alt_gd)
    return air, (r_ft, r_local, cos_lam, sin_lam, u_h, cos_psih, sin_psih, u_lv, v_lv, w_lv, D)


@njit
def rates(x, c: Constants, geometry, loads):
    """TP sections 6-11: xdot from the state, its `airmass` geometry and the
    force model's (Fx, Fy, Fz lbf, L, M, N ft lbf), body axes, about the CG.
    Also returns (g_north, g_down, a_xh, a_yh, a_zh, p_lv, q_lv, r_lv) for
    the outputs."""
    pb, qb, rb, e0, e1, e2, e3, lam = x[1], x[2], x[3], x[7], x[8], x[9], x[10], x[12]
    r_ft, _r_local, cos_lam, _sin_lam, u_h, cos_psih, sin_psih, u_lv, v_lv, w_lv, D = geometry

    # -- Forces and moments, eqs. (27)-(31) ------------------------------
    fx, fy, fz, mx, my, mz = loads
    m = c.mass_slug
    a_b = (fx / m, fy / m, fz / m)  # eq. (28)
    if c.gravity_jsbsim:
        g_north, g_down = gravity_lv_jsbsim(r_ft, lam, c.gm_ft3_s2, c.semimajor_ft, c.zonal[0] if len(c.zonal) else 0.0)
    else:
        g_north, g_down = gravity_lv_kernel(r_ft, lam, c.gm_ft3_s2, c.semimajor_ft, c.zonal)
    a_lv_f = mat_t_vec(D, a_b)
    a_lv = (a_lv_f[0] + g_north, a_lv_f[1], a_lv_f[2] + g_down)  # eq. (29)
    a_xh = cos_psih * a_lv[0] + sin_psih * a_lv[1]  # eq. (30)
    a_yh = -sin_psih * a_lv[0] + cos_psih * a_lv[1]
    a_zh = a_lv[2]

    # -- Translational equations, section 8 -------------------------------
    d_ruh = r_ft * a_xh  # eq. (134)
    # eq. (135).  At U_h = 0 the h-frame is undefined (TP footnote 15): with
    # no horizontal velocity the heading has no effect, and it is held
    # (a vertical drop over a non-rotating planet, NESC case 4).
    d_psih = v_lv * math.tan(lam) / r_ft + a_yh / u_h if u_h != 0.0 else 0.0
    d_wh = a_zh - u_h * u_h / r_ft  # eq. (136)
    d_lam = u_lv / r_ft  # eq. (137)
    d_theta = v_lv / (r_ft * cos_lam) - c.omega_rad_s  # eq. (138)
    d_dr = -w_lv  # eq. (143)

    # -- Rotational equations, section 10 --------------------------------
    ixx, iyy, izz, ixy, ixz, iyz = c.ixx, c.iyy, c.izz, c.ixy, c.ixz, c.iyz
    hx = ixx * pb - ixy * qb - ixz * rb  # eq. (159): H = I w
    hy = -ixy * pb + iyy * qb - iyz * rb
    hz = -ixz * pb - iyz * qb + izz * rb
    t1 = mx - qb * hz + rb * hy  # eq. (160)
    t2 = my + pb * hz - rb * hx
    t3 = mz - pb * hy + qb * hx
    det = ixx * iyy * izz - ixx * iyz * iyz - ixy * ixy * izz - 2 * ixy * ixz * iyz - ixz * ixz * iyy  # eq. (162)
    d_p = ((iyy * izz - iyz * iyz) * t1 + (ixy * izz + ixz * iyz) * t2 + (ixy * iyz + ixz * iyy) * t3) / det  # eq. (165)
    d_q = (d_p * (ixy * izz + ixz * iyz) + t2 * izz + t3 * iyz) / (iyy * izz - iyz * iyz)  # eq. (168)
    d_r = (t3 + ixz * d_p + iyz * d_q) / izz  # eq. (169)

    # -- lv-frame orientation, section 10.2 ------------------------------
    w_lv_b = mat_vec(D, (v_lv / r_ft, -u_lv / r_ft, -v_lv * math.tan(lam) / r_ft))  # eqs. (176)-(177)
    p_lv, q_lv, r_lv = pb - w_lv_b[0], qb - w_lv_b[1], rb - w_lv_b[2]  # eq. (178)
    d_e0 = 0.5 * (-e1 * p_lv - e2 * q_lv - e3 * r_lv)  # eq. (64)
    d_e1 = 0.5 * (e0 * p_lv - e3 * q_lv + e2 * r_lv)
    d_e2 = 0.5 * (e3 * p_lv + e0 * q_lv - e1 * r_lv)
    d_e3 = 0.5 * (-e2 * p_lv + e1 * q_lv + e0 * r_lv)

    xdot = np.array([1.0, d_p, d_q, d_r, d_ruh, d_psih, d_wh, d_e0, d_e1, d_e2, d_e3, d_dr, d_lam, d_theta])
    return xdot, (g_north, g_down, a_xh, a_yh, a_zh, p_lv, q_lv, r_lv)


@njit
def h_dot(d_dr, geometry, c: Constants) -> float:
    """dh/dt from dR/dt (xdot's DR) and the `airmass` geometry: eq. (182),
    h-dot = R-dot - R_local-dot, with eq. (184) (eq. (183) simplified): the
    local radius changes as the vehicle moves in latitude."""
    r_ft, r_local, cos_lam, sin_lam, u_h, cos_psih = geometry[0], geometry[1], geometry[2], geometry[3], geometry[4], geometry[5]
    e2 = 1.0 - (c.semiminor_ft / c.semimajor_ft) ** 2
    r_local_dot = -(r_local * u_h * cos_psih * e2 * cos_lam * sin_lam) / (r_ft * (1.0 - e2 * cos_lam * cos_lam))
    return d_dr - r_local_dot


def derivc(x, p: Params) -> np.ndarray:
    """xdot = f(x) for the state of harness.afrc.state, with the force model
    of `p`."""
    x = np.asarray(x, dtype=float)
    c = p.constants()
    air, geometry = airmass(x, c)
    return rates(x, c, geometry, p.force_model(AirData(*air)))[0]
