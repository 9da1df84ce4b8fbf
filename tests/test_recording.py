"""The Rerun recording (harness.sinks.recording), read back with rerun.chunk.RrdReader.

Inputs are real engine runs (AFRC and the reference on NESC case 6, cut to
2 s); the difference frames are made here (the compare module is not this
test's subject).  Every number the recording carries for comparison must
come back bit for bit, on sim_time = round(time * 1e9) ns exactly."""

from __future__ import annotations

import dataclasses
import re
import sys
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pyarrow as pa
import pytest

rr = pytest.importorskip("rerun")
from rerun.chunk import RrdReader  # noqa: E402
from scipy.spatial.transform import Rotation  # noqa: E402

from harness import engines  # noqa: E402
from harness.models import rotations  # noqa: E402
from harness.case import load_case  # noqa: E402
from harness.sinks.palette import ENGINE_COLORS  # noqa: E402
from harness.sinks.recording import LiveView, view  # noqa: E402
from harness.sinks.recording import write_recording as _write_result  # noqa: E402
from harness.vehicle import load_vehicle  # noqa: E402

pytestmark = pytest.mark.jsbsim  # these run JSBSim


def _result(case, frames, differences, model, provenance, **more):
    """What the recording reads of a harness.pipeline.Result."""
    judged = dict(identity=None, checks=[], failures={}, metrics={})
    return SimpleNamespace(case=case, frames=frames, differences=differences, model=model, provenance=provenance, recorded={}, band=None, **{**judged, **more})


def write_recording(path, case, frames, differences, model, provenance):
    _write_result(path, _result(case, frames, differences, model, provenance))

ROOT = Path(__file__).resolve().parent.parent
DURATION_S = 2.0
PROPERTIES = {
    "case_sha256": "0" * 64,
    "aircraft_sha256": "f" * 64,
    "rerun_sdk_version": rr.__version__,
    "git_revision": "1234abcd (test)",
}


@pytest.fixture(autouse=True)
def strict_rerun():
    before = rr.strict_mode()
    rr.set_strict_mode(True)
    yield
    rr.set_strict_mode(before)


def _fly(case):
    vehicle = load_vehicle(case.root, case.vehicle, [s.property for s in case.inputs])
    return {"afrc": engines.ENGINES["afrc"](case, vehicle), "reference": engines.ENGINES["reference"](case, vehicle)}


@pytest.fixture(scope="module")
def case():
    return dataclasses.replace(load_case(ROOT / "cases" / "nesc_atmos_06.toml"), duration_s=DURATION_S)


@pytest.fixture(scope="module")
def trajectories(case):
    return _fly(case)


def _difference(a: pd.DataFrame, b: pd.DataFrame) -> pd.DataFrame:
    """A difference frame with the compare module's kinds of names."""
    d = pd.DataFrame({"time": a["time"].to_numpy()})
    dr = a[[f"gePosition_ft_{k}" for k in "XYZ"]].to_numpy() - b[[f"gePosition_ft_{k}" for k in "XYZ"]].to_numpy()
    d["position_error_ft"] = np.linalg.norm(dr, axis=1)
    for i, k in enumerate("XYZ"):
        d[f"position_ecef_ft_{k}"] = dr[:, i]
    d["altitude_ft"] = a["altitudeMsl_ft"] - b["altitudeMsl_ft"]
    for k, axis in zip("NED", "XYZ"):
        d[f"velocity_ned_fps_{k}"] = a[f"feVelocity_ft_s_{axis}"] - b[f"feVelocity_ft_s_{axis}"]
    q = [f"quatEcefToBody_{i}" for i in range(4)]
    d["attitude_error_rad"] = rotations.attitude_error_rad(a[q].to_numpy(), b[q].to_numpy())
    for k in ("Roll", "Pitch", "Yaw"):
        d[f"euler_deg_{k}"] = a[f"eulerAngle_deg_{k}"] - b[f"eulerAngle_deg_{k}"]
        d[f"rates_deg_s_{k}"] = a[f"bodyAngularRateWrtEi_deg_s_{k}"] - b[f"bodyAngularRateWrtEi_deg_s_{k}"]
    for k in "XYZ":
        d[f"gravity_ecef_ftps2_{k}"] = a[f"gravityEcef_ft_s2_{k}"] - b[f"gravityEcef_ft_s2_{k}"]
    d["gravity_magnitude_ftps2"] = a["localGravity_ft_s2"] - b["localGravity_ft_s2"]
    d["density_slug_ft3"] = a["airDensity_slug_ft3"] - b["airDensity_slug_ft3"]
    d["mach"] = a["mach"] - b["mach"]
    return d


