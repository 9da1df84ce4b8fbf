"""The JSBSim engine: JSBSim itself flies the case from the same aircraft
file; its initial state must be the AFRC engine's (the t = 0 identity
check), and its trajectories are held against the NESC SIMs."""

from __future__ import annotations

import dataclasses
import functools
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from harness.engines import jsbsim as engine_jsbsim
from harness import engines
from harness import pipeline
from harness.compare import identity
from harness.case import load_case
from harness.vehicle import load_vehicle

pytestmark = pytest.mark.jsbsim  # these run JSBSim

ROOT = Path(__file__).resolve().parent.parent
CASES = sorted((ROOT / "cases").glob("*.toml"))
HIGHER_ORDER = {"rate_rotational": "ab4", "rate_translational": "ab4", "position_rotational": "buss1", "position_translational": "ab4"}


def _short(path, seconds=0.1):
    case = load_case(path)
    return dataclasses.replace(case, duration_s=seconds)


@pytest.mark.parametrize("path", CASES, ids=lambda p: p.stem)
def test_identity_check_passes_on_every_shipped_case(path):
    case = _short(path)
    vehicle = load_vehicle(case.root, case.vehicle, [s.property for s in case.inputs])
    rows = identity.check(case, vehicle, engines.ENGINES["afrc"](case, vehicle), engine_jsbsim.run_jsbsim(case))
    assert identity.failures(rows) == [], identity.table(rows)
    # the inertial rates of NESC case 2 reach JSBSim through its Earth-relative
    # ic/p|q|r-rad_sec (docs/jsbsim.md): they must arrive exact
    assert next(r for r in rows if r["quantity"] == "rates")["difference"] < 1e-12


def test_identity_check_fails_on_a_mismatched_vehicle(tmp_path):
    # JSBSim flies a copy of the sphere whose mass is 2 % larger; the AFRC
    # side reads the original: the check must fail on mass (and only on the
    # quantities the mass changes at t = 0).
    (tmp_path / "aircraft" / "nesc_sphere").mkdir(parents=True)
    text = (ROOT / "aircraft" / "nesc_sphere" / "nesc_sphere.xml").read_text()
    assert "<emptywt unit=\"LBS\"> 32.174049 </emptywt>" in text
    (tmp_path / "aircraft" / "nesc_sphere" / "nesc_sphere.xml").write_text(text.replace("32.174049 </emptywt>", "32.81753 </emptywt>"))
    case = _short(ROOT / "cases" / "nesc_atmos_06.toml")
    vehicle = load_vehicle(case.root, case.vehicle)
    rows = identity.check(case, vehicle, engines.ENGINES["afrc"](case, vehicle), engine_jsbsim.run_jsbsim(dataclasses.replace(case, root=tmp_path)))
    failed = {r["quantity"] for r in identity.failures(rows)}
    assert "mass" in failed
    assert abs(next(r for r in rows if r["quantity"] == "mass")["difference"] - 0.02 / 1.02) < 1e-6


def test_a_broken_aircraft_file_is_an_error_and_the_interpreter_lives(tmp_path):
    (tmp_path / "aircraft" / "nesc_sphere").mkdir(parents=True)
    (tmp_path / "aircraft" / "nesc_sphere" / "nesc_sphere.xml").write_text("<fdm_config name='x'><metrics>")
    case = dataclasses.replace(_short(ROOT / "cases" / "nesc_atmos_06.toml"), root=tmp_path)
    with pytest.raises(engine_jsbsim.JSBSimError, match="nesc_atmos_06: JSBSim"):
        engine_jsbsim.run_jsbsim(case)
    # a planet JSBSim refuses: GeographicLib's exception ends the child, not us
    bad_planet = dataclasses.replace(_short(ROOT / "cases" / "nesc_atmos_06.toml"), planet=case.planet.replace(semimajor_ft=-1.0))
    with pytest.raises(engine_jsbsim.JSBSimError, match="Equatorial radius is not positive"):
        engine_jsbsim.run_jsbsim(bad_planet)


