"""The Rerun recording of one case run: a sink, it only reads results.

One recording per call (a fresh `rr.RecordingStream` with a new recording
id), one timeline `sim_time` in exact integer nanoseconds
(round(time * 1e9)), everything logged in bulk with `send_columns`:

  /<engine>/<group>/<quantity>   each engine's trajectory columns
                                 (harness.compare.trajectory), groups position,
                                 altitude, velocity, attitude, rates, gravity,
                                 air, loads, entry, other
  /recorded/<name>/<group>/<quantity>  each recorded engine's trajectory
                                 (harness.engines.recorded), only the columns
                                 its file has, at the output times
  /diff/<pair>/<quantity>        trajectory differences, pair "a-b" (the
                                 pairs with a band's members are in
                                 diff.parquet only; the band pair is here)
  /band/<name>/<quantity>        the band of the case's [band] about its
                                 median, a pair of series per component
                                 (lower = min - median, upper = max - median),
                                 beside each engine's distance from the median
                                 (/diff/<engine>-<name>/<quantity>)
  /model/<group>/<quantity>      same-point model differences
  /summary/<pair>/<quantity>     log10 |difference| of the headline differences
                                 (position, altitude, attitude) of each pair of
                                 flown engines: Rerun 0.41's plots have no log
                                 axis, and these span decades (NaN where 0)
  /explain/summary               harness explain's explanation of the case (a
                                 markdown TextDocument, its own tab), when the
                                 run's folder holds one of the same case file
  /events                        TextLog at the case's events: each input
                                 schedule's breakpoints (a step, burnout), the
                                 t = 0 identity verdict, an engine's failure,
                                 each tolerance at the time of its max
  /ecef                          the ellipsoid and each engine's ECEF path
  /ned                           local geodetic NED scene at the first
                                 output position of the first engine: paths
                                 and each engine's vehicle (a 1 x 0.5 x 0.2
                                 box with body axes, 1/12 of the flight's
                                 extent long; a point for a point mass with
                                 no attitude), moved and turned over sim_time

Entities come from the column names by one rule (`group_columns`): columns
ending in _X/_Y/_Z, _N/_E/_D, _Roll/_Pitch/_Yaw, _L/_M/_N or _0.._3 that
share a base name form one vector entity (one series per component, the
cheap layout in Rerun), every other column is one scalar entity.  Numbers
that are compared are float64 `Scalars`; the 3D scenes are float32 (Rerun's
precision for geometry), for pictures only.

Series are named after the engine (or pair, or model group) and the
component; each engine has one fixed hue and each pair another (harness.sinks.palette, the
report's), components of
a vector are shades of it.  The recording carries the case and the caller's
provenance (file hashes, versions, revision) as recording properties, and a
default blueprint that leads with the differences: a summary tab first (the
headline differences of every pair, one view each, and the events), then
per quantity group the engines overlaid beside the differences of each pair,
the 3D scenes, a time panel.  Views are named for the quantity and its unit
("position error (ft)"); a quantity that is flat to round-off
(harness.sinks.palette.flat_range) gets a fixed axis about its value and
its range in the name, instead of an axis magnified onto its noise; the
engines' absolute ECEF and ECI positions (2e7 ft, coinciding) are left to
the ECEF scene and the entity tree.

`write_recording` writes the .rrd of a finished run; `LiveView` streams a
run to a viewer while it goes (`harness run --spawn`).
"""

from __future__ import annotations

import math
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import uuid
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from harness.compare import band as bands
from harness.models import rotations
from harness.sinks.palette import HEADLINE_DIFFERENCES, MODEL_COLOR, engine_color, flat_range, pair_color, shades
from harness.models.units import RAD_PER_DEG

APPLICATION_ID = "harness"
TIMELINE = "sim_time"
VIEWER_PORT = 9876  # Rerun's default gRPC port
VIEWER_BIND = "127.0.0.1"  # the viewer's own default, 0.0.0.0, serves the recording to every network the machine is on


# Component suffixes that make a vector entity, each set in its order.  A base
# whose suffixes fit no single set (or that is also a column itself) stays as
# scalar entities.  "N" alone belongs to north-east-down (listed first).
AXES = (("X", "Y", "Z"), ("N", "E", "D"), ("Roll", "Pitch", "Yaw"), ("L", "M", "N"), ("0", "1", "2", "3"))
_SUFFIX = re.compile(r"^(?P<base>.+)_(?P<axis>" + "|".join(sorted({a for s in AXES for a in s}, key=len, reverse=True)) + r")$")