@pytest.fixture(scope="module")
def differences(trajectories):
    forward = _difference(trajectories["afrc"], trajectories["reference"])
    # A second pair on a grid of thirds of a second (not exact in binary),
    # so that round(time * 1e9) is a real rounding.
    backward = -forward.drop(columns="time")
    backward.insert(0, "time", np.arange(len(forward)) / 3.0)
    return {"afrc-reference": forward, "reference-afrc": backward}


@pytest.fixture(scope="module")
def model_differences(trajectories):
    t = trajectories["afrc"]["time"].to_numpy()
    rng = np.random.default_rng(8)  # arbitrary float64 bits, not a physical result
    cols = {"time": t, "gravity/J8-J2_ftps2": rng.normal(size=t.size) * 1e-3}
    cols.update({f"gravity/J8_ecef_ftps2_{k}": rng.normal(size=t.size) for k in "XYZ"})
    cols["geodesy/fukushima_lat_error_rad"] = rng.normal(size=t.size) * 1e-16
    cols["frames/ned_to_lv_deg"] = rng.normal(size=t.size)
    cols.update({f"frames/euler_lv_deg_{k}": rng.normal(size=t.size) for k in ("Roll", "Pitch", "Yaw")})
    return pd.DataFrame(cols)


@pytest.fixture(scope="module")
def rrd(tmp_path_factory, case, trajectories, differences, model_differences):
    path = tmp_path_factory.mktemp("rec") / "case.rrd"
    rr.set_strict_mode(True)
    write_recording(path, case, trajectories, differences, model_differences, PROPERTIES)
    return path


class Recording:
    """The chunks of one .rrd, by entity: temporal data concatenated in time
    order, static components merged."""

    def __init__(self, path: Path):
        reader = RrdReader(path)
        self.recordings = reader.recordings()
        self.blueprints = reader.blueprints()
        self.temporal: dict[str, list[pa.RecordBatch]] = {}
        self.static: dict[str, dict] = {}
        for chunk in reader.stream():
            batch = chunk.to_record_batch()
            if chunk.is_static:
                row = batch.to_pylist()[-1]
                self.static.setdefault(chunk.entity_path, {}).update(row)
            else:
                self.temporal.setdefault(chunk.entity_path, []).append(batch)
        # each row of the blueprint with the entity it belongs to ("view/<id>", "view/<id>/ScalarAxis", "container/<id>", ...)
        self.blueprint_entities = [(chunk.entity_path.strip("/"), row) for chunk in reader.stream(store=self.blueprints[0])
                                   for row in chunk.to_record_batch().to_pylist()] if self.blueprints else []
        self.blueprint_rows = [row for _, row in self.blueprint_entities]

    @property
    def entities(self) -> set[str]:
        return set(self.temporal) | set(self.static)

    def scalars(self, entity: str) -> tuple[np.ndarray, np.ndarray]:
        """(sim_time int64 ns, values float64 of shape (rows, series))."""
        table = pa.Table.from_batches(self.temporal[entity]).sort_by("sim_time")
        t_ns = table.column("sim_time").combine_chunks().cast(pa.int64()).to_numpy()
        lists = table.column("Scalars:scalars").combine_chunks()
        values = lists.flatten().to_numpy(zero_copy_only=False)
        assert values.dtype == np.float64
        return t_ns, values.reshape(len(table), -1)

    def column(self, entity: str, name: str) -> list:
        table = pa.Table.from_batches(self.temporal[entity]).sort_by("sim_time")
        return table.column(name).to_pylist()


@pytest.fixture(scope="module")
def recording(rrd) -> Recording:
    return Recording(rrd)


def _bits(a) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


def _ns(times) -> np.ndarray:
    return np.array([round(t * 1e9) for t in times], dtype=np.int64)


# Independent of the module: the entity and series index of a difference column.
_COMPONENTS = {"X": 0, "Y": 1, "Z": 2, "N": 0, "E": 1, "D": 2, "Roll": 0, "Pitch": 1, "Yaw": 2}


