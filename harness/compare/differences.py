"""How and why two trajectories differ: pure pandas / numpy, knows nothing
of Rerun or files.

`trajectory_differences(a, b, planet)` -- a - b at their common output times
(one DataFrame per engine pair, "time" plus):
  position_ecef_ft_X/Y/Z     ECEF position difference, ft
  position_error_ft          its magnitude
  position_radial_ft         along b's radius (up)
  position_along_ft          along-track: in b's orbit plane, perpendicular to the radius,
                             toward b's inertial velocity (north if it has none)
  position_cross_ft          cross-track: along r_b x v_b (inertial)
  downrange_ft, crossrange_ft  difference of the two ground tracks' downrange and
                             crossrange from b's start point and start azimuth
                             (seed 001, harness.models.ground_track; crossrange + left)
  latitude_deg, latitude_ft  geodetic latitude difference, and as feet on the ground (x a)
  longitude_deg, longitude_ft  wrapped to (-180, 180]; feet on the ground (x a cos lat)
  altitude_ft                height above the ellipsoid
  velocity_ned_fps_N/E/D     Earth-relative velocity, geodetic NED
  attitude_error_rad         angle of the rotation between the two ECEF->body
                             attitudes (sign-invariant, stable to 1e-16 rad)
  euler_deg_Roll/Pitch/Yaw   Euler angle differences wrapped to (-180, 180]
  rates_deg_s_Roll/Pitch/Yaw inertial body rates
  gravity_ecef_ftps2_X/Y/Z   gravitation vector as each engine computed it
  gravity_magnitude_ftps2    |g_a| - |g_b|
  density_slug_ft3, mach, dynamic_pressure_psf   air data
A quantity whose columns a trajectory has not got (a recorded engine's
file holds only what it logged) is left out of the frame: "n/a".

`model_differences(trajectory, planet)` -- same-point model differences,
which separate model disagreement from trajectory divergence: at every
output time of ONE trajectory, at its own ECEF position ("time" plus):
  gravity/<m>_ecef_ftps2_X/Y/Z   gravitation of model m in {J8, J4, J2, jsbsim, point}
  gravity/<m1>-<m2>_ftps2        |g_m1 - g_m2| for J8-J4, J4-J2, J8-J2, J2-jsbsim, J2-point
  gravity/engine-<m>_ftps2       |g_engine - g_m|: which model the engine flies
  geodesy/<method>_lat_error_rad, geodesy/<method>_alt_error_ft
                                 method in {tp, fukushima, series} minus the oracle
                                 (harness.models.geodesy "bisection")
  frames/ned_to_lv_deg           rotation from geodetic NED to the geocentric lv-frame
                                 about east: lat_gd - lat_gc
  frames/euler_ned_deg_Roll/Pitch/Yaw, frames/euler_lv_deg_Roll/Pitch/Yaw
                                 the engine's attitude relative to each frame

`metrics(frame)` -- per column: max |value|, the time of the max, the final
value and the RMS.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from harness.models import geodesy, gravity, rotations
from harness.compare.quantities import DIFFERENCE_QUANTITIES
from harness.compare.trajectory import column_arrays, ground_ranges
from harness.models.planet import Planet
from harness.models.rotations import wrap_deg

GRAVITY_MODELS = ("J8", "J4", "J2", "jsbsim", "point")
GRAVITY_PAIRS = (("J8", "J4"), ("J4", "J2"), ("J8", "J2"), ("J2", "jsbsim"), ("J2", "point"))
GEODESY_METHODS = ("tp", "fukushima", "series")
_XYZ = ("X", "Y", "Z")
_RPY = ("Roll", "Pitch", "Yaw")
_TIME_TOL_S = 1e-9


def _cols(columns, prefix, axes):
    """(n, len(axes)) of the columns prefix + axis (`columns`: column_arrays),
    in column order in memory, as pandas hands out a frame's columns:
    np.einsum sums the products of a row in another order otherwise (1 ulp)."""
    return np.stack([columns[f"{prefix}{a}"] for a in axes]).astype(float, copy=False).T


def common_times(a: pd.DataFrame, b: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The rows of a and b at the output times they share (within 1e-9 s)."""
    ta, tb = a["time"].to_numpy(), b["time"].to_numpy()
    if len(ta) == len(tb) and np.all(np.abs(ta - tb) <= _TIME_TOL_S):  # two flights of one case: no copies (a sweep's run copied 0.5 MB)
        return a, b
    j = np.searchsorted(tb, ta)
    j = np.clip(j, 0, len(tb) - 1)
    best = np.where((j > 0) & (np.abs(tb[j - 1] - ta) < np.abs(tb[j] - ta)), j - 1, j)
    keep = np.abs(tb[best] - ta) <= _TIME_TOL_S
    if not keep.any():
        raise ValueError("the two trajectories share no output time")
    return a[keep].reset_index(drop=True), b.iloc[best[keep]].reset_index(drop=True)


