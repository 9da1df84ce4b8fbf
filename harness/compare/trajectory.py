"""The trajectory contract: one row per output time, the same columns from
every engine, named as in the NESC / AIAA S-119 data wherever a name exists.

Each engine supplies the physical state in common frames (`row`); the
derived columns (geodetic position, Euler angles, quaternions) are computed
here, once, for all engines.

Columns (unit in the name; frames stated):
  time                                  s
  gePosition_ft_X/Y/Z                   ECEF position
  eiPosition_ft_X/Y/Z                   ECI position (ECI = ECEF at t = 0)
  eiVelocity_ft_s_X/Y/Z                 inertial velocity, ECI axes
  feVelocity_ft_s_X/Y/Z                 velocity relative to the Earth, geodetic NED axes
  altitudeMsl_ft                        height above the ellipsoid along its normal (geodetic)
  latitude_deg                          geodetic latitude
  longitude_deg                         longitude, east positive, (-180, 180]
  latitudeGeocentric_deg                geocentric latitude
  radius_ft                             distance from the centre of the Earth
  altitudeRadial_ft                     radius - ellipsoid radius at the geocentric latitude
                                        (TP eq. (8) h, JSBSim h-sl-ft; drives the atmosphere)
  localGravity_ft_s2                    magnitude of the gravitation (no centrifugal term)
  gravityEcef_ft_s2_X/Y/Z               gravitation vector, ECEF axes
  eulerAngle_deg_Yaw/Pitch/Roll         3-2-1 body attitude relative to geodetic NED; yaw and roll in (-180, 180]
  eulerAngleLv_deg_Yaw/Pitch/Roll       the same relative to the geocentric lv-frame (the TP's)
  quatEcefToBody_0/1/2/3                q_ecef2b, scalar first, q0 >= 0
  bodyAngularRateWrtEi_deg_s_Roll/Pitch/Yaw   body rates relative to ECI, body axes
  airDensity_slug_ft3, speedOfSound_ft_s, ambientPressure_lbf_ft2, ambientTemperature_dgR
  trueAirspeed_ft_s, mach, dynamicPressure_lbf_ft2, alpha_deg, beta_deg
  aero_bodyForce_lbf_X/Y/Z              aerodynamic force, body axes
  aero_bodyMoment_ftlbf_L/M/N           aerodynamic moment about the CG, body axes
  external_bodyForce_lbf_X/Y/Z          force of the file's <external_reactions>, body axes
  external_bodyMoment_ftlbf_L/M/N       their moment about the CG, body axes
An engine may add columns of its own with a prefix.  The AFRC engine adds
  tp_t, tp_p, tp_q, tp_r, tp_RUh, tp_psih, tp_Wh, tp_e0..tp_e3, tp_dR,
  tp_lambda, tp_theta                   its states, units of harness.afrc.state
  tp_hdot_ft_s                          rate of the radial height h (TP eqs. (182), (184))
  tp_phidot/thetadot/psidot_rad_s       Euler-angle rates relative to the lv-frame (eqs. (179)-(181))
The JSBSim engine adds jsbsim_sim_time_s, JSBSim's own clock (it sums dt;
`time` is the nominal output time).

Every engine's trajectory then gains the entry columns (`with_entry_columns`):
  loadFactor_total, loadFactor_axial, loadFactor_normal
                                        seed 001 "Load Factors" from the aerodynamic plus
                                        external force: |F|/W, -F_x/W (aft), -F_z/W (up),
                                        W = m g0 (g0 = 32.174049 ft/s^2, JSBSim's)
  downrange_ft, crossrange_ft           seed 001 (harness.models.ground_track) from the trajectory's
                                        own start point and start azimuth, r_e = semimajor
                                        axis; crossrange positive left
  heatRateChapman_BTU_ft2_s             seed 001 Chapman stagnation-point heat rate at the
                                        true airspeed, when the case has an [entry] table
A point-mass engine with no prescribed attitude writes NaN for the attitude
columns and the body rates; one with a prescribed attitude ([point_mass])
writes that attitude and NaN body rates.
"""

from __future__ import annotations


import numpy as np

