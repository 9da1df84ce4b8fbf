"""The reference (truth) engine: the same vehicle, planet, gravity,
atmosphere and force model as the AFRC engine, in a formulation that shares
none of its equations of motion: ECI Cartesian position and velocity, the
ECI->body quaternion and the inertial body rates, integrated by scipy's
DOP853 at a tight tolerance.

  y[0:3]   r_eci_ft    position, ECI (= ECEF at t = 0)
  y[3:6]   v_eci_fps   inertial velocity, ECI axes
  y[6:10]  q_eci2b     body attitude relative to ECI, scalar first
  y[10:13] w_ib_b      body rate relative to ECI, body axes, rad/s

Equations: r' = v; v' = T_b2eci F/m + T_ecef2eci g_ecef(r_ecef) (Newton in
an inertial frame); q' = 1/2 q (x) [0, w] (rotations.quat_rates); the Euler
equation I w' = M - w x I w solved with numpy.linalg.solve.

Point-mass mode (a case with [point_mass]): y is y[0:6] alone, and the
attitude is the one the case prescribes relative to the air-relative
velocity (harness.engines.common.T_lv2b_point_mass), with no body rates.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pandas as pd
from scipy.integrate import solve_ivp

from harness.afrc import multistep
from harness.models import geodesy, gravity, rotations
from harness.models.air_data import AirData, ForceFunction
from harness.models.atmosphere import us1976
from harness.case import Case, PointMass
from harness.engines.common import RowStream, T_lv2b_point_mass, Timing, initial_physical, path_angles, reported_geodesy, require_finite, trajectory_row
from harness.models.planet import Planet
from harness.vehicle import Vehicle
from harness.vehicle.forces import ForceModel


class ReferenceModel:
    """Right-hand side of the ECI equations for one case."""

    def __init__(self, planet: Planet, gravity_model: str, mass_slug: float, inertia_slug_ft2, force_model: ForceFunction,
                 wind_ned_fps, wind_shear_ned_per_s, point_mass: PointMass | None = None):
        self.planet = planet
        self.point_mass = point_mass
        self.gravity_model = gravity_model
        self.mass = mass_slug
        self.J = np.asarray(inertia_slug_ft2, dtype=float)
        self.force_model = force_model
        self.wind = np.asarray(wind_ned_fps, dtype=float)
        self.shear = np.asarray(wind_shear_ned_per_s, dtype=float)
        self.omega_eci = np.array([0.0, 0.0, planet.rotation_rad_s])

    def evaluate(self, t: float, y: np.ndarray) -> dict:
        """Everything at (t, y): the derivative and the physical state."""
        r_eci, v_eci = y[0:3], y[3:6]
        earth_angle = self.planet.rotation_rad_s * t
        T_eci2ecef = rotations.T_eci2ecef(earth_angle)
        r_ecef = T_eci2ecef @ r_eci
        v_rel_ecef = T_eci2ecef @ (v_eci - _cross(self.omega_eci, r_eci))
        r_ft, lat_gc, lon = (float(v) for v in geodesy.geocentric(r_ecef))
        h_ft = r_ft - float(geodesy.local_radius(lat_gc, self.planet))
        wind_ecef = np.zeros(3)
        if self.wind.any() or self.shear.any():
            lat_gd, alt_gd, _ = geodesy.tp_geodetic_scalar(r_ft, lat_gc, self.planet.semimajor_ft, self.planet.semiminor_ft)
            wind_ecef = rotations.T_ecef2ned(lat_gd, lon).T @ (self.wind + self.shear * alt_gd)
        if self.point_mass is None:
            q, w = y[6:10] / np.linalg.norm(y[6:10]), y[10:13]
            T_eci2b = rotations.dcm_from_quat(q)
            T_ecef2b = T_eci2b @ T_eci2ecef.T
            w_aero = w - T_eci2b @ self.omega_eci  # the air mass turns with the Earth
        else:
            T_ecef2lv = rotations.T_ecef2lv(lat_gc, lon)
            _, gamma, psi = path_angles(T_ecef2lv @ (v_rel_ecef - wind_ecef))
            T_ecef2b = T_lv2b_point_mass(gamma, psi, self.point_mass.bank_rad(t), self.point_mass.alpha_rad) @ T_ecef2lv
            T_eci2b = T_ecef2b @ T_eci2ecef
            w = np.full(3, np.nan)
            w_aero = np.zeros(3)  # a point mass does not rotate relative to the air
        u, v, wz = T_ecef2b @ (v_rel_ecef - wind_ecef)
        uw2 = u * u + wz * wz
        vt = math.sqrt(uw2 + v * v)
        temperature, pressure, rho, sound = us1976(h_ft)
        air = AirData(
            t, 0.5 * rho * vt * vt, math.atan2(wz, u) if uw2 > 0.0 else 0.0, math.atan2(v, math.sqrt(uw2)) if vt > 0.0 else 0.0,
            vt, vt / sound, w_aero[0], w_aero[1], w_aero[2], rho, h_ft, temperature, pressure, sound,
        )
        fx, fy, fz, mx, my, mz = self.force_model(air)
        g_ecef = gravity.gravity_ecef(r_ecef, self.planet, self.gravity_model)
        a_eci = T_eci2b.T @ (np.array([fx, fy, fz]) / self.mass) + T_eci2ecef.T @ g_ecef
        if self.point_mass is None:
            w_dot = np.linalg.solve(self.J, np.array([mx, my, mz]) - _cross(w, self.J @ w))
            ydot = np.concatenate([v_eci, a_eci, rotations.quat_rates(q, w), w_dot])
        else:
            ydot = np.concatenate([v_eci, a_eci])
        return {
            "ydot": ydot,
            "t_s": t,
            "r_ecef_ft": r_ecef,
            "v_eci_fps": v_eci.copy(),
            "v_ecef_rel_fps": v_rel_ecef,
            "T_ecef2b": T_ecef2b,
            "w_ib_b_rad_s": w.copy(),
            "g_ecef_ftps2": g_ecef,
            "earth_angle_rad": earth_angle,
            "air": air,
            "force_body_lbf": (fx, fy, fz),
            "moment_body_ftlbf": (mx, my, mz),
        }

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        ydot = self.evaluate(t, y)["ydot"]
        if not np.all(np.isfinite(ydot)):  # scipy's solve_ivp would shrink its step for ever
            for name, part in _STATE_PARTS:
                require_finite(t, "the derivative of the ", **{name: ydot[part]})
        return ydot


def _cross(a, b) -> np.ndarray:
    """a x b of two 3-vectors in numpy.cross's own arithmetic (the same
    products and differences, the same bits) without its axis handling,
    which was a sixth of the right-hand side's time."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


