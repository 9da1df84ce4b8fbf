"""The pole family of tools/pole_family.py, short: case 15's circle started
at 89.9 and at 89.95 deg N (the TP's limit and case 15), afrc's TP RK2 and
RK4 at the case's dt against the ECI truth.  The README's table is the
180-s family; this pins its two findings on the first 30 s, so a change
that makes the TP formulation worse near the pole, or hides its growth, fails."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from harness.case import load_case
from harness.explain import Flight, fly_all, variant

pytestmark = [pytest.mark.slow, pytest.mark.jsbsim]

ROOT = Path(__file__).resolve().parent.parent
_spec = importlib.util.spec_from_file_location("pole_family", ROOT / "tools" / "pole_family.py")
pole_family = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(pole_family)

DURATION_S = 30.0


def _position_ft(frame):
    return np.stack([frame[f"gePosition_ft_{a}"].to_numpy() for a in "XYZ"], axis=1)


@pytest.fixture(scope="module")
def errors_ft():
    """(latitude, afrc method) -> worst distance from the truth, ft."""
    base = load_case(pole_family.CASE)
    flights = []
    for lat in (89.9, 89.95):
        case = pole_family.member(base, lat, DURATION_S)
        flights.append(Flight(f"{lat} truth", case, "reference"))
        flights += [Flight(f"{lat} {m}", variant(case, afrc_method=m), "afrc") for m in ("tp_rk2", "rk4")]
    frames = fly_all(flights, None)
    return {(lat, m): float(np.max(np.linalg.norm(_position_ft(frames[f"{lat} {m}"]) - _position_ft(frames[f"{lat} truth"]), axis=1)))
            for lat in (89.9, 89.95) for m in ("tp_rk2", "rk4")}


def test_the_tp_rk2_truncation_grows_as_the_circle_closes_on_the_pole(errors_ft):
    """Half the distance to the pole, eight times the error: the derivatives
    of a longitude rate that goes as 1/d make the modified RK2's truncation
    grow as 1/d^3 (measured here 3.47e-5 and 2.96e-4 ft: x8.5; the 180-s
    family: x9.2).  Held to more than x4 (the
    growth of 1/d^2, what a formulation whose error merely followed the
    longitude rate's own size would show) and less than x16."""
    ratio = errors_ft[(89.95, "tp_rk2")] / errors_ft[(89.9, "tp_rk2")]
    assert 4.0 < ratio < 16.0, (ratio, errors_ft)


def test_rk4_on_the_same_equations_removes_it(errors_ft):
    """The growth is truncation, not the equations: RK4 on the TP's
    equations at the same dt is ten times closer to the truth at 89.95 deg
    (measured here 3.0e-6 against 3.0e-4 ft; the 180-s family: 5.3e-6
    against 3.2e-4 ft)."""
    assert errors_ft[(89.95, "rk4")] < errors_ft[(89.95, "tp_rk2")] / 10.0, errors_ft
