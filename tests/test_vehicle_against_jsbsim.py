"""harness.vehicle against the jsbsim wheel itself: each vehicle loaded both
in JSBSim and with load_vehicle, JSBSim placed at many states through its
ICs, its input properties fed to Vehicle.loads, and the forces, moments,
named function values and mass properties compared with what JSBSim
reports.  Then the sign conventions on their own (physics, not the wheel),
and every kind of file the reader must refuse."""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np
import pytest

from harness.vehicle import ENGINE_PROPERTIES, VehicleError, load_vehicle

pytestmark = pytest.mark.jsbsim  # these run JSBSim

ROOT = Path(__file__).resolve().parent.parent
DATA = Path(__file__).resolve().parent / "data"
NESC = ("nesc_sphere", "nesc_sphere_cd0", "nesc_brick", "nesc_brick_damped")
LIFTING_BODY_INPUTS = ("fcs/thrust-lbs",)

# The largest |harness - JSBSim| / max|JSBSim| over a vector: 1e-12 is the
# promise; the replica follows JSBSim's order of operations, so it is 0.
RTOL = 1e-12


# --------------------------------------------------------------------------
# JSBSim, placed by its ICs


class Wheel:
    def __init__(self, root: Path, name: str):
        import jsbsim

        self.fdm = jsbsim.FGFDMExec(str(root), None)
        self.fdm.set_debug_level(0)
        assert self.fdm.load_model(name)

    def place(self, state: dict, settings: dict):
        fdm = self.fdm
        fdm["ic/terrain-elevation-ft"] = 0.0
        for key in ("ic/h-agl-ft", "ic/lat-geod-deg", "ic/long-gc-deg", "ic/u-fps", "ic/v-fps", "ic/w-fps",
                    "ic/p-rad_sec", "ic/q-rad_sec", "ic/r-rad_sec", "ic/phi-deg", "ic/theta-deg", "ic/psi-true-deg"):
            fdm[key] = state[key]
        for key, value in settings.items():
            fdm[key] = value
        fdm.run_ic()

    def vec(self, pattern: str, axes: str) -> np.ndarray:
        return np.array([self.fdm[pattern.format(a)] for a in axes])


def states(n: int, seed: int):
    """Random states: every alpha and beta (flying backwards too), Mach 0
    to about 3, altitude to 60,000 ft, rates to 1 rad/s."""
    rng = np.random.default_rng(seed)
    out = []
    for i in range(n):
        speed = rng.uniform(0.5, 3500.0) if i % 7 else rng.uniform(0.0, 2.0)
        direction = rng.normal(size=3)
        if i % 3:
            direction[0] = abs(direction[0]) * 3  # mostly forward flight
        u, v, w = speed * direction / np.linalg.norm(direction)
        out.append({
            "ic/h-agl-ft": rng.uniform(0.0, 60000.0), "ic/lat-geod-deg": rng.uniform(-80, 80),
            "ic/long-gc-deg": rng.uniform(-180, 180), "ic/u-fps": u, "ic/v-fps": v, "ic/w-fps": w,
            "ic/p-rad_sec": rng.uniform(-1, 1), "ic/q-rad_sec": rng.uniform(-1, 1), "ic/r-rad_sec": rng.uniform(-1, 1),
            "ic/phi-deg": rng.uniform(-180, 180), "ic/theta-deg": rng.uniform(-89, 89), "ic/psi-true-deg": rng.uniform(0, 360),
        })
    return out


# Values for the declared properties: table breakpoints exactly, between,
# and beyond both ends.
SETTINGS = {
    "fcs/flap-deg": (0.0, 10.0, 30.0, 5.0, 17.5, 40.0, -5.0),
    "fcs/spoiler-norm": (0.0, 0.25, 1.0),
    "fcs/thrust-lbs": (0.0, 1500.0, 4321.5),
    "fcs/trim-moment-norm": (0.5, -1.0),
    # the F-16 converted from DAVE-ML (harness import-daveml): its control laws'
    # switches and commands, sticks beyond their limits too
    "daveml/F16_control/input/sasOn": (0.0, 1.0, 1.0, 0.0, 1.0),
    "daveml/F16_control/input/apOn": (0.0, 0.0, 1.0, 1.0),
    "daveml/F16_control/input/longStk": (0.0, 0.3, -1.5, 0.8),
    "daveml/F16_control/input/latStk": (0.0, -0.4, 1.2),
    "daveml/F16_control/input/pedal": (0.0, 0.7, -0.2),
    "daveml/F16_control/input/throttle": (0.0, 0.5, 1.3, 0.9),
    "daveml/F16_control/input/keasCmd": (287.98, 300.0, 150.0),
    "daveml/F16_control/input/altCmd": (10013.0, 30000.0, 500.0),
    "daveml/F16_control/input/baseChiCmd": (45.0, -170.0, 179.0, 300.0),
    "daveml/F16_control/input/latOffset": (0.0, 2000.0, -5000.0),
    "daveml/F16_gnc/input/sasOn": (1.0, 0.0, 1.0),
    "daveml/F16_gnc/input/apOn": (1.0, 0.0, 1.0, 0.0),
    "daveml/F16_gnc/input/circlePoleSW": (1.0, 0.0),
    "daveml/F16_gnc/input/keasCmd": (287.0, 320.0),
    "daveml/F16_gnc/input/altCmd": (10000.0, 40000.0, 0.0),
}


