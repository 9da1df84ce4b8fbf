"""The `afrc` engine: NASA/TP-2016-218956's equations of motion (the kernel
in harness.afrc) flown compiled around the compiled vehicle
(harness.vehicle.tape), its trajectory in the columns of
harness.compare.trajectory plus the TP's own states (`TP_COLUMNS`)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from harness.models import geodesy, gravity
from harness.compare import trajectory
from harness.vehicle import tape as vehicle_tape
from harness.afrc import compiled, conversions, derivc, integrator, multistep
from harness.afrc.state import DR, LAT, N_STATES, RATES, T
from harness.case import Case
from harness.engines.common import RowStream, Timing, reported_geodesy, require_finite
from harness.models.air_data import AirData, reads_attitude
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
        attitude_air=int(reads_attitude(vehicle.input_properties)),
    )


# The most steps one call of the compiled loop flies (about 0.2 s of the
# sphere, 2 s of the F-16): Python's signal handlers run only between calls,
# and a case's wall-time limit is a SIGALRM (harness.pipeline), so a typo'd
# dt is heard within STEPS_PER_CALL steps, not after the whole flight (an
# output interval of more steps flies in pieces).  A call's dispatch costs 14 us.
STEPS_PER_CALL = 200_000


def run_afrc(case: Case, vehicle: Vehicle, timing: Timing | None = None, on_rows=None) -> pd.DataFrame:
    """The TP's equations flown compiled (harness.afrc.compiled, the vehicle
    as harness.vehicle.tape compiles it), the states at the output times
    kept and turned into the trajectory's columns at once, compiled too
    (CompiledOutputs). A case that asks for JSBSim's integrator arrangement or a
    held wind ([models]) is stepped from Python, one compiled step or
    derivative at a time."""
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
    outputs = CompiledOutputs(case, p.constants(), compiled_vehicle.tape, on_rows)
    outputs.rows(1)[0] = x
    outputs.filled(1)
    timing = timing or Timing()
    stepped = case.integrators.afrc_method == "jsbsim" or case.models.wind_sampling == "held"
    advance = _by_output(_stepped(case, kernel, model), every) if stepped else _compiled(case, kernel, model, x)
    # output intervals a call: the compiled loop flies them all at once, or
    # a second of flight at a time for a live viewer (on_rows), and never
    # more than STEPS_PER_CALL steps; stepped from Python, one, as it always was
    chunk = 1 if stepped else max(1, min(round(1.0 / case.output_dt_s) if on_rows else len(case.output_times()),
                                         STEPS_PER_CALL // every))
    warned = ""  # the first crossing of the latitude limit, flown past on warning
    try:
        while outputs.n < len(outputs.X):
            t0 = Timing.now()
            x, n, beyond, filled = advance(x, outputs.rows(chunk))
            timing.add(t0)
            timing.steps += every * filled
            timing.evaluations += n
            if not math.isnan(beyond) and not warned:
                if case.integrators.afrc_latitude_limit == "stop":
                    raise integrator.LatitudeLimitError(integrator.latitude_message(beyond))
                warned = f"{integrator.latitude_message(beyond)}; flown on ([integrator.afrc] latitude_limit = \"warn\")"
            outputs.filled(filled)
        frame, tp = outputs.frames()
    except vehicle_tape.MalformedConditional as exc:
        raise compiled_vehicle.error(exc) from None
    frame["time"] = case.output_times()
    reported_geodesy(frame, case)
    out = pd.concat([frame, tp], axis=1)
    if warned:
        out.attrs["warnings"] = [warned]
    return out


class CompiledOutputs:
    """The TP states at the output times, and the trajectory's columns of
    them (harness.compare.trajectory.rows) at once: the physical states
    (conversions.physical_states) and the vehicle's loads at their air data
    (harness.vehicle.tape.loads_at), compiled.  `add` raises NonFiniteState
    for a state whose position, velocity, attitude or body rates are not
    finite, as harness.engines.common.Outputs does; `on_rows` receives the
    rows while the engine flies (RowStream).  The engine writes the states
    into `rows(k)`, the next k output times' rows, and hands over the
    first `filled(k)` of them."""

    def __init__(self, case: Case, constants, tape, on_rows=None):
        self.case, self.constants, self.tape = case, constants, tape
        self.X = np.empty((len(case.output_times()), N_STATES))
        self.n = 0
        self.stream = RowStream(on_rows)

    def rows(self, k: int) -> np.ndarray:
        """The rows of the next (up to) k output times, to be written."""
        return self.X[self.n : self.n + k]

    def filled(self, k: int) -> None:
        """The next k rows hold their states: NonFiniteState at the first
        whose outputs are not finite."""
        first, self.n = self.n, self.n + k
        finite = np.isfinite(self.X[first : self.n]).all(axis=1)
        if not finite.all():
            self._physical(first + int(np.argmin(finite)), self.n)
        self.stream.offer(self.n, lambda sent: pd.DataFrame(self.columns(sent, self.n)[0]).to_dict("records"))

    def _physical(self, first: int, last: int) -> conversions.PhysicalStates:
        X = self.X[first:last]
        ps = conversions.physical_states(X, self.constants)
        finite = np.isfinite(ps.r_ecef_ft).all(1) & np.isfinite(ps.v_eci_fps).all(1) & np.isfinite(ps.T_ecef2b).all((1, 2)) & np.isfinite(X[:, RATES]).all(1)
        if not finite.all():
            k = int(np.argmin(finite))
            require_finite(X[k, T], position_ecef_ft=ps.r_ecef_ft[k], velocity_eci_fps=ps.v_eci_fps[k], attitude_T_ecef2b=ps.T_ecef2b[k],
                           body_rates_rad_s=X[k, RATES])
        return ps

    def columns(self, first: int, last: int) -> tuple[dict, conversions.PhysicalStates]:
        """The trajectory columns of states first..last-1, and their physical states."""
        X, ps = self.X[first:last], self._physical(first, last)
        loads = vehicle_tape.loads_at(ps.air, self.tape)
        air = {name: ps.air[:, k] for k, name in enumerate(AirData._fields)}
        columns = trajectory.rows(X[:, T], ps.r_ecef_ft, ps.v_eci_fps, ps.v_ecef_rel_fps, ps.T_ecef2b, X[:, RATES], ps.g_ecef_ftps2,
                                  ps.earth_angle_rad, air, loads[:, 0:3], loads[:, 3:6], self.case.planet, loads[:, 6:9], loads[:, 9:12])
        return columns, ps

    def frames(self) -> tuple[pd.DataFrame, pd.DataFrame]:
        """The trajectory and the TP's own columns (TP_COLUMNS)."""
        columns, ps = self.columns(0, self.n)
        tp = np.column_stack([self.X[: self.n], ps.h_dot_fps, ps.euler_rates_lv_rad_s])
        return pd.DataFrame(columns), pd.DataFrame(tp, columns=list(TP_COLUMNS))


