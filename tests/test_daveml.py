"""DAVE-ML (ANSI/AIAA S-119) models converted to the JSBSim file every
engine flies (harness.daveml).  The independent reference is each file's
own checkData: the values and tolerances its authors state, computed by
their tools.  Each shot passes three ways: the model evaluated directly as
S-119 defines it, the converted file read by harness.vehicle, and the
converted file in JSBSim itself through its property interface.  The
shipped aircraft/f16 is what the converter writes from its sources today."""

from __future__ import annotations

import dataclasses
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from harness.daveml import checks
from harness.daveml.evaluate import evaluate
from harness.daveml.jsbsim import to_jsbsim
from harness.daveml.model import DaveMLError, read_model

ROOT = Path(__file__).resolve().parent.parent
F16 = ROOT / "aircraft" / "f16"
# The files, and what `harness import-daveml` was given (aircraft/f16/f16.xml's header):
# the CG at 25 % MAC, the NESC cases' (CASES 11-16 set-up; the file's own default is 35).
F16_FILES = ("F16_aero.dml", "F16_prop.dml", "F16_inertia.dml", "F16_control.dml")
F16_SETTINGS = {"vrsPositionOfCM": 25.0}
# and the control laws' trim references made inputs (cases 13.x set F16_control's to their own trim: cases/nesc_atmos_13p1.toml)
F16_INPUTS = ("trimmedTheta", "trimmedAlpha")
COURSELINE = ROOT / "aircraft" / "f16_courseline"  # the F-16 with the harness's courseline navigator (case 13.4)
F16_GNC_INPUTS = (*F16_INPUTS, "circleRadius_ft")  # the circle's radius too: the pole family (tools/pole_family.py) sets it


@pytest.fixture(scope="module")
def f16_models():
    return [read_model(F16 / "daveml" / f) for f in F16_FILES]


@pytest.fixture(scope="module")
def f16_shots(f16_models):
    return checks.check_shots(f16_models)


def _assert_within_stated_tolerances(shots, values):
    for s, got in zip(shots, values):
        for prop, (value, tol, name) in s.outputs.items():
            assert abs(got[prop] - value) <= tol, (s.file, s.shot, name, got[prop], value, tol)


def _assert_internal_values(shots, values):
    """internalValues carry no tolerance: each is held to the smallest
    tolerance its shot states for an output (1e-6 in the aerodynamics,
    1e-5 lbf in the propulsion)."""
    for s, got in zip(shots, values):
        tol = min(t for _v, t, _n in s.outputs.values())
        for prop, value in s.internal.items():
            assert abs(got[prop] - value) <= tol, (s.file, s.shot, prop, got[prop], value)


def test_every_check_case_of_the_f16_files_is_there(f16_models, f16_shots):
    """16 aerodynamic shots (9 outputs each) and 9 propulsion shots (6
    outputs), as the files hold them; the inertia and control files have none."""
    assert [len(m.shots) for m in f16_models] == [16, 9, 0, 0]
    assert sum(len(s.outputs) for s in f16_shots) == 16 * 9 + 9 * 6
    assert sum(len(s.internal) for s in f16_shots) > 16 * 40


def test_check_cases_pass_evaluated_directly(f16_models, f16_shots):
    values = checks.direct_values(f16_models, f16_shots)
    _assert_within_stated_tolerances(f16_shots, values)
    _assert_internal_values(f16_shots, values)


@pytest.mark.jsbsim
def test_check_cases_pass_in_the_harness_reader(f16_models, f16_shots):
    values = checks.harness_values(f16_models, F16_SETTINGS, f16_shots)
    _assert_within_stated_tolerances(f16_shots, values)
    _assert_internal_values(f16_shots, values)


@pytest.mark.jsbsim
def test_check_cases_pass_in_jsbsim_itself(f16_models, f16_shots):
    values = checks.jsbsim_values(f16_models, F16_SETTINGS, f16_shots)
    _assert_within_stated_tolerances(f16_shots, values)
    _assert_internal_values(f16_shots, values)


