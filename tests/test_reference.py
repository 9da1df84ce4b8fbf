"""The reference (truth) engine held to independent references in the
default run: on short flights it must agree with the AFRC engine (the TP's
equations, a formulation that shares none of its equations of motion) and
with the point-mass flight-path engine (seed 001), through aerodynamics,
wind shear, body rates relative to the air, step inputs and the zonal
terms beyond J2; and its bookkeeping (output times, timing, the name of a
part that is not finite, stops at input breakpoints) must say what it did.

The 30 s NESC comparisons of the reference run only under `pytest -m slow`
(tests/test_against_nesc.py); the mutation check (tools/mutation.py) found
that, without these, changes to the reference's air-relative velocity,
height, dynamic pressure or gravity-model choice went unnoticed.
"""

from __future__ import annotations

import dataclasses
import math
import time
from pathlib import Path

import numpy as np
import pytest

from harness import jit, pipeline
from harness.case import load_case
from harness.engines import reference
from harness.engines.common import NonFiniteState, Outputs, Timing
from harness.models import planet

ROOT = Path(__file__).resolve().parent.parent
ROUND = planet.preset("wgs84").replace(rotation_rad_s=0.0)
CALM = (0.0, 0.0, 0.0)  # no wind, no shear (ft/s, (ft/s)/ft)


def _flown(name: str, seconds: float, engines: list[str]):
    case = load_case(ROOT / "cases" / f"{name}.toml")
    case = dataclasses.replace(case, duration_s=seconds, recorded=(), band=None, tolerances=())
    result = pipeline.fly_loaded(case, pipeline.vehicle_for(case), engines)
    assert result.failure is None, result.failure
    return result


# name, seconds, the independent engine, position bound (ft), attitude bound
# (rad), and the measured differences: the AFRC engine's truncation (its
# TP RK2, second order) or, for the point mass, round-off; bounds ~4x them
FLIGHTS = [
    # the tumbling brick with aerodynamic damping: rates relative to the air,
    # the aero moments, J2 on the rotating WGS-84
    ("nesc_atmos_03", 10.0, "afrc", 1e-7, 2e-7, "TP RK2 at dt = 0.001 s; measured 2.2e-8 ft, 6.3e-8 rad"),
    # the sphere in a wind shear: drag off the vertical, wind in height
    ("nesc_atmos_08", 10.0, "afrc", 1e-6, None, "TP RK2 at dt = 0.001 s; measured 2.6e-7 ft"),
    # the lifting body's boost: lift, thrust, step inputs, J2
    ("hl10_boost", 20.0, "afrc", 1.5e-3, 5e-5, "TP RK2 at dt = 0.005 s; measured 3.8e-4 ft, 2.0e-5 rad"),
    # the point-mass entry: J4, a prescribed bank, the reference in point-mass mode
    ("afe_entry", 40.0, "flightpath", 3e-7, None, "seed 001's equations vs the ECI ones, round-off; measured 6.6e-8 ft"),
]


@pytest.mark.parametrize("name, seconds, other, position_ft, attitude_rad, why", FLIGHTS, ids=[f[0] for f in FLIGHTS])
def test_the_reference_flies_beside_an_independent_engine(name, seconds, other, position_ft, attitude_rad, why):
    result = _flown(name, seconds, [other, "reference"])
    d = result.differences[f"{other}-reference"]
    assert np.max(d["position_error_ft"]) < position_ft, why
    if attitude_rad is not None:
        assert np.max(d["attitude_error_rad"]) < attitude_rad, why
    frame = result.frames["reference"]
    np.testing.assert_array_equal(frame["time"].to_numpy(), result.case.output_times())
    # the gravitation each reports, at points under a micro-foot apart (hl10:
    # 1.5e-3 ft, 5e-11 ft/s^2 of gradient): the same field
    g_columns = [f"gravityEcef_ft_s2_{a}" for a in "XYZ"]
    g_other, g_ref = result.frames[other][g_columns].to_numpy(), frame[g_columns].to_numpy()
    assert np.max(np.abs(g_other - g_ref)) < 1e-9  # ft/s^2


