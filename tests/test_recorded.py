"""Recorded engines (harness.engines.recorded): reading another
simulation's file, units, the time base, playback, and the refusals.
Independent checks: exact unit definitions, a polynomial the cubic spline
reproduces exactly, the NESC SIM files against their own rows."""

from __future__ import annotations

import gzip

import numpy as np
import pandas as pd
import pytest

from harness.compare import nesc
from harness.engines import recorded

pytestmark = pytest.mark.kernel


def _csv(path, columns: dict, fmt="{!r}"):
    names = list(columns)
    rows = zip(*(columns[n] for n in names))
    path.write_text(",".join(names) + "\n" + "".join(",".join(fmt.format(float(v)) for v in row) + "\n" for row in rows))
    return path


def test_names_and_units_are_read_from_the_column_names(tmp_path):
    t = np.arange(5) * 0.5
    path = _csv(tmp_path / "sim.csv", {
        "time": t, "altitudeMsl_m": 1000.0 + t, "feVelocity_m_s_Z": 2.0 * t, "trueAirspeed_nmi_h": 100.0 + t,
        "bodyAngularRateWrtEi_rad_s_Roll": 0.1 + t, "mach": 0.5 + t, "altitudeRateWrtMsl_ft_min": t, "myOwnThing": t,
    })  # fmt: skip
    rec = recorded.read("mysim", path)
    f = rec.frame
    # exact definitions: ft = 0.3048 m, nmi = 1852 m, h = 3600 s
    assert f["altitudeMsl_ft"].to_numpy() == pytest.approx((1000.0 + t) / 0.3048, rel=1e-15)
    assert f["feVelocity_ft_s_Z"].to_numpy() == pytest.approx(2.0 * t / 0.3048, rel=1e-15)
    assert f["trueAirspeed_ft_s"].to_numpy() == pytest.approx((100.0 + t) * 1852.0 / 0.3048 / 3600.0, rel=1e-15)
    assert f["bodyAngularRateWrtEi_deg_s_Roll"].to_numpy() == pytest.approx(np.degrees(0.1 + t), rel=1e-15)
    assert f["mach"].to_numpy() == pytest.approx(0.5 + t, rel=0)
    assert rec.ignored == ("altitudeRateWrtMsl_ft_min", "myOwnThing")
    assert rec.time_note == "as logged"


def test_a_mapping_and_units_for_a_file_with_other_names(tmp_path):
    t = np.arange(4) * 1.0
    path = _csv(tmp_path / "mine.csv", {"t_ms": 1000.0 * t, "h": 10.0 * t, "lat": 0.01 * t})
    rec = recorded.read("mine", path, columns={"time": "t_ms", "altitudeMsl_ft": "h", "latitude_deg": "lat"}, units_of={"t_ms": "ms", "h": "m", "lat": "rad"})
    assert rec.frame["time"].to_numpy() == pytest.approx(t, rel=1e-15)
    assert rec.frame["altitudeMsl_ft"].to_numpy() == pytest.approx(10.0 * t / 0.3048, rel=1e-15)
    assert rec.frame["latitude_deg"].to_numpy() == pytest.approx(np.degrees(0.01 * t), rel=1e-15)


@pytest.mark.parametrize(
    "columns, kwargs, words",
    [
        ({"t": [0.0, 1.0], "altitudeMsl_ft": [1.0, 2.0]}, {}, ["no time column 'time'"]),
        ({"time": [0.0, 1.0], "altitudeMsl_furlong": [1.0, 2.0]}, {}, ["altitudeMsl_furlong", "'furlong'", "cannot be converted to ft"]),
        ({"time": [0.0, 1.0, 1.0], "altitudeMsl_ft": [1.0, 2.0, 3.0]}, {}, ["not strictly increasing", "row 3"]),
        ({"time": [0.0, 1.0], "foo": [1.0, 2.0]}, {}, ["no column names a trajectory quantity"]),
        ({"time": [0.0, 1.0], "h": [1.0, 2.0]}, {"columns": {"altitudeMsl_ft": "alt"}}, ["no column 'alt'"]),
        ({"time": [0.0, 1.0], "h": [1.0, 2.0]}, {"columns": {"altitude": "h"}}, ["'altitude' is not a harness column"]),
        ({"time": [0.0, 1.0], "altitudeMsl_ft": [1.0, float("nan")]}, {}, ["'altitudeMsl_ft' is not finite"]),
    ],
)
def test_refusals_name_the_file_and_say_why(tmp_path, columns, kwargs, words):
    path = _csv(tmp_path / "bad.csv", columns)
    with pytest.raises(recorded.RecordedError) as err:
        recorded.read("bad", path, **kwargs)
    message = str(err.value)
    assert str(path) in message and "'bad'" in message and "\n" not in message
    for w in words:
        assert w in message, message