def test_the_two_mid_envelope_thrust_shots_carry_single_precision_values(f16_models):
    """The only shots near their tolerance: F16_prop's two mid-envelope
    shots state 5319.3491 and 9298.8926 lbf where double precision gives
    5319.34867 and 9298.89203, 0.89 and 0.58 single-precision ulps away
    (4.9e-4, 9.8e-4 lbf at those magnitudes): the file's values were made
    in single precision, hence its tolerances of 1e-3 and 6e-4 lbf there
    against 1e-5 elsewhere.  Pinned so a change in either is seen."""
    prop = f16_models[1]
    for shot, ulp in (("middle of envelope, less than mil power", 0.89), ("middle of envelope, greater than mil power", 0.58)):
        s = next(x for x in prop.shots if x.name == shot)
        got = evaluate(prop, {prop.var_id(k): v for k, v in s.inputs.items()})["FEX"]
        stated, _tol = s.outputs["thrustBodyForce_X"]
        assert abs(got - stated) / np.spacing(np.float32(stated)) == pytest.approx(ulp, abs=0.01)


def test_the_shipped_f16_is_the_converters_output(f16_models, f16_shots):
    """aircraft/f16/f16.xml and its checkdata.json, and aircraft/f16_gnc
    (the same airframe with F16_gnc, the circling autopilot of cases 15 and
    16), are what the converter writes from aircraft/f16/daveml today:
    nothing edited by hand, nothing stale."""
    assert (F16 / "f16.xml").read_text() == to_jsbsim(f16_models, "f16", F16_SETTINGS, inputs=F16_INPUTS)
    assert checks.from_json((F16 / "checkdata.json").read_text()) == f16_shots
    gnc = [read_model(F16 / "daveml" / f) for f in (*F16_FILES[:3], "F16_gnc.dml")]
    assert (ROOT / "aircraft" / "f16_gnc" / "f16_gnc.xml").read_text() == to_jsbsim(gnc, "f16_gnc", F16_SETTINGS, inputs=F16_GNC_INPUTS)
    courseline = [*f16_models, read_model(COURSELINE / "F16_courseline.dml")]
    assert (COURSELINE / "f16_courseline.xml").read_text() == to_jsbsim(courseline, "f16_courseline", F16_SETTINGS, inputs=F16_INPUTS)
    assert checks.from_json((COURSELINE / "checkdata.json").read_text()) == checks.check_shots(courseline)


def test_the_f16s_mass_properties_are_the_files(f16_models):
    """The inertia file's values in JSBSim's terms: 637.1595 slug, the S-119
    product Ixz = 982 slug ft^2 as the tensor's -982, the CG 1.132 ft ahead
    of the 35 % MAC reference point (DXCG = 0.01 * 11.32 * (35 - 25))."""
    from harness.vehicle.loader import load_vehicle

    v = load_vehicle(ROOT, "f16")
    assert v.mass_slug == pytest.approx(637.1595, rel=1e-15)
    assert np.array_equal(v.inertia_slug_ft2, [[9496.0, 0.0, -982.0], [0.0, 55814.0, 0.0], [-982.0, 0.0, 63100.0]])
    assert v.cg_in[0] == pytest.approx(-12 * 1.132, abs=1e-12) and v.aerorp_in[0] == 0.0
    assert (v.wingarea_ft2, v.wingspan_ft, v.chord_ft) == (300.0, 30.0, 11.32)


# --------------------------------------------------------------------------
# What the check cases of the F-16 do not reach: a 3-D table, input limits
# inside the breakpoints, every MathML operator.  A synthetic model,
# evaluated directly and through JSBSim, at points on and off the grid.

