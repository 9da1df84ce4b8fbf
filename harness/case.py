"""Case files (`cases/*.toml`): the contract every engine reads.

`load_case(path)` parses and validates a case and resolves it (planet preset
expanded, defaults filled in) into an immutable `Case`; any problem raises
`CaseError` naming the file, the field and what is wrong.  The schema is
documented field by field in docs/cases.md; the tables below are its source.
Field names carry their unit (`alt_gd_ft`, `p_deg_s`); values are converted
to ft, s, rad only where the engines need them (`Initial.*_rad`).
"""

from __future__ import annotations

import bisect
import json
import math
import os
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from harness.engines.registry import ENGINES as _REGISTRY, POINT_MASS_ENGINES
from harness.models import planet as planet_mod
from harness.models.planet import Planet
from harness.models.units import JSBSIM_LBS_PER_SLUG, RAD_PER_DEG

ENGINES = tuple(_REGISTRY)
GRAVITY_MODELS = ("point", "J2", "J4", "J8")
DEFAULT_GRAVITY = {"wgs84": "J8", "jsbsim": "J2", "nesc": "J2"}
# "jsbsim": JSBSim's arrangement of per-state-group multistep integrators
# (the case's [integrator.jsbsim] methods) on the TP's states
# (harness.afrc.multistep), for `harness explain`.
AFRC_METHODS = ("tp_rk2", "rk2", "rk4", "jsbsim")
# JSBSim 1.3 FGPropagate integrator enum (docs/jsbsim.md), by value.
JSBSIM_INTEGRATORS = (
    "none",
    "rect-euler",
    "trapezoidal",
    "ab2",
    "ab3",
    "ab4",
    "buss1",
    "buss2",
    "local-linearization",
    "ab5",
)
# Buss1, Buss2 and local linearisation exist only for the attitude
# (position/rotational) integrator; elsewhere JSBSim's run() raises.
JSBSIM_ATTITUDE_ONLY = ("buss1", "buss2", "local-linearization")
# JSBSim's own defaults, FGPropagate constructor: 1, 3, 1, 4.
JSBSIM_DEFAULT_INTEGRATORS = {
    "rate_rotational": "rect-euler",
    "rate_translational": "ab2",
    "position_rotational": "rect-euler",
    "position_translational": "ab3",
}
METRICS = ("max", "final", "rms")
# Sizes a case may ask for: 1e8 steps is 2-3 min of afrc or JSBSim at 1-2
# us/step (hours of the scipy reference); 1e6 output rows of ~75 float64
# columns is 600 MB per engine.  Beyond, a case is a typo, not a flight.
MAX_STEPS = 1e8
# TP footnote 16 (harness.afrc.integrator.LATITUDE_LIMIT_RAD): psi_h and
# theta-dot are singular at the poles, afrc flies |latitude| <= 89.9 deg.
AFRC_LATITUDE_LIMIT_DEG = 89.9
# The flattest planet a case may fly: b/a >= 0.5 (the Earth: 0.9966, Saturn
# 0.90).  Below, b^2 may underflow and the geodesy has no meaning.
MIN_AXIS_RATIO = 0.5
MAX_OUTPUT_ROWS = 1e6
# The metric of an engine against a band of recorded engines ([band],
# harness.compare.band): its worst distance from the band's median as a
# fraction of the band's (floored) spread; <= 1 is inside.
BAND_METRICS = ("band_ratio",)
# A recorded file inside the package (the NESC data): "harness:<path>".
PACKAGE_PREFIX = "harness:"

MAX_CASE_BYTES = 1 << 20  # a case file: the shipped ones are 3-6 kB (a 300 MB one took 22 s to refuse)
MAX_NAME_CHARS = 100  # a case's, engine's or band's name: well under a file name's 255 bytes with its prefixes
_NAME_RE = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]*")
_WORD_RE = re.compile(r"[a-z0-9][a-z0-9_-]*")
_PROPERTY_RE = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_\-/\[\].]*")
_QUANTITY_RE = re.compile(r"[A-Za-z][A-Za-z0-9_]*")
_ENGINE_NAME_RE = re.compile(r"[A-Za-z][A-Za-z0-9_]*")  # no '-': pairs are "a-b"
# Unit suffixes recognised when a field is given with the wrong unit.
_UNIT_SUFFIXES = (
    "_fps_per_ft", "_deg_s", "_rad_s", "_ft3_s2", "_m3_s2", "_km3_s2", "_fps", "_mps",
    "_kts", "_ft", "_m", "_km", "_nmi", "_mi", "_in", "_deg", "_rad", "_s", "_ms", "_min", "_hr",
)


class CaseError(ValueError):
    """A case file that cannot be used, with the file and the field."""

    def __init__(self, path, field_name: str | None, message: str):
        self.path = str(path)
        self.field = field_name
        self.message = message
        where = f"{self.path}: {field_name}: " if field_name else f"{self.path}: "
        super().__init__(where + message)


# --------------------------------------------------------------------------
# Field specifications


_REQUIRED = object()


@dataclass(frozen=True)
class _Num:
    """A real number (TOML integer or float) in [lo, hi] (open ends with lo_open/hi_open)."""

    default: object = _REQUIRED
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False

    def check(self, value, where):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            where.fail(f"expected a number, got {_show(value)}")
        value = float(value)
        if not math.isfinite(value):
            where.fail(f"{value} is not finite")
        lo_bad = self.lo is not None and (value <= self.lo if self.lo_open else value < self.lo)
        hi_bad = self.hi is not None and (value >= self.hi if self.hi_open else value > self.hi)
        if lo_bad or hi_bad:
            lo = "-inf" if self.lo is None else _num(self.lo)
            hi = "inf" if self.hi is None else _num(self.hi)
            where.fail(f"{_num(value)} is outside {'(' if self.lo_open else '['}{lo}, {hi}{')' if self.hi_open else ']'}")
        return value


@dataclass(frozen=True)
class _Int:
    """A whole number (a TOML integer) in [lo, hi]: read as an int, never
    through a float (a seed above 2**53 keeps its digits)."""

    default: object = _REQUIRED
    lo: int = 0
    hi: int = 2**63 - 1

    def check(self, value, where):
        if isinstance(value, bool) or not isinstance(value, int):
            where.fail(f"expected a whole number, got {_show(value)}")
        if not self.lo <= value <= self.hi:
            where.fail(f"{value} is outside [{self.lo}, {self.hi}]")
        return value


@dataclass(frozen=True)
class _Text:
    default: object = _REQUIRED
    choices: tuple[str, ...] | None = None
    pattern: re.Pattern | None = None

    def check(self, value, where):
        if not isinstance(value, str):
            where.fail(f"expected a string, got {_show(value)}")
        if self.choices is not None and value not in self.choices:
            where.fail(f"{value!r} is not one of {', '.join(repr(c) for c in self.choices)}")
        if self.pattern is not None and len(value) > MAX_NAME_CHARS:
            where.fail(f"{len(value)} characters, over the limit of {MAX_NAME_CHARS} (a name becomes a file or folder name)")
        if self.pattern is not None and not self.pattern.fullmatch(value):
            where.fail(f"{value!r} is not a valid name (letters, digits, '_', '-', '.')")
        if self.choices is None and not value.strip():
            where.fail("must not be empty")
        return value


@dataclass(frozen=True)
class _List:
    item: object
    default: object = _REQUIRED
    min_len: int = 0
    max_len: int | None = None
    unique: bool = False

    def check(self, value, where):
        if not isinstance(value, list):
            where.fail(f"expected a list, got {_show(value)}")
        if len(value) < self.min_len:
            where.fail(f"needs at least {self.min_len} entr{'y' if self.min_len == 1 else 'ies'}")
        if self.max_len is not None and len(value) > self.max_len:
            where.fail(f"takes at most {self.max_len} entries, got {len(value)}")
        items = tuple(self.item.check(v, where.index(i)) for i, v in enumerate(value))
        if self.unique and len(set(items)) != len(items):
            where.fail("lists an entry twice")
        return items


def _show(value) -> str:
    return f"{type(value).__name__} {value!r}"


def _num(value: float) -> str:
    return f"{value:g}"