def _where(column: str) -> tuple[str, int | None]:
    m = re.fullmatch(r"(.+)_(X|Y|Z|N|E|D|Roll|Pitch|Yaw)", column)
    return (m[1], _COMPONENTS[m[2]]) if m else (column, None)


def test_differences_come_back_bit_for_bit(recording, differences):
    checked = 0
    for pair, frame in differences.items():
        for column in frame.columns.drop("time"):
            leaf, k = _where(column)
            t_ns, values = recording.scalars(f"/diff/{pair}/{leaf}")
            assert np.array_equal(t_ns, _ns(frame["time"])), (pair, column)
            got = values[:, 0 if k is None else k]
            assert np.array_equal(_bits(got), _bits(frame[column].to_numpy())), (pair, column)
            checked += 1
    assert checked == sum(len(f.columns) - 1 for f in differences.values())
    # one entity per vector, components in X/Y/Z, N/E/D, Roll/Pitch/Yaw order
    assert recording.scalars("/diff/afrc-reference/position_ecef_ft")[1].shape[1] == 3
    assert recording.static["/diff/afrc-reference/velocity_ned_fps"]["SeriesLines:names"] == [
        "afrc-reference N", "afrc-reference E", "afrc-reference D"]
    assert recording.static["/diff/reference-afrc/euler_deg"]["SeriesLines:names"] == [
        "reference-afrc Roll", "reference-afrc Pitch", "reference-afrc Yaw"]
    assert recording.scalars("/diff/afrc-reference/position_error_ft")[1].shape[1] == 1


def test_sim_time_is_exact_integer_nanoseconds(recording, differences):
    # time = k / 3 s: 1/3 s is 333333333.33 ns, so the ns are rounded, not truncated
    t_ns, _ = recording.scalars("/diff/reference-afrc/mach")
    assert t_ns[1] == 333_333_333 and t_ns[2] == 666_666_667
    assert np.array_equal(t_ns, _ns(differences["reference-afrc"]["time"]))


def test_model_differences_grouped_and_exact(recording, model_differences):
    t_ns, v = recording.scalars("/model/gravity/J8_ecef_ftps2")
    assert np.array_equal(t_ns, _ns(model_differences["time"]))
    assert np.array_equal(_bits(v), _bits(model_differences[[f"gravity/J8_ecef_ftps2_{k}" for k in "XYZ"]].to_numpy()))
    for entity, column in [
        ("/model/gravity/J8-J2_ftps2", "gravity/J8-J2_ftps2"),
        ("/model/geodesy/fukushima_lat_error_rad", "geodesy/fukushima_lat_error_rad"),
        ("/model/frames/ned_to_lv_deg", "frames/ned_to_lv_deg"),
    ]:
        assert np.array_equal(_bits(recording.scalars(entity)[1][:, 0]), _bits(model_differences[column].to_numpy()))
    assert recording.scalars("/model/frames/euler_lv_deg")[1].shape[1] == 3


def test_engine_entities(recording, trajectories):
    for engine, frame in trajectories.items():
        for entity, columns in [
            ("position/gePosition_ft", [f"gePosition_ft_{k}" for k in "XYZ"]),
            ("position/latitude_deg", ["latitude_deg"]),
            ("position/longitude_deg", ["longitude_deg"]),
            ("altitude/altitudeMsl_ft", ["altitudeMsl_ft"]),
            ("velocity/feVelocity_ft_s", [f"feVelocity_ft_s_{k}" for k in "XYZ"]),
            ("attitude/eulerAngle_deg", [f"eulerAngle_deg_{k}" for k in ("Roll", "Pitch", "Yaw")]),
            ("attitude/quatEcefToBody", [f"quatEcefToBody_{i}" for i in range(4)]),
            ("rates/bodyAngularRateWrtEi_deg_s", [f"bodyAngularRateWrtEi_deg_s_{k}" for k in ("Roll", "Pitch", "Yaw")]),
            ("gravity/gravityEcef_ft_s2", [f"gravityEcef_ft_s2_{k}" for k in "XYZ"]),
            ("gravity/localGravity_ft_s2", ["localGravity_ft_s2"]),
            ("air/airDensity_slug_ft3", ["airDensity_slug_ft3"]),
            ("air/mach", ["mach"]),
            ("loads/aero_bodyMoment_ftlbf", [f"aero_bodyMoment_ftlbf_{k}" for k in "LMN"]),
        ]:
            t_ns, values = recording.scalars(f"/{engine}/{entity}")
            assert np.array_equal(t_ns, _ns(frame["time"]))
            assert np.array_equal(_bits(values), _bits(frame[columns].to_numpy())), (engine, entity)
        # series named after the engine, in the engine's fixed colour
        style = recording.static[f"/{engine}/air/mach"]
        assert style["SeriesLines:names"] == [engine]
        r, g, b = ENGINE_COLORS[engine]
        assert style["SeriesLines:colors"] == [(r << 24) | (g << 16) | (b << 8) | 0xFF]
    # an engine's own columns are logged too
    assert "/afrc/other/tp_hdot_ft_s" in recording.entities
    assert not any(e.startswith("/reference/other/tp_") for e in recording.entities)
    # the trees and the 3D scenes
    for prefix in ("/afrc/", "/reference/", "/diff/afrc-reference/", "/diff/reference-afrc/", "/model/gravity/", "/ecef/", "/ned/"):
        assert any(e.startswith(prefix) for e in recording.entities), prefix
    assert "/ecef/earth" in recording.static and "/ecef/afrc/trajectory" in recording.static
    for engine in trajectories:
        assert f"/ned/{engine}/vehicle" in recording.temporal
        assert "Boxes3D:half_sizes" in recording.static[f"/ned/{engine}/vehicle"]