def _compiled(case: Case, kernel, model, x):
    """advance(x, rows) -> (x, evaluations, beyond, rows filled) by the
    compiled loop (kernel.fly), an output interval a row, as many as the
    rows a call.  tp_rk2's seed is one DERIVC call (TP section 15); the
    machine code is loaded (or compiled) here by a call of no steps, so it
    is not timed."""
    method = integrator.method_code(case.integrators.afrc_method)
    tp_rk2 = method == integrator.TP_RK2
    state = {"f_n": kernel.derivative(x, model) if tp_rk2 else np.zeros_like(x), "seed": int(tp_rk2)}
    every = case.steps_per_output
    warn = case.integrators.afrc_latitude_limit == "warn"
    kernel.fly(x, state["f_n"], every, case.dt_s, method, model, warn, np.empty((0, len(x))))

    def pieces(x):
        """One output interval of more than STEPS_PER_CALL steps, in calls
        of at most that many (kernel.advance: fly's own step), stopping
        where fly would."""
        evaluations, beyond, left = 0, math.nan, every
        while left:
            n = min(left, STEPS_PER_CALL)
            x, state["f_n"], k, beyond_k = kernel.advance(x, state["f_n"], n, case.dt_s, method, model, warn)
            evaluations, left = evaluations + k, left - n
            if math.isnan(beyond):
                beyond = beyond_k
            if (not warn and not math.isnan(beyond)) or not np.isfinite(x).all():
                break
        return x, evaluations, beyond

    def advance(x, rows):
        if every > STEPS_PER_CALL:  # then a row a call (run_afrc's chunk)
            x, evaluations, beyond = pieces(x)
            rows[0], filled = x, 1
        else:
            x, state["f_n"], evaluations, beyond, filled = kernel.fly(x, state["f_n"], every, case.dt_s, method, model, warn, rows)
        seed, state["seed"] = state["seed"], 0
        return x, evaluations + seed, beyond, filled

    return advance


def _by_output(advance, every: int):
    """advance(x, rows) -> (x, evaluations, beyond, rows filled) of an
    advance(x, n) -> (x, evaluations, beyond) of n steps."""

    def by_output(x, rows):
        evaluations = 0
        for k in range(len(rows)):
            x, n, beyond = advance(x, every)
            evaluations += n
            rows[k] = x
            if not math.isnan(beyond):
                return x, evaluations, beyond, k + 1
        return x, evaluations, math.nan, len(rows)

    return by_output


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
    warn = case.integrators.afrc_latitude_limit == "warn"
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
                if integrator.range_limits(x_next, warn) and not warn:
                    return x_next, evaluations, x_next[LAT]
            else:
                if state["f_n"] is None:
                    state["f_n"] = kernel.derivative(x, m) if method == integrator.TP_RK2 else np.zeros_like(x)
                    evaluations += int(method == integrator.TP_RK2)
                x_next, state["f_n"], k, beyond = kernel.advance(x, state["f_n"], 1, case.dt_s, method, m, warn)
                evaluations += k
                if not math.isnan(beyond) and not warn:
                    return x_next, evaluations, beyond
            state["height_ft"] = start_ft  # the next multistep derivative's wind
            x = x_next
        return x, evaluations, math.nan

    return advance