@dataclass(frozen=True)
class _Where:
    path: str
    name: str

    def fail(self, message):
        raise CaseError(self.path, self.name, message)

    def index(self, i):
        return _Where(self.path, f"{self.name}[{i}]")

    def child(self, key):
        return _Where(self.path, f"{self.name}.{key}" if self.name else key)


def _strip_unit(name: str) -> str:
    for suffix in _UNIT_SUFFIXES:
        if name.endswith(suffix):
            return name[: -len(suffix)]
    return name


def _fields(table, where: _Where, spec: dict) -> dict:
    """Validate `table` against `spec` (name -> field spec): no unknown
    fields, every required one present, defaults filled in."""
    if not isinstance(table, dict):
        where.fail(f"expected a table, got {_show(table)}")
    for key in table:
        if key not in spec:
            same_quantity = [k for k in spec if _strip_unit(k) == _strip_unit(key) and k != key]
            if same_quantity:
                where.child(key).fail(f"wrong unit: this quantity is given as {where.child(same_quantity[0]).name}")
            where.child(key).fail(f"unknown field (known: {', '.join(spec)})")
    out = {}
    for key, fspec in spec.items():
        if key in table:
            out[key] = fspec.check(table[key], where.child(key))
        elif fspec.default is _REQUIRED:
            where.child(key).fail("missing (required)")
        else:
            out[key] = fspec.default
    return out


# --------------------------------------------------------------------------
# The resolved case


@dataclass(frozen=True)
class Initial:
    """Initial state.  Position geodetic; attitude 3-2-1 relative to geodetic
    NED; velocity relative to the Earth, in NED or body axes; body rates in
    body axes relative to the ECI or the ECEF frame."""

    lat_gd_deg: float
    lon_deg: float
    alt_gd_ft: float
    roll_deg: float
    pitch_deg: float
    yaw_deg: float
    velocity_frame: str  # "ned" or "body"
    velocity_fps: tuple[float, float, float]  # (v_north, v_east, v_down) or (u, v, w)
    rates_deg_s: tuple[float, float, float]  # (p, q, r)
    rates_frame: str  # "eci", "ecef" or "ned" (the geodetic NED frame, moving with the vehicle)

    @property
    def lat_gd_rad(self) -> float:
        return self.lat_gd_deg * RAD_PER_DEG

    @property
    def lon_rad(self) -> float:
        return self.lon_deg * RAD_PER_DEG

    @property
    def euler_ned_rad(self) -> tuple[float, float, float]:
        """(phi, theta, psi) relative to geodetic NED, rad."""
        return (self.roll_deg * RAD_PER_DEG, self.pitch_deg * RAD_PER_DEG, self.yaw_deg * RAD_PER_DEG)

    @property
    def rates_rad_s(self) -> tuple[float, float, float]:
        return tuple(w * RAD_PER_DEG for w in self.rates_deg_s)


@dataclass(frozen=True)
class Wind:
    """Wind (air mass velocity relative to the Earth) in geodetic NED, ft/s:
    steady_fps + shear_fps_per_ft * alt_gd_ft."""

    steady_fps: tuple[float, float, float]
    shear_fps_per_ft: tuple[float, float, float]

    def ned_fps(self, alt_gd_ft: float) -> tuple[float, float, float]:
        return tuple(s + k * alt_gd_ft for s, k in zip(self.steady_fps, self.shear_fps_per_ft))


@dataclass(frozen=True)
class InputSchedule:
    """An open-loop schedule of one property: breakpoints (time, value),
    interpolated linearly or held (step) between them, held beyond them."""

    property: str
    time_s: tuple[float, ...]
    value: tuple[float, ...]
    interpolation: str  # "linear" or "step"

    def at(self, t_s: float) -> float:
        times, values = self.time_s, self.value
        if t_s <= times[0]:
            return values[0]
        if t_s >= times[-1]:
            return values[-1]
        k = bisect.bisect_right(times, t_s) - 1  # last breakpoint at or before t
        if self.interpolation == "step":
            return values[k]
        frac = (t_s - times[k]) / (times[k + 1] - times[k])
        return values[k] + frac * (values[k + 1] - values[k])


@dataclass(frozen=True)
class Trim:
    """[trim]: the initial state and controls solved before any engine flies
    (harness.trim), so that every engine starts in the same steady flight.
    `free`: "pitch_deg" (the initial pitch attitude, the velocity held, so
    the angle of attack) and properties the vehicle declares (its controls),
    held at their solved values for the whole flight.  `target` "level":
    zero rate of the speed, of the vertical speed over the ellipsoid and of
    the pitch rate at t = 0.  `solved`/`residuals`: set by harness.trim."""

    target: str
    free: tuple[str, ...]
    low: tuple[float, ...]  # bounds of each free value (-inf, inf: none)
    high: tuple[float, ...]
    settings: tuple = ()  # ((property, value), ...) held while the trim is solved (controllers off), not in flight
    set: tuple = ()  # ((property, source), ...): in flight, a property held at a trimmed value ("pitch_deg", "alpha_deg")
    solved: tuple = ()  # ((name, value), ...) in `free`'s order
    residuals: tuple = ()  # ((name, value, unit), ...): the targets at the solution, with `settings`
    start: tuple = ()  # the same three of the case as flown (without `settings`) at t = 0, ECI truth


@dataclass(frozen=True)
class PointMass:
    """The attitude a point-mass case prescribes, relative to the
    air-relative velocity: the angle of attack, held, and the bank angle
    (seed 001: about the velocity, from the vertical plane, positive for a
    right turn) as a schedule in time.  Sideslip is zero."""

    alpha_deg: float
    bank_deg: InputSchedule

    @property
    def alpha_rad(self) -> float:
        return self.alpha_deg * RAD_PER_DEG

    def bank_rad(self, t_s: float) -> float:
        return self.bank_deg.at(t_s) * RAD_PER_DEG


@dataclass(frozen=True)
class Entry:
    """Entry-heating data: the nose radius of Chapman's stagnation-point
    heat rate (seed 001) and the reference sea-level density rho_0."""

    nose_radius_ft: float
    rho0_slug_ft3: float


@dataclass(frozen=True)
class Integrators:
    afrc_method: str
    jsbsim: dict  # the four JSBSim integrator properties -> name
    reference_rtol: float
    reference_atol_ft: float
    reference_method: str = "dop853"  # "jsbsim": JSBSim's integrators at dt_s on the ECI states (harness explain)
    afrc_latitude_limit: str = "stop"  # "warn": afrc flies past the TP's +-89.9 deg (footnote 16) with a warning


@dataclass(frozen=True)
class Models:
    """The modelling choices of the Python engines that another simulation
    may make differently, one switch each ([models]; `harness explain`
    swaps them one at a time).  The defaults are the TP's."""

    gravity_formula: str = "tp"  # "tp": TP eqs. (104)-(110); "jsbsim": FGInertial::GetGravityJ2's J2 in ECEF
    atmosphere_height: str = "radial"  # the height the atmosphere is read at: "radial" (TP eq. (8), JSBSim's h-sl-ft) or "geodetic"
    wind_frame: str = "geodetic"  # the case's NED wind: "geodetic" (rotated into lv) or "geocentric" (taken as lv, as the TP does)
    geodesy: str = "tp"  # the reported geodetic latitude and altitude: "tp" (the exact quartic) or "fukushima" (JSBSim's)
    input_sampling: str = "continuous"  # "held": each input at its value at the last multiple of dt_s
    wind_sampling: str = "continuous"  # "held": the wind of the height at the last step point before (JSBSim's driver)


MODEL_CHOICES = {
    "gravity_formula": ("tp", "jsbsim"),
    "atmosphere_height": ("radial", "geodetic"),
    "wind_frame": ("geodetic", "geocentric"),
    "geodesy": ("tp", "fukushima"),
    "input_sampling": ("continuous", "held"),
    "wind_sampling": ("continuous", "held"),
}


@dataclass(frozen=True)
class Tolerance:
    name: str
    pair: tuple[str, str]
    quantity: str
    metric: str
    limit: float
    reason: str
    regression: float = 0.1  # allowed relative growth over the stored baseline
    percentile: float | None = None  # on a sweep: this percentile of the runs' metric (None: every run)