# Engine entity groups: the S-119 base names of harness.compare.trajectory.  Any other
# column (an engine's own, e.g. afrc's tp_*) goes to "other".
ENGINE_GROUPS = {
    "position": ("gePosition_ft", "eiPosition_ft", "latitude_deg", "longitude_deg", "latitudeGeocentric_deg", "radius_ft"),
    "altitude": ("altitudeMsl_ft", "altitudeRadial_ft"),
    "velocity": ("feVelocity_ft_s", "eiVelocity_ft_s"),
    "attitude": ("eulerAngle_deg", "eulerAngleLv_deg", "quatEcefToBody"),
    "rates": ("bodyAngularRateWrtEi_deg_s",),
    "gravity": ("localGravity_ft_s2", "gravityEcef_ft_s2"),
    "air": (
        "airDensity_slug_ft3", "speedOfSound_ft_s", "ambientPressure_lbf_ft2", "ambientTemperature_dgR",
        "trueAirspeed_ft_s", "mach", "dynamicPressure_lbf_ft2", "alpha_deg", "beta_deg",
    ),
    "loads": ("aero_bodyForce_lbf", "aero_bodyMoment_ftlbf", "external_bodyForce_lbf", "external_bodyMoment_ftlbf"),
    "entry": ("loadFactor_total", "loadFactor_axial", "loadFactor_normal", "heatRateChapman_BTU_ft2_s", "downrange_ft", "crossrange_ft"),
}
_GROUP_OF = {name: group for group, names in ENGINE_GROUPS.items() for name in names}

# Blueprint tabs, in order: engine groups shown in each, and the keywords that
# put a difference quantity in it (first match on its lower-cased name; no
# match -> "other").  Layout only: every column is logged whatever its name.
PANELS = (
    ("position", ("position", "altitude"), ("position", "downrange", "crossrange", "latitude", "longitude", "altitude", "radius")),
    ("velocity", ("velocity",), ("velocity",)),
    ("attitude", ("attitude",), ("attitude", "euler", "quat")),
    ("rates", ("rates",), ("rate",)),
    ("gravity", ("gravity",), ("gravity",)),
    ("air data", ("air",), ("density", "mach", "air", "pressure", "temperature", "sound", "alpha", "beta", "qbar", "dynamic")),
    ("loads", ("loads",), ("force", "moment", "load")),
    ("entry", ("entry",), ("heat",)),
    ("other", ("other",), ()),
)

POSITION_ECEF = ("gePosition_ft_X", "gePosition_ft_Y", "gePosition_ft_Z")
QUAT_ECEF2B = ("quatEcefToBody_0", "quatEcefToBody_1", "quatEcefToBody_2", "quatEcefToBody_3")
VEHICLE_SHAPE = np.array([1.0, 0.5, 0.2])  # box length x width x height in body axes, scaled to the flight
MAX_STRIP_POINTS = 5000  # 3D line strips are decimated to about this many points


@dataclass(frozen=True)
class Quantity:
    """One entity: its leaf name, the DataFrame columns it logs and the
    component label of each (empty for a scalar)."""

    name: str
    columns: tuple[str, ...]
    labels: tuple[str, ...]


def group_columns(columns) -> list[Quantity]:
    """Entities of a set of columns (all but "time"), in column order: a
    vector per base name with component suffixes (AXES), else one scalar
    per column."""
    columns = [c for c in columns if c != "time"]
    names = set(columns)
    members: dict[str, dict[str, str]] = {}
    for c in columns:
        m = _SUFFIX.match(c)
        if m:
            members.setdefault(m["base"], {})[m["axis"]] = c
    vectors = {}
    for base, found in members.items():
        axes = next((a for a in AXES if set(found) <= set(a)), None)
        if axes is None or base in names:
            continue
        present = tuple(a for a in axes if a in found)
        vectors[base] = Quantity(base, tuple(found[a] for a in present), present)
    out, done = [], set()
    for c in columns:
        m = _SUFFIX.match(c)
        base = m["base"] if m else None
        if base in vectors:
            if base not in done:
                done.add(base)
                out.append(vectors[base])
        else:
            out.append(Quantity(c, (c,), ("",)))
    return out


def entity_path(*parts: str) -> str:
    import rerun as rr

    return "/" + "/".join(rr.escape_entity_path_part(str(p)) for p in parts)




def time_ns(times) -> np.ndarray:
    """Exact integer nanoseconds of times in s: round(t * 1e9)."""
    return np.rint(np.asarray(times, dtype=np.float64) * 1e9).astype(np.int64)


def time_column(frame: pd.DataFrame):
    import rerun as rr

    if "time" not in frame.columns:
        raise ValueError("recording: a DataFrame has no 'time' column")
    return rr.TimeColumn(TIMELINE, duration=time_ns(frame["time"].to_numpy()).astype("timedelta64[ns]"))


class _Columns:
    """A DataFrame's numeric columns as one float64 block (pandas column
    look-ups would cost more than the logging)."""

    def __init__(self, frame: pd.DataFrame):
        numeric = frame.select_dtypes(include=["number", "bool"])
        self.block = numeric.to_numpy(dtype=np.float64)
        self.where = {c: i for i, c in enumerate(numeric.columns)}

    def has(self, q: Quantity) -> bool:
        return all(c in self.where for c in q.columns)

    def values(self, q: Quantity) -> np.ndarray:
        idx = [self.where[c] for c in q.columns]
        return np.ascontiguousarray(self.block[:, idx[0]] if len(idx) == 1 else self.block[:, idx])


