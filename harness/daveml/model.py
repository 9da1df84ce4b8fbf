"""A DAVE-ML (ANSI/AIAA S-119-2011) model file read strictly into a `Model`:
its variables (with their MathML calculations as expression trees), its
breakpoint sets and gridded tables, its table functions, and its static
check cases.  Every element or attribute this reader does not know the
meaning of raises `DaveMLError` naming the file, the element and its line:
nothing is dropped silently.  Element names and semantics: S-119 section 5
(DAVEfunc), 5.1 variableDef, 5.2 breakpointDef, 5.3 griddedTableDef,
5.5 function, 5.6 checkData; MathML-2 content markup for calculations.

Expressions are tuples: ("ci", varID), ("cn", value) or (operator,
line, *arguments), the operator one of `OPERATORS`; a piecewise is
("piecewise", line, (value, condition), ..., otherwise)."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

from harness.vehicle.xml import El, Reader, VehicleError, parse_xml


class DaveMLError(VehicleError):
    """A DAVE-ML file the harness cannot read or express exactly, with the
    file, the element and its line."""


# MathML content operators -> (least, most arguments (None: any)).
# S-119 section 5.1.3 lists the MathML-2 subset a DAVE-ML tool must support.
OPERATORS = {
    "plus": (1, None), "times": (1, None), "minus": (1, 2), "divide": (2, 2), "power": (2, 2),
    "abs": (1, 1), "sin": (1, 1), "cos": (1, 1), "tan": (1, 1), "arcsin": (1, 1), "arccos": (1, 1),
    "arctan": (1, 1), "exp": (1, 1), "ln": (1, 1), "log": (1, 1), "root": (1, 1), "floor": (1, 1),
    "ceiling": (1, 1), "max": (1, None), "min": (1, None), "quotient": (2, 2), "rem": (2, 2),
    "lt": (2, 2), "leq": (2, 2), "gt": (2, 2), "geq": (2, 2), "eq": (2, 2), "neq": (2, 2),
    "and": (2, None), "or": (2, None), "not": (1, 1), "atan2": (2, 2),
}
_RELATIONS = ("lt", "leq", "gt", "geq", "eq", "neq", "and", "or", "not")
_ATAN2_URL = "http://daveml.org/function_spaces.html#atan2"  # S-119 section 5.1.3.1
_SEPARATOR = re.compile(r"[,\s]+")


@dataclass(frozen=True)
class Variable:
    """A variableDef (S-119 5.1): a signal of the model."""

    var_id: str
    name: str
    units: str
    line: int
    initial: float | None = None
    minimum: float | None = None  # minValue: the value is limited below to it
    maximum: float | None = None
    is_input: bool = False
    is_output: bool = False
    calculation: tuple | None = None  # the MathML expression


@dataclass(frozen=True)
class Axis:
    """An independentVarRef (S-119 5.5.1): which variable, its limits and
    how the table is read beyond its breakpoints."""

    var_id: str
    minimum: float | None
    maximum: float | None
    extrapolate: str  # "neither", "min", "max", "both"
    interpolate: str  # "linear", ...
    line: int


@dataclass(frozen=True)
class Table:
    """A gridded table (S-119 5.3): breakpoint sets, slowest first, and the
    data with the last breakpoint changing fastest."""

    name: str
    breakpoints: tuple  # tuple of tuples of floats
    data: tuple  # floats, row-major
    line: int


@dataclass(frozen=True)
class Function:
    """A function (S-119 5.5): dependent variable = table(independents)."""

    name: str
    axes: tuple  # Axis, in the table's breakpoint order
    output: str  # varID
    table: Table
    line: int


@dataclass(frozen=True)
class Shot:
    """A staticShot of checkData (S-119 5.6): inputs and outputs keyed by
    variable name, with each output's tolerance; internal values by varID."""

    name: str
    inputs: dict
    outputs: dict  # name -> (value, tolerance)
    internal: dict
    line: int


@dataclass(frozen=True)
class Model:
    path: Path
    name: str  # the fileHeader's name
    version: str  # the fileVersion
    variables: dict  # varID -> Variable, in file order
    functions: tuple
    shots: tuple
    by_name: dict = field(default_factory=dict)  # name -> varID

    def var_id(self, name: str) -> str:
        return self.by_name[name]