# y's parts: ECI position, ECI velocity, q_eci2b, inertial body rates
_STATE_PARTS = (("position_eci_ft", slice(0, 3)), ("velocity_eci_fps", slice(3, 6)), ("quaternion", slice(6, 10)), ("body_rates_rad_s", slice(10, 13)))


def initial_state(r_ecef_ft, v_ecef_rel_fps, T_ecef2b, w_ib_b_rad_s, planet: Planet) -> np.ndarray:
    """y at t = 0, where ECI and ECEF coincide: v_eci = v_rel + omega x r."""
    r = np.asarray(r_ecef_ft, dtype=float)
    v = np.asarray(v_ecef_rel_fps, dtype=float) + np.cross([0.0, 0.0, planet.rotation_rad_s], r)
    q = rotations.quat_from_dcm(np.asarray(T_ecef2b, dtype=float))
    return np.concatenate([r, v, q, np.asarray(w_ib_b_rad_s, dtype=float)])


def integrate(model: ReferenceModel, y0: np.ndarray, times_s, rtol: float, atol_ft: float, breaks_s=(), on_state=None):
    """The states at `times_s`: DOP853 restarted at every output time and at
    every input breakpoint (`breaks_s`), so that step inputs fall on a step
    boundary and no output is interpolated.  Absolute tolerances scale from
    atol_ft: velocities atol_ft/s, attitude and rates atol_ft / 2e7 (a ft at
    the Earth's radius).  `on_state(t, y)`, if given, sees each output state
    as soon as it is reached (the first one included)."""
    atol = np.concatenate([np.full(3, atol_ft), np.full(3, atol_ft), np.full(4, atol_ft / 2.0e7), np.full(3, atol_ft / 2.0e7)])[: len(y0)]
    stops = sorted(set(float(t) for t in times_s) | set(float(b) for b in breaks_s if times_s[0] < b < times_s[-1]))
    states = {float(times_s[0]): y0.copy()}
    outputs = set(float(t) for t in times_s)
    if on_state is not None:
        on_state(float(times_s[0]), y0.copy())
    y = y0.copy()
    for t0, t1 in zip(stops, stops[1:]):
        sol = solve_ivp(model.rhs, (t0, t1), y, method="DOP853", rtol=rtol, atol=atol)
        if not sol.success:
            raise RuntimeError(f"reference integration failed between {t0} and {t1} s: {sol.message}")
        y = sol.y[:, -1].copy()
        if len(y) > 6:
            y[6:10] /= np.linalg.norm(y[6:10])
        states[t1] = y.copy()
        if on_state is not None and t1 in outputs:
            on_state(t1, y.copy())
    return [states[float(t)] for t in times_s]