def _send_scalars(rec, path: str, index, columns: _Columns, q: Quantity, prefix: str, rgb) -> None:
    import rerun as rr

    values = columns.values(q)
    rec.send_columns(path, indexes=[index], columns=rr.Scalars.columns(scalars=values))
    names = [f"{prefix} {label}" if label else prefix for label in q.labels]
    rec.log(path, rr.SeriesLines(names=names, colors=shades(rgb, len(names))), static=True)


# --------------------------------------------------------------------------
# What gets logged where (also the blueprint's source)


@dataclass
class _Plan:
    engines: dict  # engine -> [(group, Quantity)]
    diffs: dict  # pair -> [Quantity]
    model: list  # [(group parts, Quantity)]
    columns: dict  # ("engine", name) / ("recorded", name) / ("diff", pair) / ("model", None) / ("band", "lower"|"upper") -> _Columns
    recorded: dict = None  # recorded engine -> [(group, Quantity)]
    band: list = None  # [Quantity] of the band about its median
    band_name: str = ""
    summary: list = field(default_factory=list)  # the pairs of flown engines, for the summary tab


def _plan(trajectories, differences, model_differences, result=None) -> _Plan:
    """What is logged, from the frames (and, for a whole result, its
    recorded engines and band)."""
    engines, diffs, model, columns = {}, {}, [], {}
    for name, frame in trajectories.items():
        columns[("engine", name)] = cols = _Columns(frame)
        engines[name] = [(_GROUP_OF.get(q.name, "other"), q) for q in group_columns(frame.columns) if cols.has(q)]
    recorded, band, band_name, members = {}, [], "", ()
    if result is not None:
        for name, frame in result.recorded.items():
            columns[("recorded", name)] = cols = _Columns(frame)
            recorded[name] = [(_GROUP_OF.get(q.name, "other"), q) for q in group_columns(frame.columns) if cols.has(q)]
        if result.band is not None:
            band_name, members = result.case.band.name, result.case.band.members
            lower, upper = bands.about_median(result.band)
            columns[("band", "lower")], columns[("band", "upper")] = _Columns(lower), _Columns(upper)
            band = group_columns(lower.columns)
    for pair, frame in differences.items():
        if pair.partition("-")[2] in members:
            continue  # each member's pair is in diff.parquet; the band pair is drawn
        columns[("diff", pair)] = cols = _Columns(frame)
        diffs[pair] = [q for q in group_columns(frame.columns) if cols.has(q)]
    if model_differences is not None:
        columns[("model", None)] = cols = _Columns(model_differences)
        by_group: dict[tuple, list[str]] = {}
        for c in model_differences.columns:
            if c != "time":
                *group, leaf = c.split("/")
                by_group.setdefault(tuple(group), []).append(leaf)
        for group, leaves in by_group.items():
            prefix = "/".join(group) + "/" if group else ""
            for q in group_columns(leaves):
                full = Quantity(q.name, tuple(prefix + c for c in q.columns), q.labels)
                if cols.has(full):
                    model.append((group, full))
    summary = [p for p in diffs if all(e in engines for e in p.split("-"))]
    return _Plan(engines, diffs, model, columns, recorded, band, band_name, summary)


def _panel_of_diff(name: str) -> str:
    low = name.lower()
    for panel, _groups, keywords in PANELS:
        if any(k in low for k in keywords):
            return panel
    return "other"


# Engine columns left out of the default views (still logged, one click away
# in the entity tree; drawn in the ECEF scene): absolute positions of 2e7 ft
# on one axis, where every engine's line is the same line.
_NOT_OVERLAID = ("gePosition_ft", "eiPosition_ft")

# Unit suffixes of column names and how a view's title spells them, longest first.
_UNITS = (("_BTU_ft2_s", "BTU/(ft^2 s)"), ("_slug_ft3", "slug/ft^3"), ("_lbf_ft2", "lbf/ft^2"), ("_ftps2", "ft/s^2"), ("_ft_s2", "ft/s^2"),
          ("_deg_s", "deg/s"), ("_rad_s", "rad/s"), ("_ftlbf", "ft lbf"), ("_ft_s", "ft/s"), ("_fps", "ft/s"), ("_psf", "lbf/ft^2"), ("_lbf", "lbf"),
          ("_dgR", "deg R"), ("_rad", "rad"), ("_deg", "deg"), ("_ft", "ft"))  # fmt: skip


def view_title(name: str) -> str:
    """A view's whole, short name: the quantity and its unit, as
    "position error (ft)" for position_error_ft."""
    for suffix, unit in _UNITS:
        if name.endswith(suffix) and len(name) > len(suffix):
            return f"{name[: -len(suffix)].replace('_', ' ')} ({unit})"
    return name.replace("_", " ")


def _overlay_view(name: str, paths, values):
    """Engines overlaid on one quantity; flat to round-off: a fixed axis
    about its value, the range in the name."""
    import rerun.blueprint as rrb

    title, flat = view_title(name), flat_range(values)
    if flat is None:
        return rrb.TimeSeriesView(name=title, contents=paths)
    return rrb.TimeSeriesView(name=f"{title}: flat, range {flat[2]:.2g}", contents=paths, axis_y=rrb.ScalarAxis(range=(flat[0], flat[1])))


