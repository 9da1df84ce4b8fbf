"""The [trim] of a case, solved once before any engine flies, so that every
engine starts from the same steady flight: the case's initial pitch and the
free controls replaced by the solution (the controls as constant inputs,
which JSBSim is handed like any other input).

Target "level" (wings level, straight and level, unaccelerated): the speed,
the vertical speed over the ellipsoid and the pitch rate do not change at
t = 0 (harness.models.steady states the three accelerations).  They come
from the ECI truth equations (harness.engines.eci) with the harness's
reading of the vehicle, independent of the AFRC formulation and of JSBSim;
JSBSim's own accelerations at t = 0 are then held to the truth's of the case
as flown by the t = 0 identity check (harness.compare.identity).  `settings`
hold properties while solving (the controllers off, as the NESC F-16 is
trimmed before its autopilot engages); the case then flies with its own
schedules, and `start` records its accelerations at t = 0.  `set` holds
properties at a trimmed value in flight: F16_control's trim references,
which the SIMs set to their own trim in cases 13.x (SIM 05: no transient
when the autopilot engages; the file's constants, a trim in constant
gravity, pitch the aircraft up 0.015 deg and 0.3 ft); in cases 15 and 16
they fly F16_gnc with the file's constants (cases/nesc_atmos_15.toml).  Solved by scipy's
least_squares (Levenberg-Marquardt, tolerances at round-off): three
equations, three unknowns; the lateral equations are left as they are
(roll is not freed), as in the NESC F-16 cases' trim.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from harness.case import TRIM_PITCH, Case, CaseError, InputSchedule, Trim
from harness.engines import reference
from harness.models import rotations, steady
from harness.vehicle.model import Vehicle


def _with(case: Case, free: tuple[str, ...], values, settings=()) -> Case:
    """The case at one candidate: the pitch and the controls replaced, and
    `settings` held instead of those properties' schedules."""
    held = {name for name, _v in settings}
    initial = case.initial
    inputs = [s for s in case.inputs if s.property not in held] + [InputSchedule(n, (0.0,), (v,), "linear") for n, v in settings]
    for name, value in zip(free, values):
        if name == TRIM_PITCH:
            initial = replace(initial, pitch_deg=float(value))
        else:
            inputs.append(InputSchedule(name, (0.0,), (float(value),), "linear"))
    return replace(case, initial=initial, inputs=tuple(inputs))


def level_residuals(case: Case, vehicle: Vehicle) -> np.ndarray:
    """(dV/dt ft/s^2, d(v_D)/dt ft/s^2, dq/dt rad/s^2) at t = 0 by the ECI
    truth equations (the module's docstring)."""
    model, y0, _ = reference.case_model(case, vehicle, compiled=False)
    s = model.evaluate(0.0, y0)
    w_earth = np.array([0.0, 0.0, case.planet.rotation_rad_s])
    r, v = s["r_ecef_ft"], s["v_ecef_rel_fps"]
    a_rel = s["ydot"][3:6] - 2.0 * np.cross(w_earth, v) - np.cross(w_earth, np.cross(w_earth, r))  # ECI = ECEF axes at t = 0
    ini = case.initial
    T = rotations.T_ecef2ned(ini.lat_gd_rad, ini.lon_rad)
    return steady.level_residuals(T @ v, T @ a_rel, float(s["ydot"][11]), ini.lat_gd_rad, ini.alt_gd_ft, case.planet)


def initial_alpha_rad(case: Case) -> float:
    """The angle of attack at t = 0: the Earth-relative velocity less the
    wind, in body axes (TP eq. (19))."""
    ini = case.initial
    T_ned2b = rotations.dcm_from_euler(*ini.euler_ned_rad)
    v = np.array(ini.velocity_fps) if ini.velocity_frame == "body" else T_ned2b @ np.array(ini.velocity_fps)
    u, _v, w = v - T_ned2b @ np.array(case.wind.ned_fps(ini.alt_gd_ft))
    return math.atan2(w, u)