_SYNTHETIC = """<?xml version="1.0"?>
<!DOCTYPE DAVEfunc PUBLIC "-//AIAA//DTD for Flight Dynamic Models - Functions 2.0//EN" "http://www.daveml.org/DTDs/2p0/DAVEfunc.dtd">
<DAVEfunc xmlns="http://daveml.org/2010/DAVEML">
  <fileHeader name="synthetic"><fileVersion>1</fileVersion></fileHeader>
  <variableDef name="a" varID="a" units="nd"><isInput/></variableDef>
  <variableDef name="b" varID="b" units="nd" minValue="-2" maxValue="3"><isInput/></variableDef>
  <variableDef name="c" varID="c" units="nd" initialValue="0.5"><isInput/></variableDef>
  <variableDef name="t3" varID="t3" units="nd"><isOutput/></variableDef>
  <variableDef name="mix" varID="mix" units="nd">
    <calculation><math xmlns="http://www.w3.org/1998/Math/MathML">
      <apply><plus/>
        <apply><times/><cn>0.5</cn><apply><sin/><ci>a</ci></apply><apply><cos/><ci>b</ci></apply></apply>
        <apply><divide/><apply><power/><apply><abs/><ci>a</ci></apply><cn>1.5</cn></apply><cn>7</cn></apply>
        <apply><minus/><apply><exp/><apply><divide/><ci>c</ci><cn>4</cn></apply></apply></apply>
        <apply><minus/><apply><ln/><cn>3</cn></apply><apply><log/><cn>20</cn></apply></apply>
        <apply><root/><apply><plus/><cn>2</cn><apply><abs/><ci>b</ci></apply></apply></apply>
        <apply><arctan/><ci>a</ci></apply>
        <apply><arcsin/><cn>0.25</cn></apply>
        <apply><arccos/><cn>0.25</cn></apply>
        <apply><tan/><cn>0.3</cn></apply>
        <apply><floor/><ci>a</ci></apply>
        <apply><ceiling/><ci>b</ci></apply>
        <apply><max/><ci>a</ci><ci>b</ci><ci>c</ci></apply>
        <apply><min/><ci>a</ci><ci>b</ci></apply>
        <apply><quotient/><cn>-7</cn><cn>2</cn></apply>
        <apply><rem/><ci>a</ci><cn>0.7</cn></apply>
        <apply><csymbol definitionURL="http://daveml.org/function_spaces.html#atan2" encoding="text">atan2</csymbol><ci>b</ci><ci>a</ci></apply>
        <apply><piecewise>
          <piece><cn>10</cn><apply><and/><apply><gt/><ci>a</ci><cn>0</cn></apply><apply><leq/><ci>b</ci><cn>1</cn></apply></apply></piece>
          <piece><cn>20</cn><apply><or/><apply><lt/><ci>a</ci><cn>-1</cn></apply><apply><eq/><ci>b</ci><cn>3</cn></apply></apply></piece>
          <piece><cn>30</cn><apply><not/><apply><geq/><ci>c</ci><cn>0.25</cn></apply></apply></piece>
          <piece><cn>40</cn><apply><neq/><ci>c</ci><cn>0.5</cn></apply></piece>
          <otherwise><cn>50</cn></otherwise>
        </piecewise></apply>
        <ci>t3</ci>
      </apply>
    </math></calculation>
    <isOutput/>
  </variableDef>
  <breakpointDef bpID="A"><bpVals>-1, 0, 2</bpVals></breakpointDef>
  <breakpointDef bpID="B"><bpVals>-3, -1, 0, 1, 4</bpVals></breakpointDef>
  <breakpointDef bpID="C"><bpVals>0, 1</bpVals></breakpointDef>
  <function name="t3">
    <independentVarRef varID="a" min="-0.5" max="1.5" extrapolate="neither"/>
    <independentVarRef varID="b" extrapolate="neither"/>
    <independentVarRef varID="c" extrapolate="neither"/>
    <dependentVarRef varID="t3"/>
    <functionDefn><griddedTableDef>
      <breakpointRefs><bpRef bpID="A"/><bpRef bpID="B"/><bpRef bpID="C"/></breakpointRefs>
      <dataTable>{data}</dataTable>
    </griddedTableDef></functionDefn>
  </function>
</DAVEfunc>
"""


def _synthetic(tmp_path: Path):
    data = ", ".join(repr(float(x)) for x in np.random.default_rng(4).uniform(-5, 5, 3 * 5 * 2).round(3))
    path = tmp_path / "synthetic.dml"
    path.write_text(_SYNTHETIC.format(data=data))
    return read_model(path)


def _points():
    rng = np.random.default_rng(7)
    pts = [{"a": a, "b": b, "c": c} for a, b, c in rng.uniform((-2.5, -5, -0.5), (3, 6, 1.5), (40, 3))]
    pts += [{"a": a, "b": b, "c": c} for a in (-1.0, 0.0, 2.0) for b in (-3.0, 1.0, 3.0) for c in (0.0, 1.0)]  # on the grid and the limits
    return pts


