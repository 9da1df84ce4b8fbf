"""The `afrc` engine: NASA/TP-2016-218956's equations of motion (the kernel
in harness.afrc) flown compiled around the compiled vehicle
(harness.vehicle.tape), its trajectory in the columns of
harness.compare.trajectory plus the TP's own states (`TP_COLUMNS`)."""

from __future__ import annotations

import math
import time

import numpy as np
import pandas as pd

from harness.models import gravity
from harness.vehicle import tape as vehicle_tape
from harness.afrc import compiled, conversions, derivc, integrator
from harness.case import Case
from harness.engines.common import RowStream, Timing, trajectory_row
from harness.vehicle import Vehicle
from harness.vehicle.forces import ForceModel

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
    as harness.vehicle.tape compiles it); the outputs from the Python force
    model, which gives the same forces and moments."""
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
    method = integrator.method_code(case.integrators.afrc_method)
    every = case.steps_per_output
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
        f_n = kernel.derivative(x, model) if method == integrator.TP_RK2 else np.zeros_like(x)
        evaluations = 1 if method == integrator.TP_RK2 else 0
        kernel.advance(x, f_n, 0, case.dt_s, method, model, False)
        for _ in range(len(case.output_times()) - 1):
            t0 = time.perf_counter()
            x, f_n, n, beyond = kernel.advance(x, f_n, every, case.dt_s, method, model, False)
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
    frame["time"] = case.output_times()
    tp = pd.DataFrame(np.array(states), columns=list(TP_COLUMNS))
    return pd.concat([frame, tp], axis=1)