def trimmed(case: Case, vehicle: Vehicle) -> Case:
    """The case with its [trim] solved: the initial pitch and the free
    controls at the solution, `case.trim.solved` and `.residuals` set.
    CaseError if a free control is not a property the vehicle declares, or
    if no solution reaches the residual limits."""
    from scipy.optimize import least_squares

    trim = case.trim
    for i, name in enumerate(trim.free):
        if name != TRIM_PITCH and name not in vehicle.declared_properties:
            raise CaseError(case.path, f"trim.free[{i}]", f"{name!r} is not a property {case.vehicle} declares "
                                                          f"(its controls: {', '.join(vehicle.declared_properties) or 'none'})")
    guess = [case.initial.pitch_deg if name == TRIM_PITCH else vehicle.declared_properties[name] for name in trim.free]
    scale = np.array([1.0, 1.0, 1e-2])  # rad/s^2 against ft/s^2: a pitch acceleration of 0.01 rad/s^2 weighs as 1 ft/s^2

    def residuals(x):
        return level_residuals(_with(case, trim.free, x, trim.settings), vehicle) / scale

    bounded = any(map(math.isfinite, (*trim.low, *trim.high)))
    guess = [min(max(g, lo), hi) for g, lo, hi in zip(guess, trim.low, trim.high)]
    solution = least_squares(residuals, guess, method="trf" if bounded else "lm", bounds=(trim.low, trim.high),
                             xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=400)
    values = tuple(float(x) for x in solution.x)
    out = _with(case, trim.free, values)
    trimmed_values = {TRIM_PITCH: out.initial.pitch_deg, "alpha_deg": math.degrees(initial_alpha_rad(out))}
    out = replace(out, inputs=(*out.inputs, *(InputSchedule(p, (0.0,), (trimmed_values[source],), "linear") for p, source in trim.set)))
    res = level_residuals(_with(case, trim.free, values, trim.settings), vehicle)
    bad = [f"{name} {value:.3g} {unit} (limit {limit:g})" for (name, unit), value, limit in zip(steady.LEVEL_RESIDUALS, res, steady.LEVEL_LIMITS)
           if not abs(value) <= limit]
    if bad:
        within = "" if not bounded else f" within {', '.join(f'{lo:g}..{hi:g}' for lo, hi in zip(trim.low, trim.high))}"
        raise CaseError(case.path, "trim", f"no level trim found{within} from {', '.join(f'{n} = {g:g}' for n, g in zip(trim.free, guess))}: "
                                           f"{'; '.join(bad)} remain ({solution.message})")
    start = level_residuals(out, vehicle)  # the case as flown: its controllers on, `set` held
    solved = replace(trim, solved=tuple(zip(trim.free, values)),
                     residuals=tuple((name, float(value), unit) for (name, unit), value in zip(steady.LEVEL_RESIDUALS, res)),
                     start=tuple((name, float(value), unit) for (name, unit), value in zip(steady.LEVEL_RESIDUALS, start)))
    return replace(out, trim=solved)


def trim_json(trim: Trim) -> dict:
    """A solved trim as metrics.json holds it."""
    return {"target": trim.target, "solved": dict(trim.solved), "settings": dict(trim.settings), "set": dict(trim.set),
            "residuals": {name: {"value": value, "unit": unit} for name, value, unit in trim.residuals},
            "start": {name: {"value": value, "unit": unit} for name, value, unit in trim.start}}


def describe(trim: Trim) -> str:
    """A solved trim in one line."""
    held = f" with {', '.join(f'{n} = {v:g}' for n, v in trim.settings)}" if trim.settings else ""
    text = f"trim ({trim.target}{held}): " + ", ".join(f"{name} = {value:.10g}" for name, value in trim.solved) + \
        "; residuals " + ", ".join(f"{name} {value:.2g} {unit}" for name, value, unit in trim.residuals)
    if trim.settings:
        text += "; as flown at t = 0 " + ", ".join(f"{name} {value:.3g} {unit}" for name, value, unit in trim.start)
    return text
