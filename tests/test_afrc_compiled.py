"""The compiled AFRC engine (harness.afrc.compiled) held to its stored
trajectories, tests/data/afrc_trajectories.npz (every float column; NESC
cases 1-10 for 3 s and hl10_boost for 20 s with tp_rk2, 2 s with rk2 and
rk4): a regression pin, not an independent reference (the names say so).
The same cases are held to independent references elsewhere: NESC cases
1-10 against the published SIMs' band (tests/test_against_nesc.py) and
every case against the ECI reference engine by its [tolerances]
(tests/test_gate.py's `harness gate cases/`).

History: the file first held the trajectories of the pure-Python engine
the compiled one replaced, which the compiled engine flew bit for bit on
every case whose quaternion is exact (no rotation) and to round-off on the
others (the quaternion norm was summed in another order).  It was made
anew on 2026-12-15 when the range limits stopped rounding the longitude
to ulp(pi) every step (harness.afrc.integrator._wrap_pi; the NESC band
found it): the change moved the east position by up to 2.3e-7 ft in 3 s
(case 6), and nothing that does not depend on the longitude; cases 4 and 5
now also start spinning (10, 20, 30 deg/s, from the NESC data).  It was
made anew once more when the output columns came to be computed for all
output times at once (harness.compare.trajectory.rows): one value of the
whole file moved, hl10_boost rk2's Euler pitch at one time, by 1 ulp
(1.8e-15 deg; numpy's arctan2 and power over an array against their scalar
path); the states and every other value came back bit for bit.

On 2026-12-22 a machine of another kind (AMD EPYC, OpenBLAS's Haswell
kernel) flew every run a few ulp away from the file, whose machine this
is not: numpy's `@` in the initialization (harness.afrc.conversions)
goes to the BLAS kernel OpenBLAS picks for the processor, which sums in
its own order, and numpy's array sin, arctan2 and power take SIMD paths
by processor too.  The 3-s runs came back within 2 ulp of each column's
largest value (the integrated states bit for bit); hl10_boost's 20-s
closed loop grows its few-ulp start to 1.2x what a 1-ulp nudge of every
initial condition grows to (3.4e-13 deg of lv roll at 20 s).  So each
column is held to 8x that nudge's spread plus 4 ulp of its largest value:
what the arithmetic of another machine can move, while any change of an
equation or a constant moves a trajectory by orders of magnitude more.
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

STORED = np.load(DATA / "afrc_trajectories.npz")
RUNS = sorted({tuple(k.split("/")[:2]) for k in STORED.files})
def fly(name: str, method: str, rows: int):
    case = load_case(ROOT / "cases" / f"{name}.toml")
    case = dataclasses.replace(case, duration_s=(rows - 1) * case.output_dt_s,
                               integrators=dataclasses.replace(case.integrators, afrc_method=method))
    timing = Timing()
    frame = engines.ENGINES["afrc"](case, load_vehicle(case.root, case.vehicle, [s.property for s in case.inputs]), timing)
    return frame, timing, case


def nudged(case):
    """`case` with every nonzero initial condition one ulp larger."""
    ini = case.initial

    def up(v):
        return tuple(up(e) for e in v) if isinstance(v, tuple) else float(np.nextafter(v, np.inf)) if v else v

    numeric = [f.name for f in dataclasses.fields(ini) if not isinstance(getattr(ini, f.name), str)]
    return dataclasses.replace(case, initial=dataclasses.replace(ini, **{n: up(getattr(ini, n)) for n in numeric}))


@pytest.mark.parametrize("name,method", RUNS, ids=[f"{n}-{m}" for n, m in RUNS])
def test_regression_pin_the_trajectories_equal_their_stored_ones(name, method):
    columns = list(STORED[f"{name}/{method}/columns"])
    want = STORED[f"{name}/{method}/values"]
    frame, timing, case = fly(name, method, len(want))
    got = frame[columns].to_numpy()
    other = nudged(case)
    spread = np.abs(engines.ENGINES["afrc"](other, load_vehicle(other.root, other.vehicle, [s.property for s in other.inputs]))[columns].to_numpy() - got)
    limit = 8.0 * np.nanmax(spread, axis=0) + 4.0 * np.spacing(np.nanmax(np.abs(want), axis=0))
    error = np.abs(got - want)
    assert np.array_equal(np.isnan(got), np.isnan(want))
    assert np.all(np.nan_to_num(error) <= limit), {c: (e, l) for c, e, l in zip(columns, np.nanmax(error, axis=0), limit) if e > l}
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
    assert len(compiled.kernel(vehicle_tape.forces).fly.signatures) == 1  # fly runs advance inside it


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


def _assert_bit_for_bit(got, want):
    assert list(got.columns) == list(want.columns) and got.shape == want.shape
    for column in want.columns:
        assert np.array_equal(got[column].to_numpy(), want[column].to_numpy(), equal_nan=True), column


@pytest.mark.parametrize("name,method", [("nesc_atmos_06", "tp_rk2"), ("hl10_boost", "rk4")])
@pytest.mark.parametrize("per_interval", [1, 3])
def test_a_flight_split_into_calls_of_the_compiled_loop_is_bit_for_bit_the_flight_in_one(name, method, per_interval, monkeypatch):
    """STEPS_PER_CALL bounds a call of the compiled loop so a wall-time
    limit is heard between calls; the state and the tp_rk2 derivative
    carry across a call, so the split changes no bit: here one output
    interval a call (100 and 20 steps), and an interval in three calls and
    a remainder (33 + 33 + 33 + 1, 6 + 6 + 6 + 2), against the whole flight in one."""
    from harness.engines import afrc

    case = load_case(ROOT / "cases" / f"{name}.toml")
    case = dataclasses.replace(case, duration_s=3.0, integrators=dataclasses.replace(case.integrators, afrc_method=method))
    vehicle = load_vehicle(case.root, case.vehicle, [s.property for s in case.inputs])
    whole, whole_timing = afrc.run_afrc(case, vehicle), Timing()
    afrc.run_afrc(case, vehicle, whole_timing)
    monkeypatch.setattr(afrc, "STEPS_PER_CALL", case.steps_per_output // per_interval)
    split_timing = Timing()
    split = afrc.run_afrc(case, vehicle, split_timing)
    _assert_bit_for_bit(split, whole)
    assert (split_timing.steps, split_timing.evaluations) == (whole_timing.steps, whole_timing.evaluations)


def test_an_interval_flown_in_pieces_stops_and_warns_where_the_whole_one_does(monkeypatch):
    """The pieces of an output interval stop at the latitude limit as
    kernel.fly does, and with warn fly on bit for bit: north at 30,000 ft/s
    from 89.8 deg, past 89.9 deg in 1.2 s, case 6's 100 steps an output in
    pieces of 33."""
    from harness.engines import afrc

    case = load_case(ROOT / "cases" / "nesc_atmos_06.toml")
    case = dataclasses.replace(case, duration_s=2.0, initial=dataclasses.replace(case.initial, lat_gd_deg=89.8, velocity_fps=(30000.0, 0.0, 0.0)))
    warned = dataclasses.replace(case, integrators=dataclasses.replace(case.integrators, afrc_latitude_limit="warn"))
    vehicle = load_vehicle(case.root, case.vehicle)

    def flown(c):
        try:
            return afrc.run_afrc(c, vehicle)
        except integrator.LatitudeLimitError as exc:
            return str(exc)

    whole = [flown(case), flown(warned)]
    monkeypatch.setattr(afrc, "STEPS_PER_CALL", 33)
    pieces = [flown(case), flown(warned)]
    assert isinstance(whole[0], str) and "beyond the TP's" in whole[0] and pieces[0] == whole[0]
    assert pieces[1].attrs["warnings"] == whole[1].attrs["warnings"] and len(whole[1].attrs["warnings"]) == 1
    _assert_bit_for_bit(pieces[1], whole[1])
