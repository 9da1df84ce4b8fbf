"""The NESC 6-DOF check-case reference trajectories, shipped with the package.

Source: NASA/TM-2015-218675, "Check-Cases for Verification of
6-Degree-of-Freedom Flight Vehicle Simulations" (Murri, Jackson, Shelton et
al., 2015; US Government work): atmospheric cases 1 to 10, each flown by
up to six anonymised simulation tools (SIM 01..06; cases 2 and 3 by all but
SIM 03, cases 4 and 5 by SIMs 02, 04, 05 and 06 only).  The data are
trimmed copies of the published ``Atmos_NN_sim_KK.csv`` files, kept in
``harness/nesc_data/`` (provenance and trimming in its README.md): the rows
at the output times 0.0, 0.1, ..., 30.0 s and the columns below, each value
copied verbatim as text.  They are independent references, not regression
baselines: the SIMs disagree with each other, and the spread between them
(`spread`) is the measure of how closely a simulation can be expected to
match.

Columns (AIAA S-119 names, the unit inside the name; each SIM logged a
different subset, see `load`):

- ``time`` -- s.  As logged: SIM 05's times are float32 (29.9 is logged as
  29.899999618530273) and SIM 06's accumulate rounding (30.00000000001368);
  every kept row is within 1e-6 s of its grid time k * 0.1 s.
- ``gePosition_ft_X/Y/Z`` -- position in ECEF (Earth-centred, Earth-fixed), ft.
- ``eiPosition_ft_X/Y/Z`` -- position in ECI (Earth-centred inertial,
  coincident with ECEF at t = 0), ft.
- ``feVelocity_ft_s_X/Y/Z`` -- velocity relative to the Earth, in the local
  geodetic NED frame (north, east, down), ft/s.
- ``altitudeMsl_ft`` -- height above the WGS-84 ellipsoid (geodetic
  altitude; there is no geoid in the cases), ft.
- ``latitude_deg`` -- geodetic latitude, deg; ``longitude_deg`` -- deg.
- ``localGravity_ft_s2`` -- magnitude of the J2 gravitation, without the
  centrifugal term, ft/s^2.
- ``eulerAngle_deg_Yaw/Pitch/Roll`` -- 3-2-1 Euler angles of the body from
  the local NED frame, deg (yaw and roll in (-180, 180]).
- ``bodyAngularRateWrtEi_deg_s_Roll/Pitch/Yaw`` -- inertial body rates p, q,
  r (relative to ECI) in body axes, deg/s.
- ``speedOfSound_ft_s``, ``airDensity_slug_ft3``, ``ambientPressure_lbf_ft2``,
  ``ambientTemperature_dgR`` -- US 1976 atmosphere at the vehicle.
- ``mach``; ``dynamicPressure_lbf_ft2``.
- ``aero_bodyForce_lbf_X/Y/Z``, ``aero_bodyMoment_ftlbf_L/M/N`` --
  aerodynamic force and moment in body axes.

Traps of the source (see the data README): SIM 02 logged no positions and has
known errors (the TM excludes its angles), and starts cases 4 and 5 with
0.01 ft/s northward; SIM 03 logged no attitude and does not fly cases 2 to 5;
SIM 01 does not fly cases 4 and 5; SIM 05 logged at 100 Hz (only its 0.1 s
rows are kept) and repeated ``feVelocity_ft_s_Z`` (identical, kept once).
"""

from __future__ import annotations

import csv
import functools
import gzip
import io
import re
from importlib import resources

import numpy as np


#: Columns shipped, when the SIM logged them (the comparison set).
COLUMNS = (
    "time",
    "gePosition_ft_X", "gePosition_ft_Y", "gePosition_ft_Z",
    "eiPosition_ft_X", "eiPosition_ft_Y", "eiPosition_ft_Z",
    "feVelocity_ft_s_X", "feVelocity_ft_s_Y", "feVelocity_ft_s_Z",
    "altitudeMsl_ft", "latitude_deg", "longitude_deg", "localGravity_ft_s2",
    "eulerAngle_deg_Yaw", "eulerAngle_deg_Pitch", "eulerAngle_deg_Roll",
    "bodyAngularRateWrtEi_deg_s_Roll", "bodyAngularRateWrtEi_deg_s_Pitch",
    "bodyAngularRateWrtEi_deg_s_Yaw",
    "speedOfSound_ft_s", "airDensity_slug_ft3", "ambientPressure_lbf_ft2",
    "ambientTemperature_dgR", "mach", "dynamicPressure_lbf_ft2",
    "aero_bodyForce_lbf_X", "aero_bodyForce_lbf_Y", "aero_bodyForce_lbf_Z",
    "aero_bodyMoment_ftlbf_L", "aero_bodyMoment_ftlbf_M", "aero_bodyMoment_ftlbf_N",
)  # fmt: skip

DT_S = 0.1  # output interval of the shipped rows
N_TIMES = 301  # 0.0 .. 30.0 s
GRID_TOL_S = 1e-6  # |logged time - k * DT_S| of every shipped row

_WRAPPED = ("eulerAngle_deg_Yaw", "eulerAngle_deg_Roll")  # deg, in (-180, 180]
_DATA = "nesc_data"
_NAME = re.compile(r"Atmos_(\d\d)_sim_(\d\d)\.csv\.gz")