@pytest.mark.jsbsim
def test_a_3d_table_limits_and_every_operator_agree_in_jsbsim_and_the_harness(tmp_path):
    """JSBSim and the harness against the direct S-119 evaluation at 58
    points: inside, on and beyond the grid, below and above the limits of
    b (its minValue/maxValue) and of a (the table input's min/max, inside
    its breakpoints).  1e-12 relative: the same arithmetic in another
    order (a 3-D interpolation blends its axes in another sequence)."""
    model = _synthetic(tmp_path)
    read = {f"daveml/synthetic/{k}": (math.nan, math.inf, k) for k in ("t3", "mix", "b")}  # no stated value: read only
    shots = [checks.CheckShot("synthetic.dml", str(i), {f"daveml/synthetic/input/{k}": v for k, v in p.items()}, read, {})
             for i, p in enumerate(_points())]
    direct = checks.direct_values([model], shots)
    spread = {round(d["daveml/synthetic/t3"], 9) for d in direct}
    assert len(spread) > 40  # the table is exercised, not its corner
    assert {d["daveml/synthetic/b"] for d in direct} >= {-2.0, 3.0}  # both limits reached
    for values in (checks.harness_values([model], {}, shots), checks.jsbsim_values([model], {}, shots)):
        for d, got in zip(direct, values):
            for prop in ("daveml/synthetic/t3", "daveml/synthetic/mix", "daveml/synthetic/b"):
                assert got[prop] == pytest.approx(d[prop], rel=1e-12, abs=1e-12), (prop, d, got[prop])


def test_the_direct_evaluation_of_a_3d_table_is_multilinear(tmp_path):
    """An independent check of the direct evaluator's table: data that are a
    trilinear function of the breakpoints are reproduced exactly inside the
    grid and held at its faces outside (extrapolate="neither")."""
    model = _synthetic(tmp_path)
    a_bp, b_bp, c_bp = model.functions[0].table.breakpoints
    f = lambda a, b, c: 1.0 + 2.0 * a - 3.0 * b + 0.5 * c + a * b - b * c + 0.25 * a * b * c  # noqa: E731
    data = tuple(f(a, b, c) for a in a_bp for b in b_bp for c in c_bp)
    table = model.functions[0].table.__class__(model.functions[0].table.name, (a_bp, b_bp, c_bp), data, 0)
    function = model.functions[0].__class__("t3", model.functions[0].axes, "t3", table, 0)
    model = model.__class__(model.path, model.name, model.version, model.variables, (function,), (), model.by_name)
    for p in _points():
        a = min(max(p["a"], -0.5), 1.5)  # the input limits of the function
        b = min(max(p["b"], -2.0), 3.0)  # the variable's limits
        c = min(max(p["c"], 0.0), 1.0)  # the breakpoints
        assert evaluate(model, p, wanted=("t3",))["t3"] == pytest.approx(f(a, b, c), rel=1e-13, abs=1e-13)


# --------------------------------------------------------------------------
# What cannot be converted is an error naming the element and its line


def _edited(tmp_path, old, new):
    text = (F16 / "daveml" / "F16_prop.dml").read_text()
    assert old in text
    path = tmp_path / "F16_prop.dml"
    path.write_text(text.replace(old, new, 1))
    return path


@pytest.mark.parametrize("old,new,element,words", [
    ('varID="RMACH" min="0.0" max="1.0" extrapolate="neither"', 'varID="RMACH" min="0.0" max="1.0" extrapolate="both"',
     "independentVarRef", "cannot extend a table"),
    ('varID="ALT" min="0.0" max="50000" extrapolate="neither"', 'varID="ALT" min="0.0" max="50000" extrapolate="neither" interpolate="cubic"',
     "independentVarRef", "linearly only"),
    ("<lt/>", "<factorial/>", "factorial", "not supported"),
    ("<otherwise>", "<otherwise><cn>1</cn>", "otherwise", "holds one value"),
    ('<bpRef bpID="ALT_PTS"/>', '<bpRef bpID="ALT_PTZ"/>', "bpRef", "not defined"),
    ("<isInput/>", "<isInput/><isState/>", "isState", "static models only"),
    ('<variableDef name="mach"', '<variableDef nom="mach"', "variableDef", "'nom' is not supported"),
])
def test_what_cannot_be_converted_is_an_error_with_its_line(tmp_path, old, new, element, words):
    path = _edited(tmp_path, old, new)
    line = path.read_text().split(new)[0].count("\n") + 1
    with pytest.raises(DaveMLError) as err:
        to_jsbsim([read_model(path)], "x")
    assert err.value.element == element and words in err.value.message, err.value
    assert err.value.line in (line, line + 1), (err.value.line, line)  # the element's first line, or the next when it starts it


