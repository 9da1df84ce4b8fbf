"""Recorded engines: another simulation's trajectory, read from a file and
played back at the case's output times, so that it is compared, plotted,
recorded and gated like the engines that fly.  The NESC SIMs' published
trajectories are recorded engines of the NESC cases (harness/nesc_data);
a user's own simulator output is one through `[[recorded]]` in a case or
`harness run CASE --recorded NAME=PATH`.

The file: CSV (optionally gzipped, `.csv.gz`) or parquet, one row per
time, time in seconds in `time`, every other column named as in AIAA
S-119 / the trajectory contract (harness.compare.trajectory) with its unit
in the name: `altitudeMsl_ft`, `gePosition_ft_X`, `feVelocity_ft_s_N`...
A recognised quantity in another unit is converted (`altitudeMsl_m`,
`trueAirspeed_nmi_h`, `bodyAngularRateWrtEi_rad_s_Roll`); a recognised
quantity in a unit with no conversion is refused; a column that is no
quantity of the contract is ignored (listed in `Recording.ignored`).  A
case may map its own names (`columns`: harness name -> file column) and
give their units (`units`: file column -> unit).  A repeated column (SIM 05
logs `feVelocity_ft_s_Z` twice) is read once, from its first occurrence.

A recorded engine has only the columns its file has: no column is derived
from another, and every difference, metric and plot is made for what
exists (harness.compare.differences).

Time base.  Float32 time stamps (every stamp exactly a float32, as SIM 05's
29.899999618530273 = float32(29.9)) that are the float32 roundings of a
uniform grid t0 + k dt are snapped back to that grid.  Measured on the
NESC data: SIM 05's altitude is within 3.6e-7 ft of SIM 04's at the grid
times (case 1), and 4e-4 ft from it at its float32 stamps (7.6e-7 s times
518 ft/s): its values belong to the grid times.  Float32 stamps that fit
no uniform grid are kept, and their resolution (half a float32 spacing)
times each column's rate of change is part of the column's resolution.
Other stamps are used as logged (SIM 06's accumulate round-off,
30.00000000001368 s).

Playback (`play`): each column is interpolated at the case's output
times from the file's own times: a not-a-knot cubic spline (scipy
CubicSpline) for the kinematic states (positions, latitude, longitude,
altitude, velocities, Euler angles, body rates), linearly for the rest
(air data, gravity, forces), which may have corners.  Yaw, roll and
longitude are unwrapped before and wrapped to (-180, 180] deg after.  A
file whose times do not span the case's is refused.

Resolution.  Each column's worst absolute resolution, in the harness unit:
for CSV half a unit in the last place of the file's printed precision (the
most significant digits of any of its fields: one writer prints them all
with one format, and a round value such as SIM 04's constant rate "10.0"
shows fewer), at the column's largest value;
for parquet half the spacing of the stored float type at the largest value;
plus the float32-time term above.  harness.compare.band floors the NESC
band's spread with it.
"""

from __future__ import annotations

import csv
import functools
import gzip
import io
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from harness.case import Case, output_times
from harness.models import units
from harness.models.rotations import wrap_deg


class RecordedError(ValueError):
    """A recorded trajectory that cannot be used, in one line naming the file."""


