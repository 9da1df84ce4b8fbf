"""The reference (truth) engine: the same vehicle, planet, gravity,
atmosphere and force model as the AFRC engine, in a formulation that shares
none of its equations of motion: ECI Cartesian position and velocity, the
ECI->body quaternion and the inertial body rates (harness.engines.eci, its
equations, compiled), integrated by scipy's DOP853 at a tight tolerance.

Point-mass mode (a case with [point_mass]): y is y[0:6] alone, and the
attitude is the one the case prescribes relative to the air-relative
velocity (harness.engines.common.T_lv2b_point_mass), with no body rates.

Why scipy's DOP853 around a compiled right-hand side, not a compiled
integrator: on NESC case 6 scipy's own work is 11 us an evaluation
(measured with a right-hand side of no work), 2.9 us a step of the case;
numbakit-ode's compiled DOP853 (0.5, 2022) fails on its first call with
numba 0.68.  What the harness adds around scipy is kept
small: the compiled right-hand side is called past numba's dispatch
(harness.jit.vector_call) and checked for a NaN with one dot product.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from scipy.integrate import DOP853

from harness import jit
from harness.afrc import multistep
from harness.models import geodesy, rotations
from harness.models.air_data import AirData, ForceFunction, reads_attitude
from harness.case import Case, PointMass
from harness.engines import eci
from harness.engines.common import Outputs, Timing, initial_physical, reported_geodesy, require_finite
from harness.models.planet import Planet
from harness.vehicle import Vehicle
from harness.vehicle import tape as vehicle_tape
from harness.vehicle.forces import ForceModel


class ReferenceModel:
    """Right-hand side of the ECI equations (harness.engines.eci) for one
    case, around a Python force model; given the vehicle's `tape`
    (harness.vehicle.tape, the same forces bit for bit) the right-hand side
    and the output states' loads run compiled around it."""

    def __init__(self, planet: Planet, gravity_model: str, mass_slug: float, inertia_slug_ft2, force_model: ForceFunction,
                 wind_ned_fps, wind_shear_ned_per_s, point_mass: PointMass | None = None, tape: vehicle_tape.Tape | None = None,
                 attitude_air: bool = False):
        self.planet = planet
        self.point_mass = point_mass
        self.force_model = force_model
        self.constants = eci.constants(planet, gravity_model, mass_slug, inertia_slug_ft2, wind_ned_fps, wind_shear_ned_per_s, point_mass,
                                       attitude_air)
        self.tape = tape
        self.compiled = eci.kernel(vehicle_tape.forces) if tape is not None else None
        self._call = None  # the compiled right-hand side without numba's dispatch (jit.vector_call), from the first call

    def set_wind(self, wind_ned_fps, wind_shear_ned_per_s) -> None:
        self.constants = self.constants._replace(wind_ned_fps=tuple(float(w) for w in wind_ned_fps),
                                                 wind_shear_ned_per_s=tuple(float(s) for s in wind_shear_ned_per_s))

    def evaluate(self, t: float, y: np.ndarray) -> dict:
        """Everything at (t, y): the derivative and the physical state."""
        state_frames = eci.frames(t, y, self.constants)
        air = AirData(*state_frames[0])
        if self.tape is not None:  # the Python model's loads bit for bit, 0.43 ms less on the F-16
            loads = vehicle_tape.forces(state_frames[0], self.tape)
        else:
            loads = tuple(float(f) for f in self.force_model(air))
        ydot, g_ecef = eci.derivative(y, self.constants, state_frames, loads)
        _, r_ecef, v_rel_ecef, _, T_ecef2b, _, w = state_frames
        return {
            "ydot": ydot,
            "t_s": t,
            "r_ecef_ft": np.array(r_ecef),
            "v_eci_fps": np.array(y[3:6], dtype=float),
            "v_ecef_rel_fps": np.array(v_rel_ecef),
            "T_ecef2b": np.array(T_ecef2b),
            "w_ib_b_rad_s": np.array(w),
            "g_ecef_ftps2": np.array(g_ecef),
            "earth_angle_rad": self.planet.rotation_rad_s * t,
            "air": air,
        }

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        if self.compiled is not None:
            if self._call is None:
                self._call = jit.vector_call(self.compiled, y, (self.constants, self.tape))
            ydot = self._call(t, y, (self.constants, self.tape))
        else:
            ydot = self.evaluate(t, y)["ydot"]
        # scipy's integrator would shrink its step for ever on a NaN: a
        # non-finite ydot (or one past 1e154, whose square overflows) makes
        # ydot . ydot non-finite, 0.5 us against np.isfinite(ydot).all()'s 3.6
        if not math.isfinite(ydot.dot(ydot)):
            for name, part in _STATE_PARTS:
                require_finite(t, "the derivative of the ", **{name: ydot[part]})
        return ydot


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
        # scipy's DOP853 stepped to t1 as solve_ivp steps it (the same steps,
        # bit for bit), without solve_ivp's per-call work: 11 ms of case 6's 0.13 s
        solver = DOP853(model.rhs, t0, y, t1, rtol=rtol, atol=atol)
        while solver.status == "running":
            message = solver.step()
        if solver.status == "failed":
            raise RuntimeError(f"reference integration failed between {t0} and {t1} s: {message}")
        y = solver.y.copy()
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
            r_ecef = rotations.T_eci2ecef(model.planet.rotation_rad_s * t) @ y[0:3]  # as harness.engines.eci.frames
            here = float(geodesy.ecef_to_geodetic(r_ecef, model.planet, "tp")[2])
            model.set_wind((0.0, 0.0, 0.0) if height_ft is None else case.wind.ned_fps(height_ft), (0.0, 0.0, 0.0))
            height_ft = here
        y = steps.step(y, rhs(t, y), case.dt_s)
        if len(y) > 6:
            norm = np.linalg.norm(y[6:10])
            if abs(norm - 1.0) >= 1e-10:
                y[6:10] /= norm
        if (n + 1) % every == 0:
            on_state((n + 1) // every * case.output_dt_s, y.copy())


def case_model(case: Case, vehicle: Vehicle, compiled: bool = True) -> tuple[ReferenceModel, np.ndarray, vehicle_tape.CompiledVehicle | None]:
    """The case's ReferenceModel (compiled around the vehicle tape, or
    around the Python force model alone), its y at t = 0 and the tape
    (None for the Python model: the trim's residuals, 46 of them on case 12,
    no longer build a tape each, 70 % of their time)."""
    pm = case.point_mass
    # [models] gravity_formula = "jsbsim": JSBSim's J2 formula (J2 alone, as JSBSim has it)
    gravity_model = "jsbsim" if case.models.gravity_formula == "jsbsim" and case.gravity != "point" else case.gravity
    compiled_vehicle = vehicle_tape.compile_vehicle(case, vehicle) if compiled else None
    model = ReferenceModel(case.planet, gravity_model, vehicle.mass_slug, vehicle.inertia_slug_ft2, ForceModel(case, vehicle), case.wind.steady_fps,
                           case.wind.shear_fps_per_ft, pm, compiled_vehicle.tape if compiled_vehicle is not None else None, reads_attitude(vehicle.input_properties))
    start = initial_physical(case)
    y0 = initial_state(start["r_ecef_ft"], start["v_ecef_rel_fps"], start["T_ecef2b"], start["w_ib_b_rad_s"], case.planet)
    if pm is not None:
        y0 = y0[:6]  # translation only: the case prescribes the attitude
    return model, y0, compiled_vehicle


def run_reference(case: Case, vehicle: Vehicle, timing: Timing | None = None, on_rows=None) -> pd.DataFrame:
    model, y0, compiled_vehicle = case_model(case, vehicle)
    forces, pm = model.force_model, case.point_mass
    times = case.output_times()
    schedules = list(case.inputs) + ([pm.bank_deg] if pm is not None else [])
    breaks = sorted({t for s in schedules for t in s.time_s})
    counting = _Counting(model)
    outputs = Outputs(case, forces, rotation=case.point_mass is None, on_rows=on_rows, tape=model.tape)
    output_s = [0.0, 0.0]  # wall, CPU

    def on_state(t, y):  # each output row as soon as it is reached; not timed
        t0 = Timing.now()
        outputs.add(model.evaluate(t, y))
        t1 = Timing.now()
        output_s[0] += t1[0] - t0[0]
        output_s[1] += t1[1] - t0[1]

    model.rhs(0.0, y0)  # loads (or compiles) the machine code: not timed
    t0 = Timing.now()
    try:
        if case.integrators.reference_method == "jsbsim":
            integrate_multistep(model, counting.rhs, y0, case, on_state)
        else:
            integrate(counting, y0, times, case.integrators.reference_rtol, case.integrators.reference_atol_ft, breaks, on_state)
    except vehicle_tape.MalformedConditional as exc:
        raise compiled_vehicle.error(exc) from None
    timing = timing or Timing()
    timing.add(t0, less=tuple(output_s))
    timing.steps += round(case.duration_s / case.dt_s)
    timing.evaluations = counting.calls
    return reported_geodesy(outputs.frame(), case)


class _Counting:
    """Counts right-hand-side evaluations of a ReferenceModel."""

    def __init__(self, model):
        self.model = model
        self.calls = 0

    def rhs(self, t, y):
        self.calls += 1
        return self.model.rhs(t, y)
