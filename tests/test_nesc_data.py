"""The shipped NESC reference trajectories (harness/nesc_data, harness.compare.nesc).

Two kinds of checks: the trimmed copies equal the published files
(NASA/TM-2015-218675 data: set HARNESS_NESC_SOURCE to the folder of the
published Atmos_NN_* folders; skipped without it; the published files'
sha256 are in harness/nesc_data/SOURCE.sha256), and the data say what the
NESC README and the physics say they do.  Where the README's agreement figures are not what the data
show, the test pins the data and says so.
"""

from __future__ import annotations

import csv
import gzip
import hashlib
import math
import os
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from harness.compare import nesc

pytestmark = pytest.mark.kernel  # the shipped NESC data against its manifest and the published files: no JSBSim, seconds

ROOT = Path(__file__).resolve().parent.parent
SOURCE = os.environ.get("HARNESS_NESC_SOURCE")  # the published check-case data, if at hand
MANIFEST = ROOT / "harness" / "nesc_data" / "SOURCE.sha256"
CASES = (1, 2, 3, 4, 5, 6, 7, 8, 9, 10)
SIMS = {case: (1, 2, 3, 4, 5, 6) for case in CASES} | {2: (1, 2, 4, 5, 6), 3: (1, 2, 4, 5, 6), 4: (2, 4, 5, 6), 5: (2, 4, 5, 6)}
PAIRS = [(c, s) for c in CASES for s in SIMS[c]]
EARTH_RATE_DEG_S = math.degrees(7.292115e-5)  # TM Table 73
A_FT = 20925646.32546  # TM Table 73 semimajor axis


