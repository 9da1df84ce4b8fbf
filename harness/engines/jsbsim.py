"""The JSBSim engine: JSBSim 1.3 (PyPI `jsbsim`) flies the case from the same
aircraft file, in a child process.

JSBSim can abort the interpreter on bad input (an uncaught C++ exception,
exit 134; docs/jsbsim.md), so the flight runs in `python -m
harness.engines.jsbsim`, which reads the pickled case on stdin, writes the
trajectory as parquet and one JSON line (timing, mass properties, the t = 0
loads) on stdout.  A crash becomes a JSBSimError naming the case and
JSBSim's last words; the caller goes on.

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

import json
import os
import pickle
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from xml.sax.saxutils import escape

import numpy as np

from harness.models import gravity, rotations
from harness.compare import trajectory
from harness.models.air_data import AirData
from harness.case import JSBSIM_INTEGRATORS, Case
from harness.childio import child_environment, die_with_parent, last_words, stdout_to_stderr
from harness.engines.common import initial_physical, require_finite

_TIMEOUT_S = 3600.0
INTEGRATOR_PROPERTIES = {
    "rate_rotational": "simulation/integrator/rate/rotational",
    "rate_translational": "simulation/integrator/rate/translational",
    "position_rotational": "simulation/integrator/position/rotational",
    "position_translational": "simulation/integrator/position/translational",
}


class JSBSimError(RuntimeError):
    pass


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


def _vector(fdm, pattern: str):
    return np.array([fdm[pattern.format(k)] for k in "xyz"])


def _air(fdm) -> AirData:
    return AirData(
        fdm["simulation/sim-time-sec"], fdm["aero/qbar-psf"], fdm["aero/alpha-rad"], fdm["aero/beta-rad"],
        fdm["velocities/vt-fps"], fdm["velocities/mach"], fdm["velocities/p-aero-rad_sec"], fdm["velocities/q-aero-rad_sec"],
        fdm["velocities/r-aero-rad_sec"], fdm["atmosphere/rho-slugs_ft3"], fdm["position/h-sl-ft"], fdm["atmosphere/T-R"],
        fdm["atmosphere/P-psf"], fdm["atmosphere/a-fps"],
    )


def _row(fdm, case: Case) -> dict:
    T_ecef2b = np.asarray(fdm.get_propagate().get_Tec2b())
    require_finite(fdm["simulation/sim-time-sec"], "JSBSim's ", position_ecef_ft=_vector(fdm, "position/ecef-{}-ft"),
                   velocity_eci_fps=_vector(fdm, "velocities/eci-{}-fps"), attitude_Tec2b=T_ecef2b)
    weight = _vector(fdm, "forces/fb{}-weight-lbs")
    row = trajectory.row(
        fdm["simulation/sim-time-sec"],
        _vector(fdm, "position/ecef-{}-ft"),
        _vector(fdm, "velocities/eci-{}-fps"),
        _vector(fdm, "velocities/ecef-{}-fps"),
        T_ecef2b,
        np.array([fdm["velocities/pi-rad_sec"], fdm["velocities/qi-rad_sec"], fdm["velocities/ri-rad_sec"]]),
        # weight = m T_ecef2b g_ecef.  Inverted, not transposed: JSBSim
        # renormalises its quaternion only once |q| drifts by 1e-10, so
        # Tec2b is |q|^2 times a rotation and T^T would scale g by |q|^4
        # (measured 1.3e-11 relative after 5 s of NESC case 9).
        np.linalg.solve(T_ecef2b, weight) / fdm["inertia/mass-slugs"],
        fdm["position/epa-rad"],
        _air(fdm),
        _vector(fdm, "forces/fb{}-aero-lbs"),
        np.array([fdm["moments/l-aero-lbsft"], fdm["moments/m-aero-lbsft"], fdm["moments/n-aero-lbsft"]]),
        case.planet,
        _vector(fdm, "forces/fb{}-external-lbs"),
        np.array([fdm["moments/l-external-lbsft"], fdm["moments/m-external-lbsft"], fdm["moments/n-external-lbsft"]]),
    )
    # JSBSim's own geodesy and Euler angles, not recomputed
    row.update(
        latitude_deg=fdm["position/lat-geod-deg"],
        altitudeMsl_ft=fdm["position/geod-alt-ft"],
        eulerAngle_deg_Roll=fdm["attitude/phi-deg"],
        eulerAngle_deg_Pitch=fdm["attitude/theta-deg"],
        eulerAngle_deg_Yaw=float(rotations.wrap_deg(fdm["attitude/psi-deg"])),  # JSBSim's is in [0, 360)
    )
    # (deep inside the Earth JSBSim's geodesy gives NaN from a finite state: it was written out as a flight)
    require_finite(fdm["simulation/sim-time-sec"], "JSBSim's ", geodetic_latitude_deg=row["latitude_deg"], geodetic_altitude_ft=row["altitudeMsl_ft"],
                   euler_angles_deg=[row["eulerAngle_deg_Roll"], row["eulerAngle_deg_Pitch"], row["eulerAngle_deg_Yaw"]])
    return row


def _set_wind(fdm, case: Case) -> None:
    north, east, down = case.wind.ned_fps(fdm["position/geod-alt-ft"])
    fdm["atmosphere/wind-north-fps"] = north
    fdm["atmosphere/wind-east-fps"] = east
    fdm["atmosphere/wind-down-fps"] = down


def _set_inputs(fdm, case: Case, t_s: float) -> None:
    for s in case.inputs:
        fdm[s.property] = s.at(t_s)


def fly(case: Case) -> tuple:
    """Fly the case in this process (the child's work): (trajectory rows,
    info dict)."""
    import jsbsim

    fdm = jsbsim.FGFDMExec(str(case.root), None)
    fdm.set_debug_level(0)
    with tempfile.TemporaryDirectory() as tmp:
        planet_file = Path(tmp) / "planet.xml"
        planet_file.write_text(planet_xml(case))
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
    start = initial_physical(case)
    w_eb = start["w_ib_b_rad_s"] - start["T_ecef2b"] @ np.array([0.0, 0.0, case.planet.rotation_rad_s])
    fdm["ic/p-rad_sec"], fdm["ic/q-rad_sec"], fdm["ic/r-rad_sec"] = (float(w) for w in w_eb)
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
    }
    rows = [_row(fdm, case)]
    every = case.steps_per_output
    times = case.output_times()
    seconds = 0.0
    # run_ic clears the wind: set it again; a steady wind then stays, a
    # sheared one follows the height before every step
    _set_wind(fdm, case)
    sheared = any(case.wind.shear_fps_per_ft)
    for k in range(len(times) - 1):
        t0 = time.perf_counter()
        for j in range(every):
            if sheared:
                _set_wind(fdm, case)
            # run() advances the clock and propagates first, then computes the
            # forces at the new state and time (FGFDMExec::Run): the inputs set
            # now act at the end of this step, as FGScript's would
            _set_inputs(fdm, case, (k * every + j + 1) * case.dt_s)
            fdm.run()
        seconds += time.perf_counter() - t0
        rows.append(_row(fdm, case))
    for row, t in zip(rows, times):
        # JSBSim's clock sums dt (30.00000000001368 s after 30,000 steps):
        # report the nominal output time, keep JSBSim's own beside it
        row["jsbsim_sim_time_s"] = row["time"]
        row["time"] = float(t)
    info["seconds"] = seconds
    info["steps"] = every * (len(rows) - 1)
    return rows, info


def run_jsbsim(case: Case, vehicle=None, timing=None, on_rows=None):
    """Fly the case with JSBSim in a child process; the trajectory as a
    DataFrame (columns of harness.compare.trajectory).  `vehicle` is unused (JSBSim
    reads the file itself); `timing`, if given, receives the cost; `on_rows`
    is unused too: the child's rows come back at its end, all at once."""
    import pandas as pd

    env = child_environment()
    env["PYTHONPATH"] = str(Path(__file__).resolve().parent.parent) + os.pathsep + env.get("PYTHONPATH", "")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "jsbsim.parquet"
        try:
            proc = subprocess.run(
                [sys.executable, "-m", "harness.engines.jsbsim", str(out)],
                input=pickle.dumps(case), capture_output=True, timeout=_TIMEOUT_S, env=env,
            )
        except subprocess.TimeoutExpired:
            raise JSBSimError(f"{case.name}: JSBSim did not finish within {_TIMEOUT_S:.0f} s") from None
        stdout, stderr = proc.stdout.decode(errors="replace"), proc.stderr.decode(errors="replace")
        if proc.returncode != 0:
            how = f"crashed (signal {-proc.returncode})" if proc.returncode < 0 else f"failed (exit {proc.returncode})"
            raise JSBSimError(f"{case.name}: JSBSim {how}: {last_words(stderr + stdout)}")
        frame = pd.read_parquet(out)
    info = json.loads(stdout.strip().splitlines()[-1])
    if timing is not None:
        timing.seconds += info["seconds"]
        timing.steps += info["steps"]
        timing.evaluations = info["steps"]
    frame.attrs["jsbsim"] = info
    return frame


def _child(out_path: str) -> int:
    die_with_parent()
    import pandas as pd

    case = pickle.loads(sys.stdin.buffer.read())
    with stdout_to_stderr():
        try:
            rows, info = fly(case)
        except JSBSimError as exc:
            print(f"{exc}", file=sys.stderr)
            return 1
        pd.DataFrame(rows).to_parquet(out_path, index=False)  # a file of the parent's, read after this process ends
    print(json.dumps(info))
    return 0


if __name__ == "__main__":
    sys.exit(_child(sys.argv[1]))