def test_a_doctype_with_an_internal_subset_is_refused(tmp_path):
    """The external DTD a DAVE-ML file names is never read; an internal
    subset (where entities are declared) is refused before it is read."""
    path = tmp_path / "bomb.dml"
    path.write_text('<?xml version="1.0"?>\n<!DOCTYPE DAVEfunc [<!ENTITY a "aaaaaaaa">]>\n<DAVEfunc>&a;</DAVEfunc>\n')
    with pytest.raises(DaveMLError, match="DOCTYPE declaration refused"):
        read_model(path)


def test_an_input_in_other_units_than_the_harness_supplies_is_an_error(tmp_path):
    path = _edited(tmp_path, 'varID="ALT" units="ft"', 'varID="ALT" units="m"')
    with pytest.raises(DaveMLError, match="units 'ft', but 'altitudeMSL' is defined in 'm'"):  # its check cases say ft
        read_model(path)
    text = path.read_text()
    path.write_text(text[:text.index("<checkData>")] + text[text.index("</checkData>") + len("</checkData>"):])
    with pytest.raises(DaveMLError, match="'altitudeMSL' in 'm': the harness supplies it in ft"):
        to_jsbsim([read_model(path)], "x")


def test_a_setting_that_names_no_input_is_an_error(f16_models):
    with pytest.raises(DaveMLError, match="names no input"):
        to_jsbsim(f16_models, "x", {"vrsPositionOfCG": 25.0})
    with pytest.raises(DaveMLError, match="is not an input"):
        to_jsbsim(f16_models, "x", {"totalMass": 600.0})


def test_a_constant_made_an_input_is_declared_with_its_value(f16_models):
    """--input turns a constant into a property a case sets, its
    initialValue the default; a computed variable cannot be one."""
    text = to_jsbsim(f16_models, "x", F16_SETTINGS, inputs=("trimmedTheta",))
    assert '<property value="2.653813535191715">daveml/F16_control/input/trimmedTheta</property>' in text
    assert "<property>daveml/F16_control/input/trimmedTheta</property>" in text
    with pytest.raises(DaveMLError, match="'thetaCmd' is not a constant"):
        to_jsbsim(f16_models, "x", F16_SETTINGS, inputs=("thetaCmd",))
    with pytest.raises(DaveMLError, match="names no variable"):
        to_jsbsim(f16_models, "x", F16_SETTINGS, inputs=("trimmedPhi",))


def test_a_calculation_of_numbers_alone_made_an_input_defaults_to_its_value():
    """F16_gnc's circleRadius_ft is 3.0 * 6076.12 ft (3 nmi) as MathML: a
    constant, which --input makes an input whose default is that product
    (18,228.36 ft, the NESC case-15 circle); its deg_to_ft (60 * 6076.12)
    likewise, and the navigator's latOffsetPolar, computed from the
    latitude, cannot be one."""
    gnc = [read_model(F16 / "daveml" / f) for f in (*F16_FILES[:3], "F16_gnc.dml")]
    text = to_jsbsim(gnc, "x", F16_SETTINGS, inputs=("circleRadius_ft", "deg_to_ft"))
    assert f'<property value="{3.0 * 6076.12!r}">daveml/F16_gnc/input/circleRadius_ft</property>' in text
    assert f'<property value="{60.0 * 6076.12!r}">daveml/F16_gnc/input/deg_to_ft</property>' in text
    assert "<value>6076.12</value>" not in text  # both products replaced by their inputs
    with pytest.raises(DaveMLError, match="'latOffsetPolar' is not a constant"):
        to_jsbsim(gnc, "x", F16_SETTINGS, inputs=("latOffsetPolar",))


def test_the_control_laws_feed_the_airframe_and_read_the_attitude(f16_models):
    """Linked by AIAA name: F16_control's elevatorDeflection and
    powerLeverAngle are the aerodynamics' and the propulsion's inputs; its
    Euler angles, equivalent airspeed and altitude are bound to what JSBSim
    and the engines supply."""
    text = to_jsbsim(f16_models, "x", F16_SETTINGS)
    assert '<function name="daveml/F16_aero/el">' in text and "<property>daveml/F16_control/el</property>" in text
    assert "daveml/F16_aero/input/el" not in text and "daveml/F16_prop/input/PWR" not in text
    for prop in ("attitude/phi-rad", "attitude/theta-rad", "attitude/psi-rad", "position/geod-alt-ft", "atmosphere/rho-slugs_ft3"):
        assert f"<property>{prop}</property>" in text, prop


