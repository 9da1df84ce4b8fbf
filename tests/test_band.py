"""The band of recorded engines (harness.compare.band) on synthetic members
whose median, spread and floor are known by construction."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from harness.compare import band, differences
from harness.models import planet

WGS84 = planet.preset("wgs84")

pytestmark = pytest.mark.kernel

T = np.arange(11) * 0.1


def _member(alt_offset_ft, yaw_deg, with_yaw=True):
    cols = {"time": T, "altitudeMsl_ft": 1000.0 + alt_offset_ft * T}
    if with_yaw:
        cols["eulerAngle_deg_Yaw"] = np.full(T.shape, yaw_deg)
    return pd.DataFrame(cols)


@pytest.fixture
def members():
    # altitudes 1000 + {-1, 0, 3} t ft; yaws on both sides of +-180 deg; the
    # third member logged no yaw
    return {"a": _member(-1.0, 179.5), "b": _member(0.0, -179.0), "c": _member(3.0, 0.0, with_yaw=False)}


def test_the_band_is_min_median_max_and_wraps_yaw(members):
    b = band.band_frame(members, ("a", "b", "c"))
    assert np.array_equal(b["altitudeMsl_ft/min"], 1000.0 - T) and np.array_equal(b["altitudeMsl_ft/median"], np.full(T.shape, 1000.0))
    assert np.array_equal(b["altitudeMsl_ft/max"], 1000.0 + 3.0 * T)
    # two members logged yaw, 1.5 deg apart across the wrap (not 358.5)
    assert b["eulerAngle_deg_Yaw/max"].iloc[0] - b["eulerAngle_deg_Yaw/min"].iloc[0] == pytest.approx(1.5)
    lower, upper = band.about_median(b)
    assert np.allclose(lower["altitude_ft"], -T, rtol=0, atol=1e-12) and np.allclose(upper["altitude_ft"], 3.0 * T, rtol=0, atol=1e-12)


def test_an_engine_against_the_band(members):
    engine = _member(0.5, -179.75)  # altitude 0.5 t above the median; yaw on the median of a and b
    diffs = {m: _differences(engine, f) for m, f in members.items()}
    b = band.band_frame(members, tuple(members))
    floors = band.floors(members, {m: {} for m in members}, tuple(members), WGS84)
    frame, metrics = band.against(diffs, b, floors)
    # E - median(M) = 0.5 t: worst 0.5 ft at 1 s; spread 4 t: worst 4 ft
    alt = metrics["altitude_ft"]
    assert alt["max"] == pytest.approx(0.5, abs=1e-12) and alt["t_max"] == pytest.approx(1.0) and alt["band_width"] == pytest.approx(4.0, abs=1e-12)
    assert alt["band_ratio"] == pytest.approx(0.125, rel=1e-9) and alt["members"] == 3
    assert np.allclose(frame["altitude_ft"], 0.5 * T, rtol=0, atol=1e-12)
    yaw = metrics["euler_deg_Yaw"]
    assert yaw["members"] == 2 and yaw["max"] == pytest.approx(0.0, abs=1e-12) and yaw["band_width"] == pytest.approx(1.5)


def test_the_floor_is_what_the_files_resolve(members):
    # Members agreeing exactly: the spread is 0 and the floor sets the scale:
    # the double spacing at the Earth's semimajor axis for an altitude
    # (3.7e-9 ft), or a member's own resolution where that is coarser.
    same = {m: _member(0.0, 0.0) for m in ("a", "b")}
    floors = band.floors(same, {"a": {}, "b": {}}, ("a", "b"), WGS84)
    assert floors["altitude_ft"] == pytest.approx(3.725290298461914e-09) == np.spacing(WGS84.semimajor_ft)
    coarse = band.floors(same, {"a": {"altitudeMsl_ft": 5e-8}, "b": {}}, ("a", "b"), WGS84)
    assert coarse["altitude_ft"] == 5e-8
    engine = _member(0.0, 0.0)
    engine["altitudeMsl_ft"] += 1e-8  # 2.7 spacings off, 0.2 of a 5e-8 ft resolution
    b = band.band_frame(same, ("a", "b"))
    _, tight = band.against({m: _differences(engine, f) for m, f in same.items()}, b, floors)
    _, loose = band.against({m: _differences(engine, f) for m, f in same.items()}, b, coarse)
    assert tight["altitude_ft"]["band_ratio"] == pytest.approx(1e-8 / np.spacing(WGS84.semimajor_ft), rel=1e-6)
    assert loose["altitude_ft"]["band_ratio"] == pytest.approx(0.2, rel=1e-6)


def _differences(a, b):
    return differences.trajectory_differences(a, b, WGS84)


def test_differences_leave_out_what_a_file_has_not_got():
    # A recorded engine with altitude and yaw only: its differences are those
    # two, no NaN columns and no error.
    a = _member(1.0, 10.0)
    d = _differences(a, _member(0.0, 0.0))
    assert list(d.columns) == ["time", "altitude_ft", "euler_deg_Yaw"]
    assert np.allclose(d["altitude_ft"], T, rtol=0, atol=1e-12) and np.all(d["euler_deg_Yaw"] == 10.0)