def _inertial_velocity_ecef(c, planet: Planet) -> np.ndarray:
    """Inertial velocity in ECEF axes: the Earth-relative NED velocity
    rotated to ECEF, plus omega x r (`c`: a trajectory's column_arrays)."""
    lat = np.radians(c["latitude_deg"])
    lon = np.radians(c["longitude_deg"])
    v_ned = _cols(c, "feVelocity_ft_s_", _XYZ)
    v_ecef = np.einsum("nji,nj->ni", rotations.T_ecef2ned(lat, lon), v_ned)
    r = _cols(c, "gePosition_ft_", _XYZ)
    return v_ecef + np.cross([0.0, 0.0, planet.rotation_rad_s], r)


def _has(frames, *columns) -> bool:
    return all(c in f for f in frames for c in columns)


def trajectory_differences(a: pd.DataFrame, b: pd.DataFrame, planet: Planet) -> pd.DataFrame:
    """a - b at their common output times (columns: the module docstring).
    A quantity either trajectory has not got the columns for (a recorded
    engine's file, harness.engines.recorded) is left out, not NaN."""
    a, b = (column_arrays(f) for f in common_times(a, b))
    both = (a, b)
    out = {"time": b["time"]}
    position = _has(both, *(f"gePosition_ft_{k}" for k in _XYZ))
    if position:
        ra, rb = _cols(a, "gePosition_ft_", _XYZ), _cols(b, "gePosition_ft_", _XYZ)
        d = ra - rb
        for k, axis in enumerate(_XYZ):
            out[f"position_ecef_ft_{axis}"] = d[:, k]
        out["position_error_ft"] = np.linalg.norm(d, axis=1)
        radial = rb / np.linalg.norm(rb, axis=1, keepdims=True)
        out["position_radial_ft"] = np.einsum("ni,ni->n", d, radial)
    track = ("latitudeGeocentric_deg", "longitude_deg", "latitude_deg", *(f"feVelocity_ft_s_{k}" for k in _XYZ))
    if position and _has((b,), *track):
        # along-track is the direction of b's inertial velocity off the radius;
        # with none (a vertical drop on a non-rotating planet), local north
        lat = np.radians(b["latitudeGeocentric_deg"])
        lon = np.radians(b["longitude_deg"])
        north = np.stack([-np.sin(lat) * np.cos(lon), -np.sin(lat) * np.sin(lon), np.cos(lat)], axis=1)
        cross = np.cross(rb, _inertial_velocity_ecef(b, planet))
        norm = np.linalg.norm(cross, axis=1, keepdims=True)
        cross = np.where(norm > 0.0, cross / np.where(norm > 0.0, norm, 1.0), np.cross(radial, north))
        along = np.cross(cross, radial)
        out["position_along_ft"] = np.einsum("ni,ni->n", d, along)
        out["position_cross_ft"] = np.einsum("ni,ni->n", d, cross)
    if _has(both, "latitudeGeocentric_deg", "longitude_deg") and _has((b,), "feVelocity_ft_s_X", "feVelocity_ft_s_Y"):
        # ground tracks from b's start point and start azimuth (Earth-relative;
        # north when b starts with no horizontal velocity)
        down_a, cross_a = ground_ranges(a, b, planet.semimajor_ft)
        down_b, cross_b = ground_ranges(b, b, planet.semimajor_ft)
        out["downrange_ft"] = down_a - down_b
        out["crossrange_ft"] = cross_a - cross_b
    if _has(both, "latitude_deg"):
        dlat = a["latitude_deg"] - b["latitude_deg"]
        out["latitude_deg"] = dlat
        out["latitude_ft"] = np.radians(dlat) * planet.semimajor_ft
    if _has(both, "longitude_deg", "latitude_deg"):
        dlon = wrap_deg(a["longitude_deg"] - b["longitude_deg"])
        out["longitude_deg"] = dlon
        out["longitude_ft"] = np.radians(dlon) * planet.semimajor_ft * np.cos(np.radians(b["latitude_deg"]))
    if _has(both, "altitudeMsl_ft"):
        out["altitude_ft"] = a["altitudeMsl_ft"] - b["altitudeMsl_ft"]
    if _has(both, *(f"feVelocity_ft_s_{k}" for k in _XYZ)):
        dv = _cols(a, "feVelocity_ft_s_", _XYZ) - _cols(b, "feVelocity_ft_s_", _XYZ)
        for k, axis in enumerate("NED"):
            out[f"velocity_ned_fps_{axis}"] = dv[:, k]
    if _has(both, *(f"quatEcefToBody_{k}" for k in "0123")):
        qa, qb = _cols(a, "quatEcefToBody_", "0123"), _cols(b, "quatEcefToBody_", "0123")
        out["attitude_error_rad"] = rotations.attitude_error_rad(qa, qb)
    for axis in _RPY:
        if _has(both, f"eulerAngle_deg_{axis}"):
            out[f"euler_deg_{axis}"] = wrap_deg(a[f"eulerAngle_deg_{axis}"] - b[f"eulerAngle_deg_{axis}"])
    for axis in _RPY:
        if _has(both, f"bodyAngularRateWrtEi_deg_s_{axis}"):
            out[f"rates_deg_s_{axis}"] = a[f"bodyAngularRateWrtEi_deg_s_{axis}"] - b[f"bodyAngularRateWrtEi_deg_s_{axis}"]
    if _has(both, *(f"gravityEcef_ft_s2_{k}" for k in _XYZ)):
        ga, gb = _cols(a, "gravityEcef_ft_s2_", _XYZ), _cols(b, "gravityEcef_ft_s2_", _XYZ)
        for k, axis in enumerate(_XYZ):
            out[f"gravity_ecef_ftps2_{axis}"] = ga[:, k] - gb[:, k]
        out["gravity_magnitude_ftps2"] = np.linalg.norm(ga, axis=1) - np.linalg.norm(gb, axis=1)
    elif _has(both, "localGravity_ft_s2"):  # a recorded file logs the magnitude only
        out["gravity_magnitude_ftps2"] = a["localGravity_ft_s2"] - b["localGravity_ft_s2"]
    for column, quantity in (("airDensity_slug_ft3", "density_slug_ft3"), ("mach", "mach"), ("dynamicPressure_lbf_ft2", "dynamic_pressure_psf")):
        if _has(both, column):
            out[quantity] = a[column] - b[column]
    frame = pd.DataFrame({k: out[k] for k in ("time", *DIFFERENCE_QUANTITIES) if k in out})
    assert set(out) <= {"time", *DIFFERENCE_QUANTITIES}
    return frame