def settings_for(vehicle, i: int) -> dict:
    return {p: SETTINGS[p][i % len(SETTINGS[p])] for p in vehicle.declared_properties if p in SETTINGS}


def rel(mine, theirs) -> float:
    mine, theirs = np.asarray(mine, float), np.asarray(theirs, float)
    scale = np.max(np.abs(theirs))
    diff = np.max(np.abs(mine - theirs))
    return 0.0 if diff == 0.0 else diff / scale


# --------------------------------------------------------------------------
# Vehicles: the shipped ones, the lifting-body fixture, and one generated
# file per aerodynamic axis system


def _axis_block(names, frame, funcs):
    attr = f' frame="{frame}"' if frame else ""
    return "\n".join(f'    <axis name="{n}"{attr}>\n      <function name="aero/axis/{n.lower()}-{i}">{f}</function>\n    </axis>'
                     for i, (n, f) in enumerate(zip(names, funcs)))


_COEFF = "<product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property>{}</product>"
FORCE_FUNCS = (
    _COEFF.format("<sum><value>0.03</value><product><value>0.5</value><abs><property>aero/alpha-rad</property></abs></product></sum>"),
    _COEFF.format("<value>-0.4</value><property>aero/beta-rad</property>"),
    _COEFF.format("<sum><value>0.1</value><product><value>4</value><property>aero/alpha-rad</property></product></sum>"),
)
MOMENT_FUNCS = (
    _COEFF.format("<property>metrics/bw-ft</property><sum><product><value>-0.1</value><property>aero/beta-rad</property></product>"
                  "<product><value>-0.4</value><property>aero/bi2vel</property><property>velocities/p-aero-rad_sec</property></product></sum>"),
    _COEFF.format("<property>metrics/cbarw-ft</property><sum><value>0.01</value><product><value>-0.7</value><property>aero/alpha-rad</property></product></sum>"),
    _COEFF.format("<property>metrics/bw-ft</property><product><value>0.06</value><property>aero/beta-rad</property></product>"),
)
# name -> (force axis names, force frame, moment frame, external moment frame)
AXIS_VARIANTS = {
    "axes_wind": (("DRAG", "SIDE", "LIFT"), None, None, "WIND"),
    "axes_body": (("X", "Y", "Z"), None, "STABILITY", "BODY"),
    "axes_body_frame": (("X", "Y", "Z"), "BODY", "WIND", "WIND"),
    "axes_axial_normal": (("AXIAL", "SIDE", "NORMAL"), None, "BODY", "BODY"),
    "axes_xyz_wind": (("X", "Y", "Z"), "WIND", "STABILITY", "WIND"),
    "axes_xyz_stability": (("X", "Y", "Z"), "STABILITY", "WIND", "BODY"),
}
_VARIANT_XML = """<?xml version="1.0"?>
<fdm_config name="{name}" version="2.0" release="TEST">
  <metrics>
    <wingarea unit="FT2"> 20 </wingarea> <wingspan unit="FT"> 12 </wingspan> <chord unit="FT"> 2 </chord>
    <location name="AERORP" unit="IN"> <x> 80 </x> <y> -3 </y> <z> 6 </z> </location>
  </metrics>
  <mass_balance>
    <ixx unit="SLUG*FT2"> 100 </ixx> <iyy unit="SLUG*FT2"> 200 </iyy> <izz unit="SLUG*FT2"> 250 </izz>
    <ixz unit="SLUG*FT2"> 12 </ixz>
    <emptywt unit="LBS"> 500 </emptywt>
    <location name="CG" unit="IN"> <x> 90 </x> <y> 1 </y> <z> -2 </z> </location>
  </mass_balance>
  <ground_reactions/>
  <propulsion/>
  <external_reactions>
    <moment name="m" frame="{ext_frame}">
      <function> <product> <property>aero/qbar-psf</property> <value>0.01</value> </product> </function>
      <direction> <x> 1 </x> <y> -0.5 </y> <z> 2 </z> </direction>
    </moment>
    <force name="f" frame="{ext_frame}">
      <function> <product> <property>aero/qbar-psf</property> <value>0.2</value> </product> </function>
      <location unit="IN"> <x> 40 </x> <y> 10 </y> <z> -8 </z> </location>
      <direction> <x> -1 </x> <y> 0.2 </y> <z> 0.3 </z> </direction>
    </force>
  </external_reactions>
  <aerodynamics>
{forces}
{moments}
  </aerodynamics>
</fdm_config>
"""


def write_vehicle(root: Path, name: str, xml: str) -> Path:
    folder = root / "aircraft" / name
    folder.mkdir(parents=True, exist_ok=True)
    (folder / f"{name}.xml").write_text(xml)
    return root


