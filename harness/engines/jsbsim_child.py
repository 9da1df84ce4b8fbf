"""JSBSim's side of the JSBSim engine (harness.engines.jsbsim): the process
that flies cases in JSBSim and reads its properties, nothing more.

Run as `python -m harness.engines.jsbsim_child`, it serves flights one
after another until its stdin closes: each request is the pickled (case,
planet file text, initial body rates relative to ECEF), each reply the
pickled ("ok", readings at every output time (an array: a row a time,
READ_COLUMNS), info dict: timing, mass properties) or ("error",
message), both framed by `write_frame`.  One
child serves a whole run, or a gate worker's many cases: starting one
costs 0.3 s (a Python, numpy, jsbsim).  It imports numpy, jsbsim and
harness.case alone: the trajectory columns, the geodesy and the checks
are the parent's, so a flight does not pay for numba and pandas twice.
"""

from __future__ import annotations

import os
import pickle
import signal
import struct
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from harness.case import JSBSIM_INTEGRATORS, Case, empty_weight_lbs
from harness.childio import die_with_parent

INTEGRATOR_PROPERTIES = {
    "rate_rotational": "simulation/integrator/rate/rotational",
    "rate_translational": "simulation/integrator/rate/translational",
    "position_rotational": "simulation/integrator/position/rotational",
    "position_translational": "simulation/integrator/position/translational",
}
# What the parent builds a trajectory row from (harness.engines.jsbsim.trajectory_rows),
# read at every output time
_XYZ = [f"{p}-{k}-{u}" for p, u in (("position/ecef", "ft"), ("velocities/eci", "fps"), ("velocities/ecef", "fps")) for k in "xyz"]
PROPERTIES = tuple(_XYZ + [
    "simulation/sim-time-sec", "velocities/pi-rad_sec", "velocities/qi-rad_sec", "velocities/ri-rad_sec",
    "forces/fbx-weight-lbs", "forces/fby-weight-lbs", "forces/fbz-weight-lbs", "inertia/mass-slugs", "position/epa-rad",
    "aero/qbar-psf", "aero/alpha-rad", "aero/beta-rad", "velocities/vt-fps", "velocities/mach",
    "velocities/p-aero-rad_sec", "velocities/q-aero-rad_sec", "velocities/r-aero-rad_sec", "atmosphere/rho-slugs_ft3",
    "position/h-sl-ft", "atmosphere/T-R", "atmosphere/P-psf", "atmosphere/a-fps",
    "forces/fbx-aero-lbs", "forces/fby-aero-lbs", "forces/fbz-aero-lbs",
    "moments/l-aero-lbsft", "moments/m-aero-lbsft", "moments/n-aero-lbsft",
    "forces/fbx-external-lbs", "forces/fby-external-lbs", "forces/fbz-external-lbs",
    "moments/l-external-lbsft", "moments/m-external-lbsft", "moments/n-external-lbsft",
    "position/lat-geod-deg", "position/geod-alt-ft", "attitude/phi-deg", "attitude/theta-deg", "attitude/psi-deg",
])
# A reading: PROPERTIES, then JSBSim's ECEF->body matrix row by row.  An
# array, not a dict a time: 301 dicts of a flight cost the child 7 ms to
# build and the parent 7 ms to stack again, their finite check 14 ms.
READ_COLUMNS = PROPERTIES + tuple(f"Tec2b-{i}{j}" for i in range(3) for j in range(3))
_TEC2B = slice(len(PROPERTIES), len(READ_COLUMNS))
_MUST_BE_FINITE = np.r_[0:6, _TEC2B]  # position, inertial velocity, attitude


class JSBSimError(RuntimeError):
    pass


def _read(fdm, row: np.ndarray) -> bool:
    """Fill `row` with the reading now (READ_COLUMNS); whether its position,
    velocity and attitude are finite: a flight stops at the first reading
    that is not, which the parent names (harness.engines.jsbsim)."""
    row[: len(PROPERTIES)] = [fdm[p] for p in PROPERTIES]
    row[_TEC2B] = np.asarray(fdm.get_propagate().get_Tec2b()).ravel()
    return bool(np.isfinite(row[_MUST_BE_FINITE]).all())


