"""Every shipped engine against the NESC band on the NESC atmospheric cases
1-12 (NASA/TM-2015-218675 data in harness/nesc_data, played back as the
recorded engines sim01..sim06 of each case; the band: SIMs 04, 05, 06,
harness.compare.band; SIMs 04 and 05 in the F-16 cases 11 and 12, the only
two of those without known errors).

On every quantity of every case each engine must be inside the band
(band_ratio <= 1: its worst distance from the band's median within the
SIMs' spread, floored by what the files resolve), except where OUTSIDE
says why, from measurement.  An exception is pinned to its measured range
and, where it is round-off or truncation, to a bound in physical units:
if it moves, the reason has to be looked at again.
"""

from __future__ import annotations

import functools
import math
from pathlib import Path

import numpy as np
import pytest

from harness.pipeline import fly_cases

pytestmark = pytest.mark.jsbsim

ROOT = Path(__file__).resolve().parent.parent
CASES = (*range(1, 13), "13p1", "13p2", "15")
F16 = (11, 12, "13p1", "13p2", "15")  # the trimmed F-16 of aircraft/f16 (harness import-daveml); 13.x and 15 with an autopilot on

_GAS = ("the harness's US 1976 atmosphere uses JSBSim 1.3's gas constant (R* / M_air = 8314.32 / 28.9645, harness.models.atmosphere), "
        "so that afrc and jsbsim share one atmosphere; at 30,000 ft at t = 0, with the temperature of SIMs 05/06 to 1e-10 relative, "
        "its speed of sound is 5.8e-4 to 1.3e-3 ft/s (6e-7 to 1.3e-6 relative) below SIMs 04-06, whose own gamma R differ by 7e-7: "
        "the Mach number of every engine is 7.5e-7 from the median, 1.12 x the SIMs' spread of 6.7e-7 (cases 1-3, the fastest fall)")
_RECT_EULER = ("JSBSim's default attitude integrator (rect-Euler) is first order: at dt 0.001 s its Euler angles are 0.03-0.25 deg "
               "from the SIMs' median on the tumbling brick (tests/test_jsbsim_engine.py: AB4 rates and Buss1 attitude bring them to the spread)")
OUTSIDE = {  # (case, engine, quantity) -> (lowest, highest band_ratio measured, why)
    **{(n, e, "mach"): (1.10, 1.15, _GAS) for n in (1, 2, 3) for e in ("afrc", "reference", "jsbsim")},
    **{(2, "jsbsim", q): (5.0, 200.0, _RECT_EULER) for q in (
        "euler_deg_Roll", "euler_deg_Pitch", "euler_deg_Yaw", "rates_deg_s_Roll", "rates_deg_s_Pitch", "rates_deg_s_Yaw")},
    (3, "jsbsim", "euler_deg_Yaw"): (1.1, 1.4, _RECT_EULER + "; the damped brick: 0.034 deg against a spread of 0.028"),
    (3, "jsbsim", "velocity_ned_fps_D"): (1.1, 1.4, _RECT_EULER + "; the attitude error reaches the translation through the damping: "
                                          "2.7e-7 ft/s against a spread of 2.2e-7"),
    **{("13p2", e, "density_slug_ft3"): (1.3, 1.6, "the band's density spread is 5.1e-9 slug/ft^3 and the harness's US 1976 "
                                          "(JSBSim's gas constant) is 5.1e-9 and 9.6e-9 slug/ft^3 (2.9e-6, 5.5e-6 relative) below SIMs 05 "
                                          "and 04 already at t = 0, at the same 10,013 ft: the atmosphere, not the flight") for e in ("afrc", "reference", "jsbsim")},
    ("13p2", "jsbsim", "rates_deg_s_Roll"): (1.0, 1.2, "JSBSim evaluates the converted control laws once a frame (top-level "
                                             "<aerodynamics> functions, harness/daveml/jsbsim.py) and integrates with them held over "
                                             "the step, where afrc evaluates them at every stage: at dt = 0.005 s its roll "
                                             "rate at 5.1 s, just after the 5-KEAS step, is 3.3e-3 deg/s from afrc's and 1.03 of the "
                                             "spread (2.2e-3 deg/s) from the band's median (afrc 0.21); not its integrators' order: "
                                             "with AB4 in every group the ratio is 1.6, at dt = 0.001 s 0.29 (measured 2026-12-22)"),
    (9, "jsbsim", "euler_deg_Roll"): (5.0, 50.0, "round-off: the cannonball's roll is 0 and JSBSim's 30,000 rect-Euler quaternion steps "
                                      "leave 6e-13 deg (1e-14 rad, 50 ulp of a unit quaternion); the SIMs agree to 2.8e-14 deg"),
    (9, "jsbsim", "euler_deg_Yaw"): (3e3, 3e4, "rect-Euler truncation: the yaw of the eastward cannonball drifts 1.1e-9 deg in 30 s "
                                     "(first order: (omega dt) omega t with the 0.0042 deg/s pitch rate); AB4/Buss1 leave 6.7e-13 deg"),
}
# Bounds in physical units of the round-off and truncation above.
OUTSIDE_MAX = {(9, "jsbsim", "euler_deg_Roll"): 1e-12, (9, "jsbsim", "euler_deg_Yaw"): 3e-9, (3, "jsbsim", "euler_deg_Yaw"): 0.05}
# Point-mass engines have no attitude (NaN): the band has no verdict on it.
ATTITUDE = ("euler_deg_", "rates_deg_s_")