# The quantities a recorded file may hold: S-119 base name -> (the harness
# unit, the component suffixes, or () for a scalar).  The harness column is
# f"{base}_{unit}_{axis}" (f"{base}_{unit}" for a scalar; `mach` has no unit).
QUANTITIES = {
    "gePosition": ("ft", ("X", "Y", "Z")),
    "eiPosition": ("ft", ("X", "Y", "Z")),
    "eiVelocity": ("ft_s", ("X", "Y", "Z")),
    "feVelocity": ("ft_s", ("X", "Y", "Z")),
    "altitudeMsl": ("ft", ()),
    "latitude": ("deg", ()),
    "longitude": ("deg", ()),
    "latitudeGeocentric": ("deg", ()),
    "radius": ("ft", ()),
    "localGravity": ("ft_s2", ()),
    "gravityEcef": ("ft_s2", ("X", "Y", "Z")),
    "eulerAngle": ("deg", ("Yaw", "Pitch", "Roll")),
    "bodyAngularRateWrtEi": ("deg_s", ("Roll", "Pitch", "Yaw")),
    "airDensity": ("slug_ft3", ()),
    "speedOfSound": ("ft_s", ()),
    "ambientPressure": ("lbf_ft2", ()),
    "ambientTemperature": ("dgR", ()),
    "trueAirspeed": ("ft_s", ()),
    "mach": ("", ()),
    "dynamicPressure": ("lbf_ft2", ()),
    "alpha": ("deg", ()),
    "beta": ("deg", ()),
    "aero_bodyForce": ("lbf", ("X", "Y", "Z")),
    "aero_bodyMoment": ("ftlbf", ("L", "M", "N")),
}

# Units a quantity may be logged in: harness unit -> {unit: factor to it}.
# Every factor from the exact definitions in harness.models.units.
CONVERSIONS = {
    "s": {"s": 1.0, "ms": 1e-3, "min": 60.0},
    "ft": {"ft": 1.0, "m": units.FT_PER_M, "km": 1000.0 * units.FT_PER_M, "nmi": units.M_PER_NMI * units.FT_PER_M},
    "ft_s": {"ft_s": 1.0, "m_s": units.FT_PER_M, "km_h": units.FT_PER_M / 3.6, "ft_min": 1.0 / 60.0,
             "nmi_h": units.M_PER_NMI * units.FT_PER_M / 3600.0, "kt": units.M_PER_NMI * units.FT_PER_M / 3600.0},
    "ft_s2": {"ft_s2": 1.0, "m_s2": units.FT_PER_M},
    "deg": {"deg": 1.0, "rad": units.DEG_PER_RAD},
    "deg_s": {"deg_s": 1.0, "rad_s": units.DEG_PER_RAD},
    "slug_ft3": {"slug_ft3": 1.0, "kg_m3": units.M_PER_FT**3 / units.KG_PER_SLUG},
    "lbf_ft2": {"lbf_ft2": 1.0, "Pa": units.M_PER_FT**2 / units.N_PER_LBF, "psi": 144.0},
    "dgR": {"dgR": 1.0, "dgK": 1.0 / units.K_PER_R},
    "lbf": {"lbf": 1.0, "N": 1.0 / units.N_PER_LBF},
    "ftlbf": {"ftlbf": 1.0, "Nm": 1.0 / (units.N_PER_LBF * units.M_PER_FT)},
    "": {"": 1.0},
}  # fmt: skip

# Interpolated by cubic spline (the rest linearly); wrapped at +-180 deg.
CUBIC = ("gePosition", "eiPosition", "eiVelocity", "feVelocity", "altitudeMsl", "latitude", "longitude",
         "latitudeGeocentric", "radius", "eulerAngle", "bodyAngularRateWrtEi")  # fmt: skip
WRAPPED = ("eulerAngle_deg_Yaw", "eulerAngle_deg_Roll", "longitude_deg")

TIME_TOL_S = 1e-9  # a file may end this far short of the case (the engines' common-time tolerance)
_NUMBER = re.compile(r"^\s*[+-]?(?P<int>\d*)\.?(?P<frac>\d*)(?:[eE][+-]?\d+)?\s*$")


def harness_column(base: str, axis: str = "") -> str:
    unit, _axes = QUANTITIES[base]
    return "_".join(p for p in (base, unit, axis) if p)


def parse_name(name: str) -> tuple[str, str, str] | None:
    """(base, unit, axis) of an S-119 column name, or None when it names no
    quantity of QUANTITIES.  The unit may be any, known or not."""
    for base, (_unit, axes) in QUANTITIES.items():
        if name == base:
            return base, "", ""
        if not name.startswith(base + "_"):
            continue
        rest = name[len(base) + 1 :]
        for axis in axes:
            if rest.endswith("_" + axis):
                return base, rest[: -len(axis) - 1], axis
            if rest == axis and QUANTITIES[base][0] == "":
                return base, "", axis
        if not axes:
            return base, rest, ""
    return None


