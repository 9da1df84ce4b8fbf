"""The JSBSim engine: JSBSim 1.3 (PyPI `jsbsim`) flies the case from the same
aircraft file, in a child process.

JSBSim can abort the interpreter on bad input (an uncaught C++ exception,
exit 134; docs/jsbsim.md), so the flight runs in a child process
(harness.engines.jsbsim_child), which returns JSBSim's readings at each
output time (and timing, mass properties); the trajectory rows are built
from them here.  One child serves every flight of this process (a run's,
or a gate worker's many cases); a crash becomes a JSBSimError naming the
case and JSBSim's last words, the caller goes on, and the next flight
starts a new child.

What the case sets, and how (docs/jsbsim.md):
* the planet: a temporary <planet> file through fdm.load_planet (the user's
  aircraft file is not edited); J2 is the case's effective J2 + dJ2, point
  gravity is simulation/gravity-model 0.  JSBSim has no J4 or J8: a case in
  those modes flies JSBSim in J2, and the comparison shows the difference.
* the step: set_dt(dt_s); the four integrators after run_ic (which resets
  them).
* initial conditions: terrain 0 and h-agl BEFORE the geodetic latitude
  (the IC trap of docs/jsbsim.md), Euler angles from geodetic NED,
  Earth-relative velocity, and body rates relative to ECEF (ic/p-rad_sec is
  Earth-relative: inertial case rates are converted).
* [[inputs]]: set before every step to their values at the end of the step,
  the time whose forces that step computes (run() advances the clock and
  propagates first, then runs the models: FGFDMExec::Run).
* the wind: none in run_ic's t = 0 derivative (JSBSim's initial conditions
  carry none), then set after run_ic and, sheared, before every step from
  the height at the start of the step: it acts one step late (JSBSim's winds
  have no shear with height; `[models] wind_sampling = "held"` flies the
  same in the Python engines).
"""

from __future__ import annotations

import atexit
import os
import pickle
import select
import signal
import subprocess
import sys
import tempfile
import threading
import time
from xml.sax.saxutils import escape

import numpy as np

from harness.models import gravity, rotations
from harness.compare import trajectory
from harness.case import Case
from harness.childio import child_environment, last_words
from harness.engines.common import initial_physical, require_finite
from harness.engines.jsbsim_child import HEADER, READ_COLUMNS, JSBSimError, write_frame

__all__ = ["JSBSimError", "planet_xml", "run_jsbsim", "trajectory_rows"]

_TIMEOUT_S = 3600.0


def planet_xml(case: Case) -> str:
    """The case's planet as a JSBSim <planet> file (FGInertial::Load)."""
    p = case.planet
    j2 = gravity.zonal_for(p, "J2")[0]
    return (
        '<?xml version="1.0"?>\n'
        f'<planet name="{escape(p.name)}">\n'
        f'  <semimajor_axis unit="FT"> {p.semimajor_ft!r} </semimajor_axis>\n'
        f'  <semiminor_axis unit="FT"> {p.semiminor_ft!r} </semiminor_axis>\n'
        f'  <rotation_rate unit="RAD/SEC"> {p.rotation_rad_s!r} </rotation_rate>\n'
        f'  <GM unit="FT3/SEC2"> {p.gm_ft3_s2!r} </GM>\n'
        f"  <J2> {j2!r} </J2>\n"
        "</planet>\n"
    )


_COLUMN = {name: k for k, name in enumerate(READ_COLUMNS)}


def _stack(readings: np.ndarray, names) -> np.ndarray:
    """(n, len(names)) of the readings' properties."""
    return readings[:, [_COLUMN[name] for name in names]]


def _xyz(pattern: str) -> tuple[str, ...]:
    return tuple(pattern.format(k) for k in "xyz")


# AirData's fields (harness.afrc.derivc) as JSBSim names them
_AIR = {"rho_slug_ft3": "atmosphere/rho-slugs_ft3", "sound_fps": "atmosphere/a-fps", "pressure_psf": "atmosphere/P-psf",
        "temperature_R": "atmosphere/T-R", "vt_fps": "velocities/vt-fps", "mach": "velocities/mach", "qbar_psf": "aero/qbar-psf",
        "alpha_rad": "aero/alpha-rad", "beta_rad": "aero/beta-rad"}


class Info(dict):
    """What the child says of a flight (mass properties, JSBSim's version,
    its time), kept in the trajectory's attrs.  pandas deep-copies a frame's
    attrs into every frame and column taken from it (5,000 copies in one
    comparison of NESC case 9, 15 % of it); this is never changed after the
    flight, so the copy is itself."""

    def __deepcopy__(self, memo):
        return self


