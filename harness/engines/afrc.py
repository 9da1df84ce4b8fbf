"""The `afrc` engine: NASA/TP-2016-218956's equations of motion (the kernel
in harness.afrc) flown compiled around the compiled vehicle
(harness.vehicle.tape), its trajectory in the columns of
harness.compare.trajectory plus the TP's own states (`TP_COLUMNS`)."""

from __future__ import annotations

import math
import time

import numpy as np
import pandas as pd

from harness.models import geodesy, gravity
from harness.vehicle import tape as vehicle_tape
from harness.afrc import compiled, conversions, derivc, integrator, multistep
from harness.afrc.state import DR, LAT, T
from harness.case import Case
from harness.engines.common import Outputs, Timing, reported_geodesy
from harness.vehicle import Vehicle
from harness.vehicle.forces import ForceModel

# The TP's states (harness.afrc.state, its units), then h-dot (eqs. (182),
# (184)) and the Euler-angle rates relative to the lv-frame (eqs. (179)-(181)).
TP_COLUMNS = (
    "tp_t", "tp_p", "tp_q", "tp_r", "tp_RUh", "tp_psih", "tp_Wh", "tp_e0", "tp_e1", "tp_e2", "tp_e3", "tp_dR", "tp_lambda", "tp_theta",
    "tp_hdot_ft_s", "tp_phidot_rad_s", "tp_thetadot_rad_s", "tp_psidot_rad_s",
)


def afrc_params(case: Case, vehicle: Vehicle, force_model) -> derivc.Params:
    pl, models = case.planet, case.models
    J = vehicle.inertia_slug_ft2  # [[Ixx, -Ixy, -Ixz], ...], TP eq. (156)
    return derivc.Params(
        pl.semimajor_ft, pl.semiminor_ft, pl.gm_ft3_s2, pl.rotation_rad_s, gravity.zonal_for(pl, case.gravity),
        vehicle.mass_slug, J[0, 0], J[1, 1], J[2, 2], -J[0, 1], -J[0, 2], -J[1, 2],
        case.wind.steady_fps, case.wind.shear_fps_per_ft, force_model,
        gravity_jsbsim=int(models.gravity_formula == "jsbsim"),
        atmosphere_geodetic=int(models.atmosphere_height == "geodetic"),
        wind_geocentric=int(models.wind_frame == "geocentric"),
        hold_dt_s=case.dt_s if models.input_sampling == "held" else 0.0,
    )


def run_afrc(case: Case, vehicle: Vehicle, timing: Timing | None = None, on_rows=None) -> pd.DataFrame:
    """The TP's equations flown compiled (harness.afrc.compiled, the vehicle
    as harness.vehicle.tape compiles it); the outputs from the Python force
    model, which gives the same forces and moments.  A case that asks for
    JSBSim's integrator arrangement or a held wind ([models]) is stepped
    from Python, one compiled step or derivative at a time."""
    forces = ForceModel(case, vehicle)
    p = afrc_params(case, vehicle, forces)
    compiled_vehicle = vehicle_tape.compile_vehicle(case, vehicle)
    model = (p.constants(), compiled_vehicle.tape)
    kernel = compiled.kernel(vehicle_tape.forces)
    ini = case.initial
    x = conversions.initial_state(
        ini.lat_gd_rad, ini.lon_rad, ini.alt_gd_ft, ini.euler_ned_rad, ini.velocity_frame, ini.velocity_fps,
        ini.rates_frame, ini.rates_rad_s, case.planet, p,
    )
    every = case.steps_per_output
    outputs, states = Outputs(case, forces, on_rows=on_rows), []

    constants = p.constants()

    def record(x):
        ps = conversions.physical_state(x, p, constants)
        outputs.add(ps)
        states.append([*x, ps["h_dot_fps"], *ps["euler_rates_lv_rad_s"]])

    record(x)
    timing = timing or Timing()
    stepped = case.integrators.afrc_method == "jsbsim" or case.models.wind_sampling == "held"
    advance = _stepped(case, kernel, model) if stepped else _compiled(case, kernel, model, x)
    try:
        for _ in range(len(case.output_times()) - 1):
            t0 = time.perf_counter()
            x, n, beyond = advance(x, every)
            timing.seconds += time.perf_counter() - t0
            timing.steps += every
            timing.evaluations += n
            if not math.isnan(beyond):
                raise integrator.LatitudeLimitError(integrator.latitude_message(beyond))
            record(x)
    except vehicle_tape.MalformedConditional as exc:
        raise compiled_vehicle.error(exc) from None
    frame = outputs.frame()
    frame["time"] = case.output_times()
    reported_geodesy(frame, case)
    tp = pd.DataFrame(np.array(states), columns=list(TP_COLUMNS))
    return pd.concat([frame, tp], axis=1)