@dataclass(frozen=True)
class Recording:
    """A recorded trajectory as read: harness columns in harness units on
    the file's own times (snapped, see the module docstring)."""

    name: str
    label: str
    path: str
    frame: pd.DataFrame
    resolution: dict = field(default_factory=dict)  # column -> worst absolute resolution, harness unit
    time_note: str = ""
    ignored: tuple[str, ...] = ()


def _read_table(path: Path) -> tuple[list[str], dict[str, np.ndarray], dict[str, int]]:
    """(column names in file order, first-occurrence values, significant
    digits per column (CSV: the file's precision; parquet: 17 for float64,
    9 for float32 columns))."""
    name = path.name.lower()
    if name.endswith(".parquet"):
        try:
            table = pd.read_parquet(path)
        except Exception as exc:  # pyarrow's errors are many kinds
            raise RecordedError(f"cannot read parquet: {exc}") from None
        header = [str(c) for c in table.columns]
        values, digits = {}, {}
        for c in table.columns:
            if str(c) in values:
                continue
            col = table[c]
            if not pd.api.types.is_numeric_dtype(col):
                raise RecordedError(f"column {c!r} is not numeric ({col.dtype})")
            values[str(c)] = col.to_numpy(dtype=np.float64)
            digits[str(c)] = 9 if col.dtype == np.float32 else 17
        return header, values, digits
    if not (name.endswith(".csv") or name.endswith(".csv.gz")):
        raise RecordedError("not a .csv, .csv.gz or .parquet file")
    raw = path.read_bytes()
    try:
        if name.endswith(".gz"):
            raw = gzip.decompress(raw)
        rows = list(csv.reader(io.StringIO(raw.decode("utf-8-sig"))))
    except (OSError, EOFError, UnicodeDecodeError, csv.Error) as exc:
        raise RecordedError(f"cannot read CSV: {exc}") from None
    rows = [r for r in rows if r]
    if len(rows) < 2:
        raise RecordedError("has no data rows")
    header = [h.strip() for h in rows[0]]
    first = {}
    for i, h in enumerate(header):
        first.setdefault(h, i)
    values, digits = {}, {}
    for h, i in first.items():
        texts = []
        for k, r in enumerate(rows[1:], start=2):
            if i >= len(r):
                raise RecordedError(f"line {k} has {len(r)} fields, the header {len(header)}")
            texts.append(r[i])
        try:
            values[h] = np.array([float(t) for t in texts])
        except ValueError:
            bad = next(t for t in texts if not _is_float(t))
            raise RecordedError(f"column {h!r}: {bad!r} is not a number") from None
        digits[h] = max((_significant(t) for t in texts), default=0)
    # A writer prints every field with one format; a column whose values are
    # round (SIM 04's constant rate "10.0") shows fewer digits than it has.
    precision = max(digits.values(), default=17) or 17
    return header, values, dict.fromkeys(digits, precision)


def _is_float(text: str) -> bool:
    try:
        float(text)
        return True
    except ValueError:
        return False


def _significant(text: str) -> int:
    """Significant digits printed in a number's text (0 for a zero or a
    word such as nan)."""
    m = _NUMBER.match(text)
    if not m:
        return 0
    return len((m["int"] + m["frac"]).lstrip("0"))


def _resolution(values: np.ndarray, digits: int) -> float:
    """Half a unit in the last place of `digits` significant digits, at the
    largest |value|."""
    finite = np.abs(values[np.isfinite(values)])
    top = float(finite.max()) if finite.size else 0.0
    if top == 0.0 or digits <= 0:
        return 0.0
    return 0.5 * 10.0 ** (math.floor(math.log10(top)) - digits + 1)