class _Reader(Reader):
    """harness.vehicle.xml's strict element access, failing with
    DaveMLError; attributes with the required ones named, namespace
    declarations allowed; numbers as S-119 lists them (comma or space
    separated)."""

    error = DaveMLError

    def attrs(self, el: El, allowed, required=()):
        for key in el.attrib:
            if key not in allowed and key not in required and not key.startswith("xmlns"):
                self.fail(el, f"attribute {key!r} is not supported (known here: {', '.join((*required, *allowed)) or 'none'})")
        for key in required:
            if key not in el.attrib:
                self.fail(el, f"attribute {key!r} is missing (required)")

    def optional_number(self, el: El, key: str) -> float | None:
        return self.number_text(el, el.attrib[key], key) if key in el.attrib else None

    def numbers(self, el: El) -> tuple:
        text = " ".join(el.lines)
        return tuple(self.number_text(el, tok, "value") for tok in _SEPARATOR.split(text.strip()) if tok)

    def text(self, el: El) -> str:
        self.children(el, ())
        return " ".join(el.lines).strip()


# Elements S-119 defines for documentation only: read past, never evaluated.
_DOCUMENTATION = ("description", "provenance", "provenanceRef", "uncertainty", "isStdAIAA", "alias")


def read_model(path: Path) -> Model:
    """The DAVE-ML file at `path`, read strictly."""
    path = Path(path)
    r = _Reader(path)
    try:
        doc = parse_xml(path, external_doctype=True)
    except DaveMLError:
        raise
    except VehicleError as exc:
        raise DaveMLError(path, exc.message, exc.element, exc.line) from None
    if doc.tag != "DAVEfunc":
        r.fail(doc, "the root element of a DAVE-ML model must be <DAVEfunc>")
    r.attrs(doc, ())
    r.children(doc, ("fileHeader", "variableDef", "breakpointDef", "griddedTableDef", "ungriddedTableDef",
                     "function", "checkData"))
    header = [c for c in doc.children if c.tag == "fileHeader"]
    if len(header) != 1:
        r.fail(doc, "exactly one <fileHeader> is required")
    name = header[0].attrib.get("name", path.stem)
    version = next((" ".join(c.lines) for c in header[0].children if c.tag == "fileVersion"), "")
    for el in doc.children:
        if el.tag == "ungriddedTableDef":
            r.fail(el, "an ungridded table has no JSBSim counterpart (FGTable interpolates on a grid only)")

    variables: dict[str, Variable] = {}
    by_name: dict[str, str] = {}
    for el in (c for c in doc.children if c.tag == "variableDef"):
        v = _variable(r, el)
        if v.var_id in variables:
            r.fail(el, f"varID {v.var_id!r} is defined twice (first at line {variables[v.var_id].line})")
        variables[v.var_id] = v
        by_name.setdefault(v.name, v.var_id)

    breakpoints = {}
    for el in (c for c in doc.children if c.tag == "breakpointDef"):
        r.attrs(el, ("name", "units"), ("bpID",))
        r.children(el, ("bpVals", *_DOCUMENTATION))
        vals = [c for c in el.children if c.tag == "bpVals"]
        if len(vals) != 1:
            r.fail(el, "exactly one <bpVals> is required")
        bps = r.numbers(vals[0])
        if len(bps) < 2:
            r.fail(vals[0], "a breakpoint set needs at least two values")
        for a, b in zip(bps, bps[1:]):
            if b <= a:
                r.fail(vals[0], f"breakpoints must increase strictly ({b!r} after {a!r})")
        breakpoints[el.attrib["bpID"]] = bps

    tables = {}
    for el in (c for c in doc.children if c.tag == "griddedTableDef"):
        t = _table(r, el, breakpoints)
        key = el.attrib.get("gtID")
        if key is None:
            r.fail(el, "a griddedTableDef outside a function needs a gtID to be referenced by")
        tables[key] = t

    functions = tuple(_function(r, el, variables, breakpoints, tables) for el in doc.children if el.tag == "function")
    outputs = {}
    for f in functions:
        if f.output in outputs:
            r.fail(doc, f"variable {f.output!r} is the output of two functions (lines {outputs[f.output]} and {f.line})")
        outputs[f.output] = f.line
        if variables[f.output].calculation is not None:
            r.fail(doc, f"variable {f.output!r} has a calculation and is the output of the function at line {f.line}")

    for v in variables.values():
        for ref in references(v.calculation):
            if ref not in variables:
                r.fail(doc, f"the calculation of {v.var_id!r} (line {v.line}) reads {ref!r}, which no variableDef defines")

    shots = ()
    checks = [c for c in doc.children if c.tag == "checkData"]
    if len(checks) > 1:
        r.fail(checks[1], "<checkData> given twice")
    if checks:
        shots = _check_data(r, checks[0], variables, by_name)
    return Model(path, name, version, variables, functions, shots, by_name)