def test_a_wind_off_the_prime_meridian_flies_beside_the_afrc_engine():
    # Case 8's east wind lies along ECEF Y alone at longitude 0; at 40 deg
    # east it has an ECEF X part too (-sin(lon) times the east wind), which
    # the reference subtracts from the Earth-relative velocity like the
    # others.  Bound as case 8's above: the AFRC's TP RK2 at dt = 0.001 s
    # (the TP's lv-frame wind, eqs. (13)-(15)); measured 2.9e-7 ft.
    case = load_case(ROOT / "cases" / "nesc_atmos_08.toml")
    case = dataclasses.replace(case, duration_s=10.0, recorded=(), band=None, tolerances=(),
                               initial=dataclasses.replace(case.initial, lon_deg=40.0))
    result = pipeline.fly_loaded(case, pipeline.vehicle_for(case), ["afrc", "reference"])
    assert result.failure is None, result.failure
    assert np.max(result.differences["afrc-reference"]["position_error_ft"]) < 1e-6


def test_at_rest_in_the_air_the_angles_are_zero_as_jsbsim_has_them():
    # NESC case 1 at t = 0: no air velocity, so atan2 has no angle to give;
    # JSBSim (FGAuxiliary) reports alpha = beta = 0 there, and so must the
    # reference (TP eqs. (19), (199) with their guards)
    result = _flown("nesc_atmos_01", 0.1, ["reference", "jsbsim"])
    for engine in ("reference", "jsbsim"):
        first = result.frames[engine].iloc[0]
        assert first["trueAirspeed_ft_s"] == 0.0 and first["alpha_deg"] == 0.0 and first["beta_deg"] == 0.0, engine


def test_the_reference_with_jsbsims_integrators_reports_the_output_times():
    # reference_method = "jsbsim" (harness explain's emulation) steps at dt_s
    # and reports a row every steps_per_output steps: at the case's times
    case = dataclasses.replace(load_case(ROOT / "cases" / "nesc_atmos_06.toml"), duration_s=0.5)
    case = dataclasses.replace(case, integrators=dataclasses.replace(case.integrators, reference_method="jsbsim"))
    frame = reference.run_reference(case, pipeline.vehicle_for(case))
    np.testing.assert_array_equal(frame["time"].to_numpy(), case.output_times())


def test_the_reference_counts_its_steps_and_times_only_its_integration(monkeypatch):
    # Writing a row is not timed: made to take 50 ms of this thread's CPU a
    # row, the 6 rows' 0.3 s must be outside timing.seconds and
    # timing.cpu_seconds (what a sweep's ideal is computed from) alike.
    case = dataclasses.replace(load_case(ROOT / "cases" / "nesc_atmos_06.toml"), duration_s=0.5)
    add = reference.Outputs.add

    def slow_add(*args, **kwargs):
        until = time.thread_time() + 0.05
        while time.thread_time() < until:
            pass
        return add(*args, **kwargs)

    monkeypatch.setattr(reference.Outputs, "add", slow_add)
    timing = Timing()
    t0, c0 = time.perf_counter(), time.thread_time()
    frame = reference.run_reference(case, pipeline.vehicle_for(case), timing)
    wall_s, cpu_s = time.perf_counter() - t0, time.thread_time() - c0
    assert len(frame) == len(case.output_times()) == 6
    assert timing.steps == round(case.duration_s / case.dt_s) == 500
    assert timing.evaluations > 0
    assert 0.0 < timing.seconds < wall_s - 6 * 0.05, (timing.seconds, wall_s)
    assert 0.0 < timing.cpu_seconds < cpu_s - 6 * 0.05, (timing.cpu_seconds, cpu_s)


def test_the_reference_stops_at_an_input_breakpoint():
    # A step in the force at t = 0.3 s: with a stop there DOP853 integrates
    # each side of it exactly (the solution is a polynomial on each side);
    # stepping over it would leave an error of the order of its tolerance.
    step_s, force_lbf = 0.3, 1.0

    def force_model(air):
        return (force_lbf if air.t_s >= step_s else 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)

    r0 = 1e9  # far out: gravity and the atmosphere are nothing here
    model = reference.ReferenceModel(ROUND.replace(gm_ft3_s2=0.0), "point", 1.0, np.eye(3), force_model, CALM, CALM)
    y0 = reference.initial_state([r0, 0.0, 0.0], [0.0, 0.0, 0.0], np.eye(3), [0.0, 0.0, 0.0], ROUND)
    times = [0.0, 1.0]
    y_stop = reference.integrate(model, y0, times, 1e-6, 1e-3, breaks_s=[step_s])[-1]
    exact = 0.5 * force_lbf * (1.0 - step_s) ** 2  # x - r0 at t = 1 s
    assert abs(y_stop[0] - r0 - exact) < 1e-12 * r0
    y_over = reference.integrate(model, y0, times, 1e-6, 1e-3)[-1]
    assert abs(y_over[0] - r0 - exact) > 1e-6  # stepped over, the step is smeared