def test_missing_mass_properties_are_an_error(f16_models):
    with pytest.raises(DaveMLError, match="no file gives 'totalMass'"):
        to_jsbsim(f16_models[:2], "x")


# --------------------------------------------------------------------------
# The command


@pytest.mark.jsbsim
def test_import_daveml_writes_the_file_its_sources_and_checks_and_passes_them(tmp_path):
    files = [str(F16 / "daveml" / f) for f in F16_FILES]
    proc = subprocess.run([sys.executable, "-m", "harness", "import-daveml", *files, "--name", "f16", "--set", "vrsPositionOfCM=25",
                           "--input", "trimmedTheta", "--input", "trimmedAlpha", "--root", str(tmp_path)], capture_output=True, text=True, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    out = tmp_path / "aircraft" / "f16"
    assert (out / "f16.xml").read_text() == (F16 / "f16.xml").read_text()
    assert sorted(p.name for p in (out / "daveml").iterdir()) == sorted(F16_FILES)
    assert len(json.loads((out / "checkdata.json").read_text())) == 25
    rows = [line for line in proc.stdout.splitlines() if line.startswith("| F16_")]
    checked = [r for r in rows if "no checkData" not in r]  # aero and prop, each by three evaluators
    assert len(checked) == 6 and all(float(r.split("|")[6]) <= 1.0 for r in checked), proc.stdout
    assert "| F16_inertia.dml | 0 | 0 | - | - | - | no checkData in the file |" in rows
    assert "| F16_control.dml | 0 | 0 | - | - | - | no checkData in the file |" in rows


def test_import_daveml_refuses_a_bad_file_in_one_line(tmp_path):
    bad = tmp_path / "bad.dml"
    bad.write_text("<DAVEfunc><fileHeader/><variableDef varID='x'/></DAVEfunc>")
    proc = subprocess.run([sys.executable, "-m", "harness", "import-daveml", str(bad), "--name", "b", "--root", str(tmp_path)],
                          capture_output=True, text=True, cwd=tmp_path)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1, proc.stderr
    assert "attribute 'name' is missing" in proc.stderr and not (tmp_path / "aircraft").exists()


# --------------------------------------------------------------------------
# The courseline navigator of case 13.4 (aircraft/f16_courseline/F16_courseline.dml),
# the harness's own DAVE-ML file: its check cases, and its cross-track
# distance against an independent construction of the paths it measures.

@pytest.mark.jsbsim
def test_the_courseline_navigators_check_cases_pass_three_ways():
    model = [read_model(COURSELINE / "F16_courseline.dml")]
    shots = checks.check_shots(model)
    assert len(shots) == 5
    for values in (checks.direct_values(model, shots), checks.harness_values(model, {}, shots), checks.jsbsim_values(model, {}, shots)):
        _assert_within_stated_tolerances(shots, values)


WGS84_A_FT, WGS84_E2 = 20925646.325459, 0.00669437999014


def _rhumb(lat_deg, lon_deg, alt_ft, course_deg, length_ft):
    """The end of a rhumb line (constant true course) of `length_ft` at a
    constant height, integrated on the ellipsoid: (R_M + h) dphi = cos(c) ds,
    (R_N + h) cos(phi) dlambda = sin(c) ds: the path along which simupy's
    integral of V_h sin(track - course) is exactly constant."""
    from scipy.integrate import quad
    from scipy.optimize import brentq

    def r_m(p):
        return WGS84_A_FT * (1 - WGS84_E2) / (1 - WGS84_E2 * math.sin(p) ** 2) ** 1.5 + alt_ft

    def r_n(p):
        return WGS84_A_FT / (1 - WGS84_E2 * math.sin(p) ** 2) ** 0.5 + alt_ft

    c, p0 = math.radians(course_deg), math.radians(lat_deg)
    p1 = brentq(lambda p: quad(r_m, p0, p, epsabs=1e-9)[0] - length_ft * math.cos(c), p0 - 0.1, p0 + 0.1, xtol=1e-15)
    dlon = math.tan(c) * quad(lambda p: r_m(p) / (r_n(p) * math.cos(p)), p0, p1, epsabs=1e-14)[0]
    return math.degrees(p1), lon_deg + math.degrees(dlon)


def _cross_track_ft(model, lat_deg, lon_deg, alt_ft, ref_lat_deg, ref_lon_deg, course_deg):
    """The courseline navigator's latOffset (ft right of the line) with no bias."""
    ins = {"lat_deg": lat_deg, "lon_deg": lon_deg, "alt_ft": alt_ft, "refLat_deg": ref_lat_deg, "refLon_deg": ref_lon_deg,
           "course_deg": course_deg, "bias_ft": 0.0}
    return evaluate(model, ins)["latOffset"]


@pytest.mark.parametrize("course_deg", [10.0, 45.0, 80.0])
def test_the_courseline_cross_track_distance_against_rhumb_lines(course_deg):
    """Case 13.4's start, 10,013 ft, lines of course 10, 45 (case 13.4's)
    and 80 deg.  On the line itself (a rhumb) the navigator reads 0 to the
    third order of its mid-latitude tangent plane: measured 1.9e-3 ft
    34,000 ft out at 45 deg, held to 0.01 ft.  On the parallel rhumb 2000 ft
    right (reached along the perpendicular course), where simupy's integral
    of V_h sin(track - course) stays 2000 ft, it reads less by
    2000 ft * tan(lat) * dlat / 2, dlat the latitude run along the
    parallel: the tangent plane's cos(lat), taken at the mean latitude of
    the reference and the vehicle, serves both the offset and the run
    (0.83 ft at 34,000 ft on case 13.4's line, 1.16 and 0.21 ft at 10 and
    80 deg); held to that figure within 2 %, so the definition's one known
    departure from simupy's is pinned by its size, at any course."""
    model = read_model(COURSELINE / "F16_courseline.dml")
    lat0, lon0, alt = 36.0191666667, -75.6744444444, 10013.0

    def cross_track(lat, lon):
        return _cross_track_ft(model, lat, lon, alt, lat0, lon0, course_deg)

    for s in (5000.0, 34000.0):
        assert abs(cross_track(*_rhumb(lat0, lon0, alt, course_deg, s))) <= 0.01
    lat1, lon1 = _rhumb(lat0, lon0, alt, course_deg + 90.0, 2000.0)
    assert cross_track(lat1, lon1) == pytest.approx(2000.0, abs=1e-3)
    for s in (5000.0, 34000.0):
        lat, lon = _rhumb(lat1, lon1, alt, course_deg, s)
        departure_ft = 0.5 * 2000.0 * math.tan(math.radians(0.5 * (lat + lat0))) * math.radians(lat - lat1)
        assert cross_track(lat, lon) - 2000.0 == pytest.approx(-departure_ft, rel=0.02)


def test_case_13p4s_side_step_moves_the_f16_right_of_its_line():
    """The navigator's sign, end to end (navigator -> F16_control's course
    loop -> airframe): the bias of -2000 ft from t = 20 s, "2000 ft left of
    course", turns the F-16 right, and it settles 2000 ft right of the line
    (afrc alone; the engines agree to 2.7 ft: the case's tolerances).
    Measured: 1.34 ft off the line at 20 s (the trim's residual drift), roll
    +30 deg (right, the autopilot's limit) at 25 s, 1990.6 ft at 60 s;
    held to 5 ft, a right bank, and 1 % of 2000 ft.  With the sign
    reversed the F-16 would bank left and run away from the line."""
    from harness import pipeline

    case, vehicle, _ = pipeline.load(ROOT / "cases" / "nesc_atmos_13p4.toml")
    frame = pipeline.fly_loaded(dataclasses.replace(case, band=None, tolerances=()), vehicle, ["afrc"]).frames["afrc"]
    model = read_model(COURSELINE / "F16_courseline.dml")

    def cross_track(row):
        return _cross_track_ft(model, row.latitude_deg, row.longitude_deg, row.altitudeMsl_ft, case.initial.lat_gd_deg, case.initial.lon_deg, 45.0)

    at = {t: frame.iloc[int(abs(frame["time"] - t).idxmin())] for t in (20.0, 25.0, 60.0)}
    assert abs(cross_track(at[20.0])) < 5.0
    assert at[25.0].eulerAngle_deg_Roll > 20.0
    assert cross_track(at[60.0]) == pytest.approx(2000.0, rel=0.01)