@dataclass(frozen=True)
class Recorded:
    """A recorded engine ([[recorded]]): another simulation's trajectory
    file, played back at the output times (harness.engines.recorded)."""

    name: str
    path: Path  # resolved
    label: str
    columns: dict = field(default_factory=dict)  # harness column -> file column
    units: dict = field(default_factory=dict)  # file column -> its unit
    spec: str = field(default="", compare=False)  # the path as the case gives it ("harness:..." or relative to the case file)


@dataclass(frozen=True)
class Band:
    """A band of recorded engines ([band]): their median and spread per
    quantity, which each flown engine is held against (harness.compare.band)."""

    name: str
    members: tuple[str, ...]
    label: str


@dataclass(frozen=True)
class VehicleOverrides:
    """[vehicle]: what a case changes in its aircraft file, for every engine
    alike (JSBSim reads a copy of the file with the change made,
    harness.engines.jsbsim_child; the harness's reader makes the same
    change, harness.vehicle.loader)."""

    empty_mass_slug: float | None = None  # replaces <emptywt>; point masses still add to it


def empty_weight_lbs(empty_mass_slug: float) -> float:
    """The <emptywt> in LBS of an empty mass, as JSBSim reads it back: it
    multiplies a weight in LBS by lbtoslug = 1/32.174049 (FGJSBBase)."""
    return empty_mass_slug * JSBSIM_LBS_PER_SLUG


DISTRIBUTIONS = ("normal", "uniform", "choice")


@dataclass(frozen=True)
class Dispersion:
    """[[dispersions]]: one field of the case drawn at random in each run of
    a sweep (harness.dispersion), then clipped to [clip_low, clip_high]."""

    field: str  # a numeric field of the case, as "initial.alt_gd_ft" or "inputs[0].value[1]"
    distribution: str  # DISTRIBUTIONS
    nominal: float  # the case's own value of the field
    mean: float | None = None  # normal (the nominal by default)
    sigma: float | None = None
    low: float | None = None  # uniform
    high: float | None = None
    values: tuple[float, ...] = ()  # choice, each equally likely
    clip_low: float | None = None
    clip_high: float | None = None


@dataclass(frozen=True)
class Sweep:
    """[sweep]: how many dispersed runs, from which seed, and which of them
    are flown again in full (the `worst` per pair by worst_quantity's worst_metric)."""

    runs: int = 100
    seed: int = 0
    worst: int = 3
    worst_quantity: str = "position_error_ft"
    worst_metric: str = "max"


@dataclass(frozen=True)
class Case:
    path: Path
    root: Path  # the project folder holding aircraft/
    name: str
    title: str
    verifies: tuple[str, ...]
    vehicle: str
    duration_s: float
    dt_s: float
    output_dt_s: float
    engines: tuple[str, ...]
    planet: Planet
    gravity: str
    initial: Initial
    wind: Wind
    inputs: tuple[InputSchedule, ...]
    integrators: Integrators
    tolerances: tuple[Tolerance, ...] = field(default=())
    identity: dict = field(default_factory=dict)  # quantity -> why a t = 0 difference is expected
    point_mass: PointMass | None = None  # the prescribed attitude of a point-mass case
    entry: Entry | None = None
    models: Models = Models()
    recorded: tuple[Recorded, ...] = ()
    band: Band | None = None
    wall_time_limit_s: float = 600.0  # gate and report fail a case that takes longer (a hang, a typo'd dt)
    vehicle_overrides: VehicleOverrides = VehicleOverrides()
    dispersions: tuple[Dispersion, ...] = ()
    sweep: Sweep | None = None  # set when the case has [[dispersions]]
    trim: Trim | None = None

    @property
    def vehicle_xml(self) -> Path:
        return self.root / "aircraft" / self.vehicle / f"{self.vehicle}.xml"

    @property
    def n_steps(self) -> int:
        return round(self.duration_s / self.dt_s)

    @property
    def steps_per_output(self) -> int:
        """Integration steps between two output times."""
        return round(self.output_dt_s / self.dt_s)

    def output_times(self):
        """The output times, s: 0, output_dt_s, ... duration_s (numpy)."""
        return output_times(self.duration_s, self.output_dt_s)


def output_times(duration_s: float, output_dt_s: float):
    """0, output_dt_s, ... duration_s, s (numpy): a case's output times."""
    import numpy as np  # only the engines and sinks need it: `harness check` does not

    return np.arange(round(duration_s / output_dt_s) + 1) * output_dt_s


# --------------------------------------------------------------------------
# Sections

_CASE_SPEC = {
    "name": _Text(pattern=_NAME_RE),
    "title": _Text(),
    "verifies": _List(_Text(pattern=_WORD_RE), min_len=1, unique=True),
    "vehicle": _Text(),
    "duration_s": _Num(lo=0.0, lo_open=True),
    "dt_s": _Num(lo=0.0, lo_open=True, hi=1.0),
    "output_dt_s": _Num(lo=0.0, lo_open=True),
    "engines": _List(_Text(choices=ENGINES), min_len=1, unique=True),
    "wall_time_limit_s": _Num(default=600.0, lo=0.0, lo_open=True, hi=86400.0),
}

_PLANET_SPEC = {
    "preset": _Text(choices=planet_mod.PRESET_NAMES),
    "gravity": _Text(default=None, choices=GRAVITY_MODELS),
    "semimajor_ft": _Num(default=None, lo=0.0, lo_open=True),
    "semiminor_ft": _Num(default=None, lo=0.0, lo_open=True),
    "gm_ft3_s2": _Num(default=None, lo=0.0, lo_open=True),
    "rotation_rad_s": _Num(default=None, lo=0.0, hi=1e-2),
    "j": _List(_Num(lo=-1e-1, hi=1e-1), default=None, min_len=1, max_len=planet_mod.N_ZONAL),
    "dj2": _Num(default=None, lo=-1e-3, hi=1e-3),
}

_VEL_NED = ("v_north_fps", "v_east_fps", "v_down_fps")
_VEL_BODY = ("u_fps", "v_fps", "w_fps")
_RATES = ("p_deg_s", "q_deg_s", "r_deg_s")
_SPEED_LIMIT_FPS = 1.0e5  # beyond escape speed (36,700 ft/s): a typo, not a case

_INITIAL_SPEC = {
    "lat_gd_deg": _Num(lo=-90.0, hi=90.0),
    "lon_deg": _Num(lo=-360.0, hi=360.0),
    "alt_gd_ft": _Num(lo=-1.0e6, hi=1.0e9),
    "roll_deg": _Num(default=0.0, lo=-180.0, hi=180.0),
    "pitch_deg": _Num(default=0.0, lo=-90.0, hi=90.0),
    "yaw_deg": _Num(default=0.0, lo=-360.0, hi=360.0),
    **{k: _Num(default=None, lo=-_SPEED_LIMIT_FPS, hi=_SPEED_LIMIT_FPS) for k in _VEL_NED + _VEL_BODY},
    **{k: _Num(default=0.0, lo=-3600.0, hi=3600.0) for k in _RATES},
    "rates_frame": _Text(choices=("eci", "ecef", "ned")),
}

_WIND_COMPONENTS = ("north", "east", "down")
_WIND_SPEC = {
    **{f"{c}_fps": _Num(default=0.0, lo=-1000.0, hi=1000.0) for c in _WIND_COMPONENTS},
    **{f"shear_{c}_fps_per_ft": _Num(default=0.0, lo=-1.0, hi=1.0) for c in _WIND_COMPONENTS},
}

_INPUT_SPEC = {
    "property": _Text(pattern=_PROPERTY_RE),
    "time_s": _List(_Num(lo=0.0), min_len=1),
    "value": _List(_Num(), min_len=1),
    "interpolation": _Text(default="linear", choices=("linear", "step")),
}