def test_a_spin_about_a_principal_axis_keeps_its_rates_exactly_whatever_the_tolerance():
    # Torque-free about a principal axis, w x I w = 0: Euler's equation
    # gives w' = 0 exactly, so the rates stay the initial ones bit for bit,
    # however loose the tolerance and however far |q| drifts between the
    # outputs, where the quaternion alone is normalised.
    J = np.diag([2.0, 3.0, 4.0])
    model = reference.ReferenceModel(ROUND.replace(gm_ft3_s2=0.0), "point", 1.0, J, lambda air: (0.0,) * 6, CALM, CALM)
    w0 = [0.7, 0.0, 0.0]
    y0 = reference.initial_state([1e9, 0.0, 0.0], [0.0, 0.0, 0.0], np.eye(3), w0, ROUND)
    for y in reference.integrate(model, y0, np.arange(11.0), 1e-3, 1.0):
        assert list(y[10:13]) == w0
        assert abs(np.linalg.norm(y[6:10]) - 1.0) < 1e-15


def test_the_quaternion_rate_is_that_of_the_unit_quaternion():
    # Between the outputs DOP853 lets |q| drift off 1 (the test above): the
    # rate eq. (64) is that of q / |q|, so a quaternion twice as long has
    # the same rate.  Doubling is exact in IEEE arithmetic (and so is
    # |2 q| = 2 |q|): bit for bit.
    model = reference.ReferenceModel(ROUND.replace(gm_ft3_s2=0.0), "point", 1.0, np.diag([2.0, 3.0, 4.0]), lambda air: (0.0,) * 6, CALM, CALM)
    q = np.array([0.8, 0.2, -0.4, 0.4])  # |q| = 1 to round-off
    y = reference.initial_state([1e9, 0.0, 0.0], [0.0, 0.0, 0.0], np.eye(3), [0.3, -0.5, 0.7], ROUND)
    y[6:10] = q
    unit = model.rhs(0.0, y)[6:10]
    y[6:10] = 2.0 * q
    assert np.array_equal(model.rhs(0.0, y)[6:10], unit)
    assert np.abs(unit).max() > 0.1  # a rate to compare: w is not zero


@pytest.mark.parametrize("loads, part", [((math.nan, 0.0, 0.0, 0.0, 0.0, 0.0), "velocity eci fps"),
                                         ((0.0, 0.0, 0.0, 0.0, math.nan, 0.0), "body rates rad s")])
def test_a_derivative_that_is_not_finite_is_named(loads, part):
    model = reference.ReferenceModel(ROUND, "point", 1.0, np.eye(3), lambda air: loads, CALM, CALM)
    y0 = reference.initial_state([ROUND.semimajor_ft + 1e5, 0.0, 0.0], [100.0, 0.0, 0.0], np.eye(3), [0.1, 0.0, 0.0], ROUND)
    with pytest.raises(NonFiniteState, match=f"the derivative of the {part} is not finite"):
        model.rhs(0.0, y0)


@pytest.mark.parametrize("name", ["hl10_boost", "nesc_atmos_08", "afe_entry"])
def test_the_compiled_right_hand_side_is_the_python_one(name):
    # The engine's right-hand side runs compiled around the vehicle tape; its
    # output rows come from the Python force model.  Both must be the one
    # function, bit for bit, at the states of a flight: lift, thrust and
    # step inputs (hl10), a wind shear (case 8), a point mass's prescribed
    # bank (afe_entry).  Who is right is the flights' tests above.
    case = load_case(ROOT / "cases" / f"{name}.toml")
    vehicle = pipeline.vehicle_for(case)
    compiled, y0, _ = reference.case_model(case, vehicle)
    python, _, _ = reference.case_model(case, vehicle, compiled=False)
    assert compiled.compiled is not None and python.compiled is None
    times = case.output_times()[:5]
    for t, y in zip(times, reference.integrate(compiled, y0, times, case.integrators.reference_rtol, case.integrators.reference_atol_ft)):
        for dt in (0.0, 0.37 * case.dt_s):  # between breakpoints too
            np.testing.assert_array_equal(compiled.rhs(t + dt, y), python.rhs(t + dt, y))