from harness.models import entry, geodesy, rotations
from harness.models.ground_track import downrange_crossrange
from harness.models.planet import Planet
from harness.models.units import DEG_PER_RAD, JSBSIM_LBS_PER_SLUG


def row(
    t_s: float,
    r_ecef_ft,
    v_eci_fps,
    v_ecef_rel_fps,
    T_ecef2b,
    w_ib_b_rad_s,
    g_ecef_ftps2,
    earth_angle_rad: float,
    air,
    aero_force_body_lbf,
    aero_moment_body_ftlbf,
    planet: Planet,
    external_force_body_lbf=(0.0, 0.0, 0.0),
    external_moment_body_ftlbf=(0.0, 0.0, 0.0),
) -> dict:
    """The columns of one output time from an engine's physical state:
    ECEF position, inertial velocity (ECI axes), Earth-relative velocity
    (ECEF axes), ECEF->body matrix, inertial body rates, gravitation (ECEF),
    the Earth rotation angle, the air data (harness.afrc.derivc.AirData), the
    aerodynamic force and moment and the external (<external_reactions>)
    force and moment."""
    r_ecef = np.asarray(r_ecef_ft, dtype=float)
    r_ft, lat_gc, lon = (float(v) for v in geodesy.geocentric(r_ecef))
    lat_gd, alt_gd, _ = geodesy.tp_geodetic_scalar(r_ft, lat_gc, planet.semimajor_ft, planet.semiminor_ft)
    T_ecef2ned = rotations.T_ecef2ned(lat_gd, lon)
    T_ecef2lv = rotations.T_ecef2lv(lat_gc, lon)
    if T_ecef2b is None:  # a point mass with no prescribed attitude
        q_ecef2b = np.full(4, np.nan)
        phi = theta = psi = phi_lv = theta_lv = psi_lv = np.nan
    else:
        T_ecef2b = np.asarray(T_ecef2b, dtype=float)
        q_ecef2b = rotations.quat_from_dcm(T_ecef2b)
        q_ecef2b = q_ecef2b / np.linalg.norm(q_ecef2b)  # JSBSim's Tec2b is |q|^2 times a rotation
        phi, theta, psi = rotations.euler_from_quat(rotations.quat_from_dcm(T_ecef2b @ T_ecef2ned.T))
        phi_lv, theta_lv, psi_lv = rotations.euler_from_quat(rotations.quat_from_dcm(T_ecef2b @ T_ecef2lv.T))
    r_eci = rotations.T_eci2ecef(earth_angle_rad).T @ r_ecef
    v_ned = T_ecef2ned @ np.asarray(v_ecef_rel_fps, dtype=float)
    g = np.asarray(g_ecef_ftps2, dtype=float)
    w = np.asarray(w_ib_b_rad_s, dtype=float) * DEG_PER_RAD
    out = {"time": t_s}
    out.update(zip(("gePosition_ft_X", "gePosition_ft_Y", "gePosition_ft_Z"), r_ecef))
    out.update(zip(("eiPosition_ft_X", "eiPosition_ft_Y", "eiPosition_ft_Z"), r_eci))
    out.update(zip(("eiVelocity_ft_s_X", "eiVelocity_ft_s_Y", "eiVelocity_ft_s_Z"), np.asarray(v_eci_fps, dtype=float)))
    out.update(zip(("feVelocity_ft_s_X", "feVelocity_ft_s_Y", "feVelocity_ft_s_Z"), v_ned))
    out.update(
        altitudeMsl_ft=alt_gd,
        latitude_deg=lat_gd * DEG_PER_RAD,
        longitude_deg=lon * DEG_PER_RAD,
        latitudeGeocentric_deg=lat_gc * DEG_PER_RAD,
        radius_ft=r_ft,
        altitudeRadial_ft=float(geodesy.geocentric_altitude(r_ft, lat_gc, planet)),
        localGravity_ft_s2=float(np.linalg.norm(g)),
    )
    out.update(zip(("gravityEcef_ft_s2_X", "gravityEcef_ft_s2_Y", "gravityEcef_ft_s2_Z"), g))
    out.update(
        eulerAngle_deg_Yaw=float(rotations.wrap_deg(psi * DEG_PER_RAD)),
        eulerAngle_deg_Pitch=theta * DEG_PER_RAD,
        eulerAngle_deg_Roll=phi * DEG_PER_RAD,
        eulerAngleLv_deg_Yaw=float(rotations.wrap_deg(psi_lv * DEG_PER_RAD)),
        eulerAngleLv_deg_Pitch=theta_lv * DEG_PER_RAD,
        eulerAngleLv_deg_Roll=phi_lv * DEG_PER_RAD,
    )
    out.update(zip(("quatEcefToBody_0", "quatEcefToBody_1", "quatEcefToBody_2", "quatEcefToBody_3"), q_ecef2b))
    out.update(zip(("bodyAngularRateWrtEi_deg_s_Roll", "bodyAngularRateWrtEi_deg_s_Pitch", "bodyAngularRateWrtEi_deg_s_Yaw"), w))
    out.update(
        airDensity_slug_ft3=air.rho_slug_ft3,
        speedOfSound_ft_s=air.sound_fps,
        ambientPressure_lbf_ft2=air.pressure_psf,
        ambientTemperature_dgR=air.temperature_R,
        trueAirspeed_ft_s=air.vt_fps,
        mach=air.mach,
        dynamicPressure_lbf_ft2=air.qbar_psf,
        alpha_deg=air.alpha_rad * DEG_PER_RAD,
        beta_deg=air.beta_rad * DEG_PER_RAD,
    )
    out.update(zip(("aero_bodyForce_lbf_X", "aero_bodyForce_lbf_Y", "aero_bodyForce_lbf_Z"), aero_force_body_lbf))
    out.update(zip(("aero_bodyMoment_ftlbf_L", "aero_bodyMoment_ftlbf_M", "aero_bodyMoment_ftlbf_N"), aero_moment_body_ftlbf))
    out.update(zip(("external_bodyForce_lbf_X", "external_bodyForce_lbf_Y", "external_bodyForce_lbf_Z"), external_force_body_lbf))
    out.update(zip(("external_bodyMoment_ftlbf_L", "external_bodyMoment_ftlbf_M", "external_bodyMoment_ftlbf_N"), external_moment_body_ftlbf))
    return {k: float(v) for k, v in out.items()}