def test_one_child_flies_every_flight_of_a_process_and_each_as_a_fresh_child_would():
    # A gate worker's cases share one JSBSim child (0.3 s to start one); a
    # flight must owe nothing to the flights before it in that process.
    first, second = _short(ROOT / "cases" / "nesc_atmos_03.toml"), _short(ROOT / "cases" / "nesc_atmos_09.toml")
    engine_jsbsim.run_jsbsim(first)
    pid = engine_jsbsim._current().proc.pid
    after_another = engine_jsbsim.run_jsbsim(second)
    assert engine_jsbsim._current().proc.pid == pid
    engine_jsbsim._current().stop()
    fresh = engine_jsbsim.run_jsbsim(second)
    assert engine_jsbsim._current().proc.pid != pid
    pd.testing.assert_frame_equal(after_another, fresh, check_exact=True)


def test_a_flight_started_early_is_the_same_and_one_never_collected_is_not_mistaken_for_the_next(monkeypatch):
    # The pipeline sends JSBSim its case before the other engines fly
    # (start_jsbsim) and collects it in its turn.  A run that stops before
    # its turn leaves a reply in the pipe: the next flight must not read it.
    first, second = _short(ROOT / "cases" / "nesc_atmos_03.toml"), _short(ROOT / "cases" / "nesc_atmos_09.toml", 0.2)
    plain, first_plain = engine_jsbsim.run_jsbsim(second), engine_jsbsim.run_jsbsim(first)
    engine_jsbsim.start_jsbsim(second)
    pd.testing.assert_frame_equal(engine_jsbsim.run_jsbsim(second), plain, check_exact=True)
    engine_jsbsim.start_jsbsim(first)  # never collected
    pid = engine_jsbsim._current().proc.pid
    after = engine_jsbsim.run_jsbsim(second)
    pd.testing.assert_frame_equal(after, plain, check_exact=True)
    assert engine_jsbsim._current().proc.pid != pid  # that child was stopped, its flight dropped
    # and the dropped flight's case, flown later, is flown afresh, not waited for
    monkeypatch.setattr(engine_jsbsim, "_TIMEOUT_S", 60.0)
    pd.testing.assert_frame_equal(engine_jsbsim.run_jsbsim(first), first_plain, check_exact=True)


def test_threads_fly_jsbsim_at_once_each_with_its_own_child():
    # The Python API from a thread pool: each thread's flights go to its own
    # child, and every trajectory is the one a lone flight gives.
    import concurrent.futures

    cases = [_short(ROOT / "cases" / f"nesc_atmos_{n:02d}.toml") for n in (3, 6, 9, 1)]
    alone = [engine_jsbsim.run_jsbsim(c) for c in cases]
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        together = list(pool.map(lambda c: (engine_jsbsim.run_jsbsim(c), engine_jsbsim._current().proc.pid), cases * 2))
    for k, (frame, _) in enumerate(together):
        pd.testing.assert_frame_equal(frame, alone[k % 4], check_exact=True)
    assert len({pid for _, pid in together}) == 2


def test_a_child_that_dies_mid_flight_fails_that_flight_and_the_next_has_a_new_one(monkeypatch):
    case = _short(ROOT / "cases" / "nesc_atmos_06.toml")
    engine_jsbsim.run_jsbsim(case)
    pid = engine_jsbsim._current().proc.pid
    write = engine_jsbsim.write_frame

    def die_then_write(stream, request):  # it dies as the request goes out (an abort, the OOM killer)
        engine_jsbsim._current().proc.kill()
        engine_jsbsim._current().proc.wait()
        write(stream, request)

    monkeypatch.setattr(engine_jsbsim, "write_frame", die_then_write)
    with pytest.raises(engine_jsbsim.JSBSimError, match=r"^nesc_atmos_06: JSBSim crashed \(signal 9\): killed, no last words$"):
        engine_jsbsim.run_jsbsim(case)
    monkeypatch.setattr(engine_jsbsim, "write_frame", write)
    monkeypatch.setattr(engine_jsbsim, "_TIMEOUT_S", 0.0)  # no flight is that fast: the child is stopped
    with pytest.raises(engine_jsbsim.JSBSimError, match="nesc_atmos_06: JSBSim did not finish within 0 s"):
        engine_jsbsim.run_jsbsim(case)
    monkeypatch.undo()
    assert len(engine_jsbsim.run_jsbsim(case)) == len(case.output_times())
    assert engine_jsbsim._current().proc.pid not in (pid,)