def _compiled(case: Case, kernel, model, x):
    """advance(x, n) -> (x, evaluations, beyond) by the compiled loop, n
    steps a call.  tp_rk2's seed is one DERIVC call (TP section 15); the
    machine code is loaded (or compiled) here by a call of no steps, so it
    is not timed."""
    method = integrator.method_code(case.integrators.afrc_method)
    tp_rk2 = method == integrator.TP_RK2
    state = {"f_n": kernel.derivative(x, model) if tp_rk2 else np.zeros_like(x), "seed": int(tp_rk2)}
    kernel.advance(x, state["f_n"], 0, case.dt_s, method, model, False)

    def advance(x, n):
        x, state["f_n"], evaluations, beyond = kernel.advance(x, state["f_n"], n, case.dt_s, method, model, False)
        seed, state["seed"] = state["seed"], 0
        return x, evaluations + seed, beyond

    return advance


def _stepped(case: Case, kernel, model):
    """advance(x, n) one step at a time from Python: JSBSim's integrator
    arrangement (harness.afrc.multistep) or, with a held wind, the case's
    own method one compiled step at a time.  A held wind reaches the
    derivatives one step late, as the JSBSim engine sets it before each
    step: the multistep derivative at x_n sees the wind of the height of
    x_(n-1), and none at x_0 (JSBSim's run_ic computes it before the wind
    is set).  That is exact only for a multistep method, whose derivatives
    are all at step points: a one-step method sees the wind of the height
    at each step's start, JSBSim's lag having no one-step equivalent."""
    c, tape = model
    held = case.models.wind_sampling == "held"
    emulate = case.integrators.afrc_method == "jsbsim"
    multi = multistep.Multistep(case.integrators.jsbsim, multistep.TP_GROUPS, time_index=T) if emulate else None
    method = None if emulate else integrator.method_code(case.integrators.afrc_method)
    wind = case.wind
    state = {"f_n": None, "height_ft": None}

    def constants_at(height_ft):
        if not held:
            return c
        ned = (0.0, 0.0, 0.0) if height_ft is None else tuple(float(w) for w in wind.ned_fps(height_ft))
        return c._replace(wind_ned_fps=ned, wind_shear_ned_per_s=(0.0, 0.0, 0.0))

    def height(x):
        return geodesy.tp_geodetic_scalar(c.semimajor_ft + x[DR], x[LAT], c.semimajor_ft, c.semiminor_ft)[1]

    def advance(x, n):
        evaluations = 0
        for _ in range(n):
            start_ft = height(x) if held else None
            # a multistep derivative: the height one step before; a one-step method: its step's start
            m = (constants_at(state["height_ft"] if emulate else start_ft), tape)
            if emulate:
                f = kernel.derivative(x, m)
                x_next = multi.step(x, f, case.dt_s)
                evaluations += 1
                if integrator.range_limits(x_next, False):
                    return x_next, evaluations, x_next[LAT]
            else:
                if state["f_n"] is None:
                    state["f_n"] = kernel.derivative(x, m) if method == integrator.TP_RK2 else np.zeros_like(x)
                    evaluations += int(method == integrator.TP_RK2)
                x_next, state["f_n"], k, beyond = kernel.advance(x, state["f_n"], 1, case.dt_s, method, m, False)
                evaluations += k
                if not math.isnan(beyond):
                    return x_next, evaluations, beyond
            state["height_ft"] = start_ft  # the next multistep derivative's wind
            x = x_next
        return x, evaluations, math.nan

    return advance