def test_recording_properties(recording, case):
    assert recording.static["/__properties"]["RecordingInfo:name"] == [case.name]
    assert recording.static["/__properties/case"]["name"] == [case.name]
    provenance = recording.static["/__properties/provenance"]
    assert {k: v[0] for k, v in provenance.items() if k != "rerun.controls.RowId"} == PROPERTIES


def test_blueprint_saved(recording):
    assert len(recording.blueprints) == 1
    assert recording.blueprints[0].application_id == recording.recordings[0].application_id
    origins = {row["ViewBlueprint:space_origin"][0] for row in recording.blueprint_rows if row.get("ViewBlueprint:space_origin")}
    assert {"/ned", "/ecef", "/diff/afrc-reference/position_ecef_ft", "/model/gravity/J8_ecef_ftps2"} <= origins
    names = {row["ViewBlueprint:display_name"][0] for row in recording.blueprint_rows if row.get("ViewBlueprint:display_name")}
    assert {"eulerAngle (deg)", "gravityEcef (ft/s^2)", "mach", "position error (ft)", "gravity J8-J2 (ft/s^2)"} <= names
    assert "bodyAngularRateWrtEi (deg/s): flat, range 0" in names  # the sphere does not turn
    # whole names with units, not column names cut to the view's width; no absolute ECEF position overlaid
    assert not [n for n in names if "_" in n] and not [n for n in names if n.startswith(("gePosition", "eiPosition"))], names
    tabs = {row["ContainerBlueprint:display_name"][0] for row in recording.blueprint_rows if row.get("ContainerBlueprint:display_name")}
    assert {"position", "attitude", "rates", "gravity", "air data", "model", "afrc-reference", "3D"} <= tabs
    assert any(row.get("TimePanelBlueprint:timeline") == ["sim_time"] for row in recording.blueprint_rows)


def test_new_columns_appear_without_code_changes(tmp_path, case, trajectories, differences, model_differences):
    diff = differences["afrc-reference"].copy()
    diff["foo_ft"] = np.linspace(-1.0, 1.0, len(diff))
    for k in "NED":
        diff[f"bar_ft_{k}"] = np.full(len(diff), float("NED".index(k)))
    model = model_differences.copy()
    model["winds/shear_fps_X"] = 1.5
    path = tmp_path / "new.rrd"
    write_recording(path, case, trajectories, {"afrc-reference": diff}, model, PROPERTIES)
    rec = Recording(path)
    assert np.array_equal(_bits(rec.scalars("/diff/afrc-reference/foo_ft")[1][:, 0]), _bits(diff["foo_ft"].to_numpy()))
    assert np.array_equal(rec.scalars("/diff/afrc-reference/bar_ft")[1][0], [0.0, 1.0, 2.0])
    assert rec.scalars("/model/winds/shear_fps")[1].shape[1] == 1
    views = {row["ViewBlueprint:space_origin"][0] for row in rec.blueprint_rows if row.get("ViewBlueprint:space_origin")}
    assert "/diff/afrc-reference/foo_ft" in views  # in the "other" tab