def test_text_that_is_no_number_and_a_short_line(tmp_path):
    (tmp_path / "a.csv").write_text("time,altitudeMsl_ft\n0,1\n1,abc\n")
    with pytest.raises(recorded.RecordedError, match="'abc' is not a number"):
        recorded.read("a", tmp_path / "a.csv")
    (tmp_path / "b.csv").write_text("time,altitudeMsl_ft\n0,1\n1\n")
    with pytest.raises(recorded.RecordedError, match="line 3 has 1 fields"):
        recorded.read("b", tmp_path / "b.csv")
    (tmp_path / "c.txt").write_text("time\n")
    with pytest.raises(recorded.RecordedError, match="not a .csv"):
        recorded.read("c", tmp_path / "c.txt")


def test_playback_refuses_a_span_that_does_not_cover_the_case(tmp_path):
    path = _csv(tmp_path / "short.csv", {"time": np.arange(11) * 0.1, "altitudeMsl_ft": np.arange(11.0)})
    rec = recorded.read("short", path)
    with pytest.raises(recorded.RecordedError, match=r"spans \[0, 1\] s, the case needs \[0, 2\] s"):
        recorded.play(rec, np.arange(21) * 0.1)
    assert len(recorded.play(rec, np.arange(11) * 0.1)) == 11


def test_cubic_playback_is_exact_for_a_cubic_and_wraps_yaw(tmp_path):
    # A not-a-knot cubic spline reproduces any cubic polynomial exactly (to
    # round-off): the altitude is one, sampled at uneven times, played back
    # at others.  Yaw crosses +-180 deg: unwrapped, interpolated, wrapped.
    t = np.sort(np.concatenate([[0.0, 2.0], np.random.default_rng(3).uniform(0.0, 2.0, 40)]))
    alt = 1000.0 + 3.0 * t - 2.0 * t**2 + 0.5 * t**3
    yaw = (170.0 + 10.0 * t + 180.0) % 360.0 - 180.0
    rec = recorded.read("poly", _csv(tmp_path / "p.csv", {"time": t, "altitudeMsl_ft": alt, "eulerAngle_deg_Yaw": yaw}))
    at = np.linspace(0.0, 2.0, 17)
    played = recorded.play(rec, at)
    assert np.max(np.abs(played["altitudeMsl_ft"] - (1000.0 + 3.0 * at - 2.0 * at**2 + 0.5 * at**3))) < 1e-10
    expected = (170.0 + 10.0 * at + 180.0) % 360.0 - 180.0
    assert np.max(np.abs((played["eulerAngle_deg_Yaw"] - expected + 180.0) % 360.0 - 180.0)) < 1e-10