def grid() -> np.ndarray:
    """The common output times k * 0.1 s, k = 0..300 (float64, s)."""
    return np.arange(N_TIMES) / 10.0


@functools.cache
def _index() -> dict[int, tuple[int, ...]]:
    found: dict[int, list[int]] = {}
    for entry in resources.files("harness").joinpath(_DATA).iterdir():
        m = _NAME.fullmatch(entry.name)
        if m:
            found.setdefault(int(m[1]), []).append(int(m[2]))
    return {case: tuple(sorted(s)) for case, s in sorted(found.items())}


def available_cases() -> tuple[int, ...]:
    """The NESC case numbers shipped: (1, 2, 3, 4, 5, 6, 7, 8, 9, 10)."""
    return tuple(_index())


def sims(case: int) -> tuple[int, ...]:
    """The SIM numbers that flew `case` (ValueError for an unshipped case)."""
    return _sims(case)


def _sims(case: int) -> tuple[int, ...]:  # `spread` has an argument named sims
    index = _index()
    if isinstance(case, bool) or not isinstance(case, (int, np.integer)):
        raise ValueError(f"NESC case must be an int, not {case!r}; available cases: {available_cases()}")
    if case not in index:
        raise ValueError(f"NESC case {case!r} is not shipped; available cases: {available_cases()}")
    return index[case]


@functools.cache
def _text(case: int, sim: int) -> tuple[tuple[str, ...], tuple[tuple[str, ...], ...]]:
    if isinstance(sim, bool) or not isinstance(sim, (int, np.integer)) or sim not in _sims(case):
        raise ValueError(f"NESC case {case} has no SIM {sim!r}; its SIMs: {_sims(case)}")
    path = resources.files("harness").joinpath(_DATA, f"Atmos_{case:02d}_sim_{sim:02d}.csv.gz")
    with gzip.open(io.BytesIO(path.read_bytes()), "rt", encoding="ascii", newline="") as f:
        rows = list(csv.reader(f))
    return tuple(rows[0]), tuple(tuple(r) for r in rows[1:])


def columns(case: int, sim: int) -> tuple[str, ...]:
    """The columns SIM `sim` logged for `case` (a subset of `COLUMNS`)."""
    return _text(case, sim)[0]


def load(case: int, sim: int) -> dict[str, np.ndarray]:
    """One SIM's trajectory of `case`: column name -> float64 array, 301 rows
    at 0.0, 0.1, ..., 30.0 s (``time`` as logged, see the module docstring).
    Only the columns that SIM logged are present.  Fresh arrays each call."""
    header, rows = _text(case, sim)
    values = np.array(rows, dtype=np.float64).reshape(len(rows), len(header))
    return {name: values[:, i].copy() for i, name in enumerate(header)}


def logged(case: int, column: str) -> tuple[int, ...]:
    """The SIMs of `case` that logged `column` (possibly none)."""
    _check_column(column)
    return tuple(s for s in _sims(case) if column in columns(case, s))


def _check_column(column: str) -> None:
    if column not in COLUMNS:
        raise ValueError(f"column {column!r} is not one of the shipped NESC columns {COLUMNS}")


def spread(case: int, column: str, sims=None):
    """Spread of `column` across SIMs of `case`, on the common 0.1 s grid.

    `sims` None: every SIM that logged the column.  An explicit `sims`
    must name SIMs of the case that all logged it (ValueError otherwise).
    Returns (time, min, max, median), float64 arrays of length 301; time is
    the nominal grid k * 0.1 s (each SIM's row k is logged within 1e-6 s of
    it).  Yaw and roll wrap at +-180 deg, and the SIMs wrap at different
    samples (case 2: SIM 02 at 15.4 s, the others at 15.3 s): each SIM's yaw
    and roll are taken within 180 deg of the first SIM's before the
    statistics, so max - min is the true spread, and the returned values
    may pass +-180 deg by up to that spread.
    """
    _check_column(column)
    if column == "time":
        raise ValueError("spread of 'time' is not meaningful; use grid()")
    if sims is None:
        chosen = logged(case, column)
        if not chosen:
            raise ValueError(f"no SIM of NESC case {case} logged column {column!r}")
    else:
        chosen = tuple(sims)
        if not chosen:
            raise ValueError(f"spread of NESC case {case} column {column!r}: no SIMs given")
        known = _sims(case)
        for s in chosen:
            if s not in known:
                raise ValueError(f"NESC case {case} has no SIM {s!r}; its SIMs: {known}")
            if column not in columns(case, s):
                raise ValueError(f"SIM {s} of NESC case {case} did not log column {column!r}")
    t = grid()
    stack = np.empty((len(chosen), N_TIMES))
    for j, s in enumerate(chosen):
        data = load(case, s)
        k = np.rint(data["time"] / DT_S).astype(int)
        if not (np.array_equal(k, np.arange(N_TIMES)) and np.all(np.abs(data["time"] - t) <= GRID_TOL_S)):
            raise ValueError(f"SIM {s} of NESC case {case}: times are not on the 0.1 s grid")
        stack[j] = data[column]
    if column in _WRAPPED:
        d = stack - stack[0]
        stack = stack - 360.0 * (d > 180.0) + 360.0 * (d < -180.0)  # others untouched
    return t, stack.min(axis=0), stack.max(axis=0), np.median(stack, axis=0)