def test_each_call_is_a_fresh_recording(tmp_path, case, trajectories, differences):
    first, second = tmp_path / "first.rrd", tmp_path / "second.rrd"
    extra = differences["afrc-reference"].assign(only_in_first_ft=1.0)
    write_recording(first, case, trajectories, {"afrc-reference": extra}, None, {})
    write_recording(second, case, trajectories, {"reference-afrc": differences["reference-afrc"]}, None, {})
    a, b = Recording(first), Recording(second)
    assert a.recordings[0].recording_id != b.recordings[0].recording_id
    assert "/diff/afrc-reference/only_in_first_ft" in a.entities
    assert not any(e.startswith("/diff/afrc-reference") for e in b.entities)
    assert "/__properties/provenance" not in b.entities
    assert "/model" not in {e[:6] for e in b.entities}


def test_vehicle_attitude_and_local_position(tmp_path, case):
    """In /ned the vehicle's body x axis points along the heading of its Euler
    angles (checked with scipy's own xyzw convention), and a dropped sphere
    falls along +down."""
    euler_deg = (10.0, 20.0, 30.0)  # roll, pitch, yaw
    tilted = dataclasses.replace(case, initial=dataclasses.replace(case.initial, roll_deg=euler_deg[0], pitch_deg=euler_deg[1], yaw_deg=euler_deg[2]))
    vehicle = load_vehicle(tilted.root, tilted.vehicle, [s.property for s in tilted.inputs])
    frames = {"afrc": engines.ENGINES["afrc"](tilted, vehicle)}
    path = tmp_path / "tilted.rrd"
    write_recording(path, tilted, frames, {}, None, {})
    rec = Recording(path)
    q_xyzw = np.array(rec.column("/ned/afrc/vehicle", "Transform3D:quaternion"), dtype=float)
    ned = np.array(rec.column("/ned/afrc/vehicle", "Transform3D:translation"), dtype=float)
    q_xyzw = q_xyzw.reshape(len(q_xyzw), 4)
    ned = ned.reshape(len(ned), 3)
    body_axes_in_ned = Rotation.from_quat(q_xyzw[0]).as_matrix()  # columns: body x, y, z in NED
    phi, theta, psi = np.radians(euler_deg)
    T_ned2b = rotations.dcm_from_euler(phi, theta, psi)
    assert np.max(np.abs(body_axes_in_ned - T_ned2b.T)) < 1e-6  # float32 pictures: 1e-7 rad resolution
    # heading 30 deg, pitch up 20 deg: the nose points north-east and up
    nose = body_axes_in_ned[:, 0]
    assert nose[0] > 0 and nose[1] > 0 and nose[2] < 0
    assert np.all(ned[0] == 0.0)
    # 2 s of fall from rest: about g t^2 / 2 = 64 ft down, drift far below a foot
    assert 60.0 < ned[-1, 2] < 66.0 and np.max(np.abs(ned[:, :2])) < 1.0


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="display detection is by DISPLAY / WAYLAND_DISPLAY on Linux")
def test_no_viewer_is_a_clear_error(tmp_path, monkeypatch, case, trajectories, differences):
    for var in ("DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET"):
        monkeypatch.delenv(var, raising=False)
    with pytest.raises(RuntimeError, match="no display"):
        LiveView(case)
    path = tmp_path / "saved.rrd"
    write_recording(path, case, trajectories, differences, None, PROPERTIES)
    with pytest.raises(RuntimeError, match="no display"):
        view(path)
    with pytest.raises(RuntimeError, match="no such file"):
        view(tmp_path / "missing.rrd")


def _received(memory, tmp_path, name):
    """What a memory sink has received, read as an .rrd."""
    path = tmp_path / name
    path.write_bytes(memory.drain_as_bytes())
    return Recording(path)


