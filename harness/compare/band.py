"""A band of recorded engines (a case's [band], e.g. the NESC SIMs that
agree most closely) and each flown engine held against it.

For each quantity that at least two members logged, at every output time:
the members' median and their spread, max - min.  An engine's distance
from the band is the median of its differences from the members
(harness.compare.differences, so angles wrap as there): E - median(M_k) =
median(E - M_k).  The band's verdict on the engine is one number per
quantity,

    band_ratio = max_t |E - median| / max(max_t spread, floor)

inside the band when <= 1.  The spread is the members' own disagreement,
the measure of how closely a simulation can be expected to match; the
floor is what the files can resolve, so that members agreeing to the last
digit (a latitude of 1e-19 deg on an equatorial drop) do not set a limit
below it.  The floor of a quantity is the largest of

  - the members' own resolution of the column (harness.engines.recorded:
    their printed digits, or the float32 time stamps times the rate of
    change where those could not be snapped to a grid), and
  - the spacing of a double at the size of the quantity: at the Earth's
    semimajor axis for positions and altitude (3.7e-9 ft; latitude and
    longitude as that distance on the ground), at the largest inertial
    speed for the Earth-relative velocity (the members' largest speed plus
    the Earth's surface speed omega a: an engine that integrates the
    inertial velocity gets the Earth-relative one as a difference of
    numbers that large; measured: afrc's north velocity of an equatorial
    drop is 9.3e-14 ft/s from 0 at t = 0, 0.4 spacings of 1525 ft/s), at
    the largest rate, angle (180 deg) or value of the members for the
    others.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from harness.compare.differences import common_times
from harness.models.rotations import wrap_deg
from harness.models.units import RAD_PER_DEG

# Difference quantity (harness.compare.differences) -> the trajectory column
# it is the difference of, for every quantity a band is made of.
BAND_QUANTITIES = {
    "position_ecef_ft_X": "gePosition_ft_X",
    "position_ecef_ft_Y": "gePosition_ft_Y",
    "position_ecef_ft_Z": "gePosition_ft_Z",
    "altitude_ft": "altitudeMsl_ft",
    "latitude_deg": "latitude_deg",
    "longitude_deg": "longitude_deg",
    "velocity_ned_fps_N": "feVelocity_ft_s_X",
    "velocity_ned_fps_E": "feVelocity_ft_s_Y",
    "velocity_ned_fps_D": "feVelocity_ft_s_Z",
    "euler_deg_Roll": "eulerAngle_deg_Roll",
    "euler_deg_Pitch": "eulerAngle_deg_Pitch",
    "euler_deg_Yaw": "eulerAngle_deg_Yaw",
    "rates_deg_s_Roll": "bodyAngularRateWrtEi_deg_s_Roll",
    "rates_deg_s_Pitch": "bodyAngularRateWrtEi_deg_s_Pitch",
    "rates_deg_s_Yaw": "bodyAngularRateWrtEi_deg_s_Yaw",
    "gravity_magnitude_ftps2": "localGravity_ft_s2",
    "density_slug_ft3": "airDensity_slug_ft3",
    "mach": "mach",
    "dynamic_pressure_psf": "dynamicPressure_lbf_ft2",
}
_WRAPPED = ("eulerAngle_deg_Yaw", "eulerAngle_deg_Roll", "longitude_deg")
_VECTORS = {  # the columns whose joint magnitude sets a component's double spacing
    "feVelocity_ft_s_": ("feVelocity_ft_s_X", "feVelocity_ft_s_Y", "feVelocity_ft_s_Z"),
    "bodyAngularRateWrtEi_deg_s_": ("bodyAngularRateWrtEi_deg_s_Roll", "bodyAngularRateWrtEi_deg_s_Pitch", "bodyAngularRateWrtEi_deg_s_Yaw"),
}


def logged_by(frames: dict, members, column: str) -> tuple[str, ...]:
    return tuple(m for m in members if column in frames[m].columns)


def band_frame(frames: dict[str, pd.DataFrame], members) -> pd.DataFrame:
    """The band itself: for each column of BAND_QUANTITIES that two or more
    members logged, "<column>/min", "/median", "/max" over those members
    (played at the case's output times, harness.engines.recorded.play).
    Yaw, roll and longitude are taken within 180 deg of the first member's
    before the statistics, so max - min is the true spread (the returned
    values may pass +-180 deg by up to that spread)."""
    first = frames[members[0]]
    out = {"time": first["time"].to_numpy()}
    for column in BAND_QUANTITIES.values():
        chosen = logged_by(frames, members, column)
        if len(chosen) < 2:
            continue
        stack = np.stack([frames[m][column].to_numpy(dtype=float) for m in chosen])
        if column in _WRAPPED:
            stack = stack[0] + wrap_deg(stack - stack[0])
        out[f"{column}/min"] = stack.min(axis=0)
        out[f"{column}/median"] = np.median(stack, axis=0)
        out[f"{column}/max"] = stack.max(axis=0)
    return pd.DataFrame(out)


def from_median(values, band: pd.DataFrame, column: str) -> np.ndarray:
    """A trajectory column minus the band's median of it (yaw, roll and
    longitude wrapped into (-180, 180] deg)."""
    d = np.asarray(values, dtype=float) - band[f"{column}/median"].to_numpy()
    return wrap_deg(d) if column in _WRAPPED else d


def about_median(band: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The band about its median, named as the differences from it
    (BAND_QUANTITIES): (min - median, max - median), "time" plus one column
    per quantity of the band."""
    t = band["time"].to_numpy()
    lower, upper = {"time": t}, {"time": t}
    for quantity, column in BAND_QUANTITIES.items():
        if f"{column}/median" in band.columns:
            median = band[f"{column}/median"].to_numpy()
            lower[quantity] = band[f"{column}/min"].to_numpy() - median
            upper[quantity] = band[f"{column}/max"].to_numpy() - median
    return pd.DataFrame(lower), pd.DataFrame(upper)