def trajectory_rows(readings: np.ndarray, case: Case) -> dict:
    """The trajectory columns (harness.compare.trajectory.rows) of the
    child's readings (jsbsim_child.PROPERTIES), at the case's nominal
    output times.  NonFiniteState at the first reading that is not finite
    (the child stops there)."""
    t = _stack(readings, ("simulation/sim-time-sec",))[:, 0]
    r_ecef, v_eci = _stack(readings, _xyz("position/ecef-{}-ft")), _stack(readings, _xyz("velocities/eci-{}-fps"))
    T_ecef2b = _stack(readings, READ_COLUMNS[-9:]).reshape(len(readings), 3, 3)
    own = _stack(readings, ("position/lat-geod-deg", "position/geod-alt-ft", "attitude/phi-deg", "attitude/theta-deg", "attitude/psi-deg"))
    bad = ~(np.isfinite(r_ecef).all(1) & np.isfinite(v_eci).all(1) & np.isfinite(T_ecef2b).all((1, 2)) & np.isfinite(own).all(1))
    if bad.any():  # the first such reading's first such quantity, named
        k = int(np.argmax(bad))
        require_finite(t[k], "JSBSim's ", position_ecef_ft=r_ecef[k], velocity_eci_fps=v_eci[k], attitude_Tec2b=T_ecef2b[k])
        # (deep inside the Earth JSBSim's geodesy gives NaN from a finite state: it was written out as a flight)
        require_finite(t[k], "JSBSim's ", geodetic_latitude_deg=own[k, 0], geodetic_altitude_ft=own[k, 1], euler_angles_deg=own[k, 2:])
    weight = _stack(readings, _xyz("forces/fb{}-weight-lbs"))
    mass = _stack(readings, ("inertia/mass-slugs",))
    columns = trajectory.rows(
        t,
        r_ecef,
        v_eci,
        _stack(readings, _xyz("velocities/ecef-{}-fps")),
        T_ecef2b,
        _stack(readings, ("velocities/pi-rad_sec", "velocities/qi-rad_sec", "velocities/ri-rad_sec")),
        # weight = m T_ecef2b g_ecef.  Inverted, not transposed: JSBSim
        # renormalises its quaternion only once |q| drifts by 1e-10, so
        # Tec2b is |q|^2 times a rotation and T^T would scale g by |q|^4
        # (measured 1.3e-11 relative after 5 s of NESC case 9).
        np.linalg.solve(T_ecef2b, weight[..., None])[..., 0] / mass,
        _stack(readings, ("position/epa-rad",))[:, 0],
        {k: _stack(readings, (name,))[:, 0] for k, name in _AIR.items()},
        _stack(readings, _xyz("forces/fb{}-aero-lbs")),
        _stack(readings, ("moments/l-aero-lbsft", "moments/m-aero-lbsft", "moments/n-aero-lbsft")),
        case.planet,
        _stack(readings, _xyz("forces/fb{}-external-lbs")),
        _stack(readings, ("moments/l-external-lbsft", "moments/m-external-lbsft", "moments/n-external-lbsft")),
    )
    # JSBSim's own geodesy and Euler angles, not recomputed
    columns.update(latitude_deg=own[:, 0], altitudeMsl_ft=own[:, 1], eulerAngle_deg_Roll=own[:, 2], eulerAngle_deg_Pitch=own[:, 3],
                   eulerAngle_deg_Yaw=rotations.wrap_deg(own[:, 4]))  # JSBSim's is in [0, 360)
    # JSBSim's clock sums dt (30.00000000001368 s after 30,000 steps):
    # report the nominal output time, keep JSBSim's own beside it
    columns["jsbsim_sim_time_s"] = columns["time"]
    columns["time"] = case.output_times()[: len(t)]
    return columns