def test_live_view_streams_each_engine_before_the_run_ends(tmp_path, case, trajectories, differences, model_differences):
    """--spawn: an engine's series reach the viewer as soon as it has flown,
    before the next engine and the differences; the blueprint comes last."""
    rec = rr.RecordingStream("harness", recording_id="live-test")
    memory = rec.memory_recording()
    live = LiveView(case, rec=rec)
    first, second = list(trajectories)[:2]
    live.engine(first, trajectories[first])
    rec.flush()
    early = _received(memory, tmp_path, "early.rrd")
    assert any(e.startswith(f"/{first}/") for e in early.entities)
    assert not any(e.startswith(f"/{second}/") or e.startswith("/diff/") for e in early.entities)
    t, v = early.scalars(f"/{first}/altitude/altitudeMsl_ft")
    assert np.array_equal(v[:, 0], trajectories[first]["altitudeMsl_ft"].to_numpy())  # bit for bit
    memory = rec.memory_recording()  # a second sink: it receives what follows
    live.engine(second, trajectories[second])
    live.finish(_result(case, trajectories, differences, model_differences, PROPERTIES))
    late = _received(memory, tmp_path, "late.rrd")
    pair = next(iter(differences))
    assert any(e.startswith(f"/{second}/") for e in late.entities)
    assert not any(e.startswith(f"/{first}/") for e in late.entities)  # sent once, early
    assert any(e.startswith(f"/diff/{pair}/") for e in late.entities)
    assert late.blueprints, "the default blueprint is sent at the end"


def test_live_view_streams_rows_while_an_engine_flies(tmp_path, case, trajectories):
    """Rows handed over mid-flight, then the finished trajectory: every
    entity ends with each output time once, the values bit for bit, and a
    column added at the end (here loadFactor_total) complete."""
    name = next(iter(trajectories))
    frame = trajectories[name].copy()
    frame["loadFactor_total"] = np.linspace(0.0, 1.0, len(frame))
    rows = frame.drop(columns=["loadFactor_total"]).to_dict("records")
    rec = rr.RecordingStream("harness", recording_id="rows-test")
    memory = rec.memory_recording()
    live = LiveView(case, rec=rec)
    live.rows(name, 0, rows[:3])
    live.rows(name, 3, rows[3:5])
    rec.flush()
    early = _received(memory, tmp_path, "early.rrd")
    t_early, v_early = early.scalars(f"/{name}/altitude/altitudeMsl_ft")
    assert len(t_early) == 5
    memory = rec.memory_recording()
    live.engine(name, frame)
    rec.flush()
    late = _received(memory, tmp_path, "late.rrd")
    t_late, v_late = late.scalars(f"/{name}/altitude/altitudeMsl_ft")
    times = np.concatenate([t_early, t_late])
    assert np.array_equal(times, np.rint(frame["time"].to_numpy() * 1e9).astype(np.int64))
    assert np.array_equal(np.concatenate([v_early, v_late])[:, 0], frame["altitudeMsl_ft"].to_numpy())
    assert f"/{name}/entry/loadFactor_total" not in early.entities
    assert late.scalars(f"/{name}/entry/loadFactor_total")[1].shape[0] == len(frame)


def _names(recording) -> dict[str, str]:
    """Display name of each blueprint container and view, by entity path."""
    out = {}
    for path, row in recording.blueprint_entities:
        name = (row.get("ContainerBlueprint:display_name") or row.get("ViewBlueprint:display_name") or [None])[0]
        if name is not None:
            out[path] = name
    return out


def _containers(recording) -> dict[str, list[str]]:
    """The blueprint's containers by display name: the display names of
    what each holds, in order (a name that recurs: its last)."""
    names = _names(recording)
    return {names[path]: [names.get(c.strip("/"), c) for c in row["ContainerBlueprint:contents"]]
            for path, row in recording.blueprint_entities if row.get("ContainerBlueprint:contents") and path in names}


def test_the_first_tab_is_the_summary_of_the_differences_in_log10(recording, differences):
    tabs = _containers(recording)
    assert tabs["quantities"][0] == "summary"
    assert tabs["summary"] == ["log10 position difference (ft)", "log10 altitude difference (ft)", "log10 attitude difference (rad)", "events"]
    for pair, frame in differences.items():
        for column in ("position_error_ft", "altitude_ft", "attitude_error_rad"):
            t_ns, values = recording.scalars(f"/summary/{pair}/{column}")
            assert np.array_equal(t_ns, _ns(frame["time"]))
            v = np.abs(frame[column].to_numpy())
            expected = np.full(v.shape, np.nan)
            expected[v > 0] = np.log10(v[v > 0])  # numpy's log10, independent of the module's masking
            assert np.array_equal(values[:, 0], expected, equal_nan=True), (pair, column)