_POINT_MASS_SPEC = {
    "alpha_deg": _Num(default=0.0, lo=-180.0, hi=180.0),
    "bank_time_s": _List(_Num(lo=0.0), default=[0.0], min_len=1),
    "bank_deg": _List(_Num(lo=-360.0, hi=360.0), min_len=1),
    "bank_interpolation": _Text(default="linear", choices=("linear", "step")),
}
# US 1976 sea-level density, 0.0023768924 slug/ft^3 (JSBSim's and the
# harness's atmosphere at h = 0), Chapman's rho_0 by default.
_RHO_SL_SLUG_FT3 = 0.00237689240
_ENTRY_SPEC = {
    "nose_radius_ft": _Num(lo=0.0, lo_open=True),
    "rho0_slug_ft3": _Num(default=_RHO_SL_SLUG_FT3, lo=0.0, lo_open=True),
}
_AFRC_SPEC = {"method": _Text(default="tp_rk2", choices=AFRC_METHODS), "latitude_limit": _Text(default="stop", choices=("stop", "warn"))}
_JSBSIM_SPEC = {k: _Text(default=v, choices=JSBSIM_INTEGRATORS) for k, v in JSBSIM_DEFAULT_INTEGRATORS.items()}
_MODELS_SPEC = {k: _Text(default=getattr(Models(), k), choices=v) for k, v in MODEL_CHOICES.items()}
_REFERENCE_SPEC = {
    "method": _Text(default="dop853", choices=("dop853", "jsbsim")),
    "rtol": _Num(default=1e-12, lo=0.0, lo_open=True, hi=1e-3),
    "atol_ft": _Num(default=1e-9, lo=0.0, lo_open=True, hi=1.0),
}

_TOLERANCE_SPEC = {
    "pair": _Text(),
    "quantity": _Text(pattern=_QUANTITY_RE),
    "metric": _Text(default="max", choices=METRICS + BAND_METRICS),
    "limit": _Num(lo=0.0),
    "reason": _Text(),
    "regression": _Num(default=0.1, lo=0.0, hi=1e6),
    "percentile": _Num(default=None, lo=0.0, hi=100.0),
}

_RECORDED_SPEC = {
    "name": _Text(pattern=_ENGINE_NAME_RE),
    "path": _Text(),
    "label": _Text(default=""),
}
_RECORDED_TABLES = ("columns", "units")  # name -> name tables, checked by _string_table
_BAND_SPEC = {
    "name": _Text(default="band", pattern=_ENGINE_NAME_RE),
    "members": _List(_Text(pattern=_ENGINE_NAME_RE), min_len=2, unique=True),
    "label": _Text(default=""),
}

TRIM_TARGETS = ("level",)
TRIM_PITCH = "pitch_deg"  # [trim] free: the initial pitch attitude
TRIM_VALUES = (TRIM_PITCH, "alpha_deg")  # [trim.set]: the solved pitch, the initial angle of attack
_TRIM_SPEC = {
    "target": _Text(choices=TRIM_TARGETS),
    "free": _List(_Text(pattern=_PROPERTY_RE), min_len=3, max_len=3, unique=True),
    "low": _List(_Num(), min_len=3, max_len=3, default=None),
    "high": _List(_Num(), min_len=3, max_len=3, default=None),
}
_VEHICLE_SPEC = {"empty_mass_slug": _Num(default=None, lo=0.0, lo_open=True, hi=1e9)}

_DISPERSION_SPEC = {
    "field": _Text(),
    "distribution": _Text(choices=DISTRIBUTIONS),
    "mean": _Num(default=None),
    "sigma": _Num(default=None, lo=0.0, lo_open=True),
    "low": _Num(default=None),
    "high": _Num(default=None),
    "values": _List(_Num(), default=None, min_len=1),
    "clip_low": _Num(default=None),
    "clip_high": _Num(default=None),
}
_DISTRIBUTION_FIELDS = {"normal": ("sigma",), "uniform": ("low", "high"), "choice": ("values",)}  # required; the others' are refused
_OPTIONAL_FIELDS = {"normal": ("mean",), "uniform": (), "choice": ()}
_SWEEP_SPEC = {
    "runs": _Int(default=100, lo=1, hi=10_000_000),
    "seed": _Int(default=0),
    "worst": _Int(default=3, lo=0, hi=1000),
    "worst_quantity": _Text(default="position_error_ft", pattern=_QUANTITY_RE),
    "worst_metric": _Text(default="max", choices=METRICS),
}
# The sections whose numbers a dispersion may draw, and their fields' specs
# (a field the case leaves at its default is dispersed about that default).
DISPERSIBLE_SECTIONS = ("case", "planet", "initial", "wind", "inputs", "point_mass", "entry", "vehicle")
_FIELD_PATH_RE = re.compile(r"([a-z_]+)((?:\.[A-Za-z0-9_]+|\[[0-9]+\])+)")
_FIELD_STEP_RE = re.compile(r"\.([A-Za-z0-9_]+)|\[([0-9]+)\]")

_TOP_SECTIONS = ("case", "planet", "initial", "wind", "inputs", "point_mass", "entry", "integrator", "models", "vehicle",
                 "recorded", "band", "tolerances", "identity", "dispersions", "sweep", "trim")
# harness.compare.identity.QUANTITIES: what the t = 0 identity check compares
IDENTITY_QUANTITIES = ("position", "velocity", "attitude", "rates", "mass", "cg", "inertia", "aero_force", "aero_moment", "external_force", "external_moment")
# and, in a case with a [trim], JSBSim's own accelerations at t = 0 (harness.models.steady)
IDENTITY_TRIM_QUANTITIES = ("trim_speed_rate", "trim_vertical_speed_rate", "trim_pitch_acceleration")


def _resolve_planet(raw: dict, where: _Where) -> tuple[Planet, str]:
    fields = _fields(raw, where, _PLANET_SPEC)
    base = planet_mod.preset(fields["preset"])
    changes = {k: fields[k] for k in ("semimajor_ft", "semiminor_ft", "gm_ft3_s2", "rotation_rad_s", "dj2") if fields[k] is not None}
    if fields["j"] is not None:
        changes["j"] = tuple(fields["j"]) + (0.0,) * (planet_mod.N_ZONAL - len(fields["j"]))
    planet = base.replace(**changes) if changes else base
    if planet.semiminor_ft > planet.semimajor_ft:
        where.child("semiminor_ft").fail(
            f"{_num(planet.semiminor_ft)} ft exceeds the semimajor axis {_num(planet.semimajor_ft)} ft (an oblate planet has b <= a)"
        )
    if planet.semiminor_ft < MIN_AXIS_RATIO * planet.semimajor_ft:
        where.child("semiminor_ft").fail(
            f"{_num(planet.semiminor_ft)} ft is under {MIN_AXIS_RATIO:g} of the semimajor axis {_num(planet.semimajor_ft)} ft: "
            "the TP's geodesy (its series in the flattening) is for planets near a sphere"
        )
    gravity = fields["gravity"] or DEFAULT_GRAVITY[base.name]
    return planet, gravity


def _resolve_initial(raw: dict, where: _Where) -> Initial:
    fields = _fields(raw, where, _INITIAL_SPEC)
    ned = [k for k in _VEL_NED if fields[k] is not None]
    body = [k for k in _VEL_BODY if fields[k] is not None]
    if ned and body:
        where.child(body[0]).fail(f"give the velocity either in NED ({', '.join(_VEL_NED)}) or in body axes ({', '.join(_VEL_BODY)}), not both")
    keys = _VEL_BODY if body else _VEL_NED
    return Initial(
        lat_gd_deg=fields["lat_gd_deg"],
        lon_deg=fields["lon_deg"],
        alt_gd_ft=fields["alt_gd_ft"],
        roll_deg=fields["roll_deg"],
        pitch_deg=fields["pitch_deg"],
        yaw_deg=fields["yaw_deg"],
        velocity_frame="body" if body else "ned",
        velocity_fps=tuple(fields[k] if fields[k] is not None else 0.0 for k in keys),
        rates_deg_s=tuple(fields[k] for k in _RATES),
        rates_frame=fields["rates_frame"],
    )