def integrate_multistep(model: ReferenceModel, rhs, y0: np.ndarray, case: Case, on_state) -> None:
    """JSBSim's integrators (the case's [integrator.jsbsim]) at the case's
    dt_s on these ECI states, which are JSBSim's own (FGPropagate: ECI
    position and velocity, ECI->body quaternion, body rates relative to
    ECI): what JSBSim's integration does to the truth model.  As the JSBSim
    engine flies: inputs at the time of each derivative, a held wind
    ([models] wind_sampling = "held") one step late (none in the t = 0
    derivative, which JSBSim's run_ic computes before the engine sets the
    wind; then the wind of the height of the step point before); the
    quaternion normalised as FGQuaternion::Normalize does, once
    |q| is off 1 by 1e-10.  `rhs(t, y)` is the model's (counted)."""
    groups = multistep.ECI_GROUPS if len(y0) > 6 else {k: v for k, v in multistep.ECI_GROUPS.items() if v.stop <= 6}
    methods = {k: v for k, v in case.integrators.jsbsim.items() if k in groups}
    steps = multistep.Multistep(methods, groups)
    held = case.models.wind_sampling == "held"
    every = case.steps_per_output
    y = y0.copy()
    on_state(0.0, y.copy())
    height_ft = None
    for n in range(case.n_steps):
        t = n * case.dt_s
        if held:  # one step late: none at t = 0 (run_ic), then the height of the step point before
            r_ecef = rotations.T_eci2ecef(model.planet.rotation_rad_s * t) @ y[0:3]  # as ReferenceModel.evaluate
            here = float(geodesy.ecef_to_geodetic(r_ecef, model.planet, "tp")[2])
            model.wind = np.zeros(3) if height_ft is None else np.asarray(case.wind.ned_fps(height_ft), dtype=float)
            model.shear = np.zeros(3)
            height_ft = here
        y = steps.step(y, rhs(t, y), case.dt_s)
        if len(y) > 6:
            norm = np.linalg.norm(y[6:10])
            if abs(norm - 1.0) >= 1e-10:
                y[6:10] /= norm
        if (n + 1) % every == 0:
            on_state((n + 1) // every * case.output_dt_s, y.copy())


def run_reference(case: Case, vehicle: Vehicle, timing: Timing | None = None, on_rows=None) -> pd.DataFrame:
    forces = ForceModel(case, vehicle)
    pm = case.point_mass
    # [models] gravity_formula = "jsbsim": JSBSim's J2 formula (J2 alone, as JSBSim has it)
    gravity_model = "jsbsim" if case.models.gravity_formula == "jsbsim" and case.gravity != "point" else case.gravity
    model = ReferenceModel(case.planet, gravity_model, vehicle.mass_slug, vehicle.inertia_slug_ft2, forces, case.wind.steady_fps, case.wind.shear_fps_per_ft, pm)
    start = initial_physical(case)
    y0 = initial_state(start["r_ecef_ft"], start["v_ecef_rel_fps"], start["T_ecef2b"], start["w_ib_b_rad_s"], case.planet)
    if pm is not None:
        y0 = y0[:6]  # translation only: the case prescribes the attitude
    times = case.output_times()
    schedules = list(case.inputs) + ([pm.bank_deg] if pm is not None else [])
    breaks = sorted({t for s in schedules for t in s.time_s})
    counting = _Counting(model)
    rows, stream = [], RowStream(on_rows)
    output_s = 0.0

    def on_state(t, y):  # each output row as soon as it is reached; not timed
        nonlocal output_s
        t0 = time.perf_counter()
        rows.append(trajectory_row(case, forces, model.evaluate(t, y), rotation=case.point_mass is None))
        stream.offer(rows)
        output_s += time.perf_counter() - t0

    t0 = time.perf_counter()
    if case.integrators.reference_method == "jsbsim":
        integrate_multistep(model, counting.rhs, y0, case, on_state)
    else:
        integrate(counting, y0, times, case.integrators.reference_rtol, case.integrators.reference_atol_ft, breaks, on_state)
    timing = timing or Timing()
    timing.seconds += time.perf_counter() - t0 - output_s
    timing.steps += round(case.duration_s / case.dt_s)
    timing.evaluations = counting.calls
    return reported_geodesy(pd.DataFrame(rows), case)


class _Counting:
    """Counts right-hand-side evaluations of a ReferenceModel."""

    def __init__(self, model):
        self.model = model
        self.calls = 0

    def rhs(self, t, y):
        self.calls += 1
        return self.model.rhs(t, y)