def test_a_flat_quantity_gets_a_fixed_axis_and_its_range_in_the_name(recording, trajectories):
    # case 6 drops straight down at the equator: latitude 0 +- round-off
    lat = np.concatenate([f["latitude_deg"].to_numpy() for f in trajectories.values()])
    spread = lat.max() - lat.min()
    assert spread < 1e-9
    views = {name: path for path, name in _names(recording).items() if path.startswith("view/")}
    axes = {path.rsplit("/", 1)[0]: row["ScalarAxis:range"][0] for path, row in recording.blueprint_entities if row.get("ScalarAxis:range")}
    latitude = [name for name in views if name.startswith("latitude (deg)")]
    assert latitude == [f"latitude (deg): flat, range {spread:.2g}"]
    # centred on the value, a thousandth of a degree either side: the noise is not magnified
    assert np.allclose(axes[views[latitude[0]]], [lat.mean() - 1e-3, lat.mean() + 1e-3], rtol=0, atol=1e-12)
    # a quantity that moves keeps Rerun's own axis: the altitude (30,000 ft, falling) has none fixed
    assert views["altitudeMsl (ft)"] not in axes


def test_the_events_of_a_case_are_on_the_timeline(tmp_path, trajectories, differences, model_differences):
    from harness.compare.tolerances import Check
    from harness.sinks.recording import case_events

    hl10 = dataclasses.replace(load_case(ROOT / "cases" / "hl10_boost.toml"), duration_s=DURATION_S)
    passed = Check("hl10_boost", "close", "afrc-reference", "position_error_ft", "max", 1e-9, 1e-8, "why")
    failed = Check("hl10_boost", "tight", "afrc-reference", "attitude_error_rad", "final", 2e-9, 1e-9, "why", passed=False, why="2e-09 exceeds the limit 1e-09")
    skipped = Check("hl10_boost", "other", "afrc-jsbsim", "position_error_ft", "max", float("nan"), 1.0, "why", skipped="jsbsim not flown")
    result = _result(hl10, trajectories, differences, model_differences, PROPERTIES, checks=[passed, failed, skipped], failures={"jsbsim": "its child aborted"},
                     metrics={"afrc-reference": {"position_error_ft": {"t_max": 0.4}}})
    events = case_events(hl10, result)
    # within the run (DURATION_S = 2 s): the thrust lit and the elevator's first ramp; the aileron doublet (10-13 s) is after it
    assert events == [
        (0.0, "INFO", "input fcs/thrust-lbs steps to 20000"),
        (0.0, "INFO", "input fcs/elevator-pos-rad reaches 0"),
        (0.0, "ERROR", "jsbsim failed: its child aborted"),
        (0.4, "INFO", "tolerance close: afrc-reference position_error_ft max 1e-09 <= 1e-08: pass"),
        (2.0, "WARN", "tolerance tight: afrc-reference attitude_error_rad final 2e-09 <= 1e-09: FAIL: 2e-09 exceeds the limit 1e-09"),
    ]
    path = tmp_path / "events.rrd"
    _write_result(path, result)
    back = Recording(path)
    assert back.column("/events", "TextLog:text") == [[text] for _, _, text in events]
    assert back.column("/events", "TextLog:level") == [[level] for _, level, _ in events]
    t_ns = pa.Table.from_batches(back.temporal["/events"]).sort_by("sim_time").column("sim_time").combine_chunks().cast(pa.int64()).to_numpy()
    assert np.array_equal(t_ns, _ns([t for t, _, _ in events]))


def _renders() -> str | None:
    """Why Rerun's viewer cannot render here (None: it can): it needs a
    Vulkan driver, Mesa's software one is enough (.ci/run installs
    mesa-vulkan-drivers)."""
    if not list(Path("/usr/share/vulkan/icd.d").glob("*.json")):
        return "no Vulkan driver (Debian: apt-get install mesa-vulkan-drivers)"
    if not (Path(sys.executable).parent / "rerun").is_file():
        return "no rerun viewer beside this Python"
    return None