def _set_wind(fdm, case: Case) -> None:
    north, east, down = case.wind.ned_fps(fdm["position/geod-alt-ft"])
    fdm["atmosphere/wind-north-fps"] = north
    fdm["atmosphere/wind-east-fps"] = east
    fdm["atmosphere/wind-down-fps"] = down


def _set_inputs(fdm, case: Case, t_s: float) -> None:
    for s in case.inputs:
        fdm[s.property] = s.at(t_s)


def aircraft_root(case: Case, tmp: Path) -> Path:
    """The folder JSBSim loads aircraft/<vehicle>/ from: the case's own, or,
    when its [vehicle] changes the file, `tmp` with a copy of the aircraft
    folder whose <emptywt> is the case's (the one number the harness's
    reader replaces the same way: harness.vehicle.loader.load_vehicle)."""
    mass = case.vehicle_overrides.empty_mass_slug
    if mass is None:
        return case.root
    import shutil
    import xml.etree.ElementTree as ET

    folder = tmp / "aircraft" / case.vehicle
    shutil.copytree(case.root / "aircraft" / case.vehicle, folder)
    for shared in ("engine", "systems"):  # what an aircraft file may name beside aircraft/ (JSBSim's root folders)
        if (case.root / shared).is_dir():
            (tmp / shared).symlink_to(case.root / shared)
    tree = ET.parse(folder / f"{case.vehicle}.xml")
    weights = tree.getroot().findall("mass_balance/emptywt")
    if len(weights) != 1:  # the harness's reader refuses such a file before JSBSim flies it
        raise JSBSimError(f"aircraft/{case.vehicle}/{case.vehicle}.xml has {len(weights)} <mass_balance><emptywt>, not one")
    weights[0].attrib.clear()
    weights[0].set("unit", "LBS")
    weights[0].text = f" {empty_weight_lbs(mass)!r} "
    tree.write(folder / f"{case.vehicle}.xml", xml_declaration=True, encoding="utf-8")
    return tmp