def _shipped(case, sim):
    path = resources.files("harness").joinpath("nesc_data", f"Atmos_{case:02d}_sim_{sim:02d}.csv.gz")
    with gzip.open(path.open("rb"), "rt", encoding="ascii", newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def _final(case, column, sims=None):
    _, lo, hi, _ = nesc.spread(case, column, sims)
    return hi[-1] - lo[-1]


# -- the trimmed copies against the published files ---------------------------


def _manifest() -> dict[str, str]:
    lines = [ln.split() for ln in MANIFEST.read_text().splitlines() if ln and not ln.startswith("#")]
    return {name: digest for digest, name in lines}


@pytest.fixture(scope="module")
def source() -> Path:
    if not SOURCE or not Path(SOURCE).is_dir():
        pytest.skip("NESC source data not at hand (set HARNESS_NESC_SOURCE to the folder of the published Atmos_NN_* folders)")
    return Path(SOURCE)


def test_the_manifest_names_every_shipped_file():
    names = sorted(Path(name).stem for name in _manifest())
    assert names == sorted(f"Atmos_{c:02d}_sim_{s:02d}" for c, s in PAIRS)


def test_every_source_file_is_shipped_and_is_the_published_one(source):
    # every published file of the shipped cases 1-10 (the source also holds cases 11-17)
    published = {
        p.relative_to(source).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
        for case in CASES
        for p in source.glob(f"Atmos_{case:02d}_*/Atmos_{case:02d}_sim_*.csv")
    }
    assert published == _manifest()


@pytest.mark.parametrize("case, sim", PAIRS)
def test_shipped_data_equal_the_source_exactly(source, case, sim):
    (path,) = source.glob(f"Atmos_{case:02d}_*/Atmos_{case:02d}_sim_{sim:02d}.csv")
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    src_header, src_rows = rows[0], rows[1:]
    header, data = _shipped(case, sim)

    # the columns: every comparison column the SIM logged, nothing else
    assert header == [c for c in nesc.COLUMNS if c in src_header]
    # the rows: exactly the source rows on the 0.1 s grid, in order
    on_grid = [r for r in src_rows if abs(float(r[0]) - round(float(r[0]) * 10) / 10) <= 1e-6]
    assert len(on_grid) == len(data) == 301
    for kept, src in zip(data, on_grid):
        assert len(kept) == len(header)
        for name, text in zip(header, kept):
            # every source column of that name (SIM 05 repeats one), verbatim
            assert all(text == src[i] for i, n in enumerate(src_header) if n == name), (name, src[0])


def test_shipped_files_are_reproducible_gzip():
    # mtime 0 and no file name in the header: the bytes depend on the data only
    for case, sim in PAIRS:
        path = resources.files("harness").joinpath("nesc_data", f"Atmos_{case:02d}_sim_{sim:02d}.csv.gz")
        head = path.read_bytes()[:10]
        assert head[:3] == b"\x1f\x8b\x08" and head[3] & 0x08 == 0 and head[4:8] == b"\0\0\0\0"


# -- the package interface ----------------------------------------------------


def test_cases_and_sims():
    assert nesc.available_cases() == CASES
    for case in CASES:
        assert nesc.sims(case) == SIMS[case]


@pytest.mark.parametrize("case, sim", PAIRS)
def test_every_case_and_sim_loads_on_the_grid(case, sim):
    data = nesc.load(case, sim)
    assert list(data) == list(nesc.columns(case, sim))
    assert set(data) <= set(nesc.COLUMNS)
    for name in ("time", "altitudeMsl_ft", "latitude_deg", "longitude_deg", "feVelocity_ft_s_Z"):
        assert name in data
    for name, values in data.items():
        assert values.dtype == np.float64 and values.shape == (301,), name
        assert np.all(np.isfinite(values)), name
    header, rows = _shipped(case, sim)  # parsed exactly as float() parses the text
    for i, name in enumerate(header):
        assert np.array_equal(data[name], [float(r[i]) for r in rows]), name
    t = data["time"]
    assert t[0] == 0.0 and abs(t[-1] - 30.0) <= 1e-6
    assert np.all(np.abs(t - nesc.grid()) <= 1e-6)
    assert np.all(np.diff(t) > 0.1 - 2e-6)


def test_the_logged_times_are_kept_as_logged():
    # SIM 05 logs float32 times (its states are at the nominal times)
    for case in CASES:
        assert np.array_equal(nesc.load(case, 5)["time"], np.float32(nesc.grid()).astype(np.float64))
    assert nesc.load(1, 5)["time"][299] == 29.899999618530273
    assert nesc.load(1, 6)["time"][-1] == 30.00000000001368
    assert np.array_equal(nesc.load(1, 4)["time"], nesc.grid())


def test_which_sims_logged_what():
    assert nesc.logged(1, "gePosition_ft_X") == (1, 3, 5, 6)
    assert nesc.logged(1, "eiPosition_ft_X") == (4, 5, 6)
    assert nesc.logged(6, "eulerAngle_deg_Yaw") == (1, 2, 4, 5, 6)  # SIM 03: no attitude
    assert nesc.logged(9, "dynamicPressure_lbf_ft2") == (1, 4, 5, 6)
    assert nesc.logged(2, "bodyAngularRateWrtEi_deg_s_Roll") == (1, 2, 4, 5, 6)


def test_load_returns_fresh_arrays():
    nesc.load(1, 4)["altitudeMsl_ft"][:] = 0.0
    assert nesc.load(1, 4)["altitudeMsl_ft"][0] == 30000.0


@pytest.mark.parametrize(
    "call, words",
    [
        (lambda: nesc.sims(11), ["case 11"]),
        (lambda: nesc.load(11, 1), ["case 11"]),
        (lambda: nesc.load(4, 1), ["case 4", "SIM 1"]),
        (lambda: nesc.load(2, 3), ["case 2", "SIM 3"]),
        (lambda: nesc.load(1, 7), ["case 1", "SIM 7"]),
        (lambda: nesc.load("1", 1), ["'1'"]),
        (lambda: nesc.spread(1, "altitude"), ["'altitude'"]),
        (lambda: nesc.spread(11, "altitudeMsl_ft"), ["case 11"]),
        (lambda: nesc.spread(1, "gePosition_ft_X", sims=(2, 3)), ["SIM 2", "case 1", "gePosition_ft_X"]),
        (lambda: nesc.spread(2, "altitudeMsl_ft", sims=(3,)), ["case 2", "SIM 3"]),
        (lambda: nesc.spread(1, "altitudeMsl_ft", sims=()), ["case 1", "no SIMs"]),
        (lambda: nesc.spread(1, "time"), ["time"]),
    ],
)
def test_clear_errors(call, words):
    with pytest.raises(ValueError) as err:
        call()
    for word in words:
        assert word in str(err.value)


def test_spread_statistics():
    t, lo, hi, med = nesc.spread(1, "altitudeMsl_ft")
    assert np.array_equal(t, np.arange(301) / 10)
    assert np.all(lo <= med) and np.all(med <= hi)
    stack = np.array([nesc.load(1, s)["altitudeMsl_ft"] for s in SIMS[1]])
    assert np.array_equal(lo, stack.min(0)) and np.array_equal(hi, stack.max(0))
    assert np.array_equal(med, np.median(stack, 0))
    # an explicit subset
    _, lo, hi, med = nesc.spread(1, "gePosition_ft_X", sims=(5, 6))
    assert np.array_equal(med, (nesc.load(1, 5)["gePosition_ft_X"] + nesc.load(1, 6)["gePosition_ft_X"]) / 2)


def test_spread_of_yaw_across_the_wrap():
    # case 2 yaw passes +-180 deg; at 15.3 s the others have wrapped, SIM 02 not yet
    k = 153
    yaw = {s: nesc.load(2, s)["eulerAngle_deg_Yaw"][k] for s in SIMS[2]}
    assert yaw[2] > 179.0 and all(yaw[s] < -179.0 for s in (1, 4, 5, 6))
    _, lo, hi, _ = nesc.spread(2, "eulerAngle_deg_Yaw")
    assert np.max(hi - lo) < 1.5  # not 360
    _, lo, hi, _ = nesc.spread(2, "eulerAngle_deg_Yaw", sims=(1, 4, 5, 6))
    assert np.max(hi - lo) < 0.003


# -- what the data say --------------------------------------------------------


@pytest.mark.parametrize("sim", SIMS[1])
def test_case1_sphere_falls_monotonically_from_30000_ft(sim):
    h = nesc.load(1, sim)["altitudeMsl_ft"]
    assert h[0] == pytest.approx(30000.0, abs=1e-6)  # SIM 03: 30000.0000006854
    assert np.all(np.diff(h) < 0)
    assert h[-1] == pytest.approx(15598.90, abs=0.01)


def test_case1_stays_on_the_equator_and_drifts_east():
    for sim in SIMS[1]:
        d = nesc.load(1, sim)
        assert np.all(np.abs(d["latitude_deg"]) < 1e-15)
        lon = d["longitude_deg"]
        if sim == 3:  # SIM 03 first drifts west, to -4.9e-11 deg (-1.8e-5 ft) at 0.2 s
            assert lon[2] == pytest.approx(-4.87211e-11, rel=1e-6) and lon[4] > 0
            lon = lon[4:]
        assert np.all(np.diff(lon) > 0)  # Coriolis: a falling body deflects east
        assert d["longitude_deg"][-1] == pytest.approx(5.7455e-5, abs=1e-7 if sim == 2 else 2e-8)  # SIM 02: 5.74E-5


def test_cases1_to_3_share_the_translational_motion():
    # no translational aerodynamics in cases 1-3: identical altitude histories,
    # except SIM 01's case 3, which ends 1.3e-3 ft from its cases 1 and 2
    for sim in (2, 4, 5, 6):
        h1 = nesc.load(1, sim)["altitudeMsl_ft"]
        for case in (2, 3):
            assert np.array_equal(nesc.load(case, sim)["altitudeMsl_ft"], h1)
    assert np.array_equal(nesc.load(2, 1)["altitudeMsl_ft"], nesc.load(1, 1)["altitudeMsl_ft"])
    d = nesc.load(3, 1)["altitudeMsl_ft"][-1] - nesc.load(1, 1)["altitudeMsl_ft"][-1]
    assert -0.0014 < d < -0.0012


@pytest.mark.parametrize("case", [1, 6])
def test_altitude_is_the_ecef_radius_minus_a_on_the_equator(case):
    # on the equator, geodetic height = |r_ecef| - a; SIM 01 logs 12 digits (2e-4 ft)
    for sim in nesc.logged(case, "gePosition_ft_X"):
        d = nesc.load(case, sim)
        r = np.sqrt(d["gePosition_ft_X"] ** 2 + d["gePosition_ft_Y"] ** 2 + d["gePosition_ft_Z"] ** 2)
        assert np.max(np.abs(r - A_FT - d["altitudeMsl_ft"])) < (3e-4 if sim == 1 else 1e-6)


@pytest.mark.parametrize("case", [1, 6])
def test_sphere_without_rotation_rolls_with_the_local_level_frame(case):
    # zero inertial rates, nose north on the equator: the NED frame turns about
    # the body x axis by the Earth's rotation plus the longitude gained
    for sim in nesc.logged(case, "eulerAngle_deg_Roll"):
        d = nesc.load(case, sim)
        expected = -(EARTH_RATE_DEG_S * d["time"] + d["longitude_deg"])
        assert np.max(np.abs(d["eulerAngle_deg_Roll"] - expected)) < (2e-7 if sim == 2 else 1e-8)
        assert np.all(d["bodyAngularRateWrtEi_deg_s_Roll"] == 0.0)


@pytest.mark.parametrize("case", [2, 3])
def test_brick_inertial_body_rates_start_at_10_20_30_deg_s(case):
    # the TM tables list Earth-relative rates (9.995821927 ...); the data are inertial
    for sim in SIMS[case]:
        d = nesc.load(case, sim)
        p, q, r = (d[f"bodyAngularRateWrtEi_deg_s_{k}"][0] for k in ("Roll", "Pitch", "Yaw"))
        assert (p, q, r) == pytest.approx((10.0, 20.0, 30.0), abs=1e-7)  # SIM 02: 1.1e-8
        assert d["altitudeMsl_ft"][0] == pytest.approx(30000.0, abs=1e-6)  # not 0 ft


@pytest.mark.parametrize("case", [4, 5])
def test_spinning_sphere_starts_at_10_20_30_deg_s_and_sim02_moving_north(case):
    # cases 4-5 spin the sphere like the brick of case 2: inertial rates at row 0.
    # 1e-6 deg/s: the SIMs' row 0 is within 2.3e-8 deg/s of it (SIM 02's few
    # digits), and 1e-6 deg/s would turn the body only 3e-5 deg in 30 s
    for sim in SIMS[case]:
        d = nesc.load(case, sim)
        p, q, r = (d[f"bodyAngularRateWrtEi_deg_s_{k}"][0] for k in ("Roll", "Pitch", "Yaw"))
        assert (p, q, r) == pytest.approx((10.0, 20.0, 30.0), abs=1e-6)
        # SIM 02 starts 0.01 ft/s northward (0.3 ft in 30 s), the others at rest;
        # 1e-6 ft/s (3e-5 ft in 30 s) holds both apart by 1e4 times over
        north = 0.01 if sim == 2 else 0.0
        v = [d[f"feVelocity_ft_s_{k}"][0] for k in "XYZ"]
        assert v == pytest.approx([north, 0.0, 0.0], abs=1e-6)


def test_case10_cannonball_starts_north_and_up_at_1000_ft_s():
    # V_NED = [1000, 0, -1000] ft/s; 1e-5 ft/s (1e-8 of the speed, 3e-4 ft in
    # 30 s): SIM 01 starts 1.7e-6 ft/s low, SIM 03 with 4.6e-6 ft/s east
    for sim in SIMS[10]:
        d = nesc.load(10, sim)
        v = [d[f"feVelocity_ft_s_{k}"][0] for k in "XYZ"]
        assert v == pytest.approx([1000.0, 0.0, -1000.0], abs=1e-5)


def _rotational_energy(case, sim):
    i_slug_ft2 = np.array([0.00189422, 0.006211019, 0.007194665])  # brick, NESC README
    d = nesc.load(case, sim)
    w = np.radians([d[f"bodyAngularRateWrtEi_deg_s_{k}"] for k in ("Roll", "Pitch", "Yaw")])
    return 0.5 * (i_slug_ft2[:, None] * w**2).sum(axis=0)


def test_case2_torque_free_brick_keeps_its_energy():
    for sim in SIMS[2]:
        e = _rotational_energy(2, sim)
        assert np.ptp(e) / e[0] < (1e-5 if sim == 2 else 5e-7)  # SIM 02 drifts 7e-6


def test_case3_damped_brick_loses_its_energy():
    for sim in SIMS[3]:
        e = _rotational_energy(3, sim)
        assert np.all(np.diff(e) <= 0) and e[-1] / e[0] < 1e-7


def test_case9_cannonball_pitch_follows_the_longitude():
    # it starts level heading east with an inertial pitch rate of minus the
    # Earth rate (fixed attitude relative to the Earth): pitch = longitude gained
    for sim in nesc.logged(9, "eulerAngle_deg_Pitch"):
        d = nesc.load(9, sim)
        assert d["bodyAngularRateWrtEi_deg_s_Pitch"][0] == pytest.approx(-EARTH_RATE_DEG_S, abs=2e-6)
        assert np.max(np.abs(d["eulerAngle_deg_Pitch"] - d["longitude_deg"])) < (2e-5 if sim == 2 else 2e-7)
    for sim in SIMS[9]:
        h = nesc.load(9, sim)["altitudeMsl_ft"]
        assert abs(h[0]) < 1e-6 and h.max() > h[-1] > 10000.0  # up and back down


# -- the NESC README's agreement figures (end of run), as the data show them --


def test_case1_altitude_agreement():
    assert _final(1, "altitudeMsl_ft") == pytest.approx(0.0020836, abs=1e-7)  # README: within 0.0021 ft
    # README: "SIMs 3-6 within 3e-6 ft"; the data: 3.47e-6 ft (SIMs 4-6: 2.92e-6)
    assert 3.4e-6 < _final(1, "altitudeMsl_ft", (3, 4, 5, 6)) < 3.5e-6
    assert _final(1, "altitudeMsl_ft", (4, 5, 6)) < 3e-6


def test_case2_euler_angles_of_sims_1_4_5_agree_to_1e_4_deg():
    for angle in ("Yaw", "Pitch", "Roll"):
        _, lo, hi, _ = nesc.spread(2, f"eulerAngle_deg_{angle}", (1, 4, 5))
        assert np.max(hi - lo) < 1e-4  # the whole run, not only the end
    assert _final(2, "eulerAngle_deg_Roll") > 3.7  # SIM 02's known errors


def test_case3_euler_angles_of_sims_4_5_6():
    # README: "SIMs 4/5/6 within 0.03 deg" -- yaw only; pitch 0.089, roll 0.058 deg
    assert _final(3, "eulerAngle_deg_Yaw", (4, 5, 6)) < 0.03
    assert 0.085 < _final(3, "eulerAngle_deg_Pitch", (4, 5, 6)) < 0.09
    assert 0.055 < _final(3, "eulerAngle_deg_Roll", (4, 5, 6)) < 0.06


def test_case6_altitude_of_sims_4_5_6():
    # README: "SIMs 4/5/6 within 0.006 ft"; the data: 0.0107 ft (SIM 06 high),
    # SIMs 4/5 within 0.001 ft
    assert 0.0105 < _final(6, "altitudeMsl_ft", (4, 5, 6)) < 0.0108
    assert _final(6, "altitudeMsl_ft", (4, 5)) < 0.001


def test_case9_altitude_agreement():
    # README: "SIMs 4/5 within 0.01 ft, the spread of all six 4.3 ft";
    # the data: 0.01046 ft and 4.27 ft
    assert 0.0104 < _final(9, "altitudeMsl_ft", (4, 5)) < 0.0105
    assert _final(9, "altitudeMsl_ft") == pytest.approx(4.27, abs=0.005)


# -- the F-16 cases 11 and 12 (harness/nesc_data/f16) ---------------------------

F16_DIR = ROOT / "harness" / "nesc_data" / "f16"


def test_the_f16_manifest_names_every_shipped_file():
    lines = [ln.split() for ln in (F16_DIR / "SOURCE.sha256").read_text().splitlines() if ln and not ln.startswith("#")]
    assert sorted(Path(name).name + ".gz" for _digest, name in lines) == sorted(p.name for p in F16_DIR.glob("*.csv.gz"))
    assert sorted(p.name for p in F16_DIR.glob("*.csv.gz")) == [f"Atmos_{c}_sim_{s:02d}.csv.gz" for c in ("11", "12", "13p1", "13p2", "15") for s in (2, 4, 5)]


def test_the_f16_copies_are_the_published_files_trimmed(source, tmp_path):
    """tools/nesc_trim.py --whole makes the shipped bytes again from the published files."""
    import subprocess
    import sys

    subprocess.run([sys.executable, str(ROOT / "tools" / "nesc_trim.py"), "--whole", str(source), str(tmp_path), "11", "12", "13p1", "13p2", "15"],
                   check=True, capture_output=True)
    for p in F16_DIR.iterdir():
        assert (tmp_path / p.name).read_bytes() == p.read_bytes(), p.name


@pytest.mark.parametrize("number, rows", [(11, {2: 2001, 4: 1801, 5: 1801}), (12, {2: 2001, 4: 1801, 5: 1801}),
                                          ("13p1", {2: 201, 4: 201, 5: 601}), ("13p2", {2: 201, 4: 201, 5: 601}),
                                          ("15", {2: 1801, 4: 1801, 5: 1801})])
def test_every_f16_file_holds_every_grid_row_to_its_end(number, rows):
    for sim, n in rows.items():
        with gzip.open(F16_DIR / f"Atmos_{number}_sim_{sim:02d}.csv.gz", "rt", encoding="ascii", newline="") as f:
            data = list(csv.reader(f))[1:]
        t = np.array([float(r[0]) for r in data])
        assert len(t) == n and np.all(np.abs(t - np.arange(n) / 10.0) <= 1e-5), (number, sim)  # SIM 05: float32 stamps, 7.6e-6 s at 180 s