def _resolve_trim(raw, where: _Where, inputs, point_mass) -> Trim:
    if not isinstance(raw, dict):
        where.fail(f"expected a table, got {_show(raw)}")
    raw = dict(raw)
    settings = _property_table(raw.pop("settings", {}), where.child("settings"), _Num())
    copied = _property_table(raw.pop("set", {}), where.child("set"), _Text(choices=TRIM_VALUES))
    fields = _fields(raw, where, _TRIM_SPEC)
    if point_mass is not None:
        where.fail("a point-mass case prescribes its attitude: there is nothing to trim")
    if TRIM_PITCH not in fields["free"]:
        where.child("free").fail(f"the level trim frees {TRIM_PITCH!r} and two controls (the speed, vertical and pitch equations need three unknowns)")
    scheduled = {s.property for s in inputs}
    for i, name in enumerate(fields["free"]):
        if name in scheduled:
            where.child("free").index(i).fail(f"{name!r} also has an [[inputs]] schedule: the trim holds it at its solved value")
    low = fields["low"] if fields["low"] is not None else (-math.inf,) * 3
    high = fields["high"] if fields["high"] is not None else (math.inf,) * 3
    for i, (lo, hi) in enumerate(zip(low, high)):
        if not lo < hi:
            where.child("high").index(i).fail(f"{_num(hi)} is not above low = {_num(lo)}")
    for name, _value in settings:
        if name in fields["free"]:
            where.child("settings").child(name).fail("is also free: the trim solves it")
    for name, _source in copied:
        if name in fields["free"] or name in scheduled:
            where.child("set").child(name).fail("is also free or scheduled: the trim sets it")
    return Trim(fields["target"], fields["free"], tuple(low), tuple(high), settings, copied)


def _property_table(raw, where: _Where, item) -> tuple:
    """A table of property = value ([trim.settings], [trim.set]), each value
    checked by `item` (a _Num, a _Text): ((property, value), ...)."""
    if not isinstance(raw, dict):
        where.fail(f"expected a table of property = value, got {_show(raw)}")
    out = []
    for key, value in raw.items():
        if not _PROPERTY_RE.fullmatch(key):
            where.child(key).fail("not a property name")
        out.append((key, item.check(value, where.child(key))))
    return tuple(out)


def _resolve_inputs(raw, where: _Where, duration_s: float) -> tuple[InputSchedule, ...]:
    if not isinstance(raw, list):
        where.fail("expected an array of tables ([[inputs]])")
    schedules = []
    for i, table in enumerate(raw):
        w = where.index(i)
        fields = _fields(table, w, _INPUT_SPEC)
        _check_breakpoints(fields["time_s"], fields["value"], w.child("time_s"), w.child("value"), duration_s)
        if any(s.property == fields["property"] for s in schedules):
            w.child("property").fail(f"{fields['property']!r} already has a schedule")
        schedules.append(InputSchedule(fields["property"], fields["time_s"], fields["value"], fields["interpolation"]))
    return tuple(schedules)


def _check_breakpoints(times, values, where_t: _Where, where_v: _Where, duration_s: float) -> None:
    if len(times) != len(values):
        where_v.fail(f"has {len(values)} entries but {where_t.name.rsplit('.', 1)[-1]} has {len(times)}")
    if any(b <= a for a, b in zip(times, times[1:])):
        where_t.fail("breakpoints must increase strictly")
    if times[0] > duration_s:
        where_t.fail(f"first breakpoint {_num(times[0])} s is after the end of the case ({_num(duration_s)} s)")


def _resolve_point_mass(raw, where: _Where, duration_s: float, engines: tuple[str, ...]) -> PointMass:
    fields = _fields(raw, where, _POINT_MASS_SPEC)
    times, banks = fields["bank_time_s"], fields["bank_deg"]
    _check_breakpoints(times, banks, where.child("bank_time_s"), where.child("bank_deg"), duration_s)
    attitude_engines = [e for e in engines if e not in POINT_MASS_ENGINES]
    if attitude_engines:
        where.fail(f"prescribes the attitude of a point mass, which only {' and '.join(POINT_MASS_ENGINES)} fly; "
                   f"remove {', '.join(attitude_engines)} from case.engines")
    return PointMass(fields["alpha_deg"], InputSchedule("point_mass/bank_deg", times, banks, fields["bank_interpolation"]))


def _resolve_integrators(raw, where: _Where) -> Integrators:
    if not isinstance(raw, dict):
        where.fail(f"expected a table, got {_show(raw)}")
    for key in raw:
        if key not in ("afrc", "jsbsim", "reference"):
            where.child(key).fail("unknown engine (known: afrc, jsbsim, reference)")
    afrc = _fields(raw.get("afrc", {}), where.child("afrc"), _AFRC_SPEC)
    jsb_where = where.child("jsbsim")
    jsbsim = _fields(raw.get("jsbsim", {}), jsb_where, _JSBSIM_SPEC)
    for key, name in jsbsim.items():
        if name in JSBSIM_ATTITUDE_ONLY and key != "position_rotational":
            jsb_where.child(key).fail(f"{name!r} is only available for position_rotational (the attitude integrator)")
    reference = _fields(raw.get("reference", {}), where.child("reference"), _REFERENCE_SPEC)
    return Integrators(afrc["method"], jsbsim, reference["rtol"], reference["atol_ft"], reference["method"], afrc["latitude_limit"])


def _string_table(raw, where: _Where) -> dict:
    if not isinstance(raw, dict) or not all(isinstance(v, str) and v.strip() for v in raw.values()):
        where.fail(f"expected a table of names, as {{ altitudeMsl_ft = \"h\" }}, got {_show(raw)}")
    return dict(raw)


def resolve_recorded_path(spec: str, case_path: Path) -> Path:
    """A recorded file's path: "harness:<path>" inside the package, else
    relative to the case file's folder (or absolute)."""
    if spec.startswith(PACKAGE_PREFIX):
        from importlib import resources

        return Path(str(resources.files("harness").joinpath(spec[len(PACKAGE_PREFIX):])))
    path = Path(spec).expanduser()
    return path if path.is_absolute() else Path(case_path).parent / path


def _resolve_recorded(raw, where: _Where, case_path: Path, engines: tuple[str, ...]) -> tuple[Recorded, ...]:
    if not isinstance(raw, list):
        where.fail(f"expected [[recorded]] entries, got {_show(raw)}")
    out = []
    for i, table in enumerate(raw):
        w = where.index(i)
        tables = {k: table[k] for k in _RECORDED_TABLES if isinstance(table, dict) and k in table}
        fields = _fields({k: v for k, v in table.items() if k not in tables} if isinstance(table, dict) else table, w, _RECORDED_SPEC)
        name = fields["name"]
        if name in engines or name in ENGINES or any(r.name == name for r in out):
            w.child("name").fail(f"{name!r} is already an engine of this case")
        path = resolve_recorded_path(fields["path"], case_path)
        if not path.is_file():
            w.child("path").fail(f"{path}: not a regular file" if path.exists() else f"no file {path}")
        columns, units = (_string_table(tables[k], w.child(k)) if k in tables else {} for k in _RECORDED_TABLES)
        out.append(Recorded(name, path, fields["label"] or name, columns, units, fields["path"]))
    return tuple(out)


def _resolve_band(raw, where: _Where, recorded: tuple[Recorded, ...], engines: tuple[str, ...]) -> Band:
    fields = _fields(raw, where, _BAND_SPEC)
    names = [r.name for r in recorded]
    for i, member in enumerate(fields["members"]):
        if member not in names:
            where.child("members").index(i).fail(f"{member!r} is no [[recorded]] engine of this case (recorded: {', '.join(names) or 'none'})")
    if fields["name"] in names or fields["name"] in engines or fields["name"] in ENGINES:
        where.child("name").fail(f"{fields['name']!r} is already an engine of this case")
    label = fields["label"] or f"{fields['name']}: {', '.join(fields['members'])}"
    return Band(fields["name"], fields["members"], label)


def _resolve_tolerances(raw, where: _Where, engines: tuple[str, ...], recorded=(), band: Band | None = None) -> tuple[Tolerance, ...]:
    if not isinstance(raw, dict):
        where.fail(f"expected a table of named tolerances, got {_show(raw)}")
    out = []
    for name, table in raw.items():
        w = where.child(name)
        if not _NAME_RE.fullmatch(name):
            w.fail("tolerance names use letters, digits, '_', '-', '.'")
        fields = _fields(table, w, _TOLERANCE_SPEC)
        pair = tuple(fields["pair"].split("-"))
        judges = (*engines, *(r.name for r in recorded), *((band.name,) if band else ()))
        if len(pair) != 2 or pair[0] == pair[1] or pair[0] not in engines or pair[1] not in judges:
            w.child("pair").fail(f"{fields['pair']!r} must name an engine of this case and another engine, recorded engine or band, "
                                 f"as 'afrc-jsbsim' (engines: {', '.join(engines)}; recorded and band: {', '.join(judges[len(engines):]) or 'none'})")
        if fields["metric"] in BAND_METRICS and not (band is not None and pair[1] == band.name):
            w.child("metric").fail(f"{fields['metric']!r} is a metric against a [band], and {pair[1]!r} is none")
        out.append(Tolerance(name, pair, fields["quantity"], fields["metric"], fields["limit"], fields["reason"], fields["regression"],
                             fields["percentile"]))
    return tuple(out)


