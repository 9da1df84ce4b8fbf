"""What every engine shares for one case: the initial state in common
frames, the prescribed attitude of a point mass, the trajectory columns of
its physical states (Outputs), the hand-over of rows to a live viewer, and the timing."""

from __future__ import annotations

import math
import time

import numpy as np
import pandas as pd

from harness.models import geodesy, rotations
from harness.compare import trajectory
from harness.case import Case
from harness.vehicle.forces import ForceModel


def path_angles(v_lv_fps) -> tuple[float, float, float]:
    """(V, gamma, psi) of a velocity in a north-east-down frame: speed,
    flight-path angle (up positive) and azimuth (clockwise from north), the
    angles of seed 001."""
    vn, ve, vd = (float(c) for c in v_lv_fps)
    horizontal = math.hypot(vn, ve)
    return math.hypot(horizontal, vd), math.atan2(-vd, horizontal), math.atan2(ve, vn)


def T_lv2b_point_mass(gamma_rad: float, psi_rad: float, bank_rad: float, alpha_rad: float) -> np.ndarray:
    """The body attitude a point-mass case prescribes, relative to the
    geocentric lv-frame: heading psi and flight-path angle gamma of the
    air-relative velocity, then the bank about it, then the angle of attack
    about the body y axis (zero sideslip).  Seed 002 eqs. (6) and (8) (with
    sigma = 0), written with seed 001's azimuth psi = chi + pi/2 from north.
    The bank is seed 001's: from the vertical plane through the velocity,
    positive for a right turn."""
    return rotations.rot_y(alpha_rad) @ rotations.rot_x(bank_rad) @ rotations.rot_y(gamma_rad) @ rotations.rot_z(psi_rad)


def initial_physical(case: Case) -> dict:
    """The case's initial state in common frames, straight from the case
    (independent of the AFRC initialisation): ECEF position, Earth-relative
    velocity (ECEF axes), ECEF->body matrix, body rate relative to ECI."""
    ini, planet = case.initial, case.planet
    r_ecef = geodesy.geodetic_to_ecef(ini.lat_gd_rad, ini.lon_rad, ini.alt_gd_ft, planet)
    T_ecef2ned = rotations.T_ecef2ned(ini.lat_gd_rad, ini.lon_rad)
    T_ned2b = rotations.dcm_from_euler(*ini.euler_ned_rad)
    T_ecef2b = T_ned2b @ T_ecef2ned
    v = np.array(ini.velocity_fps)
    v_ecef = T_ecef2b.T @ v if ini.velocity_frame == "body" else T_ecef2ned.T @ v
    w = np.array(ini.rates_rad_s)
    if ini.rates_frame == "ned":  # relative to the moving NED frame: add its rate relative to the Earth
        w = w + T_ned2b @ geodesy.ned_rate_ecef_rad_s(ini.lat_gd_rad, ini.alt_gd_ft, T_ecef2ned @ v_ecef, planet)
    if ini.rates_frame in ("ecef", "ned"):
        w = w + T_ecef2b @ np.array([0.0, 0.0, planet.rotation_rad_s])
    return {"r_ecef_ft": r_ecef, "v_ecef_rel_fps": v_ecef, "T_ecef2b": T_ecef2b, "w_ib_b_rad_s": w}


# How often an engine hands its new rows to a live viewer: often enough to
# watch, rarely enough that logging them costs little.
STREAM_INTERVAL_S = 0.5


class RowStream:
    """Hands an engine's new output rows to `callback(first_index, rows)`
    while it flies, at most every `interval_s` (default STREAM_INTERVAL_S)
    of wall time: what a live viewer shows (harness run --spawn).  Without
    a callback, nothing.  The rows after the last hand-over come with the
    engine's finished trajectory."""

    def __init__(self, callback=None, interval_s: float | None = None):
        self.callback = callback
        self.interval_s = STREAM_INTERVAL_S if interval_s is None else interval_s
        self.sent = 0
        self.last = time.perf_counter()

    def offer(self, count: int, rows_from) -> None:
        """`count` rows so far; `rows_from(first)` gives rows first, ...
        as dicts, called only when they are due."""
        if self.callback is None:
            return
        now = time.perf_counter()
        if now - self.last >= self.interval_s and count > self.sent:
            self.callback(self.sent, rows_from(self.sent))
            self.sent = count
            self.last = time.perf_counter()


class NonFiniteState(ArithmeticError):
    """An engine's state or derivative that is not finite (a vehicle of no
    inertia, a drag of 0/0): the flight stops there, naming the quantity
    and the time."""


def require_finite(t_s: float, what: str = "", **quantities) -> None:
    """NonFiniteState for the first of `quantities` (name -> array) with a
    NaN or an infinity, at time t_s."""
    try:  # at once: a sum of finite numbers is finite (or overflows, and the check below says they are)
        if math.isfinite(sum(float(np.sum(v)) for v in quantities.values() if v is not None)):
            return
    except (TypeError, ValueError):
        pass
    for name, value in quantities.items():
        if value is not None and not np.all(np.isfinite(value)):
            raise NonFiniteState(f"{what}{name.replace('_', ' ')} is not finite at t = {t_s:.9g} s: {np.asarray(value).tolist()}")