def _variable(r: _Reader, el: El) -> Variable:
    r.attrs(el, ("units", "axisSystem", "sign", "alias", "symbol", "initialValue", "minValue", "maxValue"),
            ("name", "varID"))
    r.children(el, ("calculation", "isInput", "isOutput", "isState", "isStateDeriv", *_DOCUMENTATION))
    for flag in ("isState", "isStateDeriv"):
        for c in el.children:
            if c.tag == flag:
                r.fail(c, "a state or state derivative needs an integrator: the harness converts static models only")
    calcs = [c for c in el.children if c.tag == "calculation"]
    if len(calcs) > 1:
        r.fail(calcs[1], "<calculation> given twice")
    expr = None
    if calcs:
        r.attrs(calcs[0], ())
        r.children(calcs[0], ("math",))
        maths = calcs[0].children
        if len(maths) != 1:
            r.fail(calcs[0], "a <calculation> holds exactly one <math>")
        expr = _math(r, maths[0])
    v = Variable(
        var_id=el.attrib["varID"], name=el.attrib["name"], units=el.attrib.get("units", ""), line=el.line,
        initial=r.optional_number(el, "initialValue"), minimum=r.optional_number(el, "minValue"),
        maximum=r.optional_number(el, "maxValue"),
        is_input=any(c.tag == "isInput" for c in el.children), is_output=any(c.tag == "isOutput" for c in el.children),
        calculation=expr,
    )
    if v.minimum is not None and v.maximum is not None and v.minimum > v.maximum:
        r.fail(el, f"minValue {v.minimum!r} is above maxValue {v.maximum!r}")
    if v.is_input and expr is not None:
        r.fail(el, "an input (isInput) cannot also have a calculation")
    return v


def _math(r: _Reader, el: El) -> tuple:
    r.attrs(el, ())
    if el.lines:
        r.fail(el, f"unexpected text {el.lines[0]!r}")
    if len(el.children) != 1:
        r.fail(el, "a <math> holds exactly one expression")
    return _expr(r, el.children[0])


def _expr(r: _Reader, el: El) -> tuple:
    if el.tag == "ci":
        r.attrs(el, ())
        return ("ci", r.text(el))
    if el.tag == "cn":
        r.attrs(el, ("type",))
        if el.attrib.get("type", "real") not in ("real", "integer"):
            r.fail(el, f"a <cn> of type {el.attrib['type']!r} is not supported (real, integer)")
        return ("cn", r.number_text(el, r.text(el), "number"))
    if el.tag == "pi":
        r.children(el, ())
        return ("cn", math.pi)
    if el.tag == "piecewise":
        return _piecewise(r, el)
    if el.tag != "apply":
        r.fail(el, "not a MathML content element this reader supports (apply, ci, cn, pi, piecewise)")
    r.attrs(el, ())
    if el.lines:
        r.fail(el, f"unexpected text {el.lines[0]!r}")
    if not el.children:
        r.fail(el, "an empty <apply>")
    head, args = el.children[0], el.children[1:]
    if head.tag == "piecewise":
        if args:
            r.fail(el, "an <apply> of <piecewise> takes no arguments")
        return _piecewise(r, head)
    if head.tag == "csymbol":
        r.attrs(head, ("encoding",), ("definitionURL",))
        if head.attrib["definitionURL"] != _ATAN2_URL:
            r.fail(head, f"csymbol {head.attrib['definitionURL']!r} is not a function this reader knows (S-119 defines {_ATAN2_URL})")
        op = "atan2"
    else:
        op = head.tag
        if op not in OPERATORS or op == "atan2":
            r.fail(head, f"MathML operator <{op}> is not supported (supported: {', '.join(k for k in OPERATORS if k != 'atan2')}, csymbol atan2)")
        r.attrs(head, ())
        if head.children or head.lines:
            r.fail(head, f"<{op}/> takes no content")
    qualifiers = [a for a in args if a.tag in ("degree", "logbase")]
    if qualifiers:
        q = qualifiers[0]
        value = _expr(r, q.children[0]) if len(q.children) == 1 else None
        plain = (q.tag == "degree" and op == "root" and value == ("cn", 2.0)) or (q.tag == "logbase" and op == "log" and value == ("cn", 10.0))
        if not plain:
            r.fail(q, f"<{q.tag}> is supported only as the default (root of degree 2, log of base 10)")
        args = [a for a in args if a is not q]
    lo, hi = OPERATORS[op]
    if len(args) < lo or (hi is not None and len(args) > hi):
        want = f"exactly {lo}" if lo == hi else f"at least {lo}" if hi is None else f"{lo} to {hi}"
        r.fail(el, f"<{op}> takes {want} argument(s), got {len(args)}")
    return (op, el.line, *(_expr(r, a) for a in args))