def field_path(text: str) -> tuple[str | int, ...]:
    """A dispersed field's path into the case file's tables: "initial.alt_gd_ft"
    -> ("initial", "alt_gd_ft"), "inputs[0].value[1]" -> ("inputs", 0,
    "value", 1); ValueError for anything else."""
    match = _FIELD_PATH_RE.fullmatch(text) if isinstance(text, str) else None
    if match is None:
        raise ValueError(f"{text!r} is not a field path (as initial.alt_gd_ft or inputs[0].value[1])")
    steps = [match.group(1)]
    for key, index in _FIELD_STEP_RE.findall(match.group(2)):
        steps.append(key if key else int(index))
    return tuple(steps)


_SECTION_SPECS = {"case": _CASE_SPEC, "planet": _PLANET_SPEC, "initial": _INITIAL_SPEC, "wind": _WIND_SPEC,
                  "point_mass": _POINT_MASS_SPEC, "entry": _ENTRY_SPEC, "vehicle": _VEHICLE_SPEC}


def _field_value(raw: dict, steps, where: _Where) -> float:
    """The number a dispersed field has in the case file (or its default)."""
    if steps[0] not in DISPERSIBLE_SECTIONS:
        where.fail(f"{steps[0]!r}: only the numbers of {', '.join(DISPERSIBLE_SECTIONS)} can be dispersed")
    node, walked = raw, steps[0]
    for k, step in enumerate(steps):
        last = k == len(steps) - 1
        if isinstance(step, int):
            if not isinstance(node, list) or step >= len(node):
                where.fail(f"{walked} has no entry [{step}]")
            node, walked = node[step], f"{walked}[{step}]"
            continue
        if k:
            walked += f".{step}"
        if isinstance(node, dict) and step in node:
            node = node[step]
            continue
        if k == 0:  # a section the case leaves out: every field at its default
            node = {}
            continue
        spec = _SECTION_SPECS.get(steps[0], {}).get(step) if k == 1 and last else None
        if isinstance(spec, _Num) and spec.default is not _REQUIRED and spec.default is not None:
            return float(spec.default)  # the case leaves it at its default
        where.fail(f"the case sets no number {walked}" + (" (and it has no default)" if isinstance(spec, _Num) else ""))
    if isinstance(node, bool) or not isinstance(node, (int, float)):
        where.fail(f"{walked} is {_show(node)}, not a number")
    return float(node)


def _resolve_dispersions(raw, where: _Where, case_raw: dict) -> tuple[Dispersion, ...]:
    if not isinstance(raw, list) or not raw:
        where.fail(f"expected [[dispersions]] entries, got {_show(raw)}")
    out = []
    for i, table in enumerate(raw):
        w = where.index(i)
        fields = _fields(table, w, _DISPERSION_SPEC)
        try:
            steps = field_path(fields["field"])
        except ValueError as exc:
            w.child("field").fail(str(exc))
        nominal = _field_value(case_raw, steps, w.child("field"))
        if any(field_path(d.field) == steps for d in out):  # inputs[0] and inputs[00] are one field
            w.child("field").fail(f"{fields['field']} is dispersed twice")
        kind = fields["distribution"]
        for key in ("mean", "sigma", "low", "high", "values"):
            if key in _DISTRIBUTION_FIELDS[kind] and fields[key] is None:
                w.child(key).fail(f"missing (a {kind} distribution needs {' and '.join(_DISTRIBUTION_FIELDS[kind])})")
            if key not in _DISTRIBUTION_FIELDS[kind] + _OPTIONAL_FIELDS[kind] and fields[key] is not None:
                w.child(key).fail(f"not a parameter of a {kind} distribution (it takes {', '.join(_DISTRIBUTION_FIELDS[kind] + _OPTIONAL_FIELDS[kind])})")
        if kind == "uniform" and not fields["low"] < fields["high"]:
            w.child("high").fail(f"{_num(fields['high'])} must be above low = {_num(fields['low'])}")
        if kind == "uniform" and not math.isfinite(fields["high"] - fields["low"]):
            w.child("high").fail(f"[{_num(fields['low'])}, {_num(fields['high'])}) is wider than a double holds")
        lo, hi = fields["clip_low"], fields["clip_high"]
        if lo is not None and hi is not None and not lo < hi:
            w.child("clip_high").fail(f"{_num(hi)} must be above clip_low = {_num(lo)}")
        mean = (nominal if fields["mean"] is None else fields["mean"]) if kind == "normal" else None
        out.append(Dispersion(fields["field"], kind, nominal, mean, fields["sigma"], fields["low"], fields["high"],
                              fields["values"] or (), lo, hi))
    return tuple(out)


def _resolve_sweep(raw, where: _Where) -> Sweep:
    fields = _fields(raw, where, _SWEEP_SPEC)
    return Sweep(fields["runs"], fields["seed"], fields["worst"], fields["worst_quantity"], fields["worst_metric"])


ROOT_VARIABLE = "HARNESS_ROOT"  # `--root DIR` of every command sets it, for its workers too


def find_root(case_path: Path) -> Path:
    """The project folder, which holds `aircraft/`: $HARNESS_ROOT (the
    commands' --root; "jsbsim" names the aircraft catalogue installed with
    JSBSim), else the nearest folder above the case file with an
    `aircraft/` folder."""
    forced = os.environ.get(ROOT_VARIABLE)
    if forced:
        root = Path(jsbsim_root() if forced == "jsbsim" else forced)
        if not (root / "aircraft").is_dir():
            raise CaseError(case_path, "case.vehicle", f"--root (${ROOT_VARIABLE}) {forced}: {root} has no aircraft/ folder")
        return root.resolve()
    for folder in case_path.resolve().parents:
        if (folder / "aircraft").is_dir():
            return folder
    raise CaseError(case_path, "case.vehicle", "no aircraft/ folder in any folder above the case file (name the project folder with --root DIR)")


def jsbsim_root() -> str:
    """The folder of the aircraft, engines and systems installed with JSBSim."""
    import jsbsim

    return jsbsim.get_default_root_dir()


def _resolve_vehicle(name: str, case_path: Path, root: Path | None, where: _Where) -> tuple[str, Path]:
    if not _NAME_RE.fullmatch(name) or name in (".", ".."):
        where.fail(f"{name!r} must be the name of a folder directly under aircraft/ (no path separators, no '..')")
    root = root if root is not None else find_root(case_path)
    aircraft = (root / "aircraft").resolve()
    xml = (aircraft / name / f"{name}.xml").resolve()
    if aircraft not in xml.parents:
        where.fail(f"{name!r} leads outside {aircraft} (through a link)")
    if not xml.is_file():
        where.fail(f"no aircraft file {xml}")
    return name, root


