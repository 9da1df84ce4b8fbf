"""The DAVE-ML models of one vehicle written as one JSBSim aircraft file,
which JSBSim loads and harness.vehicle reads, so every engine flies it.

Every DAVE-ML variable becomes the JSBSim property `daveml/<file>/<varID>`
(<file> the model file's stem), computed by a top-level <aerodynamics>
function in dependency order (JSBSim caches each once a frame and the
harness refuses a read before its evaluation).  What feeds an input
variable, in this order:
  - a value the user fixes (`settings`: the F-16's CG at 25 % MAC);
  - an output of another of the files with the same AIAA name (a control
    law's elevatorDeflection into the aerodynamics), when `bind`;
  - the JSBSim property of a standard AIAA input (`BINDINGS`: trueAirspeed
    -> velocities/vt-fps, ...), when `bind` (the flying file);
  - otherwise a declared property `daveml/<file>/input/<varID>` holding its
    initialValue (0 without one): what a case sets (control positions) and
    what the check cases set directly (`bind=False`).
A constant the user names (`inputs`, `--input`: an initialValue, or a
calculation of numbers alone) becomes such a declared input too, that
value the default.
An input's minValue/maxValue limit it (JSBSim <max>/<min>), as they limit
every other variable.

The vehicle's roles come from the AIAA names of the outputs:
  referenceWingArea/Span/Chord                       -> <metrics>
  totalMass, bodyMomentOfInertia_*, bodyProductOfInertia_*,
  bodyPositionOfCmWrtMrc_*                           -> <mass_balance>, constants
  aeroBodyForceCoefficient_X/Y/Z,
  aeroBodyMomentCoefficient_Roll/Pitch/Yaw           -> <axis> X, Y, Z, ROLL, PITCH, YAW
  thrustBodyForce_X/Y/Z, thrustBodyMoment_*          -> <external_reactions>
The aerodynamic reference point (the MRC, about which the coefficients are
given) is the structural origin; the CG sits at bodyPositionOfCmWrtMrc from
it (positive forward, right, down), so JSBSim and the harness move the aero
force to the CG (r x F) as S-119 models expect.  The thrust acts at the CG.

Tables (S-119 5.3, 5.5): JSBSim's FGTable interpolates linearly and holds
the end values beyond the last breakpoints, which is S-119's linear
interpolation with extrapolate="neither".  Any other interpolation or
extrapolation, a table of more than 3 dimensions, an ungridded table, an
operator JSBSim has no function for: DaveMLError naming the element.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from xml.sax.saxutils import escape

from harness.daveml.evaluate import evaluate
from harness.daveml.model import DaveMLError, Function, Model, references
from harness.models.units import JSBSIM_LBS_PER_SLUG

# Standard AIAA input (name, units) -> what the engines supply for it: a
# JSBSim property (harness.models.air_data.AIR_PROPERTIES, or one JSBSim
# derives from them) or a function of them, as JSBSim XML.  The body rates
# are JSBSim's relative to the air mass (p-aero: relative to the Earth in
# still air); S-119 leaves the reference frame to the model.  The Euler
# angles are JSBSim's, from the geodetic NED frame, psi in [0, 360) deg.
# Altitude above mean sea level is the height above the WGS-84 ellipsoid
# (position/geod-alt-ft), not the TP's h along the radius (position/h-sl-ft,
# 0.05 ft more at 36 deg N, 10,000 ft): what the NESC data log as altitudeMsl_ft.
_DEG = "<todegrees><property>{}</property></todegrees>"
# Equivalent airspeed, kt: V_T sqrt(rho / rho_SL), rho_SL = 0.0023768924 slug/ft^3 (US 1976 at sea level,
# 1.225 kg/m^3), 1 ft/s = 0.3048 * 3600 / 1852 kt (international nautical mile): simupy-flight's reading of
# the F-16 control laws' "Vequiv" (CASES_11_17 section 3)
_KEAS = ("<product><property>velocities/vt-fps</property><sqrt><quotient><property>atmosphere/rho-slugs_ft3</property>"
         "<value>0.0023768924</value></quotient></sqrt><value>0.5924838012958964</value></product>")
BINDINGS = {
    ("trueAirspeed", "ft_s"): "<property>velocities/vt-fps</property>",
    ("angleOfAttack", "deg"): "<property>aero/alpha-deg</property>",
    ("angleOfAttack", "rad"): "<property>aero/alpha-rad</property>",
    ("angleOfSideslip", "deg"): "<property>aero/beta-deg</property>",
    ("angleOfSideslip", "rad"): "<property>aero/beta-rad</property>",
    ("bodyAngularRate_Roll", "rad_s"): "<property>velocities/p-aero-rad_sec</property>",
    ("bodyAngularRate_Pitch", "rad_s"): "<property>velocities/q-aero-rad_sec</property>",
    ("bodyAngularRate_Yaw", "rad_s"): "<property>velocities/r-aero-rad_sec</property>",
    ("altitudeMSL", "ft"): "<property>position/geod-alt-ft</property>",
    ("altitudeMsl", "ft"): "<property>position/geod-alt-ft</property>",
    ("mach", "nd"): "<property>velocities/mach</property>",
    ("eulerAngle_Roll", "deg"): _DEG.format("attitude/phi-rad"),
    ("eulerAngle_Pitch", "deg"): _DEG.format("attitude/theta-rad"),
    ("eulerAngle_Yaw", "deg"): _DEG.format("attitude/psi-rad"),
    ("geLatitude", "deg"): _DEG.format("position/lat-geod-rad"),
    ("geLongitude", "deg"): _DEG.format("position/long-gc-rad"),
    ("equivalentAirspeed", "nmi_h"): _KEAS,
}

_METRICS = {"referenceWingArea": ("wingarea", "ft2"), "referenceWingSpan": ("wingspan", "ft"),
            "referenceWingChord": ("chord", "ft")}
_MASS = ("totalMass", "bodyMomentOfInertia_Roll", "bodyMomentOfInertia_Pitch", "bodyMomentOfInertia_Yaw",
         "bodyProductOfInertia_XY", "bodyProductOfInertia_ZX", "bodyProductOfInertia_YZ",
         "bodyPositionOfCmWrtMrc_X", "bodyPositionOfCmWrtMrc_Y", "bodyPositionOfCmWrtMrc_Z")
# axis -> (coefficient name, the length it is multiplied by)
_AERO = (("X", "aeroBodyForceCoefficient_X", None), ("Y", "aeroBodyForceCoefficient_Y", None),
         ("Z", "aeroBodyForceCoefficient_Z", None), ("ROLL", "aeroBodyMomentCoefficient_Roll", "metrics/bw-ft"),
         ("PITCH", "aeroBodyMomentCoefficient_Pitch", "metrics/cbarw-ft"),
         ("YAW", "aeroBodyMomentCoefficient_Yaw", "metrics/bw-ft"))
_THRUST = (("force", "thrustBodyForce_X", (1, 0, 0), "lbf"), ("force", "thrustBodyForce_Y", (0, 1, 0), "lbf"),
           ("force", "thrustBodyForce_Z", (0, 0, 1), "lbf"), ("moment", "thrustBodyMoment_Roll", (1, 0, 0), "ftlbf"),
           ("moment", "thrustBodyMoment_Pitch", (0, 1, 0), "ftlbf"), ("moment", "thrustBodyMoment_Yaw", (0, 0, 1), "ftlbf"))

# MathML operator -> JSBSim function element (FGFunction.cpp).
_ELEMENTS = {
    "plus": "sum", "times": "product", "divide": "quotient", "power": "pow", "abs": "abs", "sin": "sin",
    "cos": "cos", "tan": "tan", "arcsin": "asin", "arccos": "acos", "arctan": "atan", "exp": "exp", "ln": "ln",
    "log": "log10", "root": "sqrt", "floor": "floor", "ceiling": "ceil", "max": "max", "min": "min",
    "rem": "fmod", "lt": "lt", "leq": "le", "gt": "gt", "geq": "ge", "eq": "eq", "neq": "nq", "and": "and",
    "or": "or", "not": "not", "atan2": "atan2",
}


def _number(x: float) -> str:
    """The shortest text that reads back as the same double (JSBSim's atof)."""
    if x == 0.0:
        return "0.0"
    return repr(float(x))


@dataclass(frozen=True)
class Signal:
    """Where a variable lives in the converted file."""

    model: Model
    var_id: str

    @property
    def prop(self) -> str:
        return f"daveml/{self.model.path.stem}/{self.var_id}"

    @property
    def input_prop(self) -> str:
        return f"daveml/{self.model.path.stem}/input/{self.var_id}"


class _Writer:
    def __init__(self, models: list[Model], settings: dict, bind: bool, inputs=()):
        self.models = models
        self.settings = dict(settings)
        self.bind = bind
        self.promoted = _constants_named(models, inputs)
        self.outputs: dict[str, Signal] = {}  # AIAA name -> the output signal
        for m in models:
            for v in m.variables.values():
                if v.is_output:
                    if v.name in self.outputs and self.outputs[v.name].model is not m:
                        raise DaveMLError(m.path, f"output {v.name!r} is also an output of {self.outputs[v.name].model.path.name}",
                                          "variableDef", v.line)
                    self.outputs[v.name] = Signal(m, v.var_id)
        self.fixed: dict[tuple, float] = {}
        for key, m, v in _named(models, self.settings, "setting", "input"):
            if not v.is_input:
                raise DaveMLError(m.path, f"setting {key!r}: {v.var_id!r} is not an input (isInput)", "variableDef", v.line)
            self.fixed[(m.path.stem, v.var_id)] = float(self.settings[key])
        self.declared: list[tuple[str, float, str]] = []  # (property, value, what)
        self.functions: list[str] = []
        self.done: set[tuple] = set()
        self.active: set[tuple] = set()

    # -- one variable

    def declared_input(self, m: Model, var_id: str) -> str:
        v = m.variables[var_id]
        sig = Signal(m, var_id)
        default = self.promoted.get((m.path.stem, var_id), v.initial if v.initial is not None else 0.0)
        self.declared.append((sig.input_prop, default, v.name))
        return f"<property>{sig.input_prop}</property>"

    def source(self, m: Model, var_id: str) -> str:
        """The XML of what feeds input variable `var_id` of model `m`."""
        v = m.variables[var_id]
        key = (m.path.stem, var_id)
        if key in self.fixed:
            return f"<value>{_number(self.fixed[key])}</value>"
        other = self.outputs.get(v.name) if self.bind else None  # the check build takes each file alone
        if other is not None and other.model is not m:
            self.variable(other.model, other.var_id)
            ov = other.model.variables[other.var_id]
            if ov.units != v.units:
                raise DaveMLError(m.path, f"input {v.name!r} in {v.units!r} is fed by {other.model.path.name}'s output in {ov.units!r}",
                                  "variableDef", v.line)
            return f"<property>{other.prop}</property>"
        if self.bind:
            bound = BINDINGS.get((v.name, v.units))
            if bound is not None:
                return bound
            if any(name == v.name for name, _u in BINDINGS):
                known = ", ".join(u for name, u in BINDINGS if name == v.name)
                raise DaveMLError(m.path, f"input {v.name!r} in {v.units!r}: the harness supplies it in {known}",
                                  "variableDef", v.line)
        return self.declared_input(m, var_id)

    def variable(self, m: Model, var_id: str):
        key = (m.path.stem, var_id)
        if key in self.done:
            return
        v = m.variables[var_id]
        if key in self.active:
            raise DaveMLError(m.path, f"variable {var_id!r} depends on itself", "variableDef", v.line)
        self.active.add(key)
        func = next((f for f in m.functions if f.output == var_id), None)
        if v.is_input:
            body = self.source(m, var_id)
        elif key in self.promoted:  # a constant the user made an input (--input)
            body = self.declared_input(m, var_id)
        elif v.calculation is not None:
            for ref in sorted(references(v.calculation)):
                self.variable(m, ref)
            body = self.expr(m, v.calculation)
        elif func is not None:
            for axis in func.axes:
                self.variable(m, axis.var_id)
            body = self.table(m, func)
        elif v.initial is not None:
            body = f"<value>{_number(v.initial)}</value>"
        else:
            raise DaveMLError(m.path, f"variable {var_id!r} has no value: no calculation, no function, no initialValue",
                              "variableDef", v.line)
        if v.minimum is not None:
            body = f"<max><value>{_number(v.minimum)}</value>{body}</max>"
        if v.maximum is not None:
            body = f"<min><value>{_number(v.maximum)}</value>{body}</min>"
        description = escape(f"{v.name} [{v.units}]" + (" (output)" if v.is_output else ""))
        self.functions.append(f'    <function name="{Signal(m, var_id).prop}">\n'
                              f"      <description>{description}</description>\n      {body}\n    </function>")
        self.active.discard(key)
        self.done.add(key)

    # -- MathML

    def expr(self, m: Model, e: tuple) -> str:
        op = e[0]
        if op == "ci":
            return f"<property>{Signal(m, e[1]).prop}</property>"
        if op == "cn":
            return f"<value>{_number(e[1])}</value>"
        if op == "piecewise":
            out = self.expr(m, e[-1])
            for value, cond in reversed(e[2:-1]):
                out = f"<ifthen>{self.expr(m, cond)}{self.expr(m, value)}{out}</ifthen>"
            return out
        args = "".join(self.expr(m, a) for a in e[2:])
        if op == "minus":
            return f"<product><value>-1.0</value>{args}</product>" if len(e) == 3 else f"<difference>{args}</difference>"
        if op == "quotient":  # MathML: the integer part of a / b
            return f"<integer><quotient>{args}</quotient></integer>"
        return f"<{_ELEMENTS[op]}>{args}</{_ELEMENTS[op]}>"

    # -- tables

    def table(self, m: Model, f: Function) -> str:
        keys = []
        for k, (axis, bps) in enumerate(zip(f.axes, f.table.breakpoints)):
            if axis.interpolate != "linear":
                raise DaveMLError(m.path, f"interpolate={axis.interpolate!r}: JSBSim's FGTable interpolates linearly only",
                                  "independentVarRef", axis.line)
            if axis.extrapolate != "neither":
                raise DaveMLError(m.path, f"extrapolate={axis.extrapolate!r}: JSBSim's FGTable holds the end values "
                                          "(extrapolate=\"neither\") and cannot extend a table", "independentVarRef", axis.line)
            key = Signal(m, axis.var_id).prop
            lo = axis.minimum if axis.minimum is not None and axis.minimum > bps[0] else None
            hi = axis.maximum if axis.maximum is not None and axis.maximum < bps[-1] else None
            if lo is not None or hi is not None:  # an input limit inside the breakpoints: a limited copy to look up
                limited = f"{Signal(m, f.output).prop}-key{k + 1}"
                body = f"<property>{key}</property>"
                if lo is not None:
                    body = f"<max><value>{_number(lo)}</value>{body}</max>"
                if hi is not None:
                    body = f"<min><value>{_number(hi)}</value>{body}</min>"
                self.functions.append(f'    <function name="{limited}">\n      {body}\n    </function>')
                key = limited
            keys.append(key)
        bps, data = f.table.breakpoints, f.table.data
        if len(bps) > 3:
            raise DaveMLError(m.path, f"a {len(bps)}-D table: the converter writes JSBSim tables of 1 to 3 dimensions",
                              "function", f.line)
        if len(bps) == 1:
            axes = f'<independentVar lookup="row">{keys[0]}</independentVar>'
            rows = "\n".join(f"          {_number(x)} {_number(y)}" for x, y in zip(bps[0], data))
            return f"<table>\n        {axes}\n        <tableData>\n{rows}\n        </tableData>\n      </table>"
        # 2-D: DAVE-ML's first (slowest) breakpoint set -> JSBSim rows, the
        # second -> columns; 3-D: the first -> JSBSim's table axis.
        outer = bps[0] if len(bps) == 3 else (None,)
        rb, cb = bps[-2], bps[-1]
        lookups = ("table", "row", "column")[3 - len(bps):]
        axes = "\n        ".join(f'<independentVar lookup="{lk}">{key}</independentVar>' for lk, key in zip(lookups, keys))
        blocks = []
        for t, t_bp in enumerate(outer):
            lines = ["          " + " ".join(_number(c) for c in cb)]
            for i, r_bp in enumerate(rb):
                start = (t * len(rb) + i) * len(cb)
                lines.append(f"          {_number(r_bp)} " + " ".join(_number(x) for x in data[start:start + len(cb)]))
            attr = "" if t_bp is None else f' breakPoint="{_number(t_bp)}"'
            blocks.append(f"        <tableData{attr}>\n" + "\n".join(lines) + "\n        </tableData>")
        return f"<table>\n        {axes}\n" + "\n".join(blocks) + "\n      </table>"


def _named(models: list[Model], names, option: str, what: str) -> list:
    """(key, model, variable) of every variable one of `names` names (by
    its name, varID or file.varID); DaveMLError for a name that names
    nothing."""
    out = [(key, m, v) for m in models for v in m.variables.values()
           for key in (v.name, v.var_id, f"{m.path.stem}.{v.var_id}") if key in names]
    unknown = sorted(set(names) - {key for key, _m, _v in out})
    if unknown:
        raise DaveMLError(models[0].path, f"{option} {unknown[0]!r} names no {what} of these files")
    return out


def _constants_named(models: list[Model], names) -> dict:
    """The (file, varID) of each constant named (by name, varID or
    file.varID) to become an input a case sets, with its value, the
    input's default: the F-16 control laws' trimmed references, which the
    NESC SIMs set to their own trim, and F16_gnc's circle radius (a
    calculation of numbers alone, 3 nmi as 3.0 * 6076.12 ft), which the
    pole family of circles sets."""
    out = {}
    for key, m, v in _named(models, names, "--input", "variable"):
        has_function = any(f.output == v.var_id for f in m.functions)
        computed = v.calculation is not None and references(v.calculation)
        if v.is_input or computed or has_function or (v.calculation is None and v.initial is None):
            raise DaveMLError(m.path, f"--input {key!r}: {v.var_id!r} is not a constant (an initialValue or a calculation "
                                      "of numbers alone, nothing computing it from other variables)", "variableDef", v.line)
        out[(m.path.stem, v.var_id)] = evaluate(m, {}, wanted=(v.var_id,))[v.var_id]
    return out


def _mass_units(aiaa: str) -> str:
    if aiaa == "totalMass":
        return "slug"
    return "ft" if aiaa.startswith("bodyPositionOfCm") else "slugft2"


# What the check build of files that are not a whole vehicle (a control law,
# an aerodynamics file alone) stands in for what they do not give: an
# airframe JSBSim loads, whose forces the check cases never read.
_STAND_IN = {"totalMass": 1.0, "bodyMomentOfInertia_Roll": 1.0, "bodyMomentOfInertia_Pitch": 1.0,
             "bodyMomentOfInertia_Yaw": 1.0, "referenceWingArea": 1.0, "referenceWingSpan": 1.0, "referenceWingChord": 1.0}


def _constant(w: _Writer, name: str, units: str) -> float:
    """The value of output `name`, which must not depend on anything the
    engines or a case supply (mass properties, reference geometry)."""
    sig = w.outputs.get(name)
    if sig is None and not w.bind:
        return _STAND_IN.get(name, 0.0)
    if sig is None:
        raise DaveMLError(w.models[0].path, f"no file gives {name!r}: the JSBSim file needs it")
    v = sig.model.variables[sig.var_id]
    if v.units != units:
        raise DaveMLError(sig.model.path, f"{name!r} is in {v.units!r}: the converter takes {units!r}", "variableDef", v.line)
    fixed = {var_id: value for (stem, var_id), value in w.fixed.items() if stem == sig.model.path.stem}
    try:
        return evaluate(sig.model, fixed, wanted=(sig.var_id,))[sig.var_id]
    except DaveMLError as exc:
        raise DaveMLError(sig.model.path, f"{name!r} must be a constant (the JSBSim file takes a number): {exc.message}",
                          "variableDef", v.line) from None


def _source_name(path) -> str:
    """A source as the header names it: from its aircraft/ folder when it
    lives in one (another aircraft's sources), else its file name."""
    parts = path.resolve().parts
    if "aircraft" in parts:
        return "/".join(parts[len(parts) - parts[::-1].index("aircraft") - 1:])
    return path.name


def _comment(text: str) -> str:
    """Text inside an XML comment: as it is (no entities there), without the
    '--' a comment may not hold."""
    return text.replace("--", "- -")


def to_jsbsim(models: list[Model], name: str, settings: dict | None = None, bind: bool = True, inputs=()) -> str:
    """The text of the JSBSim aircraft file `name` of `models`; `settings`
    fix inputs to numbers, `inputs` make constants inputs (declared, their
    initialValue the default)."""
    if not models:
        raise ValueError("no DAVE-ML model given")
    stems = [m.path.stem for m in models]
    if len(set(stems)) != len(stems):
        raise DaveMLError(models[0].path, "two model files of the same name: their properties would collide")
    w = _Writer(models, settings or {}, bind, tuple(inputs))

    for m in models:  # every variable, in dependency order
        for var_id in m.variables:
            w.variable(m, var_id)
    metrics = {key: _constant(w, aiaa, units) for aiaa, (key, units) in _METRICS.items()}
    mass = {aiaa: _constant(w, aiaa, _mass_units(aiaa)) for aiaa in _MASS}
    dx, dy, dz = (mass[f"bodyPositionOfCmWrtMrc_{a}"] for a in "XYZ")
    cg_in = (-12.0 * dx, 12.0 * dy, -12.0 * dz)  # structural: x aft, y right, z up; the MRC at the origin
    weight_lbs = mass["totalMass"] * JSBSIM_LBS_PER_SLUG
    axes = []
    for axis, aiaa, length in _AERO:
        sig = w.outputs.get(aiaa)
        if sig is None and not w.bind:
            continue
        if sig is None:
            raise DaveMLError(models[0].path, f"no file gives {aiaa!r}: the JSBSim file needs all six body-axis coefficients")
        factor = f"<property>{length}</property>" if length else ""
        axes.append(f'    <axis name="{axis}" frame="BODY">\n      <function name="aero/{axis.lower()}-daveml">\n'
                    f"        <product><property>aero/qbar-area</property>{factor}<property>{sig.prop}</property></product>\n"
                    f"      </function>\n    </axis>")
    external = []
    for kind, aiaa, direction, units in _THRUST:
        sig = w.outputs.get(aiaa)
        if sig is None:
            continue
        v = sig.model.variables[sig.var_id]
        if v.units != units:
            raise DaveMLError(sig.model.path, f"{aiaa!r} is in {v.units!r}: the converter takes {units!r}", "variableDef", v.line)
        location = ("" if kind == "moment" else
                    f'      <location unit="IN"> <x> {_number(cg_in[0])} </x> <y> {_number(cg_in[1])} </y> <z> {_number(cg_in[2])} </z> </location>\n')
        external.append(f'    <{kind} name="{aiaa}" frame="BODY">\n      <function><property>{sig.prop}</property></function>\n'
                        f"{location}      <direction> <x> {direction[0]} </x> <y> {direction[1]} </y> <z> {direction[2]} </z> </direction>\n"
                        f"    </{kind}>")

    sources = "\n".join(f"    {_source_name(m.path)}: {_comment(m.name)}, {_comment(m.version)}, sha256 {hashlib.sha256(m.path.read_bytes()).hexdigest()}"
                        for m in models)
    fixed = ", ".join(f"{stem}.{var_id} = {_number(x)}" for (stem, var_id), x in sorted(w.fixed.items())) or "none"
    promoted = ", ".join(f"{stem}.{var_id}" for stem, var_id in sorted(w.promoted)) or "none"
    declared = "\n".join(f'    <property value="{_number(value)}">{prop}</property>' for prop, value, _what in w.declared)
    inputs = "\n".join(f"    {prop}: {_comment(what)}" for prop, _v, what in w.declared) or "    none"
    return f"""<?xml version="1.0"?>
<!--
  {name}: written by `harness import-daveml` (harness.daveml.jsbsim) from
  the DAVE-ML (ANSI/AIAA S-119) models
{sources}
  Inputs fixed: {fixed}.  Constants made inputs: {promoted}.
  Each DAVE-ML variable is the property daveml/<file>/<varID>; inputs a case sets:
{inputs}
  Do not edit: convert again (harness.daveml.jsbsim states the rules).
-->
<fdm_config name="{name}" version="2.0" release="ALPHA">
  <fileheader>
    <author>harness import-daveml</author>
    <description>{escape(", ".join(m.name for m in models))}</description>
  </fileheader>

  <metrics>
    <wingarea unit="FT2"> {_number(metrics['wingarea'])} </wingarea>
    <wingspan unit="FT"> {_number(metrics['wingspan'])} </wingspan>
    <chord unit="FT"> {_number(metrics['chord'])} </chord>
    <location name="AERORP" unit="IN"> <x> 0.0 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
  </metrics>

  <!-- S-119 products of inertia are the integrals of x y, z x, y z dm in body axes;
       negated_crossproduct_inertia="false" takes JSBSim's as those integrals in the
       structural frame (x and z reversed): ixy and iyz change sign, ixz does not. -->
  <mass_balance negated_crossproduct_inertia="false">
    <ixx unit="SLUG*FT2"> {_number(mass['bodyMomentOfInertia_Roll'])} </ixx>
    <iyy unit="SLUG*FT2"> {_number(mass['bodyMomentOfInertia_Pitch'])} </iyy>
    <izz unit="SLUG*FT2"> {_number(mass['bodyMomentOfInertia_Yaw'])} </izz>
    <ixy unit="SLUG*FT2"> {_number(-mass['bodyProductOfInertia_XY'])} </ixy>
    <ixz unit="SLUG*FT2"> {_number(mass['bodyProductOfInertia_ZX'])} </ixz>
    <iyz unit="SLUG*FT2"> {_number(-mass['bodyProductOfInertia_YZ'])} </iyz>
    <!-- totalMass {_number(mass['totalMass'])} slug as JSBSim's weight (JSBSim's unit="SLUG" is not a slug) -->
    <emptywt unit="LBS"> {_number(weight_lbs)} </emptywt>
    <location name="CG" unit="IN"> <x> {_number(cg_in[0])} </x> <y> {_number(cg_in[1])} </y> <z> {_number(cg_in[2])} </z> </location>
  </mass_balance>

  <ground_reactions/>
  <propulsion/>

  <external_reactions>
{chr(10).join(external)}
  </external_reactions>

  <aerodynamics>
{declared}
{chr(10).join(w.functions)}
{chr(10).join(axes)}
  </aerodynamics>
</fdm_config>
"""