def _summary_tab(plan: _Plan):
    """Per headline difference one view, every pair of flown engines in it
    in its colour, as log10 |value|; then the events."""
    import rerun.blueprint as rrb

    views = []
    for column, title, unit in HEADLINE_DIFFERENCES:
        paths = [entity_path("summary", pair, column) for pair in plan.summary if any(q.name == column for q in plan.diffs[pair])]
        if paths:
            views.append(rrb.TimeSeriesView(name=f"log10 {title} ({unit})", contents=paths))
    # one engine flown: no pair to summarise, the events still lead
    return rrb.Vertical(*views, rrb.TextLogView(name="events", origin="/events"), name="summary")


def blueprint(plan: _Plan, scene: "_Scene | None" = None, explained: bool = False):
    """The default layout: the summary tab (see the module), then one tab
    per quantity group (engines overlaid on the left, the differences of
    each pair on the right), a model tab, with `explained` the explanation's
    tab (harness.sinks.explanation), the local NED and ECEF scenes on the
    right, the time panel expanded."""
    import rerun.blueprint as rrb

    tabs = [_summary_tab(plan)]
    for panel, groups, _keywords in PANELS:
        overlays: dict[tuple[str, str], list[str]] = {}
        values: dict[tuple[str, str], list] = {}
        for engine, quantities in plan.engines.items():
            for group, q in quantities:
                if group in groups and q.name not in _NOT_OVERLAID:
                    overlays.setdefault((group, q.name), []).append(entity_path(engine, group, q.name))
                    values.setdefault((group, q.name), []).append(plan.columns[("engine", engine)].values(q))
        for name, quantities in (plan.recorded or {}).items():  # the recorded engines overlaid on the flown
            for group, q in quantities:
                if group in groups and (group, q.name) in overlays:
                    overlays[(group, q.name)].append(entity_path("recorded", name, group, q.name))
        engine_views = [_overlay_view(name, paths, values.get((g, name), [])) for (g, name), paths in overlays.items()]
        pair_grids = []
        for pair, quantities in plan.diffs.items():
            views = [
                rrb.TimeSeriesView(name=view_title(q.name), origin=entity_path("diff", pair, q.name))
                for q in quantities
                if _panel_of_diff(q.name) == panel
            ]
            if views:
                pair_grids.append(rrb.Grid(*views, name=pair))
        band_views = [
            rrb.TimeSeriesView(name=f"{view_title(q.name)} from the {plan.band_name} median", contents=[
                entity_path("band", plan.band_name, q.name),
                *(entity_path("diff", pair, q.name) for pair in plan.diffs if pair.partition("-")[2] == plan.band_name),
            ])
            for q in plan.band or ()
            if _panel_of_diff(q.name) == panel
        ]
        if band_views:
            pair_grids.insert(0, rrb.Grid(*band_views, name=f"band {plan.band_name}"))
        parts = []
        if engine_views:
            parts.append(rrb.Grid(*engine_views, name="engines"))
        if pair_grids:
            parts.append(rrb.Tabs(*pair_grids, name="differences"))
        if parts:
            tabs.append(rrb.Horizontal(*parts, name=panel))
    if plan.model:
        views = [
            rrb.TimeSeriesView(name=view_title("_".join((*group, q.name))), origin=entity_path("model", *group, q.name))
            for group, q in plan.model
        ]
        tabs.append(rrb.Grid(*views, name="model"))
    if explained:
        from harness.sinks.explanation import document_tab

        tabs.append(document_tab())
    ned_eye, ecef_eye = scene.eyes() if scene is not None else (None, None)
    scenes = rrb.Vertical(
        rrb.Spatial3DView(name="local NED (ft)", origin="/ned", eye_controls=ned_eye),
        rrb.Spatial3DView(name="ECEF (ft)", origin="/ecef", eye_controls=ecef_eye),
        name="3D",
    )
    main = rrb.Horizontal(rrb.Tabs(*tabs, name="quantities"), scenes, column_shares=[3, 1]) if tabs else scenes
    return rrb.Blueprint(
        main,
        rrb.TimePanel(state="expanded", timeline=TIMELINE),
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
    )


# --------------------------------------------------------------------------
# The 3D scenes


def _decimate(points: np.ndarray) -> np.ndarray:
    k = max(1, math.ceil(len(points) / MAX_STRIP_POINTS))
    out = points[::k]
    if len(points) and (len(points) - 1) % k:
        out = np.vstack([out, points[-1:]])
    return out


