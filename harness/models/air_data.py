"""The air data a vehicle's force model is given: the interface between
every engine and the vehicle.  Each engine computes these from its own
state each derivative evaluation; `AIR_PROPERTIES` names the JSBSim
property each field stands for, the one list of properties an engine
supplies to a vehicle file (harness.vehicle reads the rest from the file
or the case)."""

from __future__ import annotations

import math
from typing import Callable, NamedTuple


class AirData(NamedTuple):
    """What the vehicle's force model is given (JSBSim property names in
    brackets: `AIR_PROPERTIES`).  Equations of NASA/TP-2016-218956."""

    t_s: float  # [simulation/sim-time-sec]
    qbar_psf: float  # [aero/qbar-psf], eq. (23)
    alpha_rad: float  # [aero/alpha-rad], eq. (19)
    beta_rad: float  # [aero/beta-rad], eq. (199)
    vt_fps: float  # [velocities/vt-fps], eq. (18)
    mach: float  # [velocities/mach], eq. (22)
    p_aero_rad_s: float  # [velocities/p-aero-rad_sec]: body rate relative to the air mass
    q_aero_rad_s: float  # [velocities/q-aero-rad_sec]
    r_aero_rad_s: float  # [velocities/r-aero-rad_sec]
    rho_slug_ft3: float  # [atmosphere/rho-slugs_ft3]
    h_ft: float  # [position/h-sl-ft]: the TP's h of eq. (8)
    temperature_R: float  # [atmosphere/T-R]
    pressure_psf: float  # [atmosphere/P-psf]
    sound_fps: float  # [atmosphere/a-fps]
    # The attitude and place a closed-loop vehicle (a control law) reads, as
    # JSBSim's properties hold them: 3-2-1 Euler angles from the geodetic NED
    # frame to body, psi in [0, 2 pi); geodetic latitude, longitude in
    # (-pi, pi], geodetic height.  An engine computes them only for a
    # vehicle that reads them (ATTITUDE_PROPERTIES); NaN otherwise.
    phi_rad: float = math.nan  # [attitude/phi-rad]
    theta_rad: float = math.nan  # [attitude/theta-rad]
    psi_rad: float = math.nan  # [attitude/psi-rad]
    lat_gd_rad: float = math.nan  # [position/lat-geod-rad]
    lon_rad: float = math.nan  # [position/long-gc-rad]
    alt_gd_ft: float = math.nan  # [position/geod-alt-ft]: the height above the ellipsoid (h_ft is the TP's, along the radius)


# A force model: the air data -> (Fx, Fy, Fz lbf, L, M, N ft lbf), body
# axes, the moment about the CG.
ForceFunction = Callable[[AirData], tuple]

# The JSBSim property each AirData field stands for, in the order of the
# fields' getters below.
AIR_PROPERTIES = {
    "simulation/sim-time-sec": lambda a: a.t_s,
    "aero/qbar-psf": lambda a: a.qbar_psf,
    "aero/alpha-rad": lambda a: a.alpha_rad,
    "aero/beta-rad": lambda a: a.beta_rad,
    "velocities/vt-fps": lambda a: a.vt_fps,
    "velocities/mach": lambda a: a.mach,
    "velocities/p-aero-rad_sec": lambda a: a.p_aero_rad_s,
    "velocities/q-aero-rad_sec": lambda a: a.q_aero_rad_s,
    "velocities/r-aero-rad_sec": lambda a: a.r_aero_rad_s,
    "atmosphere/rho-slugs_ft3": lambda a: a.rho_slug_ft3,
    "atmosphere/T-R": lambda a: a.temperature_R,
    "atmosphere/P-psf": lambda a: a.pressure_psf,
    "atmosphere/a-fps": lambda a: a.sound_fps,
    "position/h-sl-ft": lambda a: a.h_ft,
    "attitude/phi-rad": lambda a: a.phi_rad,
    "attitude/theta-rad": lambda a: a.theta_rad,
    "attitude/psi-rad": lambda a: a.psi_rad,
    "position/lat-geod-rad": lambda a: a.lat_gd_rad,
    "position/long-gc-rad": lambda a: a.lon_rad,
    "position/geod-alt-ft": lambda a: a.alt_gd_ft,
}
N_AIR = len(AirData._fields)  # the fields an engine's compiled air data carry
N_AIR_PLAIN = N_AIR - 6  # without the attitude and place, the last six (what a vehicle that does not read them is given)
ATTITUDE_PROPERTIES = ("attitude/phi-rad", "attitude/theta-rad", "attitude/psi-rad", "position/lat-geod-rad", "position/long-gc-rad",
                       "position/geod-alt-ft")


def reads_attitude(input_properties) -> bool:
    """Whether a vehicle reading these properties needs the attitude fields."""
    return any(p in ATTITUDE_PROPERTIES for p in input_properties)