@pytest.mark.skipif(_renders() is not None, reason=str(_renders()))
def test_the_viewer_opens_on_the_summary_and_draws_it(rrd, tmp_path):
    """The recording in a real, headless Rerun viewer (Mesa's software
    Vulkan): every view of the summary tab is shown, no view reports a
    visualizer error, and a screenshot is drawn."""
    import socket

    from rerun.experimental import ViewerClient

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    client = ViewerClient.spawn(headless=True, port=port, hide_welcome_screen=True, executable_path=str(Path(sys.executable).parent / "rerun"))
    try:
        client.open(str(rrd))
        state = client.get_state()
        for _ in range(50):
            if not state.loading:
                break
            time.sleep(0.2)
            state = client.get_state()
        views = {v.name: v for v in state.views}
        for name in ("log10 position difference (ft)", "log10 altitude difference (ft)", "log10 attitude difference (rad)", "events"):
            assert name in views and views[name].visible, sorted(views)
        assert not {v.name: v.reports for v in state.views if v.reports}
        shot = tmp_path / "viewer.png"
        client.save_screenshot(str(shot))
    finally:
        client.quit()
    import matplotlib.image

    pixels = matplotlib.image.imread(shot)
    assert pixels.shape[0] >= 1000 and pixels.shape[1] >= 1900 and float(pixels[..., :3].std()) > 0.02


def _explanation(case_sha256: str) -> dict:
    """A small explanation of harness explain's shape (harness.explain)."""
    from harness.sinks.explanation import UNITS

    gap = {q: {"max": 1e-3, "final": 1e-3} for q in UNITS}
    rung = {"cause": "wind sampling", "why": "the wind one step late", "gap_after": {q: {"max": 1e-5, "final": 1e-5} for q in UNITS},
            "moves": {q: {"max": 9.9e-4, "final": 9.9e-4} for q in UNITS}}
    return {"case": "nesc_atmos_06", "case_sha256": case_sha256, "dt_s": 0.001, "truth_error": {q: 1e-12 for q in UNITS}, "convergence": [],
            "attribution": {"pair": "afrc-jsbsim", "gap": gap, "same": ["gravity J2"], "forward": [rung], "reverse": [rung],
                            "residual": rung["gap_after"], "residual_fraction": {q: 0.01 for q in UNITS}}}


def test_an_explanation_of_the_same_case_file_is_its_own_tab(tmp_path, case, trajectories, differences, model_differences):
    import hashlib
    import json

    from harness.sinks.explanation import markdown
    from harness.sinks.files import explanation_document

    digest = hashlib.sha256(Path(case.path).read_bytes()).hexdigest()
    result = _result(case, trajectories, differences, model_differences, {**PROPERTIES, "case_file_sha256": digest})
    (tmp_path / "explain").mkdir()
    saved = tmp_path / "explain" / "explain.json"
    assert explanation_document(result, tmp_path) is None  # none there
    for stale in (_explanation("0" * 64), {"case_sha256": digest}, "not an explanation"):  # another version of the case; not one at all
        saved.write_text(json.dumps(stale))
        assert explanation_document(result, tmp_path) is None
    saved.write_text("{not json")
    assert explanation_document(result, tmp_path) is None
    surrogate = {**_explanation(digest), "case": "\ud800"}  # JSON may hold a lone surrogate; Rerun cannot store it
    saved.write_text(json.dumps(surrogate))
    assert explanation_document(result, tmp_path) is None
    saved.write_text(json.dumps(_explanation(digest)))
    document = explanation_document(result, tmp_path)
    assert document == markdown(_explanation(digest), {})
    path = tmp_path / "explained.rrd"
    _write_result(path, result, document)
    back = Recording(path)
    assert back.static["/explain/summary"]["TextDocument:text"] == [markdown(_explanation(digest), {})]
    assert _containers(back)["quantities"][-1] == "explain"
    # and without one, no such tab
    plain = tmp_path / "plain.rrd"
    _write_result(plain, result)
    assert "explain" not in _containers(Recording(plain))["quantities"]


def test_one_engine_flown_still_leads_with_its_events(tmp_path, case, trajectories):
    from harness.compare.tolerances import Check

    check = Check(case.name, "flat", "afrc-nesc", "altitude_ft", "band_ratio", 0.5, 1.0, "why")
    result = _result(case, {"afrc": trajectories["afrc"]}, {}, None, PROPERTIES, checks=[check])
    path = tmp_path / "one.rrd"
    _write_result(path, result)
    back = Recording(path)
    tabs = _containers(back)
    assert tabs["quantities"][0] == "summary" and tabs["summary"] == ["events"]
    assert back.column("/events", "TextLog:text") == [["tolerance flat: afrc-nesc altitude_ft band_ratio 0.5 <= 1: pass"]]