class _Scene:
    """The 3D geometry, float64 until logged: each engine's ECEF path, and
    its path in the geodetic NED axes at the first output position of the
    first engine (origin there), with its attitude relative to those axes."""

    def __init__(self, trajectories):
        self.flown = {e: f for e, f in trajectories.items() if len(f) and all(c in f.columns for c in POSITION_ECEF)}
        self.ecef = {e: f[list(POSITION_ECEF)].to_numpy(dtype=np.float64) for e, f in self.flown.items()}
        self.ned, self.q_ned02b, self.origin = {}, {}, {}
        if not self.flown:
            return
        first_engine, first = next(iter(self.flown.items()))
        r0 = self.ecef[first_engine][0]
        lat0_deg, lon0_deg = float(first["latitude_deg"].iloc[0]), float(first["longitude_deg"].iloc[0])
        T_ecef2ned0 = rotations.T_ecef2ned(lat0_deg * RAD_PER_DEG, lon0_deg * RAD_PER_DEG)
        q_ned02ecef = rotations.quat_conjugate(rotations.quat_from_dcm(T_ecef2ned0))
        for engine, frame in self.flown.items():
            self.ned[engine] = (self.ecef[engine] - r0) @ T_ecef2ned0.T
            q_ecef2b = frame[list(QUAT_ECEF2B)].to_numpy(dtype=np.float64) if all(c in frame.columns for c in QUAT_ECEF2B) else None
            if q_ecef2b is not None and np.isfinite(q_ecef2b).all():  # a point mass may have no attitude
                # q_ned0->b = q_ned0->ecef (x) q_ecef->b (harness.models.rotations).
                self.q_ned02b[engine] = rotations.quat_multiply(q_ned02ecef, q_ecef2b)
        finite = [p[np.all(np.isfinite(p), axis=1)] for p in self.ned.values()]
        finite = [p for p in finite if len(p)]
        self.extent_ft = max((float(np.max(np.ptp(p, axis=0))) for p in finite), default=0.0)
        self.centre_ned = 0.5 * (np.min(finite[0], axis=0) + np.max(finite[0], axis=0)) if finite else np.zeros(3)
        self.vehicle_length_ft = max(self.extent_ft / 12.0, 1.0)
        self.r0 = r0
        self.origin = {"ned_origin_engine": first_engine, "ned_origin_lat_deg": lat0_deg, "ned_origin_lon_deg": lon0_deg, "vehicle_box_length_ft": self.vehicle_length_ft}

    def eyes(self):
        """Cameras of the NED view (from the south-west, above, at the
        whole path) and of the ECEF view (three planet radii above the
        start, at the centre of the Earth)."""
        import rerun.blueprint as rrb

        if not self.origin:
            return None, None
        reach = 1.2 * max(self.extent_ft, 4.0 * self.vehicle_length_ft)
        ned_eye = rrb.EyeControls3D(
            position=self.centre_ned + reach * np.array([-0.6, -0.6, -0.5]),
            look_target=self.centre_ned,
            eye_up=(0.0, 0.0, -1.0),
        )
        norm = float(np.linalg.norm(self.r0))
        up = (0.0, 0.0, 1.0) if abs(self.r0[2]) < 0.9 * norm else (1.0, 0.0, 0.0)
        ecef_eye = rrb.EyeControls3D(position=3.0 * self.r0, look_target=(0.0, 0.0, 0.0), eye_up=up)
        return ned_eye, ecef_eye

    def log(self, rec, planet) -> None:
        """/ecef: the ellipsoid, each path and its start.  /ned: each path and
        each vehicle as a box with body axes, moved and turned over sim_time."""
        import rerun as rr

        a, b = planet.semimajor_ft, planet.semiminor_ft
        rec.log("/ecef", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        rec.log("/ecef/earth", rr.Ellipsoids3D(half_sizes=[[a, a, b]], colors=[(90, 120, 160)], fill_mode="solid"), static=True)
        for engine, r in self.ecef.items():
            rgb = engine_color(engine)
            rec.log(entity_path("ecef", engine, "trajectory"), rr.LineStrips3D([_decimate(r).astype(np.float32)], colors=[rgb], radii=rr.Radius.ui_points(2.0)), static=True)
            rec.log(entity_path("ecef", engine, "start"), rr.Points3D(r[:1].astype(np.float32), colors=[rgb], radii=rr.Radius.ui_points(6.0)), static=True)
        if not self.ned:
            return
        half_sizes = 0.5 * self.vehicle_length_ft * VEHICLE_SHAPE
        rec.log("/ned", rr.ViewCoordinates.FRD, static=True)  # x north, y east, z down
        for engine, p in self.ned.items():
            rgb = engine_color(engine)
            rec.log(entity_path("ned", engine, "trajectory"), rr.LineStrips3D([_decimate(p).astype(np.float32)], colors=[rgb], radii=rr.Radius.ui_points(1.5)), static=True)
            vehicle = entity_path("ned", engine, "vehicle")
            if engine in self.q_ned02b:
                rec.log(vehicle, rr.Boxes3D(half_sizes=[half_sizes], colors=[rgb], fill_mode="solid"), static=True)
                rec.log(vehicle, rr.TransformAxes3D(axis_length=float(self.vehicle_length_ft)), static=True)
            else:  # no attitude: a point, not a box turned some made-up way
                rec.log(vehicle, rr.Points3D([[0.0, 0.0, 0.0]], colors=[rgb], radii=rr.Radius.ui_points(8.0)), static=True)
            if engine in self.q_ned02b:
                # The DCM of q_ned0->b is T_ned02b (v_b = T v_ned): as an active
                # rotation it takes body to NED, Rerun's child -> parent.  Rerun
                # orders the quaternion x, y, z, w.
                q_xyzw = self.q_ned02b[engine][:, [1, 2, 3, 0]]
                transform = rr.Transform3D.columns(translation=p.astype(np.float32), quaternion=q_xyzw.astype(np.float32))
            else:
                transform = rr.Transform3D.columns(translation=p.astype(np.float32))
            rec.send_columns(vehicle, indexes=[time_column(self.flown[engine])], columns=transform)


# --------------------------------------------------------------------------
# Viewer


def _display_problem() -> str | None:
    """Why no viewer window can open here, or None."""
    if sys.platform.startswith("linux") and not any(os.environ.get(v) for v in ("DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET")):
        return "no display (neither DISPLAY nor WAYLAND_DISPLAY is set)"
    return None


def _rerun_executable() -> str | None:
    here = Path(sys.executable).parent / ("rerun.exe" if sys.platform == "win32" else "rerun")
    return str(here) if here.is_file() else shutil.which("rerun")


def _port_open(port: int, timeout_s: float = 1.0) -> bool:
    try:
        with socket.create_connection(("127.0.0.1", port), timeout=timeout_s):
            return True
    except OSError:
        return False


def viewer_command(exe: str, *sources: str) -> list[str]:
    """The `rerun` viewer's command line: listening on this machine only."""
    return [exe, "--bind", VIEWER_BIND, "--port", str(VIEWER_PORT), *sources]


def _viewer_environment() -> dict:
    return dict(os.environ, RERUN_APP_ONLY="true")  # the executable itself, not the SDK's Python wrapper


def _spawn_viewer(rec, wait_s: float = 10.0) -> None:
    """Start a viewer (or reuse one on VIEWER_PORT) and stream `rec` to it;
    RuntimeError if that cannot work here.  Not rr.spawn: it cannot tell
    the viewer to listen on this machine only."""
    import time

    problem = _display_problem()
    if problem:
        raise RuntimeError(f"cannot open a Rerun viewer: {problem}")
    exe = _rerun_executable()
    if exe is None:
        raise RuntimeError("cannot open a Rerun viewer: the `rerun` executable of rerun-sdk is not installed")
    if not _port_open(VIEWER_PORT):
        try:
            subprocess.Popen([*viewer_command(exe), "--expect-data-soon"], stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL, env=_viewer_environment(), start_new_session=True)  # outlives the run, as a viewer should
        except OSError as exc:
            raise RuntimeError(f"cannot start the Rerun viewer {exe}: {exc}") from None
        deadline = time.monotonic() + wait_s
        while not _port_open(VIEWER_PORT, timeout_s=0.2):
            if time.monotonic() > deadline:
                raise RuntimeError(f"cannot open a Rerun viewer: {exe} did not start listening on port {VIEWER_PORT} in {wait_s:g} s")
            time.sleep(0.1)
    rec.connect_grpc(f"rerun+http://127.0.0.1:{VIEWER_PORT}/proxy")


RRD_MAGIC = b"RRF"  # every .rrd stream begins RRF<version> (RRF2 for rerun-sdk 0.2x)


def is_recording(path) -> bool:
    """Whether the file begins as a Rerun recording does."""
    with open(path, "rb") as f:
        return f.read(len(RRD_MAGIC)) == RRD_MAGIC


def view(path, wait: bool = True) -> None:
    """Open a saved .rrd in the Rerun viewer (the `rerun` executable of
    rerun-sdk).  wait: until the viewer is closed; else return once it runs.
    RuntimeError, with the reason, when it cannot."""
    path = Path(path)
    if not path.is_file():
        raise RuntimeError(f"cannot view {path}: no such file")
    problem = _display_problem()
    if problem:
        raise RuntimeError(f"cannot open a Rerun viewer for {path}: {problem}; copy the file to a machine with a display and run `rerun {path.name}`")
    exe = _rerun_executable()
    if exe is None:
        raise RuntimeError(f"cannot open a Rerun viewer for {path}: the `rerun` executable of rerun-sdk is not installed")
    with tempfile.TemporaryFile() as log:
        try:
            proc = subprocess.Popen(viewer_command(exe, str(path)), stdout=subprocess.DEVNULL, stderr=log, env=_viewer_environment(), start_new_session=not wait)
        except OSError as exc:
            raise RuntimeError(f"cannot start the Rerun viewer {exe}: {exc}") from None
        try:
            code = proc.wait(timeout=None if wait else 3.0)
        except subprocess.TimeoutExpired:
            return  # running
        if code != 0:
            log.seek(0)
            text = re.sub(r"\x1b\[[0-9;]*[A-Za-z]", "", log.read().decode(errors="replace"))  # the viewer colours its log
            tail = text.strip().splitlines()[-3:]
            raise RuntimeError(f"the Rerun viewer failed on {path} (exit {code}): " + " | ".join(tail))


# --------------------------------------------------------------------------
# The recording


def write_recording(path: Path, result, explanation: str | None = None) -> None:
    """Write the recording of one flown case (a harness.pipeline.Result) to
    `path` (.rrd), with its default blueprint; with `explanation` (the
    document of harness explain's explanation of the same case file,
    harness.sinks.files.explanation_document) its own "explain" tab.
    RuntimeError when Rerun logging is disabled."""
    case, trajectories = result.case, result.frames
    plan = _plan(trajectories, result.differences, result.model, result)
    scene = _Scene(trajectories)
    rec = _new_stream()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    # Written beside, then renamed over `path`: a failure never leaves a partial file.
    tmp = path.with_name(f".{path.name}.{uuid.uuid4().hex}.tmp")
    try:
        with rec:
            rec.save(tmp, default_blueprint=blueprint(plan, scene, explained=explanation is not None))
            for engine, frame in trajectories.items():
                _log_quantities(rec, engine, frame, plan.engines[engine], plan.columns[("engine", engine)])
            _log_results(rec, case, result, plan, scene)
            if explanation is not None:
                from harness.sinks.explanation import log_document

                log_document(rec, explanation)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def _new_stream():
    import rerun as rr

    rec = rr.RecordingStream(APPLICATION_ID, recording_id=uuid.uuid4())  # a fresh recording every call
    if not rr.is_enabled(rec):
        raise RuntimeError("Rerun logging is disabled (RERUN=off in the environment): no recording written")
    return rec


class LiveView:
    """`harness run --spawn`: a viewer fed while the case runs.  An engine's
    rows are streamed while it flies (`rows`, where the engine can hand them
    out: harness.engines.common.RowStream), the rest of its trajectory as soon as it
    has flown (`engine`), then the differences, the model differences, the
    3D scenes, the properties and the default blueprint.  RuntimeError,
    with the reason, when no viewer can open.  `rec`: a stream of the
    caller's (tests use a memory sink) instead of a spawned viewer."""

    def __init__(self, case, rec=None):
        self.case = case
        self._times = case.output_times()
        self._streamed: dict[str, tuple[int, set]] = {}  # engine -> (rows sent, their columns)
        self._owned = rec is None  # the caller's stream is the caller's to close
        if rec is None:
            rec = _new_stream()
            _spawn_viewer(rec)
        self.rec = rec

    def rows(self, name: str, first: int, rows: list[dict]) -> None:
        """Rows first, first + 1, ... of an engine still flying, at their
        nominal output times."""
        frame = pd.DataFrame(rows)
        frame["time"] = self._times[first : first + len(rows)]
        _log_quantities(self.rec, name, frame, _plan({name: frame}, {}, None).engines[name])
        self._streamed[name] = (first + len(rows), set(frame.columns))

    def engine(self, name: str, frame: pd.DataFrame) -> None:
        """The finished trajectory: the rows not yet sent of the columns
        streamed, every row of the others (those added at the end)."""
        sent, columns = self._streamed.pop(name, (0, set()))
        quantities = _plan({name: frame}, {}, None).engines[name]
        streamed = [(g, q) for g, q in quantities if set(q.columns) <= columns]
        _log_quantities(self.rec, name, frame.iloc[sent:], streamed)
        _log_quantities(self.rec, name, frame, [(g, q) for g, q in quantities if (g, q) not in streamed])

    def finish(self, result) -> None:
        """The rest of a flown case (a harness.pipeline.Result)."""
        plan = _plan(result.frames, result.differences, result.model, result)
        scene = _Scene(result.frames)
        try:
            _log_results(self.rec, self.case, result, plan, scene)
            self.rec.send_blueprint(blueprint(plan, scene), make_active=True, make_default=True)
            self.rec.flush(timeout_sec=60.0)
        except RuntimeError as exc:
            raise RuntimeError(f"streaming to the Rerun viewer failed: {exc}") from None
        finally:
            if self._owned:
                self.rec.disconnect()


def _log_quantities(rec, engine: str, frame: pd.DataFrame, quantities, columns: _Columns | None = None, root: tuple = ()) -> None:
    """The engine's [(group, Quantity)] of `frame`, all rows of it
    (`columns`: frame's, when the caller has them already), under /<root>."""
    if not len(frame) or not quantities:
        return
    index = time_column(frame)
    columns = columns or _Columns(frame)
    for group, q in quantities:
        _send_scalars(rec, entity_path(*root, engine, group, q.name), index, columns, q, engine, engine_color(engine))


def _log_band(rec, result, plan: _Plan) -> None:
    """/band/<name>/<quantity>: lower and upper about the median, one pair
    of series per component."""
    import rerun as rr

    lower, upper = plan.columns[("band", "lower")], plan.columns[("band", "upper")]
    index = time_column(result.band)
    rgb = engine_color(plan.band_name)
    for q in plan.band:
        values = np.hstack([lower.values(q).reshape(len(result.band), -1), upper.values(q).reshape(len(result.band), -1)])
        path = entity_path("band", plan.band_name, q.name)
        rec.send_columns(path, indexes=[index], columns=rr.Scalars.columns(scalars=values))
        names = [f"{plan.band_name} {side}{' ' + label if label else ''}" for side in ("lower", "upper") for label in q.labels]
        rec.log(path, rr.SeriesLines(names=names, colors=[rgb] * len(names)), static=True)


def case_events(case, result) -> list[tuple[float, str, str]]:
    """(time s, level, text) of a flown case's events, in time order: each
    input schedule's breakpoints within the run, the t = 0 identity verdict,
    each engine's failure, each tolerance judged at the time of its max
    (its value at the end for the other metrics)."""
    from harness.compare import identity

    events = []
    for s in case.inputs:
        kind = "steps to" if s.interpolation == "step" else "reaches"
        events += [(float(t), "INFO", f"input {s.property} {kind} {v:g}") for t, v in zip(s.time_s, s.value) if 0.0 <= t <= case.duration_s]
    if result.identity is not None:
        bad = identity.failures(result.identity)
        events.append((0.0, "ERROR" if bad else "INFO", f"t = 0 identity fails: {identity.describe(bad)}" if bad else "t = 0 identity holds"))
    events += [(0.0, "ERROR", f"{name} failed: {why}") for name, why in result.failures.items()]
    for c in result.checks:
        if c.skipped:
            continue
        m = result.metrics.get(c.pair, {}).get(c.quantity, {})
        t = m.get("t_max", case.duration_s) if c.metric == "max" else case.duration_s
        verdict = "pass" if c.passed else f"FAIL: {c.why}"
        events.append((float(t), "INFO" if c.passed else "WARN", f"tolerance {c.name}: {c.pair} {c.quantity} {c.metric} {c.value:.3g} <= {c.limit:.3g}: {verdict}"))
    return sorted(events, key=lambda e: e[0])


def _log_events(rec, case, result) -> None:
    import rerun as rr

    events = case_events(case, result)
    if events:
        t_ns = time_ns(np.array([t for t, _, _ in events]))
        rec.send_columns("/events", indexes=[rr.TimeColumn(TIMELINE, duration=t_ns.astype("timedelta64[ns]"))],
                         columns=rr.TextLog.columns(text=[text for _, _, text in events], level=[level for _, level, _ in events]))


def _log_results(rec, case, result, plan: _Plan, scene: _Scene) -> None:
    """Everything but the engines' own columns."""
    import rerun as rr

    trajectories, differences, model_differences, properties = result.frames, result.differences, result.model, result.provenance
    for name, quantities in plan.recorded.items():
        _log_quantities(rec, name, result.recorded[name], quantities, plan.columns[("recorded", name)], root=("recorded",))
    if plan.band:
        _log_band(rec, result, plan)
    for pair, quantities in plan.diffs.items():
        frame = differences[pair]
        if not len(frame):
            continue
        index = time_column(frame)
        for q in quantities:
            _send_scalars(rec, entity_path("diff", pair, q.name), index, plan.columns[("diff", pair)], q, pair, pair_color(pair))
        if pair not in plan.summary:
            continue
        for column in (c for c, _title, _unit in HEADLINE_DIFFERENCES if c in frame.columns):
            magnitude = np.abs(frame[column].to_numpy(dtype=float))
            log10 = np.full_like(magnitude, np.nan)  # NaN where 0: no log10
            np.log10(magnitude, out=log10, where=magnitude > 0.0)
            rec.send_columns(entity_path("summary", pair, column), indexes=[index], columns=rr.Scalars.columns(scalars=log10))
            rec.log(entity_path("summary", pair, column), rr.SeriesLines(names=[pair], colors=[pair_color(pair)]), static=True)
    _log_events(rec, case, result)
    if plan.model and len(model_differences):
        index = time_column(model_differences)
        for group, q in plan.model:
            _send_scalars(rec, entity_path("model", *group, q.name), index, plan.columns[("model", None)], q, "/".join((*group, q.name)), MODEL_COLOR)
    scene.log(rec, case.planet)

    rec.send_recording_name(case.name)
    info = {
        "name": case.name,
        "title": case.title,
        "file": str(case.path),
        "vehicle": case.vehicle,
        "planet": case.planet.name,
        "gravity": case.gravity,
        "duration_s": float(case.duration_s),
        "dt_s": float(case.dt_s),
        "output_dt_s": float(case.output_dt_s),
        "engines": ",".join(trajectories),
        "recorded": ",".join(result.recorded),
        "pairs": ",".join(differences),
        **scene.origin,
    }
    case_values = rr.AnyValues()
    for key, value in info.items():
        case_values.with_component_from_data(key, value)
    rec.send_property("case", case_values)
    if properties:
        provenance = rr.AnyValues()
        for key, value in properties.items():
            provenance.with_component_from_data(str(key), str(value))
        rec.send_property("provenance", provenance)