def model_differences(trajectory: pd.DataFrame, planet: Planet) -> pd.DataFrame:
    """Same-point model differences along one trajectory (the module docstring)."""
    c = column_arrays(trajectory)
    r = _cols(c, "gePosition_ft_", _XYZ)
    out = {"time": c["time"]}
    g = {m: gravity.gravity_ecef(r, planet, m) for m in GRAVITY_MODELS}
    for m in GRAVITY_MODELS:
        for k, axis in enumerate(_XYZ):
            out[f"gravity/{m}_ecef_ftps2_{axis}"] = g[m][:, k]
    for m1, m2 in GRAVITY_PAIRS:
        out[f"gravity/{m1}-{m2}_ftps2"] = np.linalg.norm(g[m1] - g[m2], axis=1)
    g_engine = _cols(c, "gravityEcef_ft_s2_", _XYZ)
    for m in GRAVITY_MODELS:
        out[f"gravity/engine-{m}_ftps2"] = np.linalg.norm(g_engine - g[m], axis=1)
    lat_o, _, alt_o = geodesy.ecef_to_geodetic(r, planet, "bisection")
    for method in GEODESY_METHODS:
        lat, _, alt = geodesy.ecef_to_geodetic(r, planet, method)
        out[f"geodesy/{method}_lat_error_rad"] = lat - lat_o
        out[f"geodesy/{method}_alt_error_ft"] = alt - alt_o
    _, lat_gc, _ = geodesy.geocentric(r)
    out["frames/ned_to_lv_deg"] = np.degrees(lat_o - lat_gc)
    for axis in _RPY:
        out[f"frames/euler_ned_deg_{axis}"] = c[f"eulerAngle_deg_{axis}"]
    for axis in _RPY:
        out[f"frames/euler_lv_deg_{axis}"] = c[f"eulerAngleLv_deg_{axis}"]
    return pd.DataFrame(out)


def metrics(frame: pd.DataFrame) -> dict:
    """Per column but time: max |value|, the time of the max, the final
    value, the RMS."""
    c = column_arrays(frame)
    t = c["time"]
    result = {}
    for name, v in c.items():
        if name == "time":
            continue
        v = v.astype(float, copy=False)
        k = int(np.argmax(np.abs(v)))
        result[name] = {"max": float(abs(v[k])), "t_max": float(t[k]), "final": float(v[-1]), "rms": float(np.sqrt(np.mean(v * v)))}
    return result


def wide(differences: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """Several pairs' differences side by side: "time" and "<pair>/<column>",
    on the first pair's times (the pairs share the case's output times)."""
    first = next(iter(differences.values()))
    out = {"time": first["time"].to_numpy()}
    for pair, frame in differences.items():
        if len(frame) != len(first) or np.max(np.abs(frame["time"].to_numpy() - out["time"])) > _TIME_TOL_S:
            raise ValueError(f"pair {pair} has other output times than {next(iter(differences))}")
        for name in frame.columns:
            if name != "time":
                out[f"{pair}/{name}"] = frame[name].to_numpy()
    return pd.DataFrame(out)
