"""The AFRC integration loop compiled with numba (harness.jit): DERIVC
(harness.afrc.derivc) around the compiled vehicle (harness.vehicle_tape),
the integrator's step (harness.afrc.integrator.make_step) and the range
limits, many steps a call, so Python is entered once per output interval."""

from __future__ import annotations

import math

from harness.afrc.derivc import airmass, rates
from harness.afrc.integrator import make_step, range_limits
from harness.afrc.state import LAT
from harness.jit import njit
from harness.vehicle_tape import forces


@njit
def derivative(x, model):
    """xdot for model = (harness.afrc.derivc.Constants, vehicle Tape)."""
    c, tape = model
    air, geometry = airmass(x, c)
    return rates(x, c, geometry, forces(air, tape))[0]


_step = njit(make_step(derivative))


@njit
def advance(x, f_n, n_steps, dt, method, model, warn):
    """`n_steps` steps of `method` (harness.afrc.integrator's code) from x,
    with tp_rk2's saved derivative f_n.  Returns (x, f_n, evaluations,
    beyond): `beyond` is the first latitude past the limit (NaN if none);
    without `warn` the steps stop at its state."""
    evaluations = 0
    beyond = math.nan
    for _ in range(n_steps):
        x, f_n, n = _step(x, f_n, dt, method, model)
        evaluations += n
        lam = x[LAT]
        if range_limits(x, warn) and math.isnan(beyond):
            beyond = lam
            if not warn:
                break
    return x, f_n, evaluations, beyond