_AIR_FIELDS = ("rho_slug_ft3", "sound_fps", "pressure_psf", "temperature_R", "vt_fps", "mach", "qbar_psf", "alpha_rad", "beta_rad")


class Outputs:
    """An engine's physical states at its output times (harness.afrc's
    `physical_state` dicts), with the vehicle's loads at their air data,
    turned into the trajectory columns at once (harness.compare.trajectory.rows:
    a state at a time cost 0.45 ms, three times the flight itself in a
    sweep's run).  `add` raises NonFiniteState for a state that is not
    finite (the body rates only where the engine flies them, `rotation`: a
    point mass has none, NaN), before its loads are evaluated; `on_rows`
    receives the rows while the engine flies (RowStream).  Given the
    vehicle's `tape` (harness.vehicle.tape, the Python model's loads bit
    for bit) the loads are evaluated compiled, all rows at once: the Python
    model's 0.43 ms a row was 0.8 s of the reference's F-16 case 12."""

    def __init__(self, case: Case, forces: ForceModel, rotation: bool = True, on_rows=None, tape=None):
        self.case, self.forces, self.rotation, self.tape = case, forces, rotation, tape
        self.states: list[tuple[dict, object]] = []
        self.stream = RowStream(on_rows)

    def add(self, ps: dict) -> None:
        require_finite(ps["t_s"], position_ecef_ft=ps["r_ecef_ft"], velocity_eci_fps=ps["v_eci_fps"], attitude_T_ecef2b=ps["T_ecef2b"],
                       body_rates_rad_s=ps["w_ib_b_rad_s"] if self.rotation else None)
        self.states.append((ps, self.forces.loads(ps["air"]) if self.tape is None else None))
        self.stream.offer(len(self.states), lambda first: pd.DataFrame(self.columns(first)).to_dict("records"))

    def _loads(self, states) -> tuple:
        """(F_aero, M_aero, F_external, M_external), (n, 3) each."""
        if self.tape is not None:
            from harness.vehicle.tape import loads_at

            loads = loads_at(np.array([tuple(s["air"]) for s, _ in states], dtype=float), self.tape)
            return loads[:, 0:3], loads[:, 3:6], loads[:, 6:9], loads[:, 9:12]
        names = ("F_aero_body_lbf", "M_aero_body_ftlbf", "F_external_body_lbf", "M_external_body_ftlbf")
        return tuple(np.array([getattr(x, key) for _, x in states], dtype=float) for key in names)

    def columns(self, first: int = 0) -> dict:
        """The columns of the states from `first` on."""
        states = self.states[first:]
        ps = [s for s, _ in states]
        stack = lambda key: np.array([p[key] for p in ps], dtype=float)  # noqa: E731
        T = None if ps[0]["T_ecef2b"] is None else stack("T_ecef2b")
        air = {k: np.array([getattr(p["air"], k) for p in ps], dtype=float) for k in _AIR_FIELDS}
        F_aero, M_aero, F_external, M_external = self._loads(states)
        return trajectory.rows(
            stack("t_s"), stack("r_ecef_ft"), stack("v_eci_fps"), stack("v_ecef_rel_fps"), T, stack("w_ib_b_rad_s"),
            stack("g_ecef_ftps2"), stack("earth_angle_rad"), air, F_aero, M_aero, self.case.planet, F_external, M_external,
        )

    def frame(self) -> pd.DataFrame:
        return pd.DataFrame(self.columns())


class Timing:
    """Wall time of the integration alone (outputs excluded), and its CPU
    time (the flying thread's): what it cost where processes share the
    cores (a sweep's workers and their JSBSim children), which wall time
    does not tell."""

    def __init__(self):
        self.seconds = 0.0
        self.cpu_seconds = 0.0
        self.steps = 0
        self.evaluations = 0

    @staticmethod
    def now() -> tuple[float, float]:
        """(wall, this thread's CPU) seconds, for `add`."""
        return time.perf_counter(), time.thread_time()

    def add(self, since: tuple[float, float], less: tuple[float, float] = (0.0, 0.0)) -> None:
        """Count the time from `since` (now()) to now, less `less`."""
        wall, cpu = Timing.now()
        self.seconds += wall - since[0] - less[0]
        self.cpu_seconds += cpu - since[1] - less[1]

    @property
    def us_per_step(self) -> float:
        return 1e6 * self.seconds / self.steps if self.steps else float("nan")


def reported_geodesy(frame, case: Case):
    """The frame's geodetic latitude and altitude by the method the case's
    [models] geodesy names: the TP's exact quartic (as computed) or
    JSBSim's Fukushima step, from the frame's own ECEF positions."""
    if case.models.geodesy == "fukushima":
        r = frame[[f"gePosition_ft_{a}" for a in "XYZ"]].to_numpy()
        lat, _, alt = geodesy.ecef_to_geodetic(r, case.planet, "fukushima")
        frame["latitude_deg"], frame["altitudeMsl_ft"] = np.degrees(lat), alt
    return frame
