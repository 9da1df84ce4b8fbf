"""The AFRC integration loop compiled with numba (harness.jit): DERIVC
(harness.afrc.derivc) around a compiled force function, the integrator's
step (harness.afrc.integrator.make_step) and the range limits, many steps a
call, so Python is entered once per output interval.

The force function is an argument, as poliastro's `cowell(k, r, v, tofs,
f=...)` takes its perturbation: `kernel(forces)` compiles the loop around
any jitted `forces(air, vehicle) -> (Fx, Fy, Fz, L, M, N)` (body axes, lbf
and ft lbf, about the CG), `air` the fields of
harness.models.air_data.AirData in order and `vehicle` whatever data the
function takes (the engine passes harness.vehicle.tape's).  The kernel
knows no vehicle code."""

from __future__ import annotations

import math
from functools import lru_cache
from typing import NamedTuple

import numpy as np

from harness.afrc.derivc import airmass, rates
from harness.afrc.integrator import make_step, range_limits
from harness.afrc.state import LAT
from harness.jit import njit


class Kernel(NamedTuple):
    derivative: object  # derivative(x, model) -> xdot, model = (harness.afrc.derivc.Constants, vehicle data)
    advance: object  # advance(x, f_n, n_steps, dt, method, model, warn) -> (x, f_n, evaluations, beyond)
    fly: object  # fly(x, f_n, every, dt, method, model, warn, rows) -> (x, f_n, evaluations, beyond, rows filled)


@lru_cache(maxsize=None)
def kernel(forces) -> Kernel:
    """The loop compiled around `forces` (once per function; numba caches
    the machine code on disk)."""

    def derivative(x, model):
        c, vehicle = model
        air, geometry = airmass(x, c)
        return rates(x, c, geometry, forces(air, vehicle))[0]

    derivative = njit(derivative)
    step = njit(make_step(derivative))

    def advance(x, f_n, n_steps, dt, method, model, warn):
        """`n_steps` steps of `method` (harness.afrc.integrator's code) from
        x, with tp_rk2's saved derivative f_n.  Returns (x, f_n, evaluations,
        beyond): `beyond` is the first latitude past the limit (NaN if none);
        without `warn` the steps stop at its state."""
        x, f_n, work = x.copy(), f_n.copy(), np.empty_like(x)  # the caller's arrays are left as they were
        evaluations = 0
        beyond = math.nan
        for _ in range(n_steps):
            evaluations += step(x, f_n, dt, method, model, work)
            lam = x[LAT]
            if range_limits(x, warn) and math.isnan(beyond):
                beyond = lam
                if not warn:
                    break
        return x, f_n, evaluations, beyond

    advance = njit(advance)

    def fly(x, f_n, every, dt, method, model, warn, rows):
        """`advance` `every` steps at a time, the state after each call
        into the next row of `rows` (the states at the next output times):
        many output intervals a call, as numba's dispatch of these
        arguments costs 14 us a call (0.14 us a step at 100 steps an
        output).  Stops after a row that is not finite (its caller names
        it) and, without `warn`, after the latitude limit.  Returns (x,
        f_n, evaluations, beyond, rows filled)."""
        evaluations = 0
        beyond = math.nan
        for k in range(rows.shape[0]):
            x, f_n, n, beyond_k = advance(x, f_n, every, dt, method, model, warn)
            evaluations += n
            rows[k] = x
            if math.isnan(beyond):
                beyond = beyond_k
            if (not warn and not math.isnan(beyond)) or not np.isfinite(x).all():
                return x, f_n, evaluations, beyond, k + 1
        return x, f_n, evaluations, beyond, rows.shape[0]

    return Kernel(derivative, advance, njit(fly))
