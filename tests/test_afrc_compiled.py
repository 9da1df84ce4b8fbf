"""The compiled AFRC engine (harness.afrc.compiled) against the pure-Python
engine it replaced: tests/data/afrc_python_trajectories.npz holds the
trajectories the pure-Python run_afrc flew before the rewrite (every float
column; NESC cases 1-10 for 3 s and hl10_boost for 20 s with tp_rk2, 2 s
with rk2 and rk4).

The one difference is the quaternion norm of the range limits (TP section
14): the Python code took |q|^2 as numpy's q @ q, whose BLAS kernel sums
in an order of its own (with fused multiply-adds); the kernel sums
e0^2 + e1^2 + e2^2 + e3^2 left to right, one ulp apart in |q| now and
then.  The pre-rewrite code with that sum flies the compiled trajectories
bit for bit (checked while rewriting).  So the cases whose quaternion is
exact (no rotation: cases 1, 4-8, 10) must agree bit for bit, and the
others to round-off, in TOLERANCES: a few ulp of each quantity's scale
(positions ~2e7 ft: ulp 3.7e-9 ft; hl10_boost's moments are qbar S b
~1e6 ft lbf times coefficients), 10-100x the worst measured over these
runs (in brackets).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from harness import engines
from harness.afrc import compiled, integrator
from harness.afrc import state as S
from harness.case import load_case
from harness.engines.common import Timing
from harness.vehicle import load_vehicle

from test_vehicle_against_jsbsim import DATA, ROOT

STORED = np.load(DATA / "afrc_python_trajectories.npz")
RUNS = sorted({tuple(k.split("/")[:2]) for k in STORED.files})
QUATERNION_EXACT = {f"nesc_atmos_{n:02d}" for n in (1, 4, 5, 6, 7, 8, 10)}
TOLERANCES = {  # column name part -> largest difference allowed [measured]
    "gePosition_ft": 1e-7,  # ft [0]
    "altitudeMsl_ft": 1e-7,  # ft [0]
    "Velocity_ft_s": 1e-10,  # ft/s, Earth-relative and inertial [1.6e-12]
    "quatEcefToBody": 1e-13,  # [2.2e-15]
    "bodyAngularRateWrtEi_deg_s": 1e-11,  # deg/s [5.7e-13]
    "eulerAngle": 1e-11,  # deg [2.9e-13]
    "alpha_deg": 1e-11,  # deg [1.4e-13]
    "beta_deg": 1e-11,  # deg [7.6e-14]
    "trueAirspeed_ft_s": 1e-10,  # ft/s [1.6e-12]
    "mach": 1e-13,  # [1.8e-15]
    "dynamicPressure_lbf_ft2": 1e-10,  # psf [1.8e-12]
    "bodyForce_lbf": 1e-9,  # lbf, aerodynamic and external [7.5e-11]
    "bodyMoment_ftlbf": 1e-8,  # ft lbf [1.6e-10]
}


def fly(name: str, method: str, rows: int):
    case = load_case(ROOT / "cases" / f"{name}.toml")
    case = dataclasses.replace(case, duration_s=(rows - 1) * case.output_dt_s,
                               integrators=dataclasses.replace(case.integrators, afrc_method=method))
    timing = Timing()
    frame = engines.ENGINES["afrc"](case, load_vehicle(case.root, case.vehicle, [s.property for s in case.inputs]), timing)
    return frame, timing, case


@pytest.mark.parametrize("name,method", RUNS, ids=[f"{n}-{m}" for n, m in RUNS])
def test_compiled_trajectories_equal_the_pure_python_ones(name, method):
    columns = list(STORED[f"{name}/{method}/columns"])
    want = STORED[f"{name}/{method}/values"]
    frame, timing, case = fly(name, method, len(want))
    got = frame[columns].to_numpy()
    if name in QUATERNION_EXACT:
        assert np.array_equal(got, want, equal_nan=True)
    worst = dict(zip(columns, np.nanmax(np.abs(got - want), axis=0)))
    for part, limit in TOLERANCES.items():
        checked = {c: d for c, d in worst.items() if part in c}
        assert checked and max(checked.values()) <= limit, (part, checked)
    steps = round(case.duration_s / case.dt_s)
    per_step = {"tp_rk2": 1, "rk2": 2, "rk4": 4}[method]
    assert timing.steps == steps and timing.evaluations == per_step * steps + (method == "tp_rk2")


def test_one_machine_code_for_every_case():
    """Every case and method runs the same compiled loop: no per-run
    compilation (two vehicles, two methods, flown here so that the test
    holds alone too)."""
    from harness.vehicle import tape as vehicle_tape

    for name, method in (("nesc_atmos_06", "tp_rk2"), ("hl10_boost", "rk4")):
        case = load_case(ROOT / "cases" / f"{name}.toml")
        case = dataclasses.replace(case, duration_s=case.output_dt_s, integrators=dataclasses.replace(case.integrators, afrc_method=method))
        engines.ENGINES["afrc"](case, load_vehicle(case.root, case.vehicle, [s.property for s in case.inputs]))
    assert len(compiled.kernel(vehicle_tape.forces).advance.signatures) == 1


def test_the_latitude_guard_stops_the_compiled_run():
    # North at 30,000 ft/s (0.08 deg/s) from 89.8 deg: past 89.9 deg in 1.2 s.
    case = load_case(ROOT / "cases" / "nesc_atmos_06.toml")
    initial = dataclasses.replace(case.initial, lat_gd_deg=89.8, velocity_fps=(30000.0, 0.0, 0.0))
    case = dataclasses.replace(case, initial=initial, duration_s=3.0)
    with pytest.raises(integrator.LatitudeLimitError, match="beyond the TP's"):
        engines.ENGINES["afrc"](case, load_vehicle(case.root, case.vehicle))


def test_the_compiled_advance_with_warn_reports_the_limit_and_flies_on():
    # With warn, `advance` reports the first latitude past the limit and
    # flies on (to 89.93 deg here; at the pole itself the equations are
    # singular).
    case = load_case(ROOT / "cases" / "nesc_atmos_06.toml")
    initial = dataclasses.replace(case.initial, lat_gd_deg=89.8, velocity_fps=(30000.0, 0.0, 0.0))
    case = dataclasses.replace(case, initial=initial)
    from harness.vehicle import tape as vehicle_tape
    from harness.afrc import conversions
    from harness.engines.afrc import afrc_params
    from harness.vehicle.forces import ForceModel

    vehicle = load_vehicle(case.root, case.vehicle)
    p = afrc_params(case, vehicle, ForceModel(case, vehicle))
    ini = case.initial
    x = conversions.initial_state(ini.lat_gd_rad, ini.lon_rad, ini.alt_gd_ft, ini.euler_ned_rad, ini.velocity_frame,
                                  ini.velocity_fps, ini.rates_frame, ini.rates_rad_s, case.planet, p)
    model = (p.constants(), vehicle_tape.compile_vehicle(case, vehicle).tape)
    kernel = compiled.kernel(vehicle_tape.forces)
    x, _f_n, _n, beyond = kernel.advance(x, kernel.derivative(x, model), 2000, 0.001, integrator.TP_RK2, model, True)
    assert 89.9 < math.degrees(beyond) < 89.901
    assert 89.92 < math.degrees(x[S.LAT]) < 90.0