@pytest.fixture(scope="module")
def variant_root(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("variants")
    for name, (axes, frame, mframe, ext_frame) in AXIS_VARIANTS.items():
        xml = _VARIANT_XML.format(name=name, ext_frame=ext_frame, forces=_axis_block(axes, frame, FORCE_FUNCS),
                                  moments=_axis_block(("ROLL", "PITCH", "YAW"), mframe, MOMENT_FUNCS))
        write_vehicle(root, name, xml)
    return root


CASES = [("root", n) for n in (*NESC, "f16", "f16_gnc", "f16_courseline")] + [("data", "lifting_body")] + [("variants", n) for n in AXIS_VARIANTS]


def _root(kind, variant_root):
    return {"root": ROOT, "data": DATA, "variants": variant_root}[kind]


def _extra(name):
    return LIFTING_BODY_INPUTS if name == "lifting_body" else ()


# --------------------------------------------------------------------------
# Against the wheel


@pytest.mark.parametrize("kind,name", CASES, ids=[c[1] for c in CASES])
def test_forces_moments_and_named_values_match_the_wheel(kind, name, variant_root):
    root = _root(kind, variant_root)
    vehicle = load_vehicle(root, name, _extra(name))
    wheel = Wheel(root, name)
    worst = 0.0
    for i, state in enumerate(states(60, seed=len(name))):
        settings = settings_for(vehicle, i)
        wheel.place(state, settings)
        props = {p: wheel.fdm[p] for p in vehicle.input_properties}
        props.update(settings)
        loads = vehicle.loads(props)
        pairs = (
            (loads.F_aero_body_lbf, wheel.vec("forces/fb{}-aero-lbs", "xyz")),
            (loads.M_aero_body_ftlbf, wheel.vec("moments/{}-aero-lbsft", "lmn")),
            (loads.F_external_body_lbf, wheel.vec("forces/fb{}-external-lbs", "xyz")),
            (loads.M_external_body_ftlbf, wheel.vec("moments/{}-external-lbsft", "lmn")),
            (loads.F_body_lbf, wheel.vec("forces/fb{}-total-lbs", "xyz")),
            (loads.M_body_ftlbf, wheel.vec("moments/{}-total-lbsft", "lmn")),
        )
        for mine, theirs in pairs:
            worst = max(worst, rel(mine, theirs))
        F, M = vehicle.forces_moments(props)
        assert np.array_equal(F, loads.F_body_lbf) and np.array_equal(M, loads.M_body_ftlbf)
        for prop, value in loads.values.items():
            theirs = wheel.fdm[prop]
            assert value == theirs or (math.isnan(value) and math.isnan(theirs)), (i, prop, value, theirs)
    assert worst <= RTOL, worst


def test_the_fixtures_exercise_what_they_claim(variant_root):
    """Nonzero forces and moments of every kind, so the comparisons mean
    something."""
    vehicle = load_vehicle(DATA, "lifting_body", LIFTING_BODY_INPUTS)
    wheel = Wheel(DATA, "lifting_body")
    wheel.place(states(3, 5)[1], {"fcs/thrust-lbs": 2000.0, "fcs/flap-deg": 17.5, "fcs/spoiler-norm": 0.25})
    for pattern, axes in (("forces/fb{}-aero-lbs", "xyz"), ("moments/{}-aero-lbsft", "lmn"),
                          ("forces/fb{}-external-lbs", "xyz"), ("moments/{}-external-lbsft", "lmn")):
        assert np.all(wheel.vec(pattern, axes) != 0.0), pattern
    assert len(vehicle.defined_properties) > 60
    assert vehicle.declared_properties == {"fcs/flap-deg": 10.0, "fcs/spoiler-norm": 0.0,
                                           "fcs/thrust-lbs": 0.0, "fcs/trim-moment-norm": 0.5}
    assert set(vehicle.input_properties) <= set(ENGINE_PROPERTIES)


def test_declared_properties_default_to_their_values_as_in_jsbsim():
    """Not supplied by the engine: a declared property is its value="..."
    (0 without one), as FGPropertyReader::Load sets it."""
    vehicle = load_vehicle(DATA, "lifting_body", LIFTING_BODY_INPUTS)
    for i, state in enumerate(states(5, 11)):
        wheel = Wheel(DATA, "lifting_body")  # fresh: no setting left from another state
        wheel.place(state, {})
        props = {p: wheel.fdm[p] for p in vehicle.input_properties}
        loads = vehicle.loads(props)
        assert np.array_equal(loads.F_body_lbf, wheel.vec("forces/fb{}-total-lbs", "xyz"))
        assert np.array_equal(loads.M_body_ftlbf, wheel.vec("moments/{}-total-lbsft", "lmn"))
        for prop, default in vehicle.declared_properties.items():
            assert wheel.fdm[prop] == default


@pytest.mark.parametrize("kind,name", CASES, ids=[c[1] for c in CASES])
def test_mass_properties_match_the_wheel(kind, name, variant_root):
    root = _root(kind, variant_root)
    vehicle = load_vehicle(root, name, _extra(name))
    wheel = Wheel(root, name)
    wheel.place(states(1, 0)[0], {})
    fdm = wheel.fdm
    assert vehicle.mass_slug == fdm["inertia/mass-slugs"]
    assert vehicle.weight_lbs == fdm["inertia/weight-lbs"]
    assert np.array_equal(vehicle.cg_in, wheel.vec("inertia/cg-{}-in", "xyz"))
    J = np.asarray(fdm.get_mass_balance().get_J())
    assert np.array_equal(vehicle.inertia_slug_ft2, J), vehicle.inertia_slug_ft2 - J
    for prop, value in vehicle.constants.items():
        assert value == fdm[prop], prop
    assert vehicle.wingarea_ft2 == fdm["metrics/Sw-sqft"]
    assert vehicle.wingspan_ft == fdm["metrics/bw-ft"]
    assert vehicle.chord_ft == fdm["metrics/cbarw-ft"]
    assert np.array_equal(vehicle.aerorp_in, wheel.vec("metrics/aero-rp-{}-in", "xyz"))


def test_lifting_body_mass_properties_are_not_trivial():
    v = load_vehicle(DATA, "lifting_body", LIFTING_BODY_INPUTS)
    J = v.inertia_slug_ft2
    assert np.all(J != 0.0) and np.array_equal(J, J.T)
    assert np.all(v.cg_in != 0.0)
    assert not v.inertia_slug_ft2.flags.writeable and not v.cg_in.flags.writeable


# Each unit the reader supports, in each place it is read, against the wheel.
UNIT_SLOTS = {
    # element -> (units, XML builder)
    "emptywt": ("LBS", "KG", "SLUG", "N"),
    "wingspan": ("FT", "M", "CM", "KM", "IN"),
    "location": ("IN", "FT", "M"),
    "wingarea": ("FT2", "M2", "CM2", "IN2"),
    "ixx": ("SLUG*FT2", "KG*M2"),
    "wing_incidence": ("RAD", "DEG"),
}
_UNIT_XML = """<?xml version="1.0"?>
<fdm_config name="{name}" version="2.0" release="TEST">
  <metrics>
    <wingarea unit="{wingarea}"> 17.3 </wingarea> <wingspan unit="{wingspan}"> 3.7 </wingspan> <chord> 1.1 </chord>
    <wing_incidence unit="{wing_incidence}"> 0.07 </wing_incidence>
    <location name="AERORP" unit="{location}"> <x> 1.3 </x> <y> -0.7 </y> <z> 0.9 </z> </location>
  </metrics>
  <mass_balance{negated}>
    <ixx unit="{ixx}"> 7.7 </ixx> <iyy unit="{ixx}"> 9.1 </iyy> <izz unit="{ixx}"> 11.3 </izz>
    <ixy unit="{ixx}"> 0.3 </ixy> <ixz unit="{ixx}"> -0.6 </ixz> <iyz unit="{ixx}"> 0.2 </iyz>
    <emptywt unit="{emptywt}"> 123.4 </emptywt>
    <location name="CG" unit="{location}"> <x> 1.1 </x> <y> 0.1 </y> <z> -0.2 </z> </location>
    <pointmass name="p">
      <weight unit="{emptywt}"> 5.5 </weight>
      <location name="POINTMASS" unit="{location}"> <x> -2 </x> <y> 1 </y> <z> 0.5 </z> </location>
      <form shape="tube"> <radius unit="{wingspan}"> 0.05 </radius> <length unit="{wingspan}"> 0.4 </length> </form>
    </pointmass>
  </mass_balance>
  <ground_reactions/>
  <propulsion/>
  <aerodynamics/>
</fdm_config>
"""


def test_every_supported_unit_converts_as_jsbsim_does(tmp_path):
    n = max(len(units) for units in UNIT_SLOTS.values())
    for i in range(n):
        name = f"units_{i}"
        units = {slot: options[i % len(options)] for slot, options in UNIT_SLOTS.items()}
        negated = ' negated_crossproduct_inertia="false"' if i % 2 else ""
        write_vehicle(tmp_path, name, _UNIT_XML.format(name=name, negated=negated, **units))
        v = load_vehicle(tmp_path, name)
        wheel = Wheel(tmp_path, name)
        wheel.place(states(1, i)[0], {})
        fdm = wheel.fdm
        assert v.mass_slug == fdm["inertia/mass-slugs"], units
        assert np.array_equal(v.cg_in, wheel.vec("inertia/cg-{}-in", "xyz")), units
        assert np.array_equal(v.inertia_slug_ft2, np.asarray(fdm.get_mass_balance().get_J())), units
        for prop in ("metrics/Sw-sqft", "metrics/bw-ft", "metrics/iw-rad", "metrics/aero-rp-x-in"):
            assert v.constants[prop] == fdm[prop], (units, prop)


# --------------------------------------------------------------------------
# The conventions, from physics


def _one_axis_vehicle(tmp_path, name, axes_xml, cg="<x> 100 </x> <y> 0 </y> <z> 0 </z>",
                      rp="<x> 100 </x> <y> 0 </y> <z> 0 </z>", mass_extra=""):
    xml = f"""<?xml version="1.0"?>
<fdm_config name="{name}" version="2.0" release="TEST">
  <metrics>
    <wingarea> 1 </wingarea> <wingspan> 1 </wingspan> <chord> 1 </chord>
    <location name="AERORP" unit="IN"> {rp} </location>
  </metrics>
  <mass_balance>
    <ixx> 1 </ixx> <iyy> 1 </iyy> <izz> 1 </izz> {mass_extra}
    <emptywt unit="LBS"> 32.174049 </emptywt>
    <location name="CG" unit="IN"> {cg} </location>
  </mass_balance>
  <ground_reactions/>
  <propulsion/>
  <aerodynamics>
{axes_xml}
  </aerodynamics>
</fdm_config>
"""
    write_vehicle(tmp_path, name, xml)
    return load_vehicle(tmp_path, name, ("fcs/x",))


def test_drag_opposes_the_air_velocity_and_lift_is_normal_to_it_upward(tmp_path):
    """F = Tw2b (-D, 0, -L): with alpha = atan2(w, u), beta = asin(v/V),
    drag lies along -(u, v, w)/V, and lift is perpendicular to it with a
    negative body z component at small alpha."""
    v = _one_axis_vehicle(tmp_path, "dl", """
    <axis name="DRAG"> <function> <property>fcs/x</property> </function> </axis>""")
    u, vv, w = 300.0, -40.0, 55.0
    V = math.sqrt(u * u + vv * vv + w * w)
    props = {"aero/alpha-rad": math.atan2(w, u), "aero/beta-rad": math.atan2(vv, math.hypot(u, w)), "fcs/x": 10.0}
    F, _ = v.forces_moments(props)
    assert F == pytest.approx(-10.0 * np.array([u, vv, w]) / V, rel=1e-14)
    lift = _one_axis_vehicle(tmp_path, "lift", """
    <axis name="LIFT"> <function> <property>fcs/x</property> </function> </axis>""")
    F, _ = lift.forces_moments(props)
    assert abs(F @ np.array([u, vv, w])) < 1e-12 and F[2] < 0.0 and np.linalg.norm(F) == pytest.approx(10.0)


def test_positive_side_force_is_to_the_right_of_the_relative_wind(tmp_path):
    v = _one_axis_vehicle(tmp_path, "side", """
    <axis name="SIDE"> <function> <property>fcs/x</property> </function> </axis>""")
    F, _ = v.forces_moments({"aero/alpha-rad": 0.0, "aero/beta-rad": 0.0, "fcs/x": 3.0})
    assert F.tolist() == [0.0, 3.0, 0.0]


def test_lift_ahead_of_the_cg_pitches_the_nose_up(tmp_path):
    """M = M_arp + r x F, r = ARP - CG in body feet (x forward = -x_struct):
    lift 6 in ahead of the CG and 12 in to the right gives +M (nose up) and
    -L (right wing down) of lift * 0.5 ft and lift * 1 ft."""
    v = _one_axis_vehicle(tmp_path, "arm", """
    <axis name="LIFT"> <function> <property>fcs/x</property> </function> </axis>""",
                          rp="<x> 94 </x> <y> 12 </y> <z> 0 </z>")
    _, M = v.forces_moments({"aero/alpha-rad": 0.0, "aero/beta-rad": 0.0, "fcs/x": 8.0})
    assert M.tolist() == pytest.approx([-8.0, 4.0, 0.0], rel=1e-15)


def test_product_of_inertia_signs(tmp_path):
    """JSBSim's default: ixz in the file is +J(1,3) of the body tensor
    [[Ixx, -Ixy, -Ixz], ...], i.e. minus the body product Ixz; ixy and iyz are
    the body products.  negated_crossproduct_inertia="false": the file
    holds the structural products (x aft, z up)."""
    extra = "<ixy> 0.1 </ixy> <ixz> 0.2 </ixz> <iyz> 0.3 </iyz>"
    v = _one_axis_vehicle(tmp_path, "pi", "", mass_extra=extra)
    assert v.inertia_slug_ft2.tolist() == [[1, -0.1, 0.2], [-0.1, 1, -0.3], [0.2, -0.3, 1]]
    assert (v.constants["inertia/ixy-slugs_ft2"], v.constants["inertia/ixz-slugs_ft2"], v.constants["inertia/iyz-slugs_ft2"]) == (0.1, 0.2, 0.3)
    text = (tmp_path / "aircraft/pi/pi.xml").read_text().replace("<mass_balance>", '<mass_balance negated_crossproduct_inertia="false">')
    write_vehicle(tmp_path, "pi2", text.replace('name="pi"', 'name="pi2"'))
    v2 = load_vehicle(tmp_path, "pi2", ("fcs/x",))
    assert v2.inertia_slug_ft2.tolist() == [[1, 0.1, -0.2], [0.1, 1, 0.3], [-0.2, 0.3, 1]]


def test_a_point_mass_adds_by_the_parallel_axis_theorem(tmp_path):
    """2 slug at 12 in aft and 24 in up of the base CG (base 1 slug): the CG
    moves 1/3 of the way; each mass contributes m d^2 about the new CG."""
    pm = """<pointmass name="m"> <weight unit="SLUG"> 2 </weight>
      <location unit="IN"> <x> 112 </x> <y> 0 </y> <z> 24 </z> </location> </pointmass>"""
    v = _one_axis_vehicle(tmp_path, "pm", "", mass_extra=pm)
    m2 = 2 * 14.59390 / 0.45359237 / 32.174049  # unit="SLUG" is not exactly 1 slug in JSBSim
    assert v.mass_slug == pytest.approx(1 + m2, rel=1e-15)
    shift = np.array([12.0, 0.0, 24.0]) * m2 / (1 + m2)
    assert v.cg_in == pytest.approx(np.array([100, 0, 0]) + shift, rel=1e-15)
    d_base, d_pm = -shift / 12, (np.array([12.0, 0.0, 24.0]) - shift) / 12  # feet, structural
    Iyy = 1 + 1.0 * (d_base[0] ** 2 + d_base[2] ** 2) + m2 * (d_pm[0] ** 2 + d_pm[2] ** 2)
    assert v.inertia_slug_ft2[1, 1] == pytest.approx(Iyy, rel=1e-14)
    # body x = -x_s, z = -z_s: Ixz_body = sum m x_b z_b = sum m x_s z_s > 0 here; J(1,3) = -Ixz_body
    Ixz = 1.0 * d_base[0] * d_base[2] + m2 * d_pm[0] * d_pm[2]
    assert v.inertia_slug_ft2[0, 2] == pytest.approx(-Ixz, rel=1e-14)


def test_unit_slug_is_not_quite_a_slug(tmp_path):
    """docs/jsbsim.md: unit="SLUG" goes through kilograms (14.59390 kg per
    slug, 0.45359237 kg per lb) and comes out 0.99999978 slug.  A point mass
    of 1 "SLUG" on a 1-slug vehicle, read by the harness and by JSBSim: both
    give 1.99999978 slug, the documented figure (to its 8 decimals), and
    agree with each other to the last bit."""
    pm = """<pointmass name="m"> <weight unit="SLUG"> 1 </weight>
      <location unit="IN"> <x> 100 </x> <y> 0 </y> <z> 0 </z> </location> </pointmass>"""
    v = _one_axis_vehicle(tmp_path, "slug", "", mass_extra=pm)
    assert v.mass_slug - 1.0 == pytest.approx(0.99999978, rel=0, abs=0.5e-8)
    wheel = Wheel(tmp_path, "slug")
    wheel.place(states(1, 0)[0], {})
    assert wheel.fdm["inertia/mass-slugs"] == v.mass_slug


# --------------------------------------------------------------------------
# Speed


def test_forces_moments_is_fast_enough():
    vehicle = load_vehicle(ROOT, "nesc_brick_damped")
    props = {"aero/qbar-psf": 1.08, "velocities/vt-fps": 30.6, "velocities/p-aero-rad_sec": 0.3,
             "velocities/q-aero-rad_sec": -0.2, "velocities/r-aero-rad_sec": 0.1}
    n = 5000
    best = math.inf
    for _ in range(3):
        t0 = time.perf_counter()
        for _ in range(n):
            vehicle.forces_moments(props)
        best = min(best, (time.perf_counter() - t0) / n)
    print(f"\nnesc_brick_damped forces_moments: {best * 1e6:.2f} us per call")
    assert best < 100e-6


# --------------------------------------------------------------------------
# Files the reader refuses


_GOOD = (ROOT / "aircraft" / "nesc_brick_damped" / "nesc_brick_damped.xml").read_text()


def _bad(tmp_path, text: str, name="bad", extra=()):
    write_vehicle(tmp_path, name, text.replace('name="nesc_brick_damped"', f'name="{name}"'))
    with pytest.raises(VehicleError) as info:
        load_vehicle(tmp_path, name, extra)
    return info.value


def _line_of(text: str, needle: str) -> int:
    return text[: text.index(needle)].count("\n") + 1


def _replace(old: str, new: str) -> str:
    assert _GOOD.count(old) >= 1, old
    return _GOOD.replace(old, new, 1)


def test_unknown_operator_names_the_file_element_and_line(tmp_path):
    text = _replace("<max>", "<maximum>").replace("</max>", "</maximum>", 1)
    err = _bad(tmp_path, text)
    assert err.element == "maximum" and err.line == _line_of(text, "<maximum>")
    assert str(err).startswith(f"{tmp_path / 'aircraft/bad/bad.xml'}:{err.line}: <maximum>: operator not supported")


def test_unknown_element(tmp_path):
    text = _replace("<ground_reactions/>", "<ground_reactions/>\n  <gizmo/>")
    err = _bad(tmp_path, text)
    assert (err.element, err.line) == ("gizmo", _line_of(text, "<gizmo/>"))
    text = _replace("<axis name=\"ROLL\">", "<axis name=\"ROLL\">\n      <table/>")
    assert _bad(tmp_path, text).element == "table"


@pytest.mark.parametrize("old,new,element,words", [
    ('<wingspan unit="FT">', '<wingspan unit="FURLONG">', "wingspan", "unit 'FURLONG' is not supported"),
    ('<location name="CG" unit="IN">', '<location name="CG" unit="CM">', "location", "unit 'CM' is not supported"),  # JSBSim has no CM -> IN
    ('<emptywt unit="LBS">', '<emptywt unit="lbs">', "emptywt", "unit 'lbs'"),
    ('<axis name="ROLL">', '<axis name="BANK">', "axis", "axis name 'BANK' not known"),
    ('<axis name="ROLL">', '<axis name="ROLL" frame="LOCAL">', "axis", "frame 'LOCAL'"),
    ('<value> 0.5 </value>', '<value> 0.5x </value>', "value", "is not a number"),
    ('<value> 0.5 </value>', '<value> 1e999 </value>', "value", "too large"),
    ('version="2.0"', 'version="1.0"', "fdm_config", "version"),
    ('<propulsion/>', '<propulsion> <engine file="x"/> </propulsion>', "propulsion", "must be empty"),
    ('<aerodynamics>', '<aerodynamics file="aero.xml">', "aerodynamics", "another file"),
    ('<aerodynamics>', '<aerodynamics>\n    <alphalimits/>', "alphalimits", "not modelled"),
    ('<property>velocities/vt-fps</property>', '<property>aero/cl-squared</property>', "property", "previous frame"),
    ('<property>velocities/vt-fps</property>', '<property>fcs/elevator[0]</property>', "property", "not a property name"),
    ('<property>velocities/vt-fps</property>', '<property>metrics/wing-area</property>', "property", "not a property this reader knows"),
    ('<ground_reactions/>', '<flight_control name="fcs"/>', "flight_control", "not modelled"),
    ('<function name="aero/moment/pitch_damping_lbsft">', '<function name="aero/moment/roll_damping_lbsft">', "function", "defined twice"),
])
def test_unsupported_constructs(tmp_path, old, new, element, words):
    err = _bad(tmp_path, _replace(old, new))
    assert err.element == element and words in err.message, str(err)
    assert err.line is not None


def test_a_property_no_one_supplies(tmp_path):
    text = _replace("<property>velocities/p-aero-rad_sec</property>", "<property>fcs/aileron-pos-rad</property>")
    err = _bad(tmp_path, text)
    assert (err.element, err.line) == ("property", _line_of(text, "fcs/aileron-pos-rad"))
    assert "'fcs/aileron-pos-rad', which no one supplies" in err.message
    # the case supplies it: it loads, and the engine must then give it
    v = load_vehicle(tmp_path, "bad", extra_properties=("fcs/aileron-pos-rad",))
    assert "fcs/aileron-pos-rad" in v.input_properties
    props = {p: 1.0 for p in v.input_properties if p != "fcs/aileron-pos-rad"}
    with pytest.raises(VehicleError) as info:
        v.forces_moments(props)
    assert (info.value.element, info.value.line) == ("property", _line_of(text, "fcs/aileron-pos-rad"))
    assert "'fcs/aileron-pos-rad' was not supplied" in info.value.message


def test_reading_a_function_jsbsim_evaluates_later_is_refused(tmp_path):
    """Axes run DRAG, SIDE, LIFT, ROLL, PITCH, YAW whatever the file's order:
    a ROLL function reading the PITCH function gets the previous frame's
    value in JSBSim."""
    text = _replace("<property>velocities/p-aero-rad_sec</property>", "<property>aero/moment/pitch_damping_lbsft</property>")
    err = _bad(tmp_path, text)
    assert "before JSBSim evaluates it this frame" in err.message and err.element == "property"
    # the other way round is fine: PITCH after ROLL
    text = _replace("<property>velocities/q-aero-rad_sec</property>", "<property>aero/moment/roll_damping_lbsft</property>")
    write_vehicle(tmp_path, "ok", text.replace('name="nesc_brick_damped"', 'name="ok"'))
    load_vehicle(tmp_path, "ok")


def test_pre_functions_cannot_read_what_fgaerodynamics_updates_after_them(tmp_path):
    text = _replace("<property>velocities/vt-fps</property>", "<property>aero/bi2vel</property>")
    err = _bad(tmp_path, text)
    assert "after the pre-functions" in err.message


def test_duplicate_and_mixed_axes(tmp_path):
    text = _replace('<axis name="PITCH">', '<axis name="ROLL">')
    assert "JSBSim keeps only the last" in _bad(tmp_path, text).message
    text = _replace('<axis name="ROLL">', '<axis name="DRAG"><function><value>1</value></function></axis>\n    <axis name="ROLL">')
    text = text.replace('<axis name="PITCH">', '<axis name="X"><function><value>1</value></function></axis>\n    <axis name="PITCH">')
    assert "mixed systems" in _bad(tmp_path, text).message


def test_external_force_frames(tmp_path):
    force = """<external_reactions>
    <force name="f" frame="{}"> <function> <value> 1 </value> </function>
      <location unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
      <direction> <x> 1 </x> <y> 0 </y> <z> 0 </z> </direction> </force>
  </external_reactions>
  <aerodynamics>"""
    for frame, words in (("LOCAL", "not supported"), ("INERTIAL", "not supported"), ("BOdY", "not known")):
        err = _bad(tmp_path, _replace("<aerodynamics>", force.format(frame)))
        assert err.element == "force" and words in err.message
    err = _bad(tmp_path, _replace("<aerodynamics>", force.format("BODY").replace('frame="BODY"', "")))
    assert "frame is missing" in err.message


def test_malformed_conditional_at_run_time(tmp_path):
    text = _replace("<value> 0.5 </value>", "<ifthen> <property>velocities/vt-fps</property> <value>0.5</value> <value>1</value> </ifthen>")
    write_vehicle(tmp_path, "cond", text.replace('name="nesc_brick_damped"', 'name="cond"'))
    v = load_vehicle(tmp_path, "cond")
    props = {p: 0.0 for p in v.input_properties}
    v.forces_moments(props)  # vt 0: false
    props["velocities/vt-fps"] = 3.0
    with pytest.raises(VehicleError) as info:
        v.forces_moments(props)
    assert info.value.element == "ifthen" and "malformed conditional" in info.value.message


def test_aerodynamics_is_required(tmp_path):
    # JSBSim loads such a file, then throws on the first run
    start, end = _GOOD.index("<aerodynamics>"), _GOOD.index("</aerodynamics>") + len("</aerodynamics>")
    err = _bad(tmp_path, _GOOD[:start] + _GOOD[end:])
    assert err.element == "fdm_config" and "<aerodynamics> is missing" in err.message


def test_not_well_formed_xml(tmp_path):
    text = _replace("</axis>", "</axes>")
    err = _bad(tmp_path, text)
    assert "not well-formed" in err.message and err.line == _line_of(text, "</axes>")


LAUGHS = """<?xml version="1.0"?>
<!DOCTYPE fdm_config [
  <!ENTITY a "ha">
  <!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">
  <!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;">
  <!ENTITY d "&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;">
  <!ENTITY e "&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;">
  <!ENTITY f "&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;">
  <!ENTITY g "&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;">
  <!ENTITY h "&g;&g;&g;&g;&g;&g;&g;&g;&g;&g;">
  <!ENTITY i "&h;&h;&h;&h;&h;&h;&h;&h;&h;&h;">
]>
<fdm_config name="bad" version="2.0"> <fileheader> <description>&i;</description> </fileheader> </fdm_config>
"""


def test_billion_laughs_is_refused_unexpanded(tmp_path):
    write_vehicle(tmp_path, "bad", LAUGHS)
    t0 = time.perf_counter()
    with pytest.raises(VehicleError) as info:
        load_vehicle(tmp_path, "bad")
    assert time.perf_counter() - t0 < 1.0
    assert "DOCTYPE" in info.value.message and info.value.line == 2
    assert "haha" not in str(info.value)


@pytest.mark.parametrize("doctype", [
    '<!DOCTYPE fdm_config [ <!ENTITY secret SYSTEM "file://{path}"> ]>',
    '<!DOCTYPE fdm_config [ <!ENTITY % secret SYSTEM "file://{path}"> %secret; ]>',
    '<!DOCTYPE fdm_config SYSTEM "file://{path}">',
])
def test_external_entities_are_refused_and_nothing_leaks(tmp_path, doctype):
    secret = tmp_path / "secret.txt"
    secret.write_text("TOP-SECRET-7431")
    body = _GOOD.replace('<?xml version="1.0"?>', '<?xml version="1.0"?>\n' + doctype.format(path=secret), 1)
    body = body.replace("<author>harness project, from NESC DAVE-ML brick models</author>", "<author>&secret;</author>")
    err = _bad(tmp_path, body)
    assert "DOCTYPE" in err.message and err.line == 2
    assert "TOP-SECRET" not in str(err)


def test_an_undeclared_entity_is_not_well_formed(tmp_path):
    err = _bad(tmp_path, _replace("<author>", "<author>&nope;"))
    assert "not well-formed" in err.message and "undefined entity" in err.message


def test_vehicle_is_immutable():
    v = load_vehicle(ROOT, "nesc_sphere")
    with pytest.raises(AttributeError):
        v.mass_slug = 2.0
    with pytest.raises(ValueError):
        v.inertia_slug_ft2[0, 0] = 1.0
    with pytest.raises(TypeError):
        v.constants["metrics/Sw-sqft"] = 1.0