def _piecewise(r: _Reader, el: El) -> tuple:
    """MathML piecewise: the first piece whose condition holds, else the
    otherwise (required here: without one MathML leaves the value undefined)."""
    r.attrs(el, ())
    r.children(el, ("piece", "otherwise"))
    pieces, otherwise = [], None
    for c in el.children:
        if c.tag == "piece":
            if otherwise is not None:
                r.fail(c, "a <piece> after <otherwise>")
            if len(c.children) != 2:
                r.fail(c, "a <piece> holds a value and a condition")
            cond = _expr(r, c.children[1])
            if cond[0] not in _RELATIONS:
                r.fail(c.children[1], "a piece's condition must be a relation or a logical operator")
            pieces.append((_expr(r, c.children[0]), cond))
        else:
            if otherwise is not None:
                r.fail(c, "<otherwise> given twice")
            if len(c.children) != 1:
                r.fail(c, "an <otherwise> holds one value")
            otherwise = _expr(r, c.children[0])
    if not pieces:
        r.fail(el, "a <piecewise> needs at least one <piece>")
    if otherwise is None:
        r.fail(el, "a <piecewise> without <otherwise> is undefined where no piece holds: give the <otherwise>")
    return ("piecewise", el.line, *pieces, otherwise)


def references(expr) -> set:
    """The varIDs an expression reads."""
    if expr is None:
        return set()
    if expr[0] == "ci":
        return {expr[1]}
    if expr[0] == "cn":
        return set()
    out = set()
    for a in expr[2:]:
        if expr[0] == "piecewise" and isinstance(a, tuple) and len(a) == 2 and isinstance(a[0], tuple):
            out |= references(a[0]) | references(a[1])
        else:
            out |= references(a)
    return out


def _table(r: _Reader, el: El, breakpoints: dict) -> Table:
    r.attrs(el, ("name", "gtID", "units", "symbol"))
    r.children(el, ("breakpointRefs", "dataTable", "confidenceBound", *_DOCUMENTATION))
    for c in el.children:
        if c.tag == "confidenceBound":
            r.fail(c, "confidence bounds are not modelled")
    refs = [c for c in el.children if c.tag == "breakpointRefs"]
    datas = [c for c in el.children if c.tag == "dataTable"]
    if len(refs) != 1 or len(datas) != 1:
        r.fail(el, "a griddedTableDef needs one <breakpointRefs> and one <dataTable>")
    r.children(refs[0], ("bpRef",))
    bps = []
    for ref in refs[0].children:
        r.attrs(ref, (), ("bpID",))
        if ref.attrib["bpID"] not in breakpoints:
            r.fail(ref, f"breakpoint set {ref.attrib['bpID']!r} is not defined")
        bps.append(breakpoints[ref.attrib["bpID"]])
    if not bps:
        r.fail(refs[0], "a table needs at least one breakpoint set")
    data = r.numbers(datas[0])
    size = math.prod(len(b) for b in bps)
    if len(data) != size:
        r.fail(datas[0], f"{len(data)} values for a {' x '.join(str(len(b)) for b in bps)} table ({size})")
    return Table(el.attrib.get("name", el.attrib.get("gtID", "")), tuple(bps), data, el.line)


