"""The trajectory contract: one row per output time, the same columns from
every engine, named as in the NESC / AIAA S-119 data wherever a name exists.

Each engine supplies the physical state in common frames (`rows`); the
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
import pandas as pd

from harness.models import entry, geodesy, rotations
from harness.models.ground_track import downrange_crossrange
from harness.models.planet import Planet
from harness.models.units import DEG_PER_RAD, JSBSIM_LBS_PER_SLUG


def rows(
    t_s,
    r_ecef_ft,
    v_eci_fps,
    v_ecef_rel_fps,
    T_ecef2b,
    w_ib_b_rad_s,
    g_ecef_ftps2,
    earth_angle_rad,
    air: dict,
    aero_force_body_lbf,
    aero_moment_body_ftlbf,
    planet: Planet,
    external_force_body_lbf,
    external_moment_body_ftlbf,
) -> dict:
    """The columns of n output times from an engine's physical states,
    stacked along a first axis of n: ECEF position, inertial velocity (ECI
    axes), Earth-relative velocity (ECEF axes), ECEF->body matrices (None
    for a point mass with no attitude), inertial body rates, gravitation
    (ECEF), the Earth rotation angle, the air data (`air`: the fields of
    harness.models.air_data.AirData as arrays of n), the aerodynamic force
    and moment and the external (<external_reactions>) force and moment.
    All at once: a row at a time cost 0.45 ms, three times the flight of a
    sweep's run."""
    t = np.asarray(t_s, dtype=float)
    n = len(t)
    r_ecef = np.asarray(r_ecef_ft, dtype=float).reshape(n, 3)
    r_ft, lat_gc, lon = geodesy.geocentric(r_ecef)
    lat_gd, alt_gd, _ = geodesy.tp_geodetic(r_ft, lat_gc, planet)
    lat_gd, alt_gd = np.atleast_1d(lat_gd), np.atleast_1d(alt_gd)
    T_ecef2ned = rotations.T_ecef2ned(lat_gd, lon)
    T_ecef2lv = rotations.T_ecef2lv(lat_gc, lon)
    if T_ecef2b is None:  # a point mass with no prescribed attitude
        q_ecef2b = np.full((n, 4), np.nan)
        phi = theta = psi = phi_lv = theta_lv = psi_lv = np.full(n, np.nan)
    else:
        T_ecef2b = np.asarray(T_ecef2b, dtype=float).reshape(n, 3, 3)
        q_ecef2b = rotations.quat_from_dcm(T_ecef2b)
        q_ecef2b = q_ecef2b / _norm(q_ecef2b)[:, None]  # JSBSim's Tec2b is |q|^2 times a rotation
        phi, theta, psi = rotations.euler_from_quat(rotations.quat_from_dcm(T_ecef2b @ np.swapaxes(T_ecef2ned, -1, -2)))
        phi_lv, theta_lv, psi_lv = rotations.euler_from_quat(rotations.quat_from_dcm(T_ecef2b @ np.swapaxes(T_ecef2lv, -1, -2)))
    r_eci = _matvec(np.swapaxes(rotations.T_eci2ecef(np.asarray(earth_angle_rad, dtype=float).reshape(n)), -1, -2), r_ecef)
    v_ned = _matvec(T_ecef2ned, np.asarray(v_ecef_rel_fps, dtype=float).reshape(n, 3))
    g = np.asarray(g_ecef_ftps2, dtype=float).reshape(n, 3)
    w = np.asarray(w_ib_b_rad_s, dtype=float).reshape(n, 3) * DEG_PER_RAD
    out = {"time": t}
    out.update(zip(("gePosition_ft_X", "gePosition_ft_Y", "gePosition_ft_Z"), r_ecef.T))
    out.update(zip(("eiPosition_ft_X", "eiPosition_ft_Y", "eiPosition_ft_Z"), r_eci.T))
    out.update(zip(("eiVelocity_ft_s_X", "eiVelocity_ft_s_Y", "eiVelocity_ft_s_Z"), np.asarray(v_eci_fps, dtype=float).reshape(n, 3).T))
    out.update(zip(("feVelocity_ft_s_X", "feVelocity_ft_s_Y", "feVelocity_ft_s_Z"), v_ned.T))
    out.update(
        altitudeMsl_ft=alt_gd,
        latitude_deg=lat_gd * DEG_PER_RAD,
        longitude_deg=lon * DEG_PER_RAD,
        latitudeGeocentric_deg=lat_gc * DEG_PER_RAD,
        radius_ft=r_ft,
        altitudeRadial_ft=geodesy.geocentric_altitude(r_ft, lat_gc, planet),
        localGravity_ft_s2=_norm(g),
    )
    out.update(zip(("gravityEcef_ft_s2_X", "gravityEcef_ft_s2_Y", "gravityEcef_ft_s2_Z"), g.T))
    out.update(
        eulerAngle_deg_Yaw=rotations.wrap_deg(psi * DEG_PER_RAD),
        eulerAngle_deg_Pitch=theta * DEG_PER_RAD,
        eulerAngle_deg_Roll=phi * DEG_PER_RAD,
        eulerAngleLv_deg_Yaw=rotations.wrap_deg(psi_lv * DEG_PER_RAD),
        eulerAngleLv_deg_Pitch=theta_lv * DEG_PER_RAD,
        eulerAngleLv_deg_Roll=phi_lv * DEG_PER_RAD,
    )
    out.update(zip(("quatEcefToBody_0", "quatEcefToBody_1", "quatEcefToBody_2", "quatEcefToBody_3"), q_ecef2b.T))
    out.update(zip(("bodyAngularRateWrtEi_deg_s_Roll", "bodyAngularRateWrtEi_deg_s_Pitch", "bodyAngularRateWrtEi_deg_s_Yaw"), w.T))
    a = {k: np.asarray(v, dtype=float).reshape(n) for k, v in air.items()}
    out.update(
        airDensity_slug_ft3=a["rho_slug_ft3"],
        speedOfSound_ft_s=a["sound_fps"],
        ambientPressure_lbf_ft2=a["pressure_psf"],
        ambientTemperature_dgR=a["temperature_R"],
        trueAirspeed_ft_s=a["vt_fps"],
        mach=a["mach"],
        dynamicPressure_lbf_ft2=a["qbar_psf"],
        alpha_deg=a["alpha_rad"] * DEG_PER_RAD,
        beta_deg=a["beta_rad"] * DEG_PER_RAD,
    )
    for names, value in ((("aero_bodyForce_lbf_X", "aero_bodyForce_lbf_Y", "aero_bodyForce_lbf_Z"), aero_force_body_lbf),
                         (("aero_bodyMoment_ftlbf_L", "aero_bodyMoment_ftlbf_M", "aero_bodyMoment_ftlbf_N"), aero_moment_body_ftlbf),
                         (("external_bodyForce_lbf_X", "external_bodyForce_lbf_Y", "external_bodyForce_lbf_Z"), external_force_body_lbf),
                         (("external_bodyMoment_ftlbf_L", "external_bodyMoment_ftlbf_M", "external_bodyMoment_ftlbf_N"), external_moment_body_ftlbf)):
        out.update(zip(names, np.asarray(value, dtype=float).reshape(n, 3).T))
    return {k: np.ascontiguousarray(v, dtype=float) for k, v in out.items()}