def test_harness_run_on_a_broken_aircraft_file_exits_nonzero(tmp_path):
    import os
    import subprocess
    import sys

    (tmp_path / "aircraft" / "nesc_sphere").mkdir(parents=True)
    (tmp_path / "aircraft" / "nesc_sphere" / "nesc_sphere.xml").write_text("<fdm_config name='x'><metrics>")
    (tmp_path / "cases").mkdir()
    shutil.copy(ROOT / "cases" / "nesc_atmos_06.toml", tmp_path / "cases" / "c.toml")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.run([sys.executable, "-m", "harness", "run", str(tmp_path / "cases" / "c.toml"), "--out", str(tmp_path / "out")], capture_output=True, text=True, env=env, timeout=120)
    assert proc.returncode == 2 and "nesc_sphere.xml" in proc.stderr and "Traceback" not in proc.stderr


def test_jsbsim_t0_air_data_omit_the_wind():
    # The reason cases 7 and 8 give for their t = 0 aero force: JSBSim's
    # run_ic computes the air data before the wind acts, its first step has it.
    case = _short(ROOT / "cases" / "nesc_atmos_07.toml", 0.2)
    j = engine_jsbsim.run_jsbsim(case)
    a = engines.ENGINES["afrc"](case, load_vehicle(case.root, case.vehicle))
    assert j["trueAirspeed_ft_s"].iloc[0] == 0.0 and a["trueAirspeed_ft_s"].iloc[0] == pytest.approx(20.0, abs=1e-9)
    assert abs(j["trueAirspeed_ft_s"].iloc[1] - a["trueAirspeed_ft_s"].iloc[1]) < 1e-5


@functools.cache
def _against_band(number: int, higher_order: bool) -> dict:
    """JSBSim alone on NESC case `number` against its band (SIMs 04-06,
    harness.compare.band): quantity -> metrics."""
    case, vehicle, _ = pipeline.load(ROOT / "cases" / f"nesc_atmos_{number:02d}.toml")
    if higher_order:
        case = dataclasses.replace(case, integrators=dataclasses.replace(case.integrators, jsbsim=HIGHER_ORDER))
    return pipeline.fly_loaded(case, vehicle, ["jsbsim"]).metrics["jsbsim-nesc"]


TRANSLATION = ("position_ecef_ft_", "altitude_ft", "latitude_deg", "longitude_deg", "velocity_ned_fps_")


@pytest.mark.parametrize("number", [1, 2, 3, 6, 9])
def test_jsbsim_translation_with_higher_order_integrators_inside_the_band(number):
    # Position, altitude, latitude, longitude and velocity at the cases' dt =
    # 0.001 s with AB4 rates and Buss1 attitude: inside the band.  (With
    # JSBSim's defaults: test_against_nesc.py, outside on one quantity, case 3
    # vertical speed 2.7e-7 against 2.2e-7 ft/s.)
    for q, m in _against_band(number, True).items():
        if q.startswith(TRANSLATION):
            assert m["band_ratio"] <= 1.0, (q, m)


def test_jsbsim_attitude_with_default_and_higher_order_integrators():
    # NESC case 2 (tumbling brick): JSBSim's default attitude integrator is
    # first order; measured 0.25 deg from the SIMs' median at dt = 0.001 s
    # (2.5 deg at 0.01 s per docs/jsbsim.md), the SIMs 4/5/6 spread 0.0104.
    # AB4 rates and Buss1 attitude: 0.0105 deg Euler, 5e-5 deg/s rates.
    default, higher = _against_band(2, False), _against_band(2, True)

    def worst(metrics, prefix):
        return max(m["max"] for q, m in metrics.items() if q.startswith(prefix))

    assert 0.1 < worst(default, "euler_deg_") < 0.5
    assert worst(higher, "euler_deg_") < 0.011
    assert worst(higher, "rates_deg_s_") < 1e-4


@pytest.mark.parametrize("number", [4, 5])
def test_jsbsim_flies_the_case_planet(number):
    # NESC cases 4 and 5: a round Earth of radius 20902254.5305 ft with 1/r^2
    # gravity (simulation/gravity-model 0), not rotating in case 4.  Applied
    # through load_planet, JSBSim must fly the AFRC engine's trajectory
    # (measured 1.5e-6 / 1.8e-6 ft at 30 s); on JSBSim's default WGS-84 J2
    # planet the drop would differ by feet (the 0.3 % larger radius alone
    # changes gravity by 0.2 %).
    case = load_case(ROOT / "cases" / f"nesc_atmos_{number:02d}.toml")
    j = engine_jsbsim.run_jsbsim(case)
    a = engines.ENGINES["afrc"](case, load_vehicle(case.root, case.vehicle))
    assert abs(j["radius_ft"].iloc[0] - (20902254.5305 + 30000.0)) < 1e-6
    assert np.max(np.abs(j["altitudeMsl_ft"] - a["altitudeMsl_ft"])) < 1e-5
    assert np.max(np.abs(j["localGravity_ft_s2"] - a["localGravity_ft_s2"])) < 1e-12 * 32.2