def _function(r: _Reader, el: El, variables: dict, breakpoints: dict, tables: dict) -> Function:
    r.attrs(el, (), ("name",))
    r.children(el, ("independentVarRef", "dependentVarRef", "functionDefn", "independentVarPts", "dependentVarPts",
                    *_DOCUMENTATION))
    for c in el.children:
        if c.tag in ("independentVarPts", "dependentVarPts"):
            r.fail(c, "a simple (independentVarPts) function is not supported: write it as a griddedTableDef")
    axes = []
    for c in (c for c in el.children if c.tag == "independentVarRef"):
        r.attrs(c, ("min", "max", "extrapolate", "interpolate"), ("varID",))
        if c.attrib["varID"] not in variables:
            r.fail(c, f"variable {c.attrib['varID']!r} is not defined")
        extrapolate = c.attrib.get("extrapolate", "neither")
        if extrapolate not in ("neither", "min", "max", "both"):
            r.fail(c, f"extrapolate={extrapolate!r} is not an S-119 value (neither, min, max, both)")
        axes.append(Axis(c.attrib["varID"], r.optional_number(c, "min"), r.optional_number(c, "max"), extrapolate,
                         c.attrib.get("interpolate", "linear"), c.line))
    deps = [c for c in el.children if c.tag == "dependentVarRef"]
    if len(deps) != 1:
        r.fail(el, "a function needs exactly one <dependentVarRef>")
    r.attrs(deps[0], (), ("varID",))
    output = deps[0].attrib["varID"]
    if output not in variables:
        r.fail(deps[0], f"variable {output!r} is not defined")
    defs = [c for c in el.children if c.tag == "functionDefn"]
    if len(defs) != 1:
        r.fail(el, "a function needs exactly one <functionDefn>")
    r.attrs(defs[0], ("name",))
    r.children(defs[0], ("griddedTableDef", "griddedTableRef", "ungriddedTableDef", "ungriddedTableRef", *_DOCUMENTATION))
    body = [c for c in defs[0].children if c.tag not in _DOCUMENTATION]
    if len(body) != 1:
        r.fail(defs[0], "a functionDefn holds exactly one table")
    t_el = body[0]
    if t_el.tag.startswith("ungridded"):
        r.fail(t_el, "an ungridded table has no JSBSim counterpart (FGTable interpolates on a grid only)")
    if t_el.tag == "griddedTableRef":
        r.attrs(t_el, (), ("gtID",))
        if t_el.attrib["gtID"] not in tables:
            r.fail(t_el, f"table {t_el.attrib['gtID']!r} is not defined")
        table = tables[t_el.attrib["gtID"]]
    else:
        table = _table(r, t_el, breakpoints)
    if len(axes) != len(table.breakpoints):
        r.fail(el, f"{len(axes)} independent variables for a {len(table.breakpoints)}-D table")
    return Function(el.attrib["name"], tuple(axes), output, table, el.line)


def _check_data(r: _Reader, el: El, variables: dict, by_name: dict) -> tuple:
    r.attrs(el, ())
    r.children(el, ("staticShot", "provenance", "provenanceRef"))
    shots = []
    for shot in (c for c in el.children if c.tag == "staticShot"):
        r.attrs(shot, ("refID",), ("name",))
        r.children(shot, ("checkInputs", "checkOutputs", "internalValues", *_DOCUMENTATION))
        parts = {}
        for part in shot.children:
            if part.tag in _DOCUMENTATION:
                continue
            if part.tag in parts:
                r.fail(part, f"<{part.tag}> given twice")
            r.children(part, ("signal",))
            parts[part.tag] = [_signal(r, s, part.tag, variables, by_name) for s in part.children]
        inputs = {k: v for k, v, _t in parts.get("checkInputs", [])}
        outputs = {k: (v, t) for k, v, t in parts.get("checkOutputs", [])}
        internal = {k: v for k, v, _t in parts.get("internalValues", [])}
        if not outputs:
            r.fail(shot, "a staticShot without <checkOutputs> checks nothing")
        shots.append(Shot(shot.attrib["name"], inputs, outputs, internal, shot.line))
    return tuple(shots)


def _signal(r: _Reader, el: El, part: str, variables: dict, by_name: dict):
    """A signal: by signalName (inputs, outputs) or varID (internal values)."""
    r.attrs(el, ())
    r.children(el, ("signalName", "signalUnits", "signalValue", "tol", "varID", "signalID"))
    got = {}
    for c in el.children:
        if c.tag in got:
            r.fail(c, f"<{c.tag}> given twice")
        got[c.tag] = c
    if "signalValue" not in got:
        r.fail(el, "<signalValue> is missing")
    value = r.number_text(got["signalValue"], r.text(got["signalValue"]), "signalValue")
    if part == "internalValues":
        key_el = got.get("varID") or got.get("signalID")
        if key_el is None:
            r.fail(el, "an internal value is named by <varID>")
        key = r.text(key_el)
        if key not in variables:
            r.fail(key_el, f"variable {key!r} is not defined")
        return key, value, None
    if "signalName" not in got:
        r.fail(el, "<signalName> is missing")
    key = r.text(got["signalName"])
    if key not in by_name:
        r.fail(got["signalName"], f"no variable is named {key!r}")
    units = r.text(got["signalUnits"]) if "signalUnits" in got else None
    var_units = variables[by_name[key]].units
    if units is not None and units != var_units:
        r.fail(got["signalUnits"], f"units {units!r}, but {key!r} is defined in {var_units!r}")
    tol = None
    if part == "checkOutputs":
        if "tol" not in got:
            r.fail(el, "a check output needs its <tol>")
        tol = r.number_text(got["tol"], r.text(got["tol"]), "tol")
        if not tol >= 0.0:
            r.fail(got["tol"], "a tolerance must not be negative")
    return key, value, tol