class _Child:
    """The JSBSim child of this process (harness.engines.jsbsim_child),
    serving one flight at a time; its stderr, JSBSim's notices and last
    words, goes to a temporary file."""

    def __init__(self):
        env = child_environment()
        self.log = tempfile.TemporaryFile()
        self.owner = os.getpid()
        self.pending: Case | None = None  # the flight sent and not yet answered
        self.start = 0  # the log's length when it was sent
        self.proc = subprocess.Popen([sys.executable, "-m", "harness.engines.jsbsim_child"], stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, stderr=self.log, env=env)

    def usable(self) -> bool:
        return self.owner == os.getpid() and self.proc.poll() is None  # (a forked worker has its own)

    def stop(self, kill: bool = True) -> None:
        """Kill it (`kill`), or close its stdin and let it end; either way
        its pipes and log are closed."""
        if self.owner != os.getpid():
            return
        if kill:
            self.proc.kill()
        try:
            self.proc.stdin.close()
        except BrokenPipeError:  # a request it never read: it died
            pass
        try:
            self.proc.wait(timeout=5.0)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        self.proc.stdout.close()
        self.log.close()

    def submit(self, case: Case) -> None:
        """Send the case's flight; `reply` then waits for it."""
        assert self.pending is None, "one flight at a time"
        request = _request(case)
        self.pending, self.start = case, os.fstat(self.log.fileno()).st_size  # where this flight's words begin
        self._guarded(lambda: write_frame(self.proc.stdin, request))

    def reply(self) -> tuple:
        """The pending flight's reply; JSBSimError if the child dies or takes
        longer than _TIMEOUT_S (it is then stopped)."""
        deadline = time.monotonic() + _TIMEOUT_S

        def read():
            length = HEADER.unpack(self._read(HEADER.size, deadline))[0]
            return pickle.loads(self._read(length, deadline))

        try:
            return self._guarded(read)
        finally:
            self.pending = None

    def _guarded(self, step):
        name = self.pending.name
        try:
            return step()
        except TimeoutError:
            self.stop()
            raise JSBSimError(f"{name}: JSBSim did not finish within {_TIMEOUT_S:.0f} s") from None
        except (EOFError, BrokenPipeError):
            code = self.proc.wait()
            how = f"crashed (signal {-code})" if code < 0 else f"failed (exit {code})"
            # a process killed from outside (kill -9, the OOM killer) says nothing: its last
            # line is a notice of its loading, not the cause
            words = last_words(os.pread(self.log.fileno(), 1 << 16, self.start).decode(errors="replace"))
            self.stop(kill=False)
            raise JSBSimError(f"{name}: JSBSim {how}: {'killed, no last words' if code == -signal.SIGKILL else words}") from None
        except BaseException:  # an interrupt mid-flight: the child's state is unknown
            self.stop()
            raise

    def _read(self, n: int, deadline: float) -> bytes:
        fd, data = self.proc.stdout.fileno(), b""
        while len(data) < n:
            if not select.select([fd], [], [], max(0.0, deadline - time.monotonic()))[0]:
                raise TimeoutError
            chunk = os.read(fd, n - len(data))
            if not chunk:
                raise EOFError
            data += chunk
        return data


# Each thread's child: the Python API may fly from several threads at once.
# (A child dies with the thread that started it: PR_SET_PDEATHSIG.)
_children = threading.local()
_started: list[_Child] = []  # every child started, for the exit


def _current() -> _Child | None:
    return getattr(_children, "child", None)


def _usable_child() -> _Child:
    """This thread's child, started (again) as needed: where the last has
    died, or holds a flight sent and never collected (a run that stopped
    before its JSBSim turn), a new one."""
    child = _current()
    if child is not None and child.usable() and child.pending is not None:
        child.stop()
    if child is None or not child.usable():
        child = _children.child = _Child()
        _started[:] = [c for c in _started if c.usable()] + [child]
    return child


def _request(case: Case):
    start = initial_physical(case)
    # ic/p-rad_sec is Earth-relative: the case's inertial rates less the Earth's
    w_eb = start["w_ib_b_rad_s"] - start["T_ecef2b"] @ np.array([0.0, 0.0, case.planet.rotation_rad_s])
    return case, planet_xml(case), w_eb


def start_jsbsim(case: Case) -> None:
    """Send the case to this thread's child now, so that JSBSim flies it
    while the thread flies the other engines; run_jsbsim(case) collects it
    (or, if the child is gone by then, flies it afresh)."""
    try:
        _usable_child().submit(case)
    except JSBSimError:
        pass  # run_jsbsim flies it afresh, and says what is wrong


@atexit.register
def _end_children() -> None:
    for child in _started:
        if child.usable():
            child.stop(kill=False)


def run_jsbsim(case: Case, vehicle=None, timing=None, on_rows=None):
    """Fly the case with JSBSim in a child process; the trajectory as a
    DataFrame (columns of harness.compare.trajectory).  `vehicle` is unused (JSBSim
    reads the file itself); `timing`, if given, receives the cost; `on_rows`
    is unused too: the child's rows come back at its end, all at once."""
    import pandas as pd

    child = _current()
    if child is None or not child.usable() or child.pending is not case:  # not sent by start_jsbsim, or its child is gone
        child = _usable_child()
        child.submit(case)
    reply = child.reply()
    if reply[0] == "error":
        raise JSBSimError(f"{case.name}: JSBSim failed: {reply[1]}")
    _, readings, info = reply
    frame = pd.DataFrame(trajectory_rows(readings, case))
    if timing is not None:
        timing.seconds += info["seconds"]
        timing.cpu_seconds += info["cpu_seconds"]
        timing.steps += info["steps"]
        timing.evaluations = info["steps"]
    frame.attrs["jsbsim"] = Info(info)
    return frame