def floors(frames: dict[str, pd.DataFrame], resolution: dict[str, dict], members, planet) -> dict[str, float]:
    """The floor of each band quantity (the module docstring), in its unit.
    `resolution`: member -> column -> its resolution (Recording.resolution)."""
    position_ft = float(np.spacing(planet.semimajor_ft))
    ground_deg = position_ft / (planet.semimajor_ft * RAD_PER_DEG)
    out = {}
    for quantity, column in BAND_QUANTITIES.items():
        chosen = logged_by(frames, members, column)
        if len(chosen) < 2:
            continue
        files = max(resolution[m].get(column, 0.0) for m in chosen)
        if column.startswith(("gePosition", "altitude")):
            size = position_ft
        elif column in ("latitude_deg", "longitude_deg"):
            size = ground_deg
        elif column.startswith("eulerAngle"):
            size = float(np.spacing(180.0))
        else:
            vector = next((v for prefix, v in _VECTORS.items() if column.startswith(prefix)), (column,))
            largest = max(float(np.max(np.linalg.norm(np.stack([frames[m][c].to_numpy(dtype=float) for c in vector if c in frames[m]]), axis=0)))
                          for m in chosen)
            if column.startswith("feVelocity"):
                largest += planet.rotation_rad_s * planet.semimajor_ft
            size = float(np.spacing(largest))
        out[quantity] = max(files, size)
    return out


def against(differences: dict[str, pd.DataFrame], band: pd.DataFrame, floor: dict[str, float]) -> tuple[pd.DataFrame, dict]:
    """One engine against the band: `differences` member -> (engine -
    member) (harness.compare.differences).  Returns the engine's distance
    from the band's median per quantity (a DataFrame like a pair's
    differences) and per quantity its metrics: max, t_max, final, rms of
    that distance, band_width (the worst spread), floor and band_ratio."""
    members = list(differences)
    first, band = common_times(differences[members[0]], band)
    on_band = {m: common_times(differences[m], band)[0] for m in members}  # each member's rows at the band's times
    out = {"time": first["time"].to_numpy()}
    metrics = {}
    for quantity, column in BAND_QUANTITIES.items():
        if quantity not in floor or f"{column}/min" not in band.columns:
            continue
        chosen = [m for m in members if quantity in differences[m].columns]
        if len(chosen) < 2:
            continue
        stack = np.stack([on_band[m][quantity].to_numpy(dtype=float) for m in chosen])
        distance = np.median(stack, axis=0)
        width = float(np.max(band[f"{column}/max"].to_numpy() - band[f"{column}/min"].to_numpy()))
        out[quantity] = distance
        magnitude = np.abs(distance)
        if np.isnan(magnitude).all():  # an engine without the quantity (a point mass's attitude)
            worst, k = float("nan"), 0
        else:
            k = int(np.nanargmax(magnitude))
            worst = float(magnitude[k])
        metrics[quantity] = {
            "max": worst,
            "t_max": float(out["time"][k]),
            "final": float(distance[-1]),
            "rms": float(np.sqrt(np.mean(distance * distance))),
            "band_width": width,
            "floor": floor[quantity],
            "band_ratio": worst / max(width, floor[quantity]),
            "members": len(chosen),
        }
    return pd.DataFrame(out), metrics