def _matvec(T, v):
    """T @ v for stacks of 3x3 matrices and 3-vectors."""
    return np.matmul(T, v[..., None])[..., 0]


def _norm(v):
    """|v| of each row of a stack, summed as np.linalg.norm sums one vector
    (BLAS; a plain sum differs in the last bit in one case of 10)."""
    return np.sqrt(np.matmul(v[..., None, :], v[..., :, None])[..., 0, 0])


def column_arrays(frame: pd.DataFrame) -> dict[str, np.ndarray]:
    """Every column of `frame` by name, as numpy arrays read at once.
    pandas 3 (its column labels Arrow strings) takes 40 us to hand out one
    column and 0.8 ms a list of three: a sweep run's comparison read 150
    of them, 15 ms.  The arrays are views of one copy of the frame."""
    names, values = frame.columns.tolist(), frame.to_numpy()
    if values.dtype.kind != "f":  # a column that is not float: each as it is
        return {name: frame[name].to_numpy() for name in names}
    return dict(zip(names, values.T))


def ground_ranges(frame, start, radius_ft: float):
    """(downrange_ft, crossrange_ft) of every row of `frame` from the first
    row of `start` (each a DataFrame or column_arrays): its point and its
    Earth-relative azimuth (north when it has no horizontal velocity).
    Seed 001, harness.models.ground_track."""
    def first(name):
        return np.asarray(start[name])[0]

    lat0, lon0 = np.radians(first("latitudeGeocentric_deg")), np.radians(first("longitude_deg"))
    azimuth0 = np.arctan2(first("feVelocity_ft_s_Y"), first("feVelocity_ft_s_X"))
    lat = np.radians(np.asarray(frame["latitudeGeocentric_deg"]))
    return downrange_crossrange(lat0, lon0, azimuth0, lat, np.radians(np.asarray(frame["longitude_deg"])), radius_ft)


def with_entry_columns(frame, case, mass_slug: float):
    """`frame` with the entry columns of the module docstring added (a new
    frame, made in one step: a column at a time into a copy cost a sweep's
    run 9 ms)."""
    c = column_arrays(frame)
    force = np.stack([c[f"aero_bodyForce_lbf_{a}"] + c[f"external_bodyForce_lbf_{a}"] for a in "XYZ"], axis=-1)
    new = dict(zip(("loadFactor_total", "loadFactor_axial", "loadFactor_normal"), entry.load_factors_body(force, mass_slug * JSBSIM_LBS_PER_SLUG)))
    new["downrange_ft"], new["crossrange_ft"] = ground_ranges(c, c, case.planet.semimajor_ft)
    if case.entry is not None:
        new["heatRateChapman_BTU_ft2_s"] = entry.chapman_heat_rate(
            c["trueAirspeed_ft_s"], c["airDensity_slug_ft3"], case.entry.nose_radius_ft,
            case.entry.rho0_slug_ft3, case.planet.gm_ft3_s2, case.planet.semimajor_ft)
    out = pd.concat([frame, pd.DataFrame(new, index=frame.index)], axis=1)
    out.attrs = frame.attrs
    return out
