"""The pole family of tools/pole_family.py, short: case 15's circle started
at 89.9 and at 89.95 deg N (the TP's limit and case 15), afrc's TP RK2 and
RK4 and JSBSim's AB4 at the case's dt against the ECI truth, 30 s.  The
README's table is the 180-s family; this pins its findings, so a change
that makes the TP formulation worse near the pole, or hides its growth,
fails."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from harness.case import load_case
from harness.compare import trajectory_differences
from harness.explain import JSBSIM_BEST, Flight, fly_all, variant

pytestmark = [pytest.mark.slow, pytest.mark.jsbsim]

ROOT = Path(__file__).resolve().parent.parent
_spec = importlib.util.spec_from_file_location("pole_family", ROOT / "tools" / "pole_family.py")
pole_family = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(pole_family)

DURATION_S = 30.0
LATITUDES = (89.9, 89.95)
STEADY_S = (10.0, 25.0)  # on the circle: after the roll-in (89.9's worst, at 3 s), before 89.95's worst at 32 s


@pytest.fixture(scope="module")
def errors_ft():
    """(latitude, flight) -> (times, distance from the truth in ft)."""
    base = load_case(pole_family.CASE)
    flights = []
    for lat in LATITUDES:
        case = pole_family.member(base, lat, DURATION_S)
        flights += [Flight(f"{lat} truth", case, "reference"), Flight(f"{lat} jsbsim ab4", variant(case, jsbsim=JSBSIM_BEST), "jsbsim")]
        flights += [Flight(f"{lat} {m}", variant(case, afrc_method=m), "afrc") for m in ("tp_rk2", "rk4")]
    frames = fly_all(flights, None)
    out = {}
    for lat in LATITUDES:
        truth = frames[f"{lat} truth"]
        for name in ("tp_rk2", "rk4", "jsbsim ab4"):
            d = trajectory_differences(frames[f"{lat} {name}"], truth, base.planet)
            out[(lat, name)] = (d["time"].to_numpy(), d["position_error_ft"].to_numpy())
    return out


def _steady(errors_ft, key):
    t, d = errors_ft[key]
    return float(np.median(d[(t >= STEADY_S[0]) & (t <= STEADY_S[1])]))


def test_the_tp_rk2_error_on_the_circle_grows_as_it_closes_on_the_pole(errors_ft):
    """Half the distance to the pole, on the circle (the median over
    10-25 s): measured 2.77e-5 and 1.57e-4 ft, x5.6 (the 180-s family at
    10 s: 2.69e-5 and 1.01e-4).  Held to more than x2, the growth of the
    longitude rate itself (1/d), which the TP's equations carry."""
    ratio = _steady(errors_ft, (89.95, "tp_rk2")) / _steady(errors_ft, (89.9, "tp_rk2"))
    assert ratio > 2.0, (ratio, _steady(errors_ft, (89.95, "tp_rk2")), _steady(errors_ft, (89.9, "tp_rk2")))


def test_rk4_on_the_same_equations_removes_it(errors_ft):
    """The growth is the modified RK2's truncation, not the equations: RK4
    on them at the same dt is far closer to the truth at 89.95 deg over the
    30 s (measured 3.0e-6 against 3.0e-4 ft, 100x; the 180-s family 5.3e-6
    against 3.2e-4).  Held to 10x."""
    assert np.max(errors_ft[(89.95, "rk4")][1]) < np.max(errors_ft[(89.95, "tp_rk2")][1]) / 10.0


def test_past_the_limit_the_tp_equations_at_rk4_beat_jsbsims_at_ab4(errors_ft):
    """Both fourth order, at the same dt: the TP's equations past their
    89.9 deg limit against JSBSim's ECI ones, which have no singularity at
    the pole.  Measured over the 30 s at 89.95 deg: 3.0e-6 against 2.7e-5
    ft (the 180-s family: 5.3e-6 against 3.0e-5; at 89.99 deg 1.7e-3
    against 0.10).  Held to: closer."""
    assert np.max(errors_ft[(89.95, "rk4")][1]) < np.max(errors_ft[(89.95, "jsbsim ab4")][1])


@pytest.mark.parametrize("argv", [["--latitudes", "abc"], ["--latitudes", "89.9,"], ["--latitudes", "90"], ["--latitudes", "nan"], ["--duration", "0"]])
def test_bad_arguments_are_one_line_and_exit_2(argv, capsys):
    with pytest.raises(SystemExit) as exit_:
        pole_family.main(argv)
    assert exit_.value.code == 2
    assert ": error: --" in capsys.readouterr().err.strip().splitlines()[-1]