def _time_base(t: np.ndarray) -> tuple[np.ndarray, float, str]:
    """(times, their resolution s, a note): float32 stamps of a uniform grid
    snapped to it (the module docstring)."""
    if len(t) < 2 or not np.array_equal(t.astype(np.float32).astype(np.float64), t):
        return t, 0.0, "as logged"
    spacing32 = np.spacing(np.abs(t).astype(np.float32)).astype(np.float64)
    dt = float(f"{float(np.median(np.diff(t))):.6g}")  # float32 carries about 7 digits
    k = np.rint((t - t[0]) / dt)
    grid = t[0] + k * dt
    if dt > 0 and np.all(np.abs(grid - t) <= spacing32) and np.all(np.diff(k) > 0):
        if np.array_equal(grid, t):
            return t, 0.0, "as logged"
        return grid, 0.0, f"float32 stamps of a {dt:g} s grid, snapped to it"
    return t, float(spacing32.max()) / 2.0, "float32 stamps, no uniform grid: resolution half a float32 spacing"


def read(name: str, path, label: str = "", columns: dict | None = None, units_of: dict | None = None) -> Recording:
    """Read a recorded trajectory (the module docstring).  `columns`:
    harness column -> file column; `units_of`: file column -> its unit.
    RecordedError, naming the file, for anything unusable."""
    path = Path(path)
    try:
        return _read(name, path, label or name, dict(columns or {}), dict(units_of or {}))
    except OSError as exc:
        raise RecordedError(f"{path}: recorded {name!r}: cannot read: {exc.strerror or exc}") from None
    except RecordedError as exc:
        raise RecordedError(f"{path}: recorded {name!r}: {exc}") from None


def _read(name: str, path: Path, label: str, mapping: dict, units_of: dict) -> Recording:
    header, values, digits = _read_table(path)
    twice = sorted({h for h in header if header.count(h) > 1})
    if twice:  # the first was taken and the other silently dropped
        raise RecordedError(f"column {twice[0]!r} appears {header.count(twice[0])} times in the header")
    mapped = {file_col: harness for harness, file_col in mapping.items()}
    for harness, file_col in mapping.items():
        if file_col not in values:
            raise RecordedError(f"columns: {harness} = {file_col!r}, but the file has no column {file_col!r}")
    time_col = mapping.get("time", "time")
    if time_col not in values:
        raise RecordedError(f"no time column {time_col!r} (columns: {', '.join(header[:8])}{', ...' if len(header) > 8 else ''})")
    t = values[time_col] * _factor("s", units_of.get(time_col, "s"), time_col)
    if not np.all(np.isfinite(t)):
        raise RecordedError(f"time column {time_col!r} is not finite everywhere")
    if np.any(np.diff(t) <= 0.0):
        k = int(np.argmax(np.diff(t) <= 0.0))
        raise RecordedError(f"time is not strictly increasing at row {k + 2} ({float(t[k])!r} then {float(t[k + 1])!r} s)")
    t, time_resolution_s, note = _time_base(t)
    out, resolution, ignored = {"time": t}, {}, []
    for file_col in values:
        if file_col == time_col:
            continue
        if file_col in mapped:
            target = mapped[file_col]
            parsed = parse_name(target)
            if parsed is None or harness_column(parsed[0], parsed[2]) != target:
                raise RecordedError(f"columns: {target!r} is not a harness column (e.g. altitudeMsl_ft, gePosition_ft_X)")
            unit = units_of.get(file_col, QUANTITIES[parsed[0]][0])
        else:
            parsed = parse_name(file_col)
            if parsed is None:
                ignored.append(file_col)
                continue
            unit = units_of.get(file_col, parsed[1])
            target = harness_column(parsed[0], parsed[2])
        if target in out:
            raise RecordedError(f"two columns give {target} (one of them {file_col!r})")
        factor = _factor(QUANTITIES[parsed[0]][0], unit, file_col)
        v = values[file_col] * factor
        if not np.all(np.isfinite(v)):
            raise RecordedError(f"column {file_col!r} is not finite everywhere")
        out[target] = v
        resolution[target] = _resolution(values[file_col], digits[file_col]) * abs(factor)
        if time_resolution_s:
            resolution[target] += time_resolution_s * float(np.max(np.abs(np.gradient(v, t)))) if len(t) > 1 else 0.0
    unused = [u for u in units_of if u not in values]
    if unused:
        raise RecordedError(f"units: the file has no column {unused[0]!r}")
    if len(out) == 1:
        raise RecordedError(f"no column names a trajectory quantity (e.g. altitudeMsl_ft, gePosition_ft_X); ignored: {', '.join(ignored[:6])}")
    return Recording(name, label, str(path), pd.DataFrame(out), resolution, note, tuple(ignored))


