"""The point-mass flight-path engine `flightpath`: seed 001 "FLIGHT PATH
EQUATIONS OF MOTION (Rotating Oblate Earth and Zonal Gravity Model)",
integrated by fixed-step RK4 at the case's dt_s, with Miele, Zhao and Lee's
Earth-fixed form (seed 002 eqs. (59)-(60)) beside it as a cross-check.

State (seed 001), Earth-relative:
  r       geocentric radius, ft
  lon     longitude, east positive, rad
  dec     geocentric declination (latitude), rad
  V       speed relative to the Earth, ft/s
  gamma   flight-path angle, up positive, rad
  psi     flight azimuth, clockwise from north, rad

Forces.  The vehicle file's force (aerodynamic plus external, body axes) is
evaluated at the attitude the case prescribes ([point_mass]: angle of
attack, bank; harness.engines.common.T_lv2b_point_mass) and resolved on the wind
axes (x along the velocity, z down in the plane of symmetry):
  X_w = T cos(alpha) - D      (seed 001's "T cos alpha - D")
  -Z_w = T sin(alpha) + L     (seed 001's "T sin alpha + L")
with the thrust along the body x axis.  A side force Y_w enters as Miele's
Q = -Y_w (eqs. (58b)-(58c)); seed 001 has none.  Gravity is the case's zonal
model, its north (g_phi) and down (g_r) components at the geocentric
latitude (harness.models.gravity.gravity_lv_scalar: the TP form, equal to seed
001's Legendre gradient to 1e-14 ft/s^2, tests/test_gravity.py).  The
atmosphere is at rest relative to the Earth (both seeds assume it): a case
with wind is refused.

The equations divide by V and cos(gamma): a start at rest or in vertical
flight (NESC cases 1-8, dropped from rest) is refused with a clear error.

Conventions between the two seeds (tests/test_flightpath.py holds the two
sets of rates equal at many states, and both against Newton's law in ECEF):
  Miele's local horizon is east-south-down (eq. (5a)): his heading chi is
  from east toward south, chi = psi - pi/2; his f is the SOUTHWARD gravity,
  f = -g_phi, and g = g_r; his bank mu is seed 001's bank; his
  D, Q, L are -X_w, -Y_w, -Z_w (eq. (32)); he has no thrust (eq. (28)).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from functools import lru_cache
from typing import NamedTuple

from harness.jit import njit, shared
from harness.models import geodesy, gravity, rotations
from harness.models.air_data import ATTITUDE_PROPERTIES, AirData, reads_attitude
from harness.models.atmosphere import us1976
from harness.models.units import RAD_PER_DEG
from harness.case import Case
from harness.engines.common import Outputs, T_lv2b_point_mass, Timing, initial_physical, path_angles
from harness.vehicle import Vehicle
from harness.vehicle import tape as vehicle_tape
from harness.vehicle.forces import ForceModel
from harness.vehicle.frames import matvec_t, tw2b, wind_to_body

STATE = ("r_ft", "lon_rad", "dec_rad", "v_fps", "gamma_rad", "psi_rad")
# Below these the seed's 1/V and 1/cos(gamma) are not usable.
MIN_SPEED_FPS = 1e-6
MIN_COS_GAMMA = 1e-9
# The attitude probe of `check_point_mass`: the wind-axis force may not
# change when the angles and rates the point mass leaves out change.
_PROBE = ((0.0, 0.0, 0.0), (0.3, 0.0, 0.0), (0.0, 0.2, 0.0), (0.0, 0.0, 0.1), (-0.2, -0.1, -0.1))


class FlightPathError(ValueError):
    """A case the flight-path equations cannot fly."""


@shared
def seed001_rates(r, dec, v, gamma, psi, x_w, y_w, z_w, bank, mass, g_r, g_phi, omega):
    """(r', lon', dec', V', gamma', psi') of seed 001, the aerodynamic and
    thrust terms from the wind-axis force (module docstring; the side-force
    terms from Miele eqs. (58b)-(58c))."""
    sg, cg = math.sin(gamma), math.cos(gamma)
    sd, cd = math.sin(dec), math.cos(dec)
    sp, cp = math.sin(psi), math.cos(psi)
    sb, cb = math.sin(bank), math.cos(bank)
    lift = -z_w  # T sin(alpha) + L
    r_dot = v * sg  # "Geocentric radius"
    lon_dot = v * cg * sp / (r * cd)  # "Geographic longitude"
    dec_dot = v * cg * cp / r  # "Geocentric declination"
    v_dot = (x_w / mass - g_r * sg + g_phi * cg * cp  # "Speed"
             + omega * omega * r * cd * (sg * cd - sd * cg * cp))
    gamma_dot = (v / r * cg + lift / (mass * v) * cb - g_r * cg / v - g_phi * sg * cp / v  # "Flight path angle"
                 + 2.0 * omega * sp * cd + omega * omega * r / v * cd * (cp * sg * sd + cg * cd)
                 - y_w * sb / (mass * v))
    psi_dot = (v / r * math.tan(dec) * sp * cg + lift / (mass * v * cg) * sb - sp / (v * cg) * g_phi  # "Flight azimuth"
               + 2.0 * omega * (sd - cp * cd * math.tan(gamma)) + r / (v * cg) * omega * omega * sp * cd * sd
               + y_w * cb / (mass * v * cg))
    return r_dot, lon_dot, dec_dot, v_dot, gamma_dot, psi_dot


def miele_rates(r, phi, v, gamma, chi, drag, side, lift, mu, mass, g, f, omega):
    """(theta', phi', r', V', gamma', chi') of Miele, Zhao and Lee, seed 002
    eqs. (59a)-(59c) and (60a)-(60c), as printed (theta is the longitude,
    phi the latitude, chi the heading from east toward south, mu the bank,
    D, Q, L the drag, side force and lift, g and f the downward and
    southward gravity)."""
    sg, cg = math.sin(gamma), math.cos(gamma)
    sf, cf = math.sin(phi), math.cos(phi)
    sc, cc = math.sin(chi), math.cos(chi)
    sm, cm = math.sin(mu), math.cos(mu)
    theta_dot = v * cg * cc / (r * cf)  # eq. (59a)
    phi_dot = -v * cg * sc / r  # eq. (59b)
    r_dot = v * sg  # eq. (59c)
    v_dot = -drag / mass - g * sg + f * cg * sc + omega * omega * r * (sg * cf * cf + cg * sc * cf * sf)  # eq. (60a)
    gamma_dot = (lift / (mass * v) * cm + side / (mass * v) * sm + (v / r - g / v) * cg - f / v * sg * sc  # eq. (60b)
                 + 2.0 * omega * cc * cf + omega * omega * r / v * (cg * cf * cf - sg * sc * cf * sf))
    chi_dot = (lift / (mass * v) * sm / cg - side / (mass * v) * cm / cg  # eq. (60c)
               + v / r * cg * cc * math.tan(phi) + f / v * cc / cg
               + 2.0 * omega * (sf + math.tan(gamma) * sc * cf) + omega * omega * r / v * cc * cf * sf / cg)
    return theta_dot, phi_dot, r_dot, v_dot, gamma_dot, chi_dot


class FlightPathModel:
    """The right-hand side of one case: its vehicle, planet, gravity model
    and prescribed attitude."""

    def __init__(self, case: Case, vehicle: Vehicle, forces: ForceModel | None = None):
        if any(case.wind.steady_fps) or any(case.wind.shear_fps_per_ft):
            raise FlightPathError(f"{case.path}: flightpath: seeds 001 and 002 take the atmosphere at rest relative to the Earth; this case has wind")
        if reads_attitude(vehicle.input_properties):
            raise FlightPathError(f"{case.path}: flightpath: {case.vehicle} reads the attitude or the place (a control law), "
                                  f"which a point mass has not: {', '.join(p for p in vehicle.input_properties if p in ATTITUDE_PROPERTIES)}")
        self.case = case
        self.planet = case.planet
        self.forces = forces or ForceModel(case, vehicle)
        self.mass = vehicle.mass_slug
        self.zonal = gravity.zonal_for(case.planet, case.gravity)
        pm = case.point_mass
        self.alpha = pm.alpha_rad if pm is not None else 0.0
        self.bank = pm.bank_rad if pm is not None else (lambda _t: 0.0)

    def air_data(self, t: float, y) -> AirData:
        r, dec, v = y[0], y[2], y[3]  # y[1], the longitude, does not enter the air data
        h_ft = r - float(geodesy.local_radius(dec, self.planet))  # TP eq. (8), as every engine's atmosphere
        temperature, pressure, rho, sound = us1976(h_ft)
        # zero sideslip; a point mass does not rotate relative to the air
        return AirData(t, 0.5 * rho * v * v, self.alpha, 0.0, v, v / sound, 0.0, 0.0, 0.0, rho, h_ft, temperature, pressure, sound)

    def wind_force(self, air: AirData) -> tuple[float, float, float]:
        """The vehicle's force on the wind axes at the air data's angles."""
        return body_to_wind(self.forces(air)[:3], air.alpha_rad, air.beta_rad)

    def gravity(self, r: float, dec: float) -> tuple[float, float]:
        """(g_phi north, g_r down), ft/s^2."""
        return gravity.gravity_lv_scalar(r, dec, self.planet.gm_ft3_s2, self.planet.semimajor_ft, self.zonal)

    def rates(self, t: float, y) -> np.ndarray:
        r, _lon, dec, v, gamma, psi = y
        if v < MIN_SPEED_FPS or abs(math.cos(gamma)) < MIN_COS_GAMMA:
            raise FlightPathError(f"{self.case.path}: flightpath: at t = {t:.6g} s the speed is {v:.6g} ft/s and the flight-path angle "
                                  f"{math.degrees(gamma):.9g} deg: the seed-001 equations divide by V and cos(gamma)")
        x_w, y_w, z_w = self.wind_force(self.air_data(t, y))
        g_phi, g_r = self.gravity(r, dec)
        return np.array(seed001_rates(r, dec, v, gamma, psi, x_w, y_w, z_w, self.bank(t), self.mass, g_r, g_phi, self.planet.rotation_rad_s))

    def physical(self, t: float, y) -> dict:
        """The state in the common frames of harness.compare.trajectory.rows."""
        r, lon, dec, v, gamma, psi = (float(c) for c in y)
        cd = math.cos(dec)
        r_ecef = np.array([r * cd * math.cos(lon), r * cd * math.sin(lon), r * math.sin(dec)])
        T_ecef2lv = rotations.T_ecef2lv(dec, lon)
        cg = math.cos(gamma)
        v_rel_ecef = T_ecef2lv.T @ np.array([v * cg * math.cos(psi), v * cg * math.sin(psi), -v * math.sin(gamma)])
        omega = np.array([0.0, 0.0, self.planet.rotation_rad_s])
        earth_angle = self.planet.rotation_rad_s * t
        v_eci = rotations.T_eci2ecef(earth_angle).T @ (v_rel_ecef + np.cross(omega, r_ecef))
        g_phi, g_r = self.gravity(r, dec)
        air = self.air_data(t, y)
        # a point mass has an attitude only where the case prescribes one
        T_ecef2b = None
        if self.case.point_mass is not None:
            T_ecef2b = T_lv2b_point_mass(gamma, psi, self.bank(t), self.alpha) @ T_ecef2lv
        return {
            "t_s": t, "r_ecef_ft": r_ecef, "v_eci_fps": v_eci, "v_ecef_rel_fps": v_rel_ecef, "T_ecef2b": T_ecef2b,
            "w_ib_b_rad_s": np.full(3, np.nan), "g_ecef_ftps2": T_ecef2lv.T @ np.array([g_phi, 0.0, g_r]),
            "earth_angle_rad": earth_angle, "air": air,
        }


def check_point_mass(model: FlightPathModel, y0) -> None:
    """Without a [point_mass] table the vehicle must be a point mass for
    translation: its wind-axis force may not depend on the angle of attack,
    the sideslip or the body rates, which the flight-path state does not
    hold.  Probed at the initial flight condition."""
    if model.case.point_mass is not None:
        return
    air = model.air_data(0.0, y0)
    forces = []
    for alpha, beta, rate in _PROBE:
        probe = air._replace(alpha_rad=alpha, beta_rad=beta, p_aero_rad_s=rate, q_aero_rad_s=rate, r_aero_rad_s=rate)
        forces.append(np.array(body_to_wind(model.forces(probe)[:3], alpha, beta)))
    spread = max(float(np.max(np.abs(f - forces[0]))) for f in forces)
    scale = max(float(np.max(np.abs(forces[0]))), 1.0)
    if spread > 1e-12 * scale:
        raise FlightPathError(f"{model.case.path}: flightpath: the force of {model.case.vehicle} depends on the attitude or the body rates "
                              f"(by {spread:.3g} lbf at the start): it is not a point mass for translation; prescribe the attitude in a [point_mass] table")


def body_to_wind(f_body, alpha_rad: float, beta_rad: float) -> tuple[float, float, float]:
    """A body-axis vector on the wind axes: the transpose of JSBSim's Tw2b
    (harness.vehicle._tw2b, the matrix the vehicle resolves wind-axis
    forces with)."""
    fx, fy, fz = f_body
    return matvec_t(tw2b(alpha_rad, beta_rad), fx, fy, fz)


def initial_state(case: Case) -> np.ndarray:
    start = initial_physical(case)
    r, dec, lon = (float(c) for c in geodesy.geocentric(start["r_ecef_ft"]))
    v, gamma, psi = path_angles(rotations.T_ecef2lv(dec, lon) @ start["v_ecef_rel_fps"])
    return np.array([r, lon, dec, v, gamma, psi])


class Constants(NamedTuple):
    """What the compiled rates read (FlightPathModel's, as numba takes them)."""

    semimajor_ft: float
    semiminor_ft: float
    gm_ft3_s2: float
    omega_rad_s: float
    zonal: np.ndarray  # (J2 + dJ2, J3, ...); empty for a point mass
    mass_slug: float
    alpha_rad: float
    bank_deg: np.ndarray  # the bank schedule (harness.vehicle.tape.schedule_array; 0 without a [point_mass])
    bank_step: int  # 1: held between breakpoints


def constants(model: FlightPathModel) -> Constants:
    pl, pm = model.planet, model.case.point_mass
    bank_deg, bank_step = vehicle_tape.schedule_array(pm.bank_deg if pm is not None else None)
    return Constants(
        float(pl.semimajor_ft), float(pl.semiminor_ft), float(pl.gm_ft3_s2), float(pl.rotation_rad_s),
        np.array(model.zonal, dtype=float), float(model.mass), float(model.alpha), bank_deg, bank_step,
    )


@lru_cache(maxsize=None)
def kernel(forces):
    """advance(y, step, n, dt, (constants, vehicle)) -> (y, failed): n RK4
    steps of the seed-001 rates from step number `step`, compiled around a
    jitted `forces(air, vehicle)` (harness.vehicle.tape's), each operation
    that of FlightPathModel.rates and rk4_step in their order, so the two
    give the same bits (tests/test_flightpath.py).  `failed` is the number
    of the step whose rates the seed cannot take (V or cos(gamma) too
    small; FlightPathModel.rates says why), or -1."""

    def rates(t, y, model):
        c, vehicle = model
        r, dec, v, gamma, psi = y[0], y[2], y[3], y[4], y[5]
        if v < MIN_SPEED_FPS or abs(math.cos(gamma)) < MIN_COS_GAMMA:
            return np.full(6, np.nan), False
        h_ft = r - geodesy.local_radius_ft(dec, c.semimajor_ft, c.semiminor_ft)  # TP eqs. (6), (8), as FlightPathModel.air_data
        temperature, pressure, rho, sound = us1976(h_ft)
        nan = math.nan  # no attitude or place: a point mass (the vehicle reads none, FlightPathModel)
        air = (t, 0.5 * rho * v * v, c.alpha_rad, 0.0, v, v / sound, 0.0, 0.0, 0.0, rho, h_ft, temperature, pressure, sound,
               nan, nan, nan, nan, nan, nan)
        fx, fy, fz = forces(air, vehicle)[:3]
        # body_to_wind, zero sideslip
        x_w, y_w, z_w = matvec_t(wind_to_body(math.cos(c.alpha_rad), math.sin(c.alpha_rad), math.cos(0.0), math.sin(0.0)), fx, fy, fz)
        g_phi, g_r = gravity.gravity_lv_kernel(r, dec, c.gm_ft3_s2, c.semimajor_ft, c.zonal)
        bank = vehicle_tape.one_schedule_at(t, c.bank_deg, c.bank_step) * RAD_PER_DEG
        out = np.empty(6)
        out[0], out[1], out[2], out[3], out[4], out[5] = seed001_rates(r, dec, v, gamma, psi, x_w, y_w, z_w, bank, c.mass_slug, g_r, g_phi, c.omega_rad_s)
        return out, True

    rates = njit(rates)

    def advance(y, step, n, dt, model):
        for k in range(n):
            t = (step + k) * dt
            k1, ok1 = rates(t, y, model)
            k2, ok2 = rates(t + 0.5 * dt, y + 0.5 * dt * k1, model)
            k3, ok3 = rates(t + 0.5 * dt, y + 0.5 * dt * k2, model)
            k4, ok4 = rates(t + dt, y + dt * k3, model)
            if not (ok1 and ok2 and ok3 and ok4):
                return y, step + k
            y = y + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        return y, -1

    return njit(advance)


def rk4_step(model: FlightPathModel, t: float, y: np.ndarray, dt: float) -> np.ndarray:
    k1 = model.rates(t, y)
    k2 = model.rates(t + 0.5 * dt, y + 0.5 * dt * k1)
    k3 = model.rates(t + 0.5 * dt, y + 0.5 * dt * k2)
    k4 = model.rates(t + dt, y + dt * k3)
    return y + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


def run_flightpath(case: Case, vehicle: Vehicle, timing=None, on_rows=None) -> pd.DataFrame:
    forces = ForceModel(case, vehicle)
    model = FlightPathModel(case, vehicle, forces)
    y = initial_state(case)
    check_point_mass(model, y)
    every = case.steps_per_output
    times = case.output_times()
    timing = timing or Timing()
    compiled_vehicle = vehicle_tape.compile_vehicle(case, vehicle)
    outputs = Outputs(case, forces, rotation=False, on_rows=on_rows, tape=compiled_vehicle.tape)
    outputs.add(model.physical(0.0, y))
    advance = kernel(vehicle_tape.forces)
    compiled_model = (constants(model), compiled_vehicle.tape)
    step = 0
    try:
        advance(y, 0, 0, case.dt_s, compiled_model)  # loads (or compiles) the machine code: not timed
        for _ in range(len(times) - 1):
            t0 = Timing.now()
            y, failed = advance(y, step, every, case.dt_s, compiled_model)
            timing.add(t0)
            if failed >= 0:  # the Python rates say why, at the same step
                rk4_step(model, failed * case.dt_s, y, case.dt_s)
                raise AssertionError("the compiled and Python flight-path rates disagree on a state they can take")
            step += every
            timing.steps += every
            outputs.add(model.physical(step * case.dt_s, y))
    except vehicle_tape.MalformedConditional as exc:
        raise compiled_vehicle.error(exc) from None
    timing.evaluations = 4 * step
    frame = outputs.frame()
    frame["time"] = times
    return frame