# The default run flies every case's engines but the scipy reference (two
# thirds of the time); `pytest -m slow` holds the reference too.
FAST = ("afrc", "jsbsim")


@functools.cache
def _all(engines: tuple | None) -> dict:
    """The cases flown once, in parallel (harness.pipeline.fly_cases)."""
    paths = [str(ROOT / "cases" / (f"nesc_atmos_{n:02d}.toml" if isinstance(n, int) else f"nesc_atmos_{n}.toml")) for n in CASES]
    return dict(zip(CASES, fly_cases(paths, engines=list(engines) if engines else None)))


def flown(number: int, engines: tuple | None = None):
    result = _all(engines)[number]
    assert result.failure is None, result.failure
    return result


@pytest.mark.parametrize("engines", [FAST, pytest.param(None, marks=pytest.mark.slow)], ids=["afrc,jsbsim", "every engine"])
@pytest.mark.parametrize("number", CASES)
def test_every_engine_inside_the_nesc_band(number, engines):
    result = flown(number, engines)
    band = result.case.band
    assert band.name == "nesc" and band.members == (("sim04", "sim05") if number in F16 else ("sim04", "sim05", "sim06"))
    outside = []
    for engine in result.engines:
        metrics = result.metrics[f"{engine}-nesc"]
        # every quantity that the band's SIMs all logged is judged (SIM 04 logs no ECEF position in 11 and 12)
        assert {"altitude_ft", "latitude_deg", "longitude_deg", "velocity_ned_fps_N", "velocity_ned_fps_E", "velocity_ned_fps_D",
                "euler_deg_Roll", "rates_deg_s_Yaw", "mach", "dynamic_pressure_psf",
                *(() if number in F16 else ("position_ecef_ft_X",))} <= set(metrics)
        for quantity, m in metrics.items():
            ratio = m["band_ratio"]
            if math.isnan(ratio):
                assert engine == "flightpath" and quantity.startswith(ATTITUDE), (engine, quantity)
                continue
            known = OUTSIDE.get((number, engine, quantity))
            if known is None:
                if ratio > 1.0:
                    outside.append(f"{engine} {quantity}: {ratio:.3g} x the spread ({m['max']:.3g} vs {max(m['band_width'], m['floor']):.3g})")
                continue
            low, high, why = known
            assert low <= ratio <= high, f"{engine} {quantity}: {ratio:.3g}, expected {low:g}-{high:g} because {why}"
            if (number, engine, quantity) in OUTSIDE_MAX:
                assert m["max"] <= OUTSIDE_MAX[(number, engine, quantity)]
    assert not outside, "\n".join(outside)