def test_jsbsim_computes_each_frame_with_the_inputs_of_its_own_time():
    """JSBSim's Run() advances the clock and propagates first, then computes
    the forces at the new state and time (FGFDMExec::Run: IncrTime, then the
    models from Propagate to Accelerations; FGScript sets its properties
    after IncrTime).  The inputs set before run() therefore act at t + dt.
    Bug found 2026-12-15 by `harness explain` on hl10_boost: the driver set
    u(t) before the frame that computes t + dt, so every input reached
    JSBSim one step late (5.7 ft of its 10.8 ft gap to the truth).
    Independent check: at every output time, the aerodynamic pitching
    moment JSBSim reports equals the vehicle file evaluated by the harness
    (held to the jsbsim wheel by test_vehicle_against_jsbsim) at JSBSim's
    own air data and the inputs of that time."""
    from harness.models import rotations
    from harness.models.air_data import AirData
    from harness.vehicle.forces import ForceModel

    case = dataclasses.replace(load_case(ROOT / "cases" / "hl10_boost.toml"), duration_s=3.0)  # the elevator ramp: -0.02 rad/s
    vehicle = load_vehicle(case.root, case.vehicle, [s.property for s in case.inputs])
    frame = engine_jsbsim.run_jsbsim(case)
    forces = ForceModel(case, vehicle)
    worst = 0.0
    for _, row in frame.iloc[1:].iterrows():
        q = np.array([row[f"quatEcefToBody_{k}"] for k in range(4)])
        w_ib = np.radians([row[f"bodyAngularRateWrtEi_deg_s_{a}"] for a in ("Roll", "Pitch", "Yaw")])
        w_eb = w_ib - rotations.dcm_from_quat(q) @ np.array([0.0, 0.0, case.planet.rotation_rad_s])  # no wind: the air rates
        air = AirData(row["time"], row["dynamicPressure_lbf_ft2"], np.radians(row["alpha_deg"]), np.radians(row["beta_deg"]),
                      row["trueAirspeed_ft_s"], row["mach"], *w_eb, row["airDensity_slug_ft3"], row["altitudeRadial_ft"],
                      row["ambientTemperature_dgR"], row["ambientPressure_lbf_ft2"], row["speedOfSound_ft_s"])
        mine = forces.loads(air).M_aero_body_ftlbf[1]
        worst = max(worst, abs(mine - row["aero_bodyMoment_ftlbf_M"]) / abs(row["aero_bodyMoment_ftlbf_M"]))
    # the columns carry JSBSim's doubles; the air data pass through degrees
    # and back (a few ulp): 1e-9 relative is the identity check's limit, and
    # one step of the ramp (1e-4 rad of elevator) moves the moment ~1e-3
    assert worst < 1e-9


# The identity check's limits as specified (harness/compare/identity.py's
# docstring, from the issue that asked for it), not as the code has them:
# a loosened limit fails the test below.
IDENTITY_LIMITS = {"position": 1e-6, "velocity": 1e-9, "attitude": 1e-12, "rates": 1e-12, "mass": 1e-9, "cg": 1e-9, "inertia": 1e-9,
                   "aero_force": 1e-9, "aero_moment": 1e-9, "external_force": 1e-9, "external_moment": 1e-9}


@functools.cache
def _hl10_at_t0():
    """afrc's and JSBSim's first rows on hl10_boost (thrust, aerodynamic
    forces and moments, a CG off the origin: no identity row is zero)."""
    case = _short(ROOT / "cases" / "hl10_boost.toml", 0.1)
    vehicle = load_vehicle(case.root, case.vehicle, [s.property for s in case.inputs])
    return case, vehicle, engines.ENGINES["afrc"](case, vehicle), engine_jsbsim.run_jsbsim(case)