@pytest.mark.parametrize("lat, lon, alt, euler_deg", [
    (36.0191666667, -75.6744444444, 10013.0, (0.0, 2.638914, 45.0)),
    (-60.0, 179.99, 30000.0, (-28.1, -12.0, 359.99)),
    (89.95, -45.0, 10000.0, (-28.0, 2.7, 90.0)),
])
def test_the_attitude_air_data_of_the_truth_are_the_states_euler_angles(lat, lon, alt, euler_deg):
    """eci.frames with attitude_air: the Euler angles from the geodetic NED
    frame, latitude, longitude and height the ECI state was made from (psi
    in [0, 2 pi) as JSBSim's), to 1e-12 rad and 1e-8 ft."""
    import math

    from harness.engines import eci
    from harness.models import geodesy, rotations

    pl = planet.preset("wgs84")
    lat_r, lon_r = math.radians(lat), math.radians(lon)
    euler = tuple(math.radians(a) for a in euler_deg)
    T_ecef2b = rotations.dcm_from_euler(*euler) @ rotations.T_ecef2ned(lat_r, lon_r)
    y0 = reference.initial_state(geodesy.geodetic_to_ecef(lat_r, lon_r, alt, pl), T_ecef2b.T @ np.array([500.0, 0.0, 0.0]), T_ecef2b,
                                 np.zeros(3), pl)
    c = eci.constants(pl, "J2", 1.0, np.eye(3), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), None, True)
    air = eci.frames(0.0, y0, c)[0]
    phi, theta, psi, lat_gd, lon_out, alt_gd = air[14:]
    assert abs(phi - euler[0]) < 1e-12 and abs(theta - euler[1]) < 1e-12 and abs(psi - euler[2] % (2 * math.pi)) < 1e-12
    assert abs(lat_gd - lat_r) < 1e-12 and abs(lon_out - lon_r) < 1e-12 and abs(alt_gd - alt) < 1e-8
    plain = eci.frames(0.0, y0, c._replace(attitude_air=0))[0]
    assert all(math.isnan(v) for v in plain[14:]) and plain[:14] == air[:14]


def _truth_and_jsbsim_integrators(name: str, duration_s: float):
    """The case's first duration_s flown by the reference with DOP853 and
    with JSBSim's integrators (reference_method = "jsbsim")."""
    case = dataclasses.replace(load_case(ROOT / "cases" / f"{name}.toml"), duration_s=duration_s, recorded=(), band=None, tolerances=())
    vehicle = pipeline.vehicle_for(case)
    emulation = dataclasses.replace(case, integrators=dataclasses.replace(case.integrators, reference_method="jsbsim"))
    return reference.run_reference(case, vehicle), reference.run_reference(emulation, vehicle)


def test_the_reference_with_jsbsims_integrators_flies_beside_the_truth():
    """reference_method = "jsbsim" (JSBSim's integrators on the truth's
    equations, harness explain's emulation) against DOP853 on hl10_boost's
    first second at dt 0.005 s, its elevator ramping and its rocket lit:
    first order, measured 4.0e-3 ft and 0.013 deg; limits 0.02 ft and 0.05
    deg.  Each step's clock matters: the inputs are read at it (a clock
    that runs ahead cuts the rocket and moves the elevator: feet and
    degrees)."""
    truth, emulated = _truth_and_jsbsim_integrators("hl10_boost", 1.0)
    columns = ["gePosition_ft_X", "gePosition_ft_Y", "gePosition_ft_Z"]
    gap = np.max(np.linalg.norm(truth[columns].to_numpy() - emulated[columns].to_numpy(), axis=1))
    assert 0 < gap < 0.02, gap
    assert np.max(np.abs(truth["eulerAngle_deg_Pitch"] - emulated["eulerAngle_deg_Pitch"])) < 0.05