def fly(case: Case, planet_xml: str, w_eb_rad_s) -> tuple[np.ndarray, dict]:
    """Fly the case in this process: (the readings at each output time up to
    the first that is not finite, a row each, info dict).  `w_eb_rad_s`:
    the initial body rates relative to ECEF (ic/p-rad_sec is
    Earth-relative)."""
    import jsbsim

    with tempfile.TemporaryDirectory() as tmp:
        fdm = jsbsim.FGFDMExec(str(aircraft_root(case, Path(tmp))), None)
        fdm.set_debug_level(0)
        planet_file = Path(tmp) / "planet.xml"
        planet_file.write_text(planet_xml)
        if not fdm.load_planet(str(planet_file), False):
            raise JSBSimError("JSBSim refused the case's planet")
        if not fdm.load_model(case.vehicle):
            raise JSBSimError(f"JSBSim could not load aircraft/{case.vehicle}/{case.vehicle}.xml")
    fdm["simulation/gravity-model"] = 0 if case.gravity == "point" else 1
    fdm.set_dt(case.dt_s)
    ini = case.initial
    fdm["ic/terrain-elevation-ft"] = 0.0
    fdm["ic/h-agl-ft"] = ini.alt_gd_ft  # before the latitude: docs/jsbsim.md
    fdm["ic/lat-geod-deg"] = ini.lat_gd_deg
    fdm["ic/long-gc-deg"] = ini.lon_deg
    fdm["ic/phi-deg"], fdm["ic/theta-deg"], fdm["ic/psi-true-deg"] = ini.roll_deg, ini.pitch_deg, ini.yaw_deg
    keys = ("ic/u-fps", "ic/v-fps", "ic/w-fps") if ini.velocity_frame == "body" else ("ic/vn-fps", "ic/ve-fps", "ic/vd-fps")
    for key, value in zip(keys, ini.velocity_fps):
        fdm[key] = value
    fdm["ic/p-rad_sec"], fdm["ic/q-rad_sec"], fdm["ic/r-rad_sec"] = (float(w) for w in w_eb_rad_s)
    wind0 = case.wind.ned_fps(ini.alt_gd_ft)
    fdm["atmosphere/wind-north-fps"], fdm["atmosphere/wind-east-fps"], fdm["atmosphere/wind-down-fps"] = wind0
    _set_inputs(fdm, case, 0.0)
    if not fdm.run_ic():
        raise JSBSimError("JSBSim's run_ic failed")
    for key, name in case.integrators.jsbsim.items():  # after run_ic, which resets them
        fdm[INTEGRATOR_PROPERTIES[key]] = JSBSIM_INTEGRATORS.index(name)
    info = {
        "mass_slug": fdm["inertia/mass-slugs"],
        "cg_in": [fdm["inertia/cg-x-in"], fdm["inertia/cg-y-in"], fdm["inertia/cg-z-in"]],
        "inertia_slug_ft2": np.asarray(fdm.get_mass_balance().get_J()).tolist(),
        "jsbsim_version": jsbsim.__version__,
        # JSBSim's own accelerations at t = 0 (FGAccelerations, run by run_ic):
        # what a [trim] is checked against (harness.trim.jsbsim_residuals)
        "accelerations": {
            "uvw_fps": [fdm["velocities/u-fps"], fdm["velocities/v-fps"], fdm["velocities/w-fps"]],
            "uvw_dot_fps2": [fdm["accelerations/udot-ft_sec2"], fdm["accelerations/vdot-ft_sec2"], fdm["accelerations/wdot-ft_sec2"]],
            "pqr_eb_rad_s": [fdm["velocities/p-rad_sec"], fdm["velocities/q-rad_sec"], fdm["velocities/r-rad_sec"]],
            "pqr_dot_ib_rad_s2": [fdm["accelerations/pidot-rad_sec2"], fdm["accelerations/qidot-rad_sec2"], fdm["accelerations/ridot-rad_sec2"]],
        },
    }
    every = case.steps_per_output
    times = case.output_times()
    readings = np.empty((len(times), len(READ_COLUMNS)))
    finite = _read(fdm, readings[0])
    read = 1
    seconds = cpu_seconds = 0.0
    # run_ic clears the wind: set it again; a steady wind then stays, a
    # sheared one follows the height before every step
    _set_wind(fdm, case)
    sheared = any(case.wind.shear_fps_per_ft)
    scheduled = bool(case.inputs)  # most cases have none: 30,000 empty calls cost 4 ms of a 70 ms flight (a sweep's profile)
    for k in range(len(times) - 1):
        if not finite:
            break
        t0, c0 = time.perf_counter(), time.thread_time()
        for j in range(every):
            if sheared:
                _set_wind(fdm, case)
            # run() advances the clock and propagates first, then computes the
            # forces at the new state and time (FGFDMExec::Run): the inputs set
            # now act at the end of this step, as FGScript's would
            if scheduled:
                _set_inputs(fdm, case, (k * every + j + 1) * case.dt_s)
            fdm.run()
        seconds += time.perf_counter() - t0
        cpu_seconds += time.thread_time() - c0
        finite = _read(fdm, readings[read])
        read += 1
    info["seconds"], info["cpu_seconds"] = seconds, cpu_seconds
    info["steps"] = every * (read - 1)
    return readings[:read], info


HEADER = struct.Struct("<Q")  # a frame: its length, then its bytes


def write_frame(stream, obj) -> None:
    data = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    stream.write(HEADER.pack(len(data)) + data)
    stream.flush()


def _read_exactly(stream, n: int) -> bytes | None:
    data = stream.read(n)
    return data if len(data) == n else None


def serve() -> int:
    """Fly every request on stdin until it closes.  Ctrl-C is the parent's
    to act on (it stops this process itself); JSBSim's notices, which it
    prints on file descriptor 1 from C++, go to stderr, and the replies
    to the stdout the parent reads."""
    die_with_parent()
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    replies = os.fdopen(os.dup(1), "wb")
    os.dup2(2, 1)
    requests = sys.stdin.buffer
    while True:
        header = _read_exactly(requests, HEADER.size)
        if header is None:
            return 0
        body = _read_exactly(requests, HEADER.unpack(header)[0])
        if body is None:  # the parent died mid-request
            return 1
        case, planet_xml, w_eb_rad_s = pickle.loads(body)
        try:
            reply = ("ok", *fly(case, planet_xml, w_eb_rad_s))
        except Exception as exc:  # the flight's, not the process's: the next request is flown
            reply = ("error", str(exc) if isinstance(exc, JSBSimError) else f"{type(exc).__name__}: {exc}")
        sys.stdout.flush()
        write_frame(replies, reply)


if __name__ == "__main__":
    sys.exit(serve())
