"""The engines, each turning a case into a trajectory (a DataFrame with the
columns of harness.trajectory): `afrc` (NASA/TP-2016-218956, the kernel in
harness.afrc), `reference` (ECI truth, harness.reference) and `jsbsim`
(JSBSim itself, harness.engine_jsbsim)."""

from __future__ import annotations

import math
import time

import numpy as np
import pandas as pd

from harness import gravity, reference, vehicle_tape
from harness.afrc import compiled, conversions, derivc, integrator
from harness.case import Case
from harness.engine_jsbsim import run_jsbsim
from harness.flightpath import run_flightpath
from harness.flight import ForceModel, RowStream, Timing, initial_physical, output_steps, output_times, trajectory_row
from harness.vehicle import Vehicle

# The TP's states (harness.afrc.state, its units), then h-dot (eqs. (182),
# (184)) and the Euler-angle rates relative to the lv-frame (eqs. (179)-(181)).
TP_COLUMNS = (
    "tp_t", "tp_p", "tp_q", "tp_r", "tp_RUh", "tp_psih", "tp_Wh", "tp_e0", "tp_e1", "tp_e2", "tp_e3", "tp_dR", "tp_lambda", "tp_theta",
    "tp_hdot_ft_s", "tp_phidot_rad_s", "tp_thetadot_rad_s", "tp_psidot_rad_s",
)


def afrc_params(case: Case, vehicle: Vehicle, force_model) -> derivc.Params:
    pl = case.planet
    J = vehicle.inertia_slug_ft2  # [[Ixx, -Ixy, -Ixz], ...], TP eq. (156)
    return derivc.Params(
        pl.semimajor_ft, pl.semiminor_ft, pl.gm_ft3_s2, pl.rotation_rad_s, gravity.zonal_for(pl, case.gravity),
        vehicle.mass_slug, J[0, 0], J[1, 1], J[2, 2], -J[0, 1], -J[0, 2], -J[1, 2],
        case.wind.steady_fps, case.wind.shear_fps_per_ft, force_model,
    )


def run_afrc(case: Case, vehicle: Vehicle, timing: Timing | None = None, on_rows=None) -> pd.DataFrame:
    """The TP's equations flown compiled (harness.afrc.compiled, the vehicle
    as harness.vehicle_tape compiles it); the outputs from the Python force
    model, which gives the same forces and moments."""
    forces = ForceModel(case, vehicle)
    p = afrc_params(case, vehicle, forces)
    compiled_vehicle = vehicle_tape.compile_vehicle(case, vehicle)
    model = (p.constants(), compiled_vehicle.tape)
    ini = case.initial
    x = conversions.initial_state(
        ini.lat_gd_rad, ini.lon_rad, ini.alt_gd_ft, ini.euler_ned_rad, ini.velocity_frame, ini.velocity_fps,
        ini.rates_frame, ini.rates_rad_s, case.planet, p,
    )
    method = integrator.method_code(case.integrators.afrc_method)
    every = output_steps(case)
    rows, states = [], []

    def record(x):
        ps = conversions.physical_state(x, p)
        rows.append(trajectory_row(case, forces, ps))
        states.append([*x, ps["h_dot_fps"], *ps["euler_rates_lv_rad_s"]])

    record(x)
    stream = RowStream(on_rows)
    timing = timing or Timing()
    try:
        # tp_rk2's seed, one DERIVC call (TP section 15); then the machine
        # code loaded (or compiled) by a call of no steps, outside the timing
        f_n = compiled.derivative(x, model) if method == integrator.TP_RK2 else np.zeros_like(x)
        evaluations = 1 if method == integrator.TP_RK2 else 0
        compiled.advance(x, f_n, 0, case.dt_s, method, model, False)
        for _ in range(len(output_times(case)) - 1):
            t0 = time.perf_counter()
            x, f_n, n, beyond = compiled.advance(x, f_n, every, case.dt_s, method, model, False)
            timing.seconds += time.perf_counter() - t0
            timing.steps += every
            evaluations += n
            if not math.isnan(beyond):
                raise integrator.LatitudeLimitError(integrator.latitude_message(beyond))
            record(x)
            stream.offer(rows)
    except vehicle_tape.MalformedConditional as exc:
        raise compiled_vehicle.error(exc) from None
    timing.evaluations = evaluations
    frame = pd.DataFrame(rows)
    frame["time"] = output_times(case)
    tp = pd.DataFrame(np.array(states), columns=list(TP_COLUMNS))
    return pd.concat([frame, tp], axis=1)


def run_reference(case: Case, vehicle: Vehicle, timing: Timing | None = None, on_rows=None) -> pd.DataFrame:
    forces = ForceModel(case, vehicle)
    pm = case.point_mass
    model = reference.ReferenceModel(case.planet, case.gravity, vehicle.mass_slug, vehicle.inertia_slug_ft2, forces, case.wind.steady_fps, case.wind.shear_fps_per_ft, pm)
    start = initial_physical(case)
    y0 = reference.initial_state(start["r_ecef_ft"], start["v_ecef_rel_fps"], start["T_ecef2b"], start["w_ib_b_rad_s"], case.planet)
    if pm is not None:
        y0 = y0[:6]  # translation only: the case prescribes the attitude
    times = output_times(case)
    schedules = list(case.inputs) + ([pm.bank_deg] if pm is not None else [])
    breaks = sorted({t for s in schedules for t in s.time_s})
    counting = _Counting(model)
    rows, stream = [], RowStream(on_rows)
    output_s = 0.0

    def on_state(t, y):  # each output row as soon as it is reached; not timed
        nonlocal output_s
        t0 = time.perf_counter()
        rows.append(trajectory_row(case, forces, model.evaluate(t, y)))
        stream.offer(rows)
        output_s += time.perf_counter() - t0

    t0 = time.perf_counter()
    reference.integrate(counting, y0, times, case.integrators.reference_rtol, case.integrators.reference_atol_ft, breaks, on_state)
    timing = timing or Timing()
    timing.seconds += time.perf_counter() - t0 - output_s
    timing.steps += round(case.duration_s / case.dt_s)
    timing.evaluations = counting.calls
    return pd.DataFrame(rows)

class _Counting:
    """Counts right-hand-side evaluations of a ReferenceModel."""

    def __init__(self, model):
        self.model = model
        self.calls = 0

    def rhs(self, t, y):
        self.calls += 1
        return self.model.rhs(t, y)


ENGINES = {"afrc": run_afrc, "reference": run_reference, "jsbsim": run_jsbsim, "flightpath": run_flightpath}