def _perturbed(quantity: str, fraction: float):
    """The hl10 t = 0 frames with afrc's (or JSBSim's mass properties)
    moved by `fraction` of the quantity's identity limit, in its own terms."""
    import copy
    import math

    case, vehicle, a, j = _hl10_at_t0()
    a, j = a.copy(), j.copy()
    # a copy of the child's info to change: deepcopy keeps the Info itself
    # (harness.engines.jsbsim.Info: pandas copies attrs everywhere)
    info = type(j.attrs["jsbsim"])(copy.deepcopy(dict(j.attrs["jsbsim"])))
    j.attrs = {**j.attrs, "jsbsim": info}
    d = fraction * IDENTITY_LIMITS[quantity]
    weight = vehicle.weight_lbs
    moment = weight * max(vehicle.wingspan_ft, vehicle.chord_ft, 1.0)

    def bump(column, amount):
        a.loc[0, column] = a.loc[0, column] + amount

    def scale_of(prefix, axes, floor):
        return max(max(abs(a.loc[0, f"{prefix}{k}"]), abs(j.loc[0, f"{prefix}{k}"])) for k in axes) if floor is None else max(
            floor, *(max(abs(a.loc[0, f"{prefix}{k}"]), abs(j.loc[0, f"{prefix}{k}"])) for k in axes))

    if quantity == "position":
        bump("gePosition_ft_X", d)
    elif quantity == "velocity":
        bump("feVelocity_ft_s_Y", d)
    elif quantity == "attitude":  # q_ecef2b composed with a turn of d about body x
        q = np.array([a.loc[0, f"quatEcefToBody_{k}"] for k in range(4)])
        t = np.array([math.cos(d / 2.0), math.sin(d / 2.0), 0.0, 0.0])
        w0, x0, y0, z0 = q
        w1, x1, y1, z1 = t
        turned = [w0 * w1 - x0 * x1 - y0 * y1 - z0 * z1, w0 * x1 + x0 * w1 + y0 * z1 - z0 * y1,
                  w0 * y1 - x0 * z1 + y0 * w1 + z0 * x1, w0 * z1 + x0 * y1 - y0 * x1 + z0 * w1]
        for k in range(4):
            a.loc[0, f"quatEcefToBody_{k}"] = turned[k]
    elif quantity == "rates":
        bump("bodyAngularRateWrtEi_deg_s_Pitch", math.degrees(d))
    elif quantity == "mass":
        info["mass_slug"] *= 1.0 + d
    elif quantity == "cg":
        info["cg_in"] = [c + d * max(abs(x) for x in info["cg_in"]) * (k == 0) for k, c in enumerate(info["cg_in"])]
    elif quantity == "inertia":
        big = max(abs(x) for row in info["inertia_slug_ft2"] for x in row)
        info["inertia_slug_ft2"] = [[x + d * big * (r == c == 1) for c, x in enumerate(row)] for r, row in enumerate(info["inertia_slug_ft2"])]
    else:
        prefix, axes, floor = {"aero_force": ("aero_bodyForce_lbf_", "XYZ", weight), "aero_moment": ("aero_bodyMoment_ftlbf_", "LMN", moment),
                               "external_force": ("external_bodyForce_lbf_", "XYZ", weight),
                               "external_moment": ("external_bodyMoment_ftlbf_", "LMN", moment)}[quantity]
        bump(f"{prefix}{axes[0]}", d * scale_of(prefix, axes, floor))
    return identity.check(case, vehicle, a, j)


@pytest.mark.parametrize("quantity", identity.QUANTITIES)
def test_every_identity_row_fails_just_past_its_limit_and_passes_just_inside(quantity):
    # Issue 19, 2: loosening any limit but mass 1e4x, or comparing an
    # engine with itself, left every test green.  On hl10_boost at t = 0 the
    # two engines agree far inside every limit; moving afrc's side (or
    # JSBSim's mass properties) by 1.5x the specified limit must fail that
    # row alone, by 0.5x must pass.
    case, vehicle, a, j = _hl10_at_t0()
    base = {r["quantity"]: r for r in identity.check(case, vehicle, a, j)}
    assert list(base) == list(IDENTITY_LIMITS) and base[quantity]["limit"] == IDENTITY_LIMITS[quantity]
    assert base[quantity]["difference"] < 0.05 * IDENTITY_LIMITS[quantity], identity.table(list(base.values()))
    past = {r["quantity"]: r for r in _perturbed(quantity, 1.5)}
    assert [q for q, r in past.items() if not r["passed"]] == [quantity], identity.table(list(past.values()))
    assert 1.4 < past[quantity]["difference"] / IDENTITY_LIMITS[quantity] < 1.6
    inside = {r["quantity"]: r for r in _perturbed(quantity, 0.5)}
    assert all(r["passed"] for r in inside.values()), identity.table(list(inside.values()))