def read_toml(text: str, path: Path) -> dict:
    """The tables of a case file's TOML `text`; CaseError if it is not TOML."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(path, None, f"not valid TOML: {exc}") from None
    except RecursionError:  # tomllib reads nested arrays and tables recursively
        raise CaseError(path, None, "arrays or tables nested too deep to read (a case needs two levels)") from None


def parse_case(text: str, path: Path, root: Path | None = None) -> Case:
    """Validate and resolve the TOML `text` of the case file at `path`."""
    return parse_tables(read_toml(text, path), path, root)


def parse_tables(raw: dict, path: Path, root: Path | None = None) -> Case:
    """Validate and resolve a case file's tables (`raw`, as tomllib reads
    them; a dispersed run's are the nominal's with its draws put in:
    harness.dispersion)."""
    top = _Where(str(path), "")
    for key in raw:
        if key not in _TOP_SECTIONS:
            top.child(key).fail(f"unknown section (known: {', '.join(_TOP_SECTIONS)})")
    for key in ("case", "planet", "initial"):
        if key not in raw:
            top.child(key).fail("missing section (required)")
    meta = _fields(raw["case"], top.child("case"), _CASE_SPEC)
    where_case = top.child("case")
    dt, out_dt, duration = meta["dt_s"], meta["output_dt_s"], meta["duration_s"]
    steps = duration / dt  # first: a step count over the limit may be infinite
    if steps > MAX_STEPS:
        where_case.child("dt_s").fail(f"{_num(duration)} s in steps of {_num(dt)} s is {steps:.3g} steps, over the limit of {MAX_STEPS:.0e}")
    ratio = out_dt / dt
    if not math.isfinite(ratio) or abs(ratio - round(ratio)) > 1e-9 * ratio or round(ratio) < 1:
        where_case.child("output_dt_s").fail(f"{_num(out_dt)} s must be a whole multiple of dt_s = {_num(dt)} s")
    if abs(steps - round(steps)) > 1e-9 * steps:
        where_case.child("duration_s").fail(f"{_num(duration)} s must be a whole number of steps dt_s = {_num(dt)} s")
    outputs = duration / out_dt
    if abs(outputs - round(outputs)) > 1e-9 * max(outputs, 1.0) or round(outputs) < 1:
        where_case.child("output_dt_s").fail(f"{_num(out_dt)} s must divide duration_s = {_num(duration)} s into whole output intervals")
    if outputs + 1 > MAX_OUTPUT_ROWS:
        where_case.child("output_dt_s").fail(f"{_num(duration)} s every {_num(out_dt)} s is {outputs + 1:.3g} output rows, over the limit of {MAX_OUTPUT_ROWS:.0e}")
    planet, gravity = _resolve_planet(raw["planet"], top.child("planet"))
    initial = _resolve_initial(raw["initial"], top.child("initial"))
    wind_fields = _fields(raw.get("wind", {}), top.child("wind"), _WIND_SPEC)
    wind = Wind(
        tuple(wind_fields[f"{c}_fps"] for c in _WIND_COMPONENTS),
        tuple(wind_fields[f"shear_{c}_fps_per_ft"] for c in _WIND_COMPONENTS),
    )
    inputs = _resolve_inputs(raw.get("inputs", []), top.child("inputs"), duration)
    integrators = _resolve_integrators(raw.get("integrator", {}), top.child("integrator"))
    if "afrc" in meta["engines"] and abs(initial.lat_gd_deg) > AFRC_LATITUDE_LIMIT_DEG and integrators.afrc_latitude_limit == "stop":
        top.child("initial").child("lat_gd_deg").fail(
            f"{_num(initial.lat_gd_deg)} deg: afrc's states are singular at the poles (TP footnote 16 limits the latitude to "
            f"+-{AFRC_LATITUDE_LIMIT_DEG:g} deg); start below it, fly without afrc, or fly past it on warning ([integrator.afrc] latitude_limit = \"warn\")")
    recorded = _resolve_recorded(raw.get("recorded", []), top.child("recorded"), Path(path), meta["engines"])
    band = _resolve_band(raw["band"], top.child("band"), recorded, meta["engines"]) if "band" in raw else None
    tolerances = _resolve_tolerances(raw.get("tolerances", {}), top.child("tolerances"), meta["engines"], recorded, band)
    identity = _fields(raw.get("identity", {}), top.child("identity"), {q: _Text(default=None) for q in (*IDENTITY_QUANTITIES, *IDENTITY_TRIM_QUANTITIES)})
    identity = {q: reason for q, reason in identity.items() if reason is not None}
    point_mass = None
    if "point_mass" in raw:
        point_mass = _resolve_point_mass(raw["point_mass"], top.child("point_mass"), duration, meta["engines"])
    entry = Entry(**_fields(raw["entry"], top.child("entry"), _ENTRY_SPEC)) if "entry" in raw else None
    models = Models(**_fields(raw.get("models", {}), top.child("models"), _MODELS_SPEC))
    overrides = VehicleOverrides(**_fields(raw.get("vehicle", {}), top.child("vehicle"), _VEHICLE_SPEC))
    dispersions = _resolve_dispersions(raw["dispersions"], top.child("dispersions"), raw) if "dispersions" in raw else ()
    if "sweep" in raw and not dispersions:
        top.child("sweep").fail("a sweep needs [[dispersions]]: the fields it draws")
    sweep = _resolve_sweep(raw.get("sweep", {}), top.child("sweep")) if dispersions else None
    trim = _resolve_trim(raw["trim"], top.child("trim"), inputs, point_mass) if "trim" in raw else None
    vehicle, root = _resolve_vehicle(meta["vehicle"], Path(path), root, where_case.child("vehicle"))
    return Case(
        path=Path(path),
        root=root,
        name=meta["name"],
        title=meta["title"],
        verifies=meta["verifies"],
        vehicle=vehicle,
        duration_s=duration,
        dt_s=dt,
        output_dt_s=out_dt,
        engines=meta["engines"],
        planet=planet,
        gravity=gravity,
        initial=initial,
        wind=wind,
        inputs=inputs,
        integrators=integrators,
        tolerances=tolerances,
        identity=identity,
        point_mass=point_mass,
        entry=entry,
        models=models,
        recorded=recorded,
        band=band,
        wall_time_limit_s=meta["wall_time_limit_s"],
        vehicle_overrides=overrides,
        dispersions=dispersions,
        sweep=sweep,
        trim=trim,
    )


def with_recorded(case: Case, name: str, path) -> Case:
    """`case` with one more recorded engine (`harness run --recorded
    NAME=PATH`; the path as given, relative to the working folder)."""
    where = _Where("--recorded", f"{name}={path}")
    if len(name) > MAX_NAME_CHARS:
        where.fail(f"{len(name)} characters, over the limit of {MAX_NAME_CHARS} (a name becomes a file or folder name)")
    if not _ENGINE_NAME_RE.fullmatch(name):
        where.fail(f"{name!r} is not a valid name (a letter, then letters, digits or '_')")
    taken = (*case.engines, *ENGINES, *(r.name for r in case.recorded), *((case.band.name,) if case.band else ()))
    if name in taken:
        where.fail(f"{name!r} is already an engine of {case.name}")
    if not Path(path).is_file():
        where.fail(f"{path}: not a regular file" if Path(path).exists() else f"no file {path}")
    from dataclasses import replace

    return replace(case, recorded=(*case.recorded, Recorded(name, Path(path).resolve(), name, {}, {}, str(path))))


def case_files(paths) -> list[str]:
    """Case files and folders (every *.toml inside) in order."""
    out = []
    for p in paths:
        p = Path(p)
        out += [str(f) for f in sorted(p.glob("*.toml"))] if p.is_dir() else [str(p)]
    return out


def load_case(path, root: Path | None = None) -> Case:
    """Read, validate and resolve the case file at `path`."""
    path = Path(path)
    try:
        if path.exists() and not path.is_file():  # /dev/zero, a FIFO: read forever or block; a folder
            raise CaseError(path, None, "not a regular file")
        if path.stat().st_size > MAX_CASE_BYTES:
            raise CaseError(path, None, f"{path.stat().st_size} bytes, over the limit of {MAX_CASE_BYTES} for a case file")
        text = path.read_text(encoding="utf-8-sig")  # a byte-order mark, as some editors write, is no TOML statement
    except OSError as exc:
        raise CaseError(path, None, f"cannot read: {exc.strerror}") from None
    except UnicodeDecodeError:
        raise CaseError(path, None, "not UTF-8 text") from None
    return parse_case(text, path, root)


# --------------------------------------------------------------------------
# The resolved case as TOML


def _toml_value(value) -> str:
    if isinstance(value, str):
        return json.dumps(value)  # a JSON string literal is a TOML basic string
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value)  # shortest repr round-trips exactly
    if isinstance(value, (tuple, list)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(f"no TOML form for {value!r}")


def _toml_table(header: str, rows: list[tuple[str, object, str]]) -> list[str]:
    lines = [f"[{header}]" if not header.startswith("[") else header]
    width = max(len(k) for k, _, _ in rows)
    for key, value, note in rows:
        line = f"{key:<{width}} = {_toml_value(value)}"
        lines.append(f"{line:<44} # {note}" if note else line)
    return lines + [""]


def render_case(case: Case) -> str:
    """The fully resolved case as TOML: presets expanded, every default
    filled in, units in the names (and in comments where a name has none).
    Reading it back gives the same case."""
    p = case.planet
    ini = case.initial
    n_out = round(case.duration_s / case.output_dt_s) + 1
    vel_keys = _VEL_BODY if ini.velocity_frame == "body" else _VEL_NED
    lines = [f"# {case.path} resolved; project root {case.root}", ""]
    lines += _toml_table("case", [
        ("name", case.name, ""),
        ("title", case.title, ""),
        ("verifies", case.verifies, ""),
        ("vehicle", case.vehicle, f"{case.vehicle_xml.relative_to(case.root)}"),
        ("duration_s", case.duration_s, f"{case.n_steps} steps"),
        ("dt_s", case.dt_s, "fixed integration step"),
        ("output_dt_s", case.output_dt_s, f"{n_out} output times"),
        ("engines", case.engines, ""),
        ("wall_time_limit_s", case.wall_time_limit_s, "gate and report fail the case beyond it"),
    ])
    lines += _toml_table("planet", [
        ("preset", p.name, "overrides applied below"),
        ("gravity", case.gravity, ""),
        ("semimajor_ft", p.semimajor_ft, ""),
        ("semiminor_ft", p.semiminor_ft, f"flattening 1/{1 / p.flattening:.9f}" if p.flattening else "round planet"),
        ("gm_ft3_s2", p.gm_ft3_s2, ""),
        ("rotation_rad_s", p.rotation_rad_s, ""),
        ("j", p.j, "J2..J8, dimensionless"),
        ("dj2", p.dj2, "added to J2 (TP eq. 96)"),
    ])
    lines += _toml_table("initial", [
        ("lat_gd_deg", ini.lat_gd_deg, "geodetic"),
        ("lon_deg", ini.lon_deg, ""),
        ("alt_gd_ft", ini.alt_gd_ft, "above the ellipsoid, along its normal"),
        ("roll_deg", ini.roll_deg, "3-2-1 Euler angles relative to geodetic NED"),
        ("pitch_deg", ini.pitch_deg, ""),
        ("yaw_deg", ini.yaw_deg, ""),
        *((k, v, "relative to the Earth" if i == 0 else "") for i, (k, v) in enumerate(zip(vel_keys, ini.velocity_fps))),
        *((k, v, "body axes" if i == 0 else "") for i, (k, v) in enumerate(zip(_RATES, ini.rates_deg_s))),
        ("rates_frame", ini.rates_frame, "the body rates are relative to this frame"),
    ])
    lines += _toml_table("wind", [
        *((f"{c}_fps", v, "geodetic NED, air mass relative to the Earth" if i == 0 else "") for i, (c, v) in enumerate(zip(_WIND_COMPONENTS, case.wind.steady_fps))),
        *((f"shear_{c}_fps_per_ft", v, "times alt_gd_ft, added" if i == 0 else "") for i, (c, v) in enumerate(zip(_WIND_COMPONENTS, case.wind.shear_fps_per_ft))),
    ])
    for s in case.inputs:
        lines += _toml_table("[[inputs]]", [
            ("property", s.property, ""),
            ("time_s", s.time_s, ""),
            ("value", s.value, ""),
            ("interpolation", s.interpolation, ""),
        ])
    if case.point_mass is not None:
        pm = case.point_mass
        lines += _toml_table("point_mass", [
            ("alpha_deg", pm.alpha_deg, "held, relative to the air-relative velocity"),
            ("bank_time_s", pm.bank_deg.time_s, ""),
            ("bank_deg", pm.bank_deg.value, "positive for a right turn"),
            ("bank_interpolation", pm.bank_deg.interpolation, ""),
        ])
    if case.entry is not None:
        lines += _toml_table("entry", [
            ("nose_radius_ft", case.entry.nose_radius_ft, "Chapman heat rate"),
            ("rho0_slug_ft3", case.entry.rho0_slug_ft3, "Chapman's reference density"),
        ])
    ints = case.integrators
    lines += _toml_table("integrator.afrc", [("method", ints.afrc_method, ""),
                                             ("latitude_limit", ints.afrc_latitude_limit, "past the TP's +-89.9 deg: stop, or fly on warning")])
    lines += _toml_table("integrator.jsbsim", [
        (k, v, "JSBSim default" if JSBSIM_DEFAULT_INTEGRATORS[k] == v else "") for k, v in ints.jsbsim.items()
    ])
    lines += _toml_table("integrator.reference", [
        ("method", ints.reference_method, "the truth" if ints.reference_method == "dop853" else "JSBSim's integrators on the ECI states"),
        ("rtol", ints.reference_rtol, "scipy DOP853"),
        ("atol_ft", ints.reference_atol_ft, ""),
    ])
    lines += _toml_table("models", [(k, getattr(case.models, k), "" if getattr(case.models, k) == getattr(Models(), k) else "not the TP's")
                                     for k in MODEL_CHOICES])
    if case.vehicle_overrides.empty_mass_slug is not None:
        lines += _toml_table("vehicle", [("empty_mass_slug", case.vehicle_overrides.empty_mass_slug, "replaces the aircraft file's <emptywt>")])
    for r in case.recorded:
        lines += _toml_table("[[recorded]]", [
            ("name", r.name, ""),
            ("path", r.spec if r.spec.startswith(PACKAGE_PREFIX) else str(r.path.resolve()), "inside the package" if r.spec.startswith(PACKAGE_PREFIX) else ""),
            ("label", r.label, ""),
        ])
        for key, table in (("columns", r.columns), ("units", r.units)):
            if table:
                lines[-1:-1] = [f"{key} = {{ " + ", ".join(f"{_toml_value(k)} = {_toml_value(v)}" for k, v in table.items()) + " }"]
    if case.band is not None:
        lines += _toml_table("band", [
            ("name", case.band.name, ""),
            ("members", case.band.members, "recorded engines"),
            ("label", case.band.label, ""),
        ])
    if case.identity:
        lines += _toml_table("identity", [(q, reason, "expected t=0 difference") for q, reason in case.identity.items()])
    if case.trim is not None:
        lines += _toml_table("trim", [("target", case.trim.target, "solved before any engine flies (harness.trim)"),
                                      ("free", list(case.trim.free), ""),
                                      *((k, list(v), "bounds of each free value") for k, v in (("low", case.trim.low), ("high", case.trim.high))
                                        if all(math.isfinite(x) for x in v))])
        if case.trim.settings:
            lines += _toml_table("trim.settings", [(f'"{k}"', v, "") for k, v in case.trim.settings])
        if case.trim.set:
            lines += _toml_table("trim.set", [(f'"{k}"', v, "") for k, v in case.trim.set])
    for t in case.tolerances:
        lines += _toml_table(f"tolerances.{t.name}", [
            ("pair", "-".join(t.pair), ""),
            ("quantity", t.quantity, ""),
            ("metric", t.metric, ""),
            ("limit", t.limit, ""),
            ("reason", t.reason, ""),
            ("regression", t.regression, "allowed growth over the baseline, relative"),
            *((("percentile", t.percentile, "of a sweep's runs"),) if t.percentile is not None else ()),
        ])
    for d in case.dispersions:
        params = {"normal": (("mean", d.mean), ("sigma", d.sigma)), "uniform": (("low", d.low), ("high", d.high)),
                  "choice": (("values", d.values),)}[d.distribution]
        clips = tuple((k, v) for k, v in (("clip_low", d.clip_low), ("clip_high", d.clip_high)) if v is not None)
        lines += _toml_table("[[dispersions]]", [
            ("field", d.field, f"nominal {d.nominal!r}"),
            ("distribution", d.distribution, ""),
            *((k, v, "") for k, v in params + clips),
        ])
    if case.sweep is not None:
        sw = case.sweep
        lines += _toml_table("sweep", [
            ("runs", sw.runs, ""),
            ("seed", sw.seed, "run k draws from (seed, k) alone"),
            ("worst", sw.worst, "runs flown again in full, per pair"),
            ("worst_quantity", sw.worst_quantity, ""),
            ("worst_metric", sw.worst_metric, ""),
        ])
    return "\n".join(lines).rstrip() + "\n"