def ground_ranges(frame, start, radius_ft: float):
    """(downrange_ft, crossrange_ft) of every row of `frame` from the first
    row of `start`: its point and its Earth-relative azimuth (north when it
    has no horizontal velocity).  Seed 001, harness.models.ground_track."""
    lat0 = np.radians(start["latitudeGeocentric_deg"].iloc[0])
    lon0 = np.radians(start["longitude_deg"].iloc[0])
    azimuth0 = np.arctan2(start["feVelocity_ft_s_Y"].iloc[0], start["feVelocity_ft_s_X"].iloc[0])
    lat = np.radians(frame["latitudeGeocentric_deg"].to_numpy())
    return downrange_crossrange(lat0, lon0, azimuth0, lat, np.radians(frame["longitude_deg"].to_numpy()), radius_ft)


def with_entry_columns(frame, case, mass_slug: float):
    """`frame` with the entry columns of the module docstring added."""
    frame = frame.copy()
    force = np.stack([frame[f"aero_bodyForce_lbf_{a}"].to_numpy() + frame[f"external_bodyForce_lbf_{a}"].to_numpy() for a in "XYZ"], axis=-1)
    total, axial, normal = entry.load_factors_body(force, mass_slug * JSBSIM_LBS_PER_SLUG)
    frame["loadFactor_total"], frame["loadFactor_axial"], frame["loadFactor_normal"] = total, axial, normal
    frame["downrange_ft"], frame["crossrange_ft"] = ground_ranges(frame, frame, case.planet.semimajor_ft)
    if case.entry is not None:
        frame["heatRateChapman_BTU_ft2_s"] = entry.chapman_heat_rate(
            frame["trueAirspeed_ft_s"].to_numpy(), frame["airDensity_slug_ft3"].to_numpy(), case.entry.nose_radius_ft,
            case.entry.rho0_slug_ft3, case.planet.gm_ft3_s2, case.planet.semimajor_ft)
    return frame