def test_the_identity_table_gives_every_row_its_verdict():
    # What a run prints when the check fails: one line per quantity, each
    # with its difference, its limit and its verdict (ok, FAILS, or the
    # case's reason for an expected difference).
    rows = [
        {"quantity": "position", "difference": 2.5e-7, "limit": 1e-6, "unit": "ft", "passed": True, "expected": None},
        {"quantity": "velocity", "difference": 3e-9, "limit": 1e-9, "unit": "ft/s", "passed": False, "expected": None},
        {"quantity": "aero_force", "difference": 0.02, "limit": 1e-9, "unit": "relative", "passed": False, "expected": "t = 0 air data"},
    ]
    lines = identity.table(rows).splitlines()
    assert len(lines) == 4 and "afrc - jsbsim" in lines[0]
    assert lines[1].split() == ["position", "2.5e-07", "1e-06", "ft", "ok"]
    assert lines[2].split() == ["velocity", "3e-09", "1e-09", "ft/s", "FAILS"]
    assert lines[3].split()[:4] == ["aero_force", "0.02", "1e-09", "relative"] and lines[3].endswith("expected: t = 0 air data")
    assert identity.failures(rows) == [rows[1]]


def _off_equator(lat_gd_deg: float, seconds: float = 2.0):
    """NESC case 6's sphere dropped at `lat_gd_deg` (J2, rotating WGS-84)."""
    case = _short(ROOT / "cases" / "nesc_atmos_06.toml", seconds)
    return dataclasses.replace(case, initial=dataclasses.replace(case.initial, lat_gd_deg=lat_gd_deg), recorded=(), band=None, tolerances=())


# JSBSim's J2 (FGInertial::GetGravityJ2) is code independent of the
# harness's TP eq. (98); the NESC cases sit on the equator, where the
# polar component of eq. (98) vanishes and a 0.1 % error in it was caught
# by no test against another program.  Measured here: at JSBSim's own
# positions the two agree to 3.6e-15 ft/s^2 (2 ulp of 32 ft/s^2); a 0.1 %
# change of J2 moves gravity by 3e-5 to 5e-5 ft/s^2 at these latitudes.
SAME_POINT_GRAVITY_FTPS2 = 3e-14


@pytest.mark.parametrize("lat_gd_deg", [35.0, 45.0, 60.0])
def test_gravity_off_the_equator_is_jsbsims_at_the_same_points(lat_gd_deg):
    from harness.models import gravity

    case = _off_equator(lat_gd_deg)
    frame = engine_jsbsim.run_jsbsim(case)
    r = frame[["gePosition_ft_X", "gePosition_ft_Y", "gePosition_ft_Z"]].to_numpy()
    jsbsim_g = frame[["gravityEcef_ft_s2_X", "gravityEcef_ft_s2_Y", "gravityEcef_ft_s2_Z"]].to_numpy()
    ours = np.array([gravity.gravity_ecef(p, case.planet, "J2") for p in r])
    assert np.abs(jsbsim_g[:, 2]).min() > 10.0  # the polar component is there: 19 to 28 ft/s^2
    assert np.abs(ours - jsbsim_g).max() <= SAME_POINT_GRAVITY_FTPS2, np.abs(ours - jsbsim_g).max()


def test_the_off_equator_trajectories_agree_with_jsbsim():
    # afrc and JSBSim flying the 45 deg drop: J2 x 1.001 would part them by
    # 0.5 * 4e-5 ft/s^2 * (2 s)^2 = 8e-5 ft.  They agree to JSBSim's own
    # integration error, which the reference measures: JSBSim - reference
    # 2.69e-6 ft here, 2.60e-6 ft at the equator, reached in the first 0.5 s
    # and flat after; afrc - reference 1.1e-8 ft.
    case = _off_equator(45.0)
    vehicle = load_vehicle(case.root, case.vehicle)
    result = pipeline.compare_flown(pipeline.fly(case, vehicle, ["afrc", "jsbsim"]), vehicle)
    m = result.metrics["afrc-jsbsim"]
    assert m["position_error_ft"]["max"] < 5e-6, m["position_error_ft"]
    assert m["gravity_magnitude_ftps2"]["max"] < 1e-10, m["gravity_magnitude_ftps2"]