def _factor(harness_unit: str, unit: str, column: str) -> float:
    known = CONVERSIONS[harness_unit]
    if unit not in known:
        wanted = harness_unit or "no unit"
        raise RecordedError(f"column {column!r}: unit {unit!r} cannot be converted to {wanted} (known: {', '.join(repr(u) for u in known)})")
    return known[unit]


def play(recording: Recording, times) -> pd.DataFrame:
    """The recording at `times` (the case's output times, s): the module
    docstring's interpolation.  RecordedError when its span does not cover
    them."""
    from scipy.interpolate import CubicSpline

    times = np.asarray(times, dtype=np.float64)
    t = recording.frame["time"].to_numpy()
    if t[0] > times[0] + TIME_TOL_S or t[-1] < times[-1] - TIME_TOL_S or len(t) < 2:
        raise RecordedError(
            f"{recording.path}: its time spans [{t[0]:.9g}, {t[-1]:.9g}] s, "
            f"the case needs [{times[0]:.9g}, {times[-1]:.9g}] s (case.duration_s)"
        )
    at = np.clip(times, t[0], t[-1])
    out = {"time": times}
    for column in recording.frame.columns:
        if column == "time":
            continue
        v = recording.frame[column].to_numpy()
        wrapped = column in WRAPPED
        if wrapped:
            v = np.unwrap(v, period=360.0)
        try:
            with np.errstate(all="ignore"):  # an overflow is the ValueError below, said once
                if parse_name(column)[0] in CUBIC and len(t) > 2:
                    played = CubicSpline(t, v)(at)
                else:
                    played = np.interp(at, t, v)
        except ValueError as exc:  # values that are not finite, or so large their slopes are not
            raise RecordedError(f"{recording.path}: column {column!r}: {exc}") from None
        if wrapped:  # only what is outside: wrap_deg itself rounds to ulp(180 deg)
            played = np.where((played > 180.0) | (played <= -180.0), wrap_deg(played), played)
        out[column] = played
    return pd.DataFrame(out)


@functools.lru_cache(maxsize=64)
def _read_cached(name: str, path: str, label: str, columns: tuple, units: tuple, _stamp: tuple):
    return read(name, path, label, dict(columns), dict(units))


@functools.lru_cache(maxsize=64)
def _play_cached(key: tuple, duration_s: float, output_dt_s: float) -> tuple:
    recording = _read_cached(*key)
    return recording, play(recording, output_times(duration_s, output_dt_s))


def play_recorded(case: Case) -> dict:
    """The case's recorded engines: name -> (Recording, its trajectory at
    the output times).  RecordedError for a file that cannot be used.  A
    file is read and played once per process while it and the output
    times are unchanged (harness.pipeline.load validates what its fly then uses); each call
    gets its own copy of the trajectory."""
    out = {}
    for i, r in enumerate(case.recorded):
        try:
            stat = r.path.stat()
            key = (r.name, str(r.path), r.label, tuple(r.columns.items()), tuple(r.units.items()), (stat.st_mtime_ns, stat.st_size))
            recording, frame = _play_cached(key, case.duration_s, case.output_dt_s)
        except (OSError, RecordedError) as exc:  # the case names the file: say which case and entry
            raise RecordedError(f"{case.path}: recorded[{i}] {r.name!r}: {exc}") from None
        out[r.name] = recording, frame.copy()
    return out