def test_a_point_mass_with_jsbsims_integrators_flies_beside_the_truth():
    """The emulation on a point mass (afe_entry, y of 6: position and
    velocity alone, the attitude prescribed): JSBSim's AB2 on the
    velocity and AB3 on the position at dt 0.05 s, against DOP853 over
    20 s of the entry at 33,000 ft/s: measured 6.7e-3 ft and 9.4e-5 ft/s,
    limits 0.03 ft and 4e-4 ft/s (a velocity left unstepped is off by
    hundreds of feet: gravity and drag over 20 s)."""
    truth, emulated = _truth_and_jsbsim_integrators("afe_entry", 20.0)
    position = ["gePosition_ft_X", "gePosition_ft_Y", "gePosition_ft_Z"]
    velocity = ["feVelocity_ft_s_X", "feVelocity_ft_s_Y", "feVelocity_ft_s_Z"]
    gap = np.max(np.linalg.norm(truth[position].to_numpy() - emulated[position].to_numpy(), axis=1))
    assert 0 < gap < 0.03, gap
    assert np.max(np.abs(truth[velocity].to_numpy() - emulated[velocity].to_numpy())) < 4e-4

def test_the_quaternion_alone_is_renormalised_between_outputs():
    """integrate() divides the quaternion (y[6:10]) by its norm at every
    output, nothing else: a right-hand side that grows the quaternion
    (q' = q) at a constant velocity leaves the velocity exactly as it was
    and the quaternion of norm 1."""

    class Growing:
        def rhs(self, t, y):
            ydot = np.zeros_like(y)
            ydot[0:3] = y[3:6]
            ydot[6:10] = y[6:10]
            return ydot

    y0 = np.array([0.0, 0.0, 0.0, 100.0, -50.0, 25.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    states = reference.integrate(Growing(), y0, [0.0, 0.5, 1.0], 1e-12, 1e-9)
    for y in states[1:]:
        np.testing.assert_array_equal(y[3:6], y0[3:6])
        assert abs(np.linalg.norm(y[6:10]) - 1.0) < 1e-15


def test_the_right_hand_side_past_numbas_dispatch_is_the_dispatched_one():
    """The engine calls its compiled right-hand side's machine code
    directly (jit.vector_call: 4 us a call less); at the states of a
    flight with lift, thrust and step inputs it is the dispatched call,
    bit for bit."""
    case = load_case(ROOT / "cases" / "hl10_boost.toml")
    model, y0, _ = reference.case_model(case, pipeline.vehicle_for(case))
    fixed = (model.constants, model.tape)
    call = jit.vector_call(model.compiled, y0, fixed)
    times = case.output_times()[:4]
    for t, y in zip(times, reference.integrate(model, y0, times, case.integrators.reference_rtol, case.integrators.reference_atol_ft)):
        np.testing.assert_array_equal(call(t + 0.3 * case.dt_s, y, fixed), model.compiled(t + 0.3 * case.dt_s, y, fixed))



@pytest.mark.parametrize("name", ["hl10_boost", "nesc_atmos_13p1"])
def test_the_output_rows_with_the_compiled_loads_are_the_python_models(name):
    """The output rows take the vehicle's loads from its compiled tape
    (0.43 ms a row less on the F-16): at the states of a flight with lift,
    thrust and step inputs (hl10) and through the F-16's control laws
    (13.1), every column is the one the Python model gives, bit for bit."""
    case, vehicle, _ = pipeline.load(ROOT / "cases" / f"{name}.toml")
    model, y0, _ = reference.case_model(case, vehicle)
    times = case.output_times()[:6]
    compiled, python = Outputs(case, model.force_model, tape=model.tape), Outputs(case, model.force_model)
    for t, y in zip(times, reference.integrate(model, y0, times, case.integrators.reference_rtol, case.integrators.reference_atol_ft)):
        for outputs in (compiled, python):
            outputs.add(model.evaluate(t + 0.3 * case.dt_s, y))
    got, want = compiled.frame(), python.frame()
    assert list(got.columns) == list(want.columns)
    for column in want.columns:
        assert np.array_equal(got[column].to_numpy(), want[column].to_numpy(), equal_nan=True), column
    assert (got["aero_bodyForce_lbf_Z"].abs() > 1000.0).all()  # loads to compare: the lift
