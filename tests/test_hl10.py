"""The hl10_rocket vehicle and the hl10_boost case, beyond NESC: tabulated
aerodynamics (2-D CL, CD, Cm of alpha and Mach, 1-D damping and control
tables), open-loop inputs (step thrust, linear elevator and aileron), a
thrust force off the CG, from Mach 0.9 at 45,000 ft to Mach 3.2 at
118,000 ft.

(a) harness.vehicle equals the jsbsim wheel on the file, with nonzero
    control inputs, at flight states and random ones;
(b) the case resolves, and the AFRC engine agrees with the reference (ECI
    truth) to its RK2 truncation, second order in dt;
(c) the flight is physical: it climbs and accelerates with the thrust on,
    stays wings level and inside the tables.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from harness import engines
from harness.models import rotations
from harness.case import load_case
from harness.vehicle import load_vehicle
from test_vehicle_against_jsbsim import RTOL, Wheel, rel, states

pytestmark = pytest.mark.jsbsim  # these run JSBSim

ROOT = Path(__file__).resolve().parent.parent
CASE = ROOT / "cases" / "hl10_boost.toml"
NAME = "hl10_rocket"
INPUTS = ("fcs/thrust-lbs", "fcs/elevator-pos-rad", "fcs/aileron-pos-rad")


def vehicle():
    return load_vehicle(ROOT, NAME, INPUTS)


# --------------------------------------------------------------------------
# (a) the reader against the wheel


def _flight_state(h_ft, lat, lon, vt, alpha_deg, beta_deg, pqr, euler):
    a, b = math.radians(alpha_deg), math.radians(beta_deg)
    return {
        "ic/h-agl-ft": h_ft, "ic/lat-geod-deg": lat, "ic/long-gc-deg": lon,
        "ic/u-fps": vt * math.cos(a) * math.cos(b), "ic/v-fps": vt * math.sin(b), "ic/w-fps": vt * math.sin(a) * math.cos(b),
        "ic/p-rad_sec": pqr[0], "ic/q-rad_sec": pqr[1], "ic/r-rad_sec": pqr[2],
        "ic/phi-deg": euler[0], "ic/theta-deg": euler[1], "ic/psi-true-deg": euler[2],
    }


# States of the hl10_boost flight (drop, pull-up with the aileron doublet,
# push-over, burnout, coast) and their control inputs, then random states
# (any alpha and beta, Mach 0-3.6, to 60,000 ft) with random inputs.
FLIGHT = [
    (_flight_state(45000.0, 34.9, -117.9, 870.0, 8.6, 0.0, (0.0, 0.0, 0.0), (0.0, 10.0, 60.0)), (20000.0, 0.0, 0.0)),
    (_flight_state(45700.0, 34.913, -117.872, 1150.0, 10.0, 0.6, (0.17, 0.02, 0.015), (4.0, 19.0, 60.5)), (20000.0, -0.06, 0.03)),
    (_flight_state(48900.0, 34.93, -117.836, 1300.0, 8.8, -0.8, (-0.15, 0.03, 0.04), (10.4, 29.8, 61.6)), (20000.0, -0.04, -0.03)),
    (_flight_state(79400.0, 35.005, -117.668, 2020.0, 6.5, 0.01, (0.0, -0.007, 0.0), (-0.8, 34.5, 61.0)), (20000.0, 0.02, 0.0)),
    (_flight_state(117900.0, 35.132, -117.388, 3150.0, 4.6, 0.0, (0.0, -0.008, 0.0), (-0.6, 19.9, 61.2)), (20000.0, 0.02, 0.0)),
    (_flight_state(121800.0, 35.153, -117.342, 3090.0, 10.4, 0.0, (0.0, -0.01, 0.0), (-0.6, 23.6, 61.2)), (0.0, 0.02, 0.0)),
    (_flight_state(129800.0, 35.213, -117.208, 2950.0, 8.9, 0.0, (0.0, -0.009, 0.0), (-0.6, 15.0, 61.3)), (0.0, 0.02, 0.0)),
    # beyond the tables: alpha 40 deg, Mach 7 (the lookups clamp)
    (_flight_state(150000.0, 30.0, 10.0, 6900.0, 40.0, 12.0, (0.3, -0.2, 0.1), (20.0, 50.0, 200.0)), (5000.0, 0.35, -0.25)),
]


def _inputs(values):
    return dict(zip(INPUTS, values))


def _all_states():
    rng = np.random.default_rng(2024)
    out = [(state, _inputs(values)) for state, values in FLIGHT]
    for state in states(30, seed=10):
        out.append((state, _inputs((rng.uniform(0.0, 25000.0), rng.uniform(-0.35, 0.35), rng.uniform(-0.3, 0.3)))))
    return out


def test_loads_match_the_wheel_with_control_inputs():
    v = vehicle()
    wheel = Wheel(ROOT, NAME)
    worst = 0.0
    for i, (state, settings) in enumerate(_all_states()):
        wheel.place(state, settings)
        for prop, value in settings.items():  # elevator-pos-rad is FGFCS's own: it must hold through run_ic
            assert wheel.fdm[prop] == value, (i, prop)
        props = {p: wheel.fdm[p] for p in v.input_properties}
        props.update(settings)
        loads = v.loads(props)
        for mine, pattern, axes in (
            (loads.F_aero_body_lbf, "forces/fb{}-aero-lbs", "xyz"),
            (loads.M_aero_body_ftlbf, "moments/{}-aero-lbsft", "lmn"),
            (loads.F_external_body_lbf, "forces/fb{}-external-lbs", "xyz"),
            (loads.M_external_body_ftlbf, "moments/{}-external-lbsft", "lmn"),
            (loads.F_body_lbf, "forces/fb{}-total-lbs", "xyz"),
            (loads.M_body_ftlbf, "moments/{}-total-lbsft", "lmn"),
        ):
            worst = max(worst, rel(mine, wheel.vec(pattern, axes)))
        for prop, value in loads.values.items():  # every table and coefficient, as JSBSim has it
            assert value == wheel.fdm[prop], (i, prop, value, wheel.fdm[prop])
    assert worst <= RTOL, worst


def test_mass_properties_match_the_wheel():
    v = vehicle()
    wheel = Wheel(ROOT, NAME)
    wheel.place(FLIGHT[0][0], {})
    fdm = wheel.fdm
    assert v.mass_slug == fdm["inertia/mass-slugs"] == 13500.0 / 32.174049
    assert np.array_equal(v.cg_in, wheel.vec("inertia/cg-{}-in", "xyz"))
    assert np.array_equal(v.inertia_slug_ft2, np.asarray(fdm.get_mass_balance().get_J()))
    assert v.inertia_slug_ft2[0, 2] == v.inertia_slug_ft2[2, 0] == 450.0  # the product of inertia couples roll and yaw
    assert np.array_equal(v.aerorp_in, wheel.vec("metrics/aero-rp-{}-in", "xyz"))
    assert np.all((v.cg_in - v.aerorp_in)[[0, 2]] != 0.0)  # the CG is off the aero reference point in x and z


def _props(alpha_deg, mach, elevator=0.0, aileron=0.0, thrust=0.0, beta_deg=0.0, pqr=(0.0, 0.0, 0.0), qbar=100.0):
    return {
        "aero/alpha-rad": math.radians(alpha_deg), "aero/beta-rad": math.radians(beta_deg), "aero/qbar-psf": qbar,
        "velocities/mach": mach, "velocities/vt-fps": 1000.0 * mach,
        "velocities/p-aero-rad_sec": pqr[0], "velocities/q-aero-rad_sec": pqr[1], "velocities/r-aero-rad_sec": pqr[2],
        "fcs/elevator-pos-rad": elevator, "fcs/aileron-pos-rad": aileron, "fcs/thrust-lbs": thrust,
    }


def test_the_vehicle_is_what_its_header_says():
    """Statically stable in pitch, trimmed near 9-11 deg alpha at Mach 2-4
    (elevator 0, thrust off, about the CG), controls and damping of the right
    signs, the moment transfer and the thrust moment not negligible."""
    v = vehicle()

    def pitch(*args, **kw):
        return v.forces_moments(_props(*args, **kw))[1][1]

    for mach in (0.9, 1.2, 2.0, 3.0, 4.0, 6.0):
        m = [pitch(a, mach) for a in range(-10, 31, 2)]
        assert all(b < a for a, b in zip(m, m[1:])), mach  # dCm/dalpha < 0 over the whole table
    trims = [brentq(lambda a: pitch(a, mach), -5.0, 25.0) for mach in (2.0, 3.0, 4.0)]
    assert all(8.5 < t < 11.0 for t in trims), trims  # measured 8.95, 10.23, 10.61 deg
    assert pitch(9.0, 2.0, elevator=0.05) < pitch(9.0, 2.0) < pitch(9.0, 2.0, elevator=-0.05)  # trailing edge down: nose down
    assert pitch(9.0, 2.0, pqr=(0.0, 0.2, 0.0)) < pitch(9.0, 2.0)  # Cm_q damps
    roll = [v.forces_moments(_props(9.0, 2.0, aileron=da))[1][0] for da in (-0.05, 0.0, 0.05)]
    assert roll[0] < roll[1] < roll[2]  # positive aileron rolls right
    assert v.forces_moments(_props(9.0, 2.0, beta_deg=3.0))[1][0] < 0.0  # dihedral effect
    assert v.forces_moments(_props(9.0, 2.0, beta_deg=3.0))[1][2] > 0.0  # weathercock stability
    assert v.forces_moments(_props(9.0, 2.0, pqr=(0.3, 0.0, 0.0)))[1][0] < 0.0  # Cl_p damps
    assert v.forces_moments(_props(9.0, 2.0, pqr=(0.0, 0.0, 0.3)))[1][2] < 0.0  # Cn_r damps
    loads = v.loads(_props(9.0, 3.0, thrust=20000.0))
    about_arp = loads.values["aero/moment/pitch_lbsft"]
    transfer = loads.M_aero_body_ftlbf[1] - about_arp
    assert abs(transfer) > 0.1 * abs(loads.M_aero_body_ftlbf[1]) and transfer < 0.0  # CG ahead of the ARP: more stable
    assert np.allclose(loads.F_external_body_lbf, (20000.0, 0.0, 0.0), rtol=0, atol=1e-9)
    assert loads.M_external_body_ftlbf[1] == pytest.approx(-20000.0 * 2.0 / 12.0, rel=1e-12)  # 2 in above the CG: nose down


# --------------------------------------------------------------------------
# (b) the case, and the AFRC engine against the reference


def test_the_case_resolves():
    case = load_case(CASE)
    assert case.vehicle == NAME and case.engines == ("afrc", "reference", "jsbsim")
    assert case.planet.name == "wgs84" and case.gravity == "J2"
    assert case.tolerances and all("measured" in t.reason for t in case.tolerances)  # from measurement, with the figure
    assert {s.property for s in case.inputs} == set(INPUTS)
    thrust = next(s for s in case.inputs if s.property == "fcs/thrust-lbs")
    assert thrust.interpolation == "step" and thrust.at(99.999) == 20000.0 and thrust.at(100.0) == 0.0
    assert case.dt_s == 0.005 and case.duration_s == 120.0 and case.output_dt_s == 0.1
    v = load_vehicle(case.root, case.vehicle, [s.property for s in case.inputs])
    assert set(v.input_properties) - {"aero/alpha-rad", "aero/beta-rad", "aero/qbar-psf", "velocities/mach", "velocities/vt-fps",
                                      "velocities/p-aero-rad_sec", "velocities/q-aero-rad_sec", "velocities/r-aero-rad_sec"} \
        == {"fcs/elevator-pos-rad"}  # thrust and aileron are declared in the file, the elevator is JSBSim's FCS property


@functools.cache
def _case():
    return load_case(CASE)


@functools.cache
def _afrc(dt_s: float, output_dt_s: float):
    case = dataclasses.replace(_case(), dt_s=dt_s, output_dt_s=output_dt_s)
    return engines.ENGINES["afrc"](case, load_vehicle(case.root, case.vehicle, INPUTS))


@functools.cache
def _reference():
    # Outputs every 1 s (the reference restarts DOP853 at each output time)
    # and rtol 1e-10 instead of the case's 1e-12: 4.5 s for the 120 s
    # instead of 14 s.  Its own error then: 8e-6 ft and 8e-8 deg against the
    # case's settings (4e-7 ft, 1.5e-10 deg from those to rtol 1e-13), 4e-4
    # of the AFRC difference at dt/2.
    case = _case()
    case = dataclasses.replace(case, output_dt_s=1.0, integrators=dataclasses.replace(case.integrators, reference_rtol=1e-10))
    return engines.ENGINES["reference"](case, load_vehicle(case.root, case.vehicle, INPUTS))


def _differences(a, r):
    """Worst position (ft) and attitude (deg) difference over the common
    output times."""
    assert np.allclose(a["time"].to_numpy(), r["time"].to_numpy(), rtol=0, atol=1e-9)
    pos = np.stack([a[f"gePosition_ft_{k}"].to_numpy() - r[f"gePosition_ft_{k}"].to_numpy() for k in "XYZ"], axis=1)
    qa = a[[f"quatEcefToBody_{k}" for k in range(4)]].to_numpy()
    qr = r[[f"quatEcefToBody_{k}" for k in range(4)]].to_numpy()
    return float(np.max(np.linalg.norm(pos, axis=1))), float(np.max(np.degrees(rotations.attitude_error_rad(qa, qr))))


@pytest.mark.slow  # flights at several steps (8 s); CI runs it (pytest -m slow)
def test_afrc_against_the_reference_is_second_order():
    # The whole 120 s (drop, doublet, push-over, burnout, coast), compared
    # every 1 s.  Measured at the case's dt = 0.005 s: 0.0813 ft (at 120 s)
    # and 1.16e-3 deg (at 15 s, the Dutch roll after the doublet; 1.17e-3
    # deg at 15.8 s on the 0.1 s outputs); at dt/2 0.0205 ft and 2.89e-4
    # deg: ratios 3.96 and 4.00, the TP RK2's second order, through the
    # thrust step at 100 s.
    r = _reference()
    pos, att = _differences(_afrc(0.005, 1.0), r)
    pos2, att2 = _differences(_afrc(0.0025, 1.0), r)
    assert pos < 0.1 and att < 1.5e-3, (pos, att)
    assert 3.6 < pos / pos2 < 4.4 and 3.6 < att / att2 < 4.4, (pos / pos2, att / att2)


# --------------------------------------------------------------------------
# (c) the flight is physical


def test_the_flight_climbs_and_accelerates_and_stays_in_the_tables():
    f = _afrc(0.005, 0.1)
    t = f["time"].to_numpy()
    burn = t <= 100.0
    alt, mach, alpha, beta = (f[c].to_numpy() for c in ("altitudeMsl_ft", "mach", "alpha_deg", "beta_deg"))
    at_burnout = int(np.argmin(np.abs(t - 100.0)))
    # measured: 117,866 ft and Mach 3.19 at burnout, 129,803 ft at 120 s
    assert alt[at_burnout] > 115000.0 and mach[at_burnout] > 3.1
    assert np.max(mach[burn]) == mach[at_burnout]  # accelerating all through the burn
    assert np.all(np.diff(alt) > 0.0) and alt[-1] > 125000.0  # never sinks, still climbing at the end
    assert np.all(np.diff(mach[~burn]) < 0.0)  # the coast decelerates
    # inside the tables (alpha -10..30 deg, Mach 0.3..6): measured 4.6..12.5 deg, Mach 0.90..3.19
    assert 3.0 < alpha.min() and alpha.max() < 14.0
    assert 0.85 < mach.min() and mach.max() < 3.5
    # wings level after the doublet (peak 10.7 deg of roll at 12.8 s, 1.1 deg of sideslip), no tumbling
    roll = f["eulerAngle_deg_Roll"].to_numpy()
    assert np.max(np.abs(roll)) < 15.0 and np.max(np.abs(roll[t >= 25.0])) < 1.5
    assert np.max(np.abs(beta)) < 2.0
    p, q, r = (f[f"bodyAngularRateWrtEi_deg_s_{k}"].to_numpy() for k in ("Roll", "Pitch", "Yaw"))
    assert np.max(np.abs(p[t >= 25.0])) < 1.0 and np.max(np.abs(r[t >= 25.0])) < 1.0
    assert np.max(np.abs(q)) < 10.0  # the largest: 6.6 deg/s, the trim change at burnout (alpha 4.6 -> 12.5 deg)
    assert 30.0 < f["eulerAngle_deg_Pitch"].max() < 40.0  # pull-up to 35.6 deg, then the push-over
    assert f["latitude_deg"].max() < 35.5  # heading 060 from 34.9 N: 120 s later 35.21 N
