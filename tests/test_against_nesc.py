"""The Python engines on NESC cases 1, 2, 3, 6, 9 against the published SIMs
(NASA/TM-2015-218675 data in harness/nesc_data) and against each other.

Target (the issue): inside the spread of SIMs 4/5/6, which agree most
closely.  Where the SIMs agree to round-off (latitude 1e-18 deg on an
equatorial drop, a north velocity of 1e-16 ft/s), "inside the spread" is
read with a floor in physical units, the round-off of the quantity itself
(harness.compare.nesc.FLOORS: 1e-6 ft on the ground for latitude and longitude,
1e-6 ft of altitude, 1e-12 ft/s, 1e-10 deg and 1e-12 deg/s).
"""

from __future__ import annotations

import functools
import math
from pathlib import Path

import numpy as np
import pytest

from harness import engines
from harness.compare import nesc
from harness.models import rotations
from harness.case import load_case
from harness.vehicle import load_vehicle

ROOT = Path(__file__).resolve().parent.parent
FLOORS = nesc.FLOORS
CASES = (1, 2, 3, 6, 9)


@functools.cache
def flown(number: int, engine: str):
    case = load_case(ROOT / "cases" / f"nesc_atmos_{number:02d}.toml")
    vehicle = load_vehicle(case.root, case.vehicle)
    return engines.ENGINES[engine](case, vehicle)


@pytest.mark.parametrize("engine", ["afrc", "reference"])
@pytest.mark.parametrize("number", CASES)
def test_inside_the_spread_of_sims_4_5_6(number, engine):
    rows = nesc.compare(flown(number, engine), number)
    assert {r["quantity"] for r in rows} == set(nesc.COMPARED)
    outside = [r for r in rows if not nesc.inside(r)]
    assert not outside, "\n".join(f"{r['quantity']}: {r['vs_median']:.3g} vs spread {r['spread']:.3g}" for r in outside)


def test_issue_targets():
    # case 1 altitude 3e-6 ft, case 6 altitude 0.006 ft, case 2 Euler 1e-4
    # deg against SIMs 1/4/5 (SIM 06 is 0.01 deg off them).  Measured (AFRC):
    # 1.3e-7 ft, 0.0025 ft, 5.3e-5 deg.
    (alt1,) = [r for r in nesc.compare(flown(1, "afrc"), 1) if r["quantity"] == "altitudeMsl_ft"]
    assert alt1["vs_median"] < 3e-6
    (alt6,) = [r for r in nesc.compare(flown(6, "afrc"), 6) if r["quantity"] == "altitudeMsl_ft"]
    assert alt6["vs_median"] < 0.006
    for r in nesc.compare(flown(2, "afrc"), 2, sims=(1, 4, 5), quantities=("eulerAngle_deg_Yaw", "eulerAngle_deg_Pitch", "eulerAngle_deg_Roll")):
        assert max(r["vs_sim"].values()) < 1e-4, r


@pytest.mark.parametrize("number", CASES)
def test_afrc_against_the_reference(number):
    # Two formulations, one model: the difference is the TP RK2's truncation
    # at dt = 0.001 s.  Measured worst: 4.7e-6 ft (case 9; 1.1e-6 ft at
    # dt/2: second order) and 4.3e-5 deg (case 2).  The reference itself
    # moves 3e-8 ft from rtol 1e-12 to 1e-13.
    a, r = flown(number, "afrc"), flown(number, "reference")
    pos = np.stack([a[f"gePosition_ft_{k}"] - r[f"gePosition_ft_{k}"] for k in "XYZ"], axis=1)
    assert np.max(np.linalg.norm(pos, axis=1)) < 1e-5
    qa = a[[f"quatEcefToBody_{k}" for k in range(4)]].to_numpy()
    qr = r[[f"quatEcefToBody_{k}" for k in range(4)]].to_numpy()
    assert np.max(rotations.attitude_error_rad(qa, qr)) < math.radians(1e-4)