def test_float32_stamps_of_a_grid_are_snapped_and_others_cost_resolution(tmp_path):
    # SIM 05's trap: times logged as float32 (29.899999618530273 is
    # float32(29.9)).  Stamps that are float32 roundings of a uniform grid are
    # put back on it; stamps that are float32 but uneven keep their times and
    # add half a float32 spacing times the rate of change to the resolution.
    grid = np.arange(301) * 0.1
    stamps = grid.astype(np.float32).astype(np.float64)
    assert not np.array_equal(stamps, grid)
    snapped = recorded.read("f32", _csv(tmp_path / "g.csv", {"time": stamps, "altitudeMsl_ft": 100.0 * stamps}))
    assert np.array_equal(snapped.frame["time"].to_numpy(), np.arange(301) * 0.1)
    assert snapped.time_note == "float32 stamps of a 0.1 s grid, snapped to it"
    uneven = np.sort(np.random.default_rng(5).uniform(0.0, 30.0, 300)).astype(np.float32).astype(np.float64)
    kept = recorded.read("u32", _csv(tmp_path / "u.csv", {"time": uneven, "altitudeMsl_ft": 100.0 * uneven}))
    assert np.array_equal(kept.frame["time"].to_numpy(), uneven)
    half_spacing = float(np.spacing(np.float32(uneven.max()))) / 2.0
    assert kept.resolution["altitudeMsl_ft"] >= 100.0 * half_spacing * 0.99


def test_resolution_from_the_printed_digits(tmp_path):
    # 12 significant digits printed, the largest altitude 30000 ft: half a
    # unit in the 12th digit is 0.5e-7 ft; a column of round values ("10.0")
    # has the file's precision, not its own three digits.
    path = tmp_path / "p.csv"
    path.write_text("time,altitudeMsl_ft,bodyAngularRateWrtEi_deg_s_Roll\n0.0,30000.0,10.0\n0.1,29999.8395912,10.0\n")
    rec = recorded.read("p", path)
    assert rec.resolution["altitudeMsl_ft"] == pytest.approx(0.5e-7, rel=1e-12)
    assert rec.resolution["bodyAngularRateWrtEi_deg_s_Roll"] == pytest.approx(0.5e-10, rel=1e-12)


def test_parquet_and_gzip_read_as_csv_does(tmp_path):
    t = np.arange(6) * 0.2
    frame = pd.DataFrame({"time": t, "gePosition_ft_X": 2.09e7 + t, "eulerAngle_deg_Pitch": np.float32(t)})
    frame.to_parquet(tmp_path / "s.parquet", index=False)
    rec = recorded.read("pq", tmp_path / "s.parquet")
    assert rec.frame["gePosition_ft_X"].to_numpy() == pytest.approx(2.09e7 + t, rel=0)
    assert rec.resolution["gePosition_ft_X"] == pytest.approx(0.5 * 10.0 ** (7 - 16), rel=1e-9)  # float64: 17 digits
    text = (tmp_path / "s.csv").write_text("time,altitudeMsl_ft\n0,1\n1,2\n")
    assert text
    (tmp_path / "s.csv.gz").write_bytes(gzip.compress((tmp_path / "s.csv").read_bytes()))
    assert recorded.read("gz", tmp_path / "s.csv.gz").frame.equals(recorded.read("csv", tmp_path / "s.csv").frame)


@pytest.mark.parametrize("case, sim", [(6, 5), (6, 6), (2, 1), (9, 4)])
def test_the_shipped_nesc_files_play_back_as_their_rows(case, sim):
    # At the 0.1 s output times the playback is the SIM's own rows: exact
    # where the stamps are the grid (or snapped to it), and within the rate
    # of change times the stamp offset where they accumulate round-off
    # (SIM 06: 1.4e-11 s at 30 s).
    from importlib import resources

    path = resources.files("harness").joinpath("nesc_data", f"Atmos_{case:02d}_sim_{sim:02d}.csv.gz")
    rec = recorded.read(f"sim{sim:02d}", path)
    played = recorded.play(rec, nesc.grid())
    rows = nesc.load(case, sim)
    offset_s = float(np.max(np.abs(rows["time"] - nesc.grid()))) if sim != 5 else 0.0
    for column in ("altitudeMsl_ft", "latitude_deg", "longitude_deg", "feVelocity_ft_s_Z"):
        rate = float(np.max(np.abs(np.gradient(rows[column], nesc.grid()))))
        scale = float(np.max(np.abs(rows[column])))
        assert np.max(np.abs(played[column].to_numpy() - rows[column])) <= 2.0 * rate * offset_s + 4.0 * np.spacing(scale), column