def test_the_euler_angles_and_rates_of_case_4_inside_the_band():
    # The example: the spinning sphere over a round, still Earth;
    # the case names fourth-order integrators for afrc and JSBSim.
    result = flown(4, FAST)
    for engine in FAST:
        for q in ("euler_deg_Roll", "euler_deg_Pitch", "euler_deg_Yaw", "rates_deg_s_Roll", "rates_deg_s_Pitch", "rates_deg_s_Yaw"):
            assert result.metrics[f"{engine}-nesc"][q]["band_ratio"] <= 1.0, (engine, q)


@pytest.mark.parametrize("number", (11, 12))
def test_the_f16_flies_as_sim05_to_a_centimetre(number):
    """The F-16 converted from the NESC DAVE-ML, trimmed by the harness and
    flown 180 s by the TP's equations and by JSBSim, against SIM 05 (whose
    initial rates follow the NED frame, as the case's): measured afrc 1.0e-3
    and 3.1e-3 ft in altitude, 5e-3 and 1.1e-2 ft in horizontal position,
    1.4e-5 and 1.5e-6 deg in pitch; SIM 04 is 0.15 and 1.0 ft away.  Limits
    a few times that: a change in the aerodynamic tables, the trim, the
    moment transfer or the inertia moves these by far more."""
    result = flown(number, FAST)
    for engine in FAST:
        m = result.metrics[f"{engine}-sim05"]
        assert m["altitude_ft"]["max"] < 0.01, (engine, m["altitude_ft"]["max"])
        assert max(m["latitude_ft"]["max"], m["longitude_ft"]["max"]) < 0.03, engine
        assert m["euler_deg_Pitch"]["max"] < 5e-5, (engine, m["euler_deg_Pitch"]["max"])


def test_the_pole_circle_past_the_tp_limit():
    """Case 15 at 89.95 deg N, past the TP's 89.9 deg: afrc flies on with a
    warning, within 1.0e-2 ft of JSBSim over 180 s (its limit: 0.02 ft),
    and as SIM 05 through the roll-in and around the circle, once F16_gnc
    keeps its own trim references as the SIMs do (cases/nesc_atmos_15.toml):
    measured afrc 0.0012 ft and 0.0045 deg of roll, JSBSim 0.0074 ft and
    0.0082 deg (its first-order integrators); held to 0.01 and 0.02 ft,
    0.02 deg.  With the references at the case's trim they were 0.74 ft
    and 0.059 deg off."""
    result = flown("15", FAST)
    assert result.warnings["afrc"][0].startswith("geocentric latitude 89.9496") and "flown on" in result.warnings["afrc"][0]
    assert result.metrics["afrc-jsbsim"]["position_error_ft"]["max"] < 0.02
    for engine, altitude_ft in (("afrc", 0.01), ("jsbsim", 0.02)):
        m = result.metrics[f"{engine}-sim05"]
        assert m["altitude_ft"]["max"] < altitude_ft, (engine, m["altitude_ft"]["max"])
        assert m["euler_deg_Roll"]["max"] < 0.02, (engine, m["euler_deg_Roll"]["max"])


@pytest.mark.slow
@pytest.mark.parametrize("number", CASES[:12])  # 13.x fly without the reference (its DOP853 crawls through the control laws' limits)
def test_afrc_against_the_reference(number):
    # Two formulations, one model: the difference is the afrc integrator's
    # truncation at dt = 0.001 s (the TP RK2; RK4 in cases 4 and 5).
    # Measured worst: 4.7e-6 ft (case 9; 1.1e-6 ft at dt/2: second order)
    # and 4.3e-5 deg (case 2).  The reference itself moves 3e-8 ft from
    # rtol 1e-12 to 1e-13.
    d = flown(number).differences["afrc-reference"]
    assert np.max(d["position_error_ft"]) < 1e-5
    assert np.max(d["attitude_error_rad"]) < math.radians(1e-4)
