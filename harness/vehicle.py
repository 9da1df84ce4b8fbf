"""One JSBSim aircraft file for every engine.

`load_vehicle(root, name)` reads `root/aircraft/<name>/<name>.xml`, the very
file JSBSim loads, and returns an immutable `Vehicle`: mass, CG and inertia
(with point masses), the reference geometry, and the aerodynamic and external
forces and moments compiled once into Python closures.
`Vehicle.forces_moments(props)` evaluates them from the values of the input
properties the engine supplies (a dict of JSBSim property name -> float).

Every rule below is JSBSim 1.3.3's, read from its source (file and function
cited at each place) and held against the jsbsim wheel by
tests/test_vehicle.py.  Anything this reader does not reproduce exactly --
an unknown element, attribute, operator, axis, frame or unit, a property no
one supplies, a reference JSBSim would resolve to the previous frame's value
-- raises `VehicleError` naming the file, the element and its line: never a
silent zero.  The XML is parsed without any DTD: a DOCTYPE (and so every
entity declaration, internal or external) is refused before it is read.

Frames: structural (inches, x aft, y right, z up) for locations; body
(x forward, y right, z down; ft, lbf, ft lbf) for forces and moments, the
moment taken about the CG.  Units inside are ft, slug, s, rad, lbf.
"""

from __future__ import annotations

import bisect
import ctypes
import ctypes.util
import math
import re
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Iterable, Mapping
from xml.parsers import expat

import numpy as np

from harness.jit import shared

# --------------------------------------------------------------------------
# Errors


class VehicleError(ValueError):
    """A vehicle file the harness cannot evaluate exactly as JSBSim does,
    with the file, the element and its line."""

    def __init__(self, path, message: str, element: str | None = None, line: int | None = None):
        self.path = str(path)
        self.element = element
        self.line = line
        self.message = message
        where = self.path
        if line is not None:
            where += f":{line}"
        if element is not None:
            where += f": <{element}>"
        super().__init__(f"{where}: {message}")


# --------------------------------------------------------------------------
# JSBSim constants (src/FGJSBBase.h)

SLUGTOLB = 32.174049  # FGJSBBase::slugtolb
LBTOSLUG = 1.0 / SLUGTOLB  # FGJSBBase::lbtoslug: JSBSim multiplies by this
INCHTOFT = 1.0 / 12.0  # FGJSBBase::inchtoft (the double nearest 1/12)
RADTODEG = 180.0 / math.pi  # FGJSBBase::radtodeg
HUGE_VAL = math.inf  # <cmath> HUGE_VAL

# Unit conversions, FGXMLElement.cpp Element::Element(): convert[from][to],
# written with the same floating-point expressions so each factor is the
# same double.  Only the conversions to the target units this reader uses.
_M_FT = 3.2808399
_CM_FT = 0.032808399
_KM_FT = 3280.8399
_IN_FT = 1.0 / 12.0
_LBS_KG = 0.45359237
_SLUG_KG = 14.59390
_CONVERT = {
    "FT": {"FT": 1.0, "M": _M_FT, "CM": _CM_FT, "KM": _KM_FT, "IN": _IN_FT},
    "IN": {"IN": 1.0, "FT": 12.0, "M": _M_FT * 12.0},
    "FT2": {"FT2": 1.0, "M2": _M_FT * _M_FT, "CM2": _CM_FT * _CM_FT, "IN2": 1.0 / 144.0},
    "LBS": {"LBS": 1.0, "KG": 1.0 / _LBS_KG, "SLUG": _SLUG_KG / _LBS_KG, "N": 0.22482},
    "SLUG*FT2": {"SLUG*FT2": 1.0, "KG*M2": 1.0 / 1.35594},
    "RAD": {"RAD": 1.0, "DEG": 1.0 / (180.0 / math.pi)},
}

# atof_locale_c (src/input_output/string_utilities.cpp): the only numbers JSBSim reads.
_NUMBER_RE = re.compile(r"^\s*[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?\s*$", re.ASCII)
_TOKEN_RE = re.compile(r"^[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?$", re.ASCII)
# A property path: SimGear names (a letter or '_', then letters, digits,
# '_', '-', '.'), joined by '/'.  No leading '/', no '..', no [index].
_PROPERTY_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_.\-]*(/[A-Za-z_][A-Za-z0-9_.\-]*)*$", re.ASCII)
_C_SPACE = " \t\n\v\f\r"  # isspace() in the C locale, JSBSim's trim()


# --------------------------------------------------------------------------
# The properties an engine supplies (harness engines all compute these each
# derivative evaluation: harness.flight.AIR_PROPERTIES), and the ones that
# come from elsewhere.  aero/alpha-deg, beta-deg and the like are derived
# here from the radians (see _DERIVED).

ENGINE_PROPERTIES = (
    "aero/qbar-psf",
    "aero/alpha-rad",
    "aero/beta-rad",
    "velocities/vt-fps",
    "velocities/mach",
    "velocities/p-aero-rad_sec",
    "velocities/q-aero-rad_sec",
    "velocities/r-aero-rad_sec",
    "atmosphere/rho-slugs_ft3",
    "atmosphere/T-R",
    "atmosphere/P-psf",
    "atmosphere/a-fps",
    "position/h-sl-ft",
    "simulation/sim-time-sec",
)

# Computed by JSBSim's aerodynamics or external reactions themselves (often
# from the previous frame), or outputs: a file that reads them cannot be
# evaluated from the engine's inputs.
_FORBIDDEN_PREFIXES = ("forces/", "moments/", "accelerations/", "external_reactions/")
_FORBIDDEN = {
    "aero/cl-squared": "FGAerodynamics computes it from the previous frame's lift",
    "forces/lod-norm": "FGAerodynamics computes it from the previous frame's forces",
    "aero/stall-hyst-norm": "FGAerodynamics stall hysteresis (<hysteresis_limits>) is not modelled",
    "systems/stall-warn-norm": "FGAerodynamics stall warning (<alphalimits>) is not modelled",
    "aero/alpha-max-rad": "<alphalimits> is not modelled",
    "aero/alpha-min-rad": "<alphalimits> is not modelled",
}


# --------------------------------------------------------------------------
# XML without a DTD, with JSBSim's data lines and the line of every element


@dataclass
class _El:
    tag: str
    attrib: dict
    line: int
    children: list
    lines: list  # JSBSim data lines: text split at '\n', trimmed, empties dropped
    _text: list


class _Refused(Exception):
    pass


def _parse_xml(path: Path) -> _El:
    """Parse with expat (the parser under ElementTree), refusing any DOCTYPE
    before its internal subset is read, so no entity is ever declared,
    expanded or fetched.  Data lines as FGXMLParse::dumpDataLines makes them."""
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise VehicleError(path, f"cannot read: {exc.strerror}") from None
    parser = expat.ParserCreate()
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    stack: list[_El] = []
    root: list[_El] = []

    def refuse(what):
        def handler(*_args):
            raise _Refused(f"{what} refused: the vehicle file must not declare a DTD or entities (no entity is expanded)")
        return handler

    def dump(el):
        if el._text:
            for piece in "".join(el._text).split("\n"):
                piece = piece.strip(_C_SPACE)
                if piece:
                    el.lines.append(piece)
            el._text.clear()

    def start(tag, attrib):
        el = _El(tag, dict(attrib), parser.CurrentLineNumber, [], [], [])
        if stack:
            dump(stack[-1])
            stack[-1].children.append(el)
        else:
            root.append(el)
        stack.append(el)

    def end(_tag):
        dump(stack.pop())

    def text(chunk):
        if stack:
            stack[-1]._text.append(chunk)

    parser.StartDoctypeDeclHandler = refuse("DOCTYPE declaration")
    parser.EntityDeclHandler = refuse("entity declaration")
    parser.UnparsedEntityDeclHandler = refuse("entity declaration")
    parser.NotationDeclHandler = refuse("notation declaration")
    parser.ExternalEntityRefHandler = refuse("external entity reference")
    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CharacterDataHandler = text
    try:
        parser.Parse(data, True)
    except _Refused as exc:
        raise VehicleError(path, str(exc), "!DOCTYPE", parser.CurrentLineNumber) from None
    except expat.ExpatError as exc:
        raise VehicleError(path, f"not well-formed XML: {expat.ErrorString(exc.code)} (column {exc.offset})", line=exc.lineno) from None
    return root[0]


# --------------------------------------------------------------------------
# Reading elements strictly


class _Reader:
    """Element access that fails with the file, the element and its line."""

    def __init__(self, path: Path):
        self.path = path

    def fail(self, el: _El, message: str):
        raise VehicleError(self.path, message, el.tag, el.line)

    def attrs(self, el: _El, allowed: Iterable[str]):
        allowed = tuple(allowed)
        for key in el.attrib:
            if key not in allowed:
                known = f" (known here: {', '.join(allowed)})" if allowed else ""
                self.fail(el, f"attribute {key!r} is not supported{known}")

    def children(self, el: _El, allowed: Iterable[str]):
        allowed = tuple(allowed)
        for child in el.children:
            if child.tag not in allowed:
                known = f" (known here: {', '.join(allowed)})" if allowed else ""
                self.fail(child, f"element not supported inside <{el.tag}>{known}")

    def no_text(self, el: _El):
        if el.lines:
            self.fail(el, f"unexpected text {el.lines[0]!r}")

    def once(self, el: _El, tag: str, required: bool = False) -> _El | None:
        found = [c for c in el.children if c.tag == tag]
        if len(found) > 1:
            self.fail(found[1], f"given twice in <{el.tag}> (first at line {found[0].line}); JSBSim reads only one")
        if not found:
            if required:
                self.fail(el, f"<{tag}> is missing (required)")
            return None
        return found[0]

    def leaf_text(self, el: _El) -> str:
        self.children(el, ())
        if len(el.lines) != 1:
            self.fail(el, "expects exactly one line of text" if el.lines else "is empty")
        return el.lines[0]

    def number_text(self, el: _El, text: str, what: str = "value") -> float:
        # atof_locale_c: the regex, then strtod; +-HUGE_VAL with ERANGE is refused.
        if not _NUMBER_RE.match(text):
            self.fail(el, f"{what} {text!r} is not a number")
        value = float(text.strip(_C_SPACE))
        if math.isinf(value):
            self.fail(el, f"{what} {text!r} is too large")
        return value

    def number(self, el: _El) -> float:
        return self.number_text(el, self.leaf_text(el))

    def unit_factor(self, el: _El, target: str) -> float:
        """FindElementValueAsNumberConvertTo: the factor from the element's
        unit attribute (none: the value is already in `target`)."""
        unit = el.attrib.get("unit")
        if unit is None:
            return 1.0
        table = _CONVERT[target]
        if unit not in table:
            self.fail(el, f"unit {unit!r} is not supported here (to {target}: {', '.join(table)})")
        return table[unit]

    def quantity(self, el: _El, target: str) -> float:
        self.attrs(el, ("unit",))
        value = self.number(el)
        factor = self.unit_factor(el, target)
        return value * factor if "unit" in el.attrib else value

    def triplet(self, el: _El, target: str, extra_attrs=()) -> tuple[float, float, float]:
        """FindElementTripletConvertTo: <x>, <y>, <z>, the element's unit."""
        self.attrs(el, ("unit", *extra_attrs))
        self.children(el, ("x", "y", "z"))
        self.no_text(el)
        factor = self.unit_factor(el, target)
        out = []
        for axis in "xyz":
            item = self.once(el, axis, required=True)
            self.attrs(item, ())
            value = self.number(item)
            out.append(value * factor if "unit" in el.attrib else value)
        return tuple(out)

    def prop_name(self, el: _El, text: str) -> str:
        if not _PROPERTY_RE.match(text):
            self.fail(el, f"{text!r} is not a property name this reader supports (letters, digits, '_', '-', '.', joined by '/'; no index, no '#')")
        return text


# --------------------------------------------------------------------------
# Math with C semantics.  Python's math module calls the same libm as the
# JSBSim wheel but raises where C returns inf or nan; then libm itself is
# asked (ctypes), so results are the C ones in every case.

_libm = ctypes.CDLL(ctypes.util.find_library("m") or None)


def _c_fn(name: str, nargs: int):
    fn = getattr(_libm, name)
    fn.restype = ctypes.c_double
    fn.argtypes = [ctypes.c_double] * nargs
    return fn


def _with_c_fallback(py_fn, c_name: str, nargs: int = 1):
    c_fn = _c_fn(c_name, nargs)
    if nargs == 1:
        def f(x):
            try:
                return py_fn(x)
            except (ValueError, OverflowError):
                return c_fn(x)
    else:
        def f(x, y):
            try:
                return py_fn(x, y)
            except (ValueError, OverflowError):
                return c_fn(x, y)
    f.__name__ = c_name
    return f


_sin = _with_c_fallback(math.sin, "sin")
_cos = _with_c_fallback(math.cos, "cos")
_tan = _with_c_fallback(math.tan, "tan")
_asin = _with_c_fallback(math.asin, "asin")
_acos = _with_c_fallback(math.acos, "acos")
_atan = _with_c_fallback(math.atan, "atan")
_exp = _with_c_fallback(math.exp, "exp")
_log = _with_c_fallback(math.log, "log")
_log10 = _with_c_fallback(math.log10, "log10")
_pow = _with_c_fallback(math.pow, "pow", 2)
_atan2 = _with_c_fallback(math.atan2, "atan2", 2)
_fmod = _with_c_fallback(math.fmod, "fmod", 2)
_sqrt = _with_c_fallback(math.sqrt, "sqrt")
_INVLOG2 = 1.0 / math.log10(2.0)  # FGFunction.cpp invlog2val


def _floor_fast(x):
    """C floor: Python's math.floor returns an int and loses -0.0."""
    if x != x or math.isinf(x) or x == 0.0:
        return x
    r = float(math.floor(x))
    return math.copysign(0.0, x) if r == 0.0 else r


def _ceil_fast(x):
    if x != x or math.isinf(x) or x == 0.0:
        return x
    r = float(math.ceil(x))
    return math.copysign(0.0, x) if r == 0.0 else r


# --------------------------------------------------------------------------
# The function compiler: FGFunction (src/math/FGFunction.cpp) and FGTable
# (src/math/FGTable.cpp), once at load, into closures f(v) -> float where v
# is the dict of property values of one evaluation.  A compiled node is a
# float (a constant, folded at load exactly as JSBSim would evaluate it) or
# a closure.  Each closure carries its tree as `closure.ir`, from which
# harness.vehicle_tape compiles the same arithmetic a second way: a tuple
# (operator, operands...) whose operands are nodes or such tuples (`_ir`).

def _ir(fn, *tree):
    """`fn` with its tree: ("input", name), (operator tag, args, element),
    ("table", keys, lookup), ("t1", xs, ys), ... (harness.vehicle_tape)."""
    fn.ir = tree
    return fn


def _input(name: str):
    return _ir(lambda v: v[name], "input", name)


def _fn(node):
    if callable(node):
        return node
    c = node
    return _ir(lambda v: c, "const", c)


class _Compiler:
    """Compiles the function trees of one file.  A property the file defines
    is cached (a top-level function JSBSim evaluates once a frame with
    cacheValue: aerodynamics pre/post/axis functions, external_reactions
    pre/post), kept with its position in JSBSim's evaluation order, or live
    (a named <table>, an external force's function: tied to GetValue, so
    JSBSim evaluates it afresh whenever it is read).  Reading a cached one
    before its position would read the previous frame's value in JSBSim:
    refused."""

    def __init__(self, reader: _Reader, constants: Mapping[str, float], declared: Mapping[str, float],
                 supplied: frozenset, metrics: Mapping[str, float]):
        self.r = reader
        self.constants = constants
        self.declared = declared
        self.supplied = supplied
        self.metrics = metrics
        self.cached: dict[str, tuple[int, _El]] = {}  # name -> (order, element)
        self.live: dict[str, _El] = {}  # name -> element (<table> or <function>)
        self.live_compiled: dict[str, tuple[object, int]] = {}  # name -> (node, max cached dependency)
        self.in_progress: set[str] = set()
        self.current = 0  # position in the evaluation order being compiled
        self.in_aero_pre = False
        self.dep_stack: list[int] = [-1]
        self.inputs: dict[str, tuple[str, int]] = {}  # engine property -> first reader (tag, line)

    # -- definitions

    def define(self, name_el: _El, name: str, kind: str, order: int = 0):
        name = self.r.prop_name(name_el, name)
        if name in self.cached or name in self.live:
            first = self.cached[name][1] if name in self.cached else self.live[name]
            self.r.fail(name_el, f"property {name!r} is defined twice (first at line {first.line}); JSBSim refuses to bind it again")
        if name in self.declared:
            self.r.fail(name_el, f"property {name!r} is also declared with <property>; JSBSim would tie the declaration to this function")
        if name in self.constants or name in ENGINE_PROPERTIES or name in _DERIVED or name in _FORBIDDEN or name.startswith(_FORBIDDEN_PREFIXES):
            self.r.fail(name_el, f"property {name!r} is one of JSBSim's own; a function cannot define it")
        if kind == "cached":
            self.cached[name] = (order, name_el)
        else:
            self.live[name] = name_el

    def collect_tables(self, el: _El):
        """Register every named <table> inside a function tree (live)."""
        for child in el.children:
            if child.tag in ("table", "t") and "name" in child.attrib:
                self.define(child, child.attrib["name"], "live")
            self.collect_tables(child)

    # -- references

    def note_input(self, name: str, el: _El):
        self.inputs.setdefault(name, (el.tag, el.line))

    def reference(self, name: str, el: _El):
        """The node reading property `name` at element `el`."""
        if name in self.cached:
            order, def_el = self.cached[name]
            if order >= self.current:
                self.r.fail(el, f"reads {name!r} (line {def_el.line}) before JSBSim evaluates it this frame: JSBSim would use the previous frame's value")
            self.dep_stack[-1] = max(self.dep_stack[-1], order)
            return _input(name)
        if name in self.live:
            node, dep = self.compile_live(name)
            if dep >= self.current:
                self.r.fail(el, f"reads {name!r}, which depends on a function JSBSim evaluates later this frame (previous frame's value)")
            self.dep_stack[-1] = max(self.dep_stack[-1], dep)
            return node
        if name in self.declared:
            return _input(name)
        if name in self.constants:
            return self.constants[name]
        if name in _DERIVED:
            build, from_aero_run = _DERIVED[name]
            if from_aero_run and self.in_aero_pre:
                self.r.fail(el, f"reads {name!r} in an <aerodynamics> pre-function: FGAerodynamics::Run updates it after the pre-functions (previous frame's value)")
            return build(self, el)
        if name in _FORBIDDEN:
            self.r.fail(el, f"reads {name!r}: {_FORBIDDEN[name]}")
        if name.startswith(_FORBIDDEN_PREFIXES):
            self.r.fail(el, f"reads {name!r}: computed by JSBSim from the forces themselves (not an input)")
        if name.startswith(("metrics/", "inertia/")):
            self.r.fail(el, f"reads {name!r}: not a property this reader knows under {name.split('/')[0]}/")
        if name not in self.supplied:
            self.r.fail(el, f"reads {name!r}, which no one supplies (engines supply {', '.join(ENGINE_PROPERTIES)}; declare it with <property> or give it as an input of the case)")
        self.note_input(name, el)
        return _input(name)

    def compile_live(self, name: str):
        if name in self.live_compiled:
            return self.live_compiled[name]
        el = self.live[name]
        if name in self.in_progress:
            self.r.fail(el, f"property {name!r} depends on itself")
        self.in_progress.add(name)
        self.dep_stack.append(-1)
        node = self.table(el) if el.tag in ("table", "t") else self.top_function(el)
        dep = self.dep_stack.pop()
        self.in_progress.discard(name)
        self.live_compiled[name] = (node, dep)
        return node, dep

    # -- function elements

    def top_function(self, el: _El, extra_attrs=()):
        """A <function>: optional <description>, exactly one argument
        (FGFunction::FGFunction: CheckMinArguments 1, CheckMaxArguments 1)."""
        self.r.attrs(el, ("name", *extra_attrs))
        self.r.no_text(el)
        args = [c for c in el.children if c.tag != "description"]
        if len(args) != 1:
            self.r.fail(el, f"a <function> takes exactly one argument, got {len(args)}")
        return self.node(args[0])

    def node(self, el: _El):
        tag = el.tag
        if tag in ("value", "v"):
            self.r.attrs(el, ())
            return self.r.number(el)
        if tag == "pi":
            self.r.attrs(el, ())
            self.r.children(el, ())
            self.r.no_text(el)
            return math.pi
        if tag in ("property", "p"):
            self.r.attrs(el, ())
            text = self.r.leaf_text(el)
            sign = 1.0
            if text.startswith("-"):  # FGPropertyValue: a leading '-' negates
                text, sign = text[1:], -1.0
            node = self.reference(self.r.prop_name(el, text), el)
            if sign == 1.0:
                return node
            if not callable(node):
                return node * sign
            return _ir(lambda v: node(v) * -1.0, "mul", node, -1.0)
        if tag in ("table", "t"):
            if "name" in el.attrib:
                name = el.attrib["name"]
                node, dep = self.compile_live(name)
                self.dep_stack[-1] = max(self.dep_stack[-1], dep)
                return node
            return self.table(el)
        spec = _OPERATORS.get(tag)
        if spec is None:
            if tag == "description":
                self.r.fail(el, "a <description> cannot stand in for an argument")
            self.r.fail(el, f"operator not supported (JSBSim would skip an unknown one silently; supported: {', '.join(sorted(_OPERATORS))}, value, pi, property, table)")
        self.r.attrs(el, ())
        self.r.no_text(el)
        args = [self.node(c) for c in el.children if c.tag != "description"]
        lo, hi, build = spec
        if len(args) < lo or (hi is not None and len(args) > hi):
            want = f"exactly {lo}" if lo == hi else f"at least {lo}" if hi is None else f"{lo} to {hi}"
            self.r.fail(el, f"<{tag}> takes {want} argument(s), got {len(args)}")
        if hi is None and len(args) == 1 and tag in _PASS_THROUGH:
            return args[0]  # VarArgsFn: one argument is a no-op
        node = build(args, self, el)
        if callable(node) and not any(callable(a) for a in args):
            return node({})  # FGFunction::Load folds operators on constants: the same arithmetic, once
        return _ir(node, tag, tuple(args), el)

    # -- tables

    def table(self, el: _El):
        r = self.r
        r.attrs(el, ("name",))
        r.children(el, ("independentVar", "tableData"))
        r.no_text(el)
        axes: dict[int, object] = {}
        for iv in el.children:
            if iv.tag != "independentVar":
                continue
            r.attrs(iv, ("lookup",))
            lookup = iv.attrib.get("lookup", "")
            axis = _lookup_axis(lookup)
            if axis is None:
                r.fail(iv, f"lookup axis {lookup!r} not understood (row, column, table, axisN)")
            if axis in axes:
                r.fail(iv, f"lookup axis {lookup or 'row'!r} given twice")
            text = r.leaf_text(iv)
            sign = 1.0
            if text.startswith("-"):
                text, sign = text[1:], -1.0
            key = self.reference(r.prop_name(iv, text), iv)
            if sign != 1.0:
                key = key * sign if not callable(key) else (lambda k: _ir(lambda v: k(v) * -1.0, "mul", k, -1.0))(key)
            axes[axis] = key
        if not axes:
            r.fail(el, "no <independentVar> (an internal table is not supported)")
        dims = max(axes) + 1
        for axis in range(dims):
            if axis not in axes:
                r.fail(el, f"lookup axis {_axis_name(axis)!r} is missing")
        datas = [c for c in el.children if c.tag == "tableData"]
        if not datas:
            r.fail(el, "<tableData> is missing")
        if len(datas) == 1:
            lookup, nd = self.leaf_table(datas[0])
        else:
            lookup, nd = self.nd_table(el, datas)
        if nd != dims:
            r.fail(el, f"{dims} lookup axes were declared, but the tableData implies a {nd}-D table")
        keys = tuple(_fn(axes[a]) for a in range(dims))
        if dims == 1:
            (k0,) = keys
            return _ir(lambda v: lookup((k0(v),)), "table", keys, lookup)
        if dims == 2:
            k0, k1 = keys
            return _ir(lambda v: lookup((k0(v), k1(v))), "table", keys, lookup)
        return _ir(lambda v: lookup(tuple(k(v) for k in keys)), "table", keys, lookup)

    def nd_table(self, el: _El, datas: list[_El]):
        """FGTable ND: several <tableData breakPoint=...>, each a table of one
        dimension less (at least 2-D)."""
        r = self.r
        bps, subs, sub_dim = [], [], None
        for td in datas:
            r.attrs(td, ("breakPoint",))
            if "breakPoint" not in td.attrib:
                r.fail(td, "missing breakPoint on <tableData>")
            bp = r.number_text(td, td.attrib["breakPoint"], "breakPoint")
            nested = [c for c in td.children if c.tag == "tableData"]
            if nested:
                r.children(td, ("tableData",))
                r.no_text(td)
                if len(nested) < 2:
                    r.fail(td, "a nested table needs at least two <tableData>")
                sub, dim = self.nd_table(td, nested)
            else:
                sub, dim = self.leaf_table(td, attrs=("breakPoint",))
            if dim < 2:
                r.fail(td, "nested tables must contain at least 2-D subtables")
            if sub_dim is not None and dim != sub_dim:
                r.fail(td, "inconsistent sub-table dimensionality")
            if bps and bp <= bps[-1]:
                r.fail(td, f"breakPoint {bp:g} does not increase (previous {bps[-1]:g})")
            sub_dim = dim
            bps.append(bp)
            subs.append(sub)
        return _nd_lookup(tuple(bps), tuple(subs), sub_dim), sub_dim + 1

    def leaf_table(self, td: _El, attrs=()):
        """A <tableData> of numbers: 1-D (two columns) or 2-D (a first line of
        column breakpoints), FGTable.cpp InferLeafDimension."""
        r = self.r
        r.attrs(td, attrs)
        r.children(td, ())
        rows = []
        for i, line in enumerate(td.lines):
            tokens = line.split()
            for tok in tokens:
                if not _TOKEN_RE.match(tok):
                    r.fail(td, f"line {td.line + i + 1}: {tok!r} is not a number")
            rows.append([float(t) for t in tokens])
        if not rows:
            r.fail(td, "<tableData> is empty")
        if any(math.isinf(x) for row in rows for x in row):
            r.fail(td, "a number is too large")
        if len(rows) >= 2 and len(rows[1]) == len(rows[0]) + 1:
            ncols = len(rows[0])
            for i, row in enumerate(rows[1:], start=1):
                if len(row) != ncols + 1:
                    r.fail(td, f"row {i} has {len(row)} numbers, expected {ncols + 1}")
            cols = tuple(rows[0])
            keys = tuple(row[0] for row in rows[1:])
            vals = tuple(tuple(row[1:]) for row in rows[1:])
            _increasing(r, td, cols, "column")
            _increasing(r, td, keys, "row")
            return _lookup_2d(keys, cols, vals), 2
        for i, row in enumerate(rows):
            if len(row) != 2:
                r.fail(td, f"row {i} has {len(row)} numbers: a 1-D table has two per row (a 2-D table's first line has one number fewer than the next)")
        keys = tuple(row[0] for row in rows)
        vals = tuple(row[1] for row in rows)
        _increasing(r, td, keys, "row")
        return _lookup_1d(keys, vals), 1


def _lookup_axis(lookup: str):
    # FGTable.cpp ParseLookupAxis
    if lookup in ("", "row", "axis1"):
        return 0
    if lookup in ("column", "axis2"):
        return 1
    if lookup in ("table", "axis3"):
        return 2
    m = re.fullmatch(r"axis([0-9]+)", lookup)
    if m and int(m.group(1)) >= 1:
        return int(m.group(1)) - 1
    return None


def _axis_name(axis: int) -> str:
    return ("row", "column", "table")[axis] if axis < 3 else f"axis{axis + 1}"


def _increasing(r: _Reader, el: _El, xs, what: str):
    for a, b in zip(xs, xs[1:]):
        if b <= a:
            r.fail(el, f"{what} lookup is not monotonically increasing ({b:g} after {a:g})")


def _lookup_1d(xs: tuple, ys: tuple):
    """FGTable::GetValue(double key): the end values beyond the ends, else
    Factor*(y_r - y_{r-1}) + y_{r-1} on the first segment whose upper
    breakpoint is >= key (an interior breakpoint is reached from below)."""
    n = len(xs)
    x_first, y_first, x_last, y_last = xs[0], ys[0], xs[-1], ys[-1]
    bl = bisect.bisect_left

    def lookup(keys):
        key = keys[0]
        if key <= x_first:
            return y_first
        if key >= x_last:
            return y_last
        r = bl(xs, key, 1, n - 1)
        x0 = xs[r - 1]
        y0 = ys[r - 1]
        return (key - x0) / (xs[r] - x0) * (ys[r] - y0) + y0

    return _ir(lookup, "t1", xs, ys)


def _lookup_2d(rows: tuple, cols: tuple, vals: tuple):
    """FGTable::GetValue(double rowKey, double colKey): factors clamped to
    [0, 1] (Constrain), rows blended as r*v_r + (1 - r)*v_{r-1}, then the
    columns as c*(col2 - col1) + col1.  One column: the 1-D lookup on rows;
    one row: the columns alone."""
    nr, nc = len(rows), len(cols)
    if nc == 1:
        return _lookup_1d(rows, tuple(v[0] for v in vals))
    bl = bisect.bisect_left

    def constrain(x):
        return 0.0 if x < 0.0 else (1.0 if x > 1.0 else x)

    def lookup(keys):
        row_key, col_key = keys[0], keys[1]
        c = bl(cols, col_key, 1, nc - 1)  # while (Data[c] < colKey && c < nCols) c++
        x0 = cols[c - 1]
        cf = constrain((col_key - x0) / (cols[c] - x0))
        if nr == 1:
            y0 = vals[0][c - 1]
            return cf * (vals[0][c] - y0) + y0
        r = bl(rows, row_key, 1, nr - 1)
        x0 = rows[r - 1]
        rf = constrain((row_key - x0) / (rows[r] - x0))
        lo, hi = vals[r - 1], vals[r]
        col1 = rf * hi[c - 1] + (1.0 - rf) * lo[c - 1]
        col2 = rf * hi[c] + (1.0 - rf) * lo[c]
        return cf * (col2 - col1) + col1

    return _ir(lookup, "t2", rows, cols, vals)


def _nd_lookup(bps: tuple, subs: tuple, sub_dim: int):
    """FGTable::GetValue(const double* keys) for an N-D table: the outer key
    is keys[N-1]; the end subtables beyond the ends, else Factor*(T_r -
    T_{r-1}) + T_{r-1}."""
    n = len(bps)
    outer = sub_dim  # index of this table's key
    bl = bisect.bisect_left

    def lookup(keys):
        key = keys[outer]
        if key <= bps[0]:
            return subs[0](keys)
        if key >= bps[-1]:
            return subs[-1](keys)
        r = bl(bps, key, 1, n - 1)
        x0 = bps[r - 1]
        factor = (key - x0) / (bps[r] - x0)
        y0 = subs[r - 1](keys)
        return factor * (subs[r](keys) - y0) + y0

    return _ir(lookup, "tnd", bps, subs, outer)


# -- operators: (min args, max args or None, builder(args, compiler, element))


def _nary(op: str):
    """product, sum, difference (FGFunction.cpp lambdas): a left fold, in the
    file's order; product from 1.0, sum from 0.0, difference from the first."""

    def build(args, _c, _el):
        fs = tuple(_fn(a) for a in args)
        if op == "product":
            if len(fs) == 2:
                a, b = fs
                if not callable(args[1]):
                    cb = args[1]
                    return lambda v: a(v) * cb
                if not callable(args[0]):
                    ca = args[0]
                    return lambda v: ca * b(v)
                return lambda v: a(v) * b(v)

            def product(v):
                t = 1.0
                for g in fs:
                    t *= g(v)
                return t
            return product
        if op == "sum":
            def total(v):
                t = 0.0
                for g in fs:
                    t += g(v)
                return t
            return total
        first, rest = fs[0], fs[1:]

        def difference(v):
            t = first(v)
            for g in rest:
                t -= g(v)
            return t
        return difference

    return build


def _build_avg(args, _c, _el):
    fs = tuple(_fn(a) for a in args)
    n = len(fs)

    def avg(v):
        t = 0.0
        for g in fs:
            t += g(v)
        return t / n
    return avg


def _build_min(args, _c, _el):
    fs = tuple(_fn(a) for a in args)

    def fmin(v):
        m = HUGE_VAL
        for g in fs:
            x = g(v)
            if x < m:
                m = x
        return m
    return fmin


def _build_max(args, _c, _el):
    fs = tuple(_fn(a) for a in args)

    def fmax(v):
        m = -HUGE_VAL
        for g in fs:
            x = g(v)
            if x > m:
                m = x
        return m
    return fmax


def _unary(fn):
    def build(args, _c, _el):
        a = _fn(args[0])
        return lambda v: fn(a(v))
    return build


def _binary(fn):
    def build(args, _c, _el):
        a, b = _fn(args[0]), _fn(args[1])
        return lambda v: fn(a(v), b(v))
    return build


def _quotient(x, y):
    return x / y if y != 0.0 else HUGE_VAL  # FGFunction.cpp "quotient"


def _guarded_fmod(x, y):
    return _fmod(x, y) if y != 0.0 else HUGE_VAL


def _sqrt_op(x):
    return _sqrt(x) if x >= 0.0 else -HUGE_VAL


def _ln_op(x):
    return _log(x) if x > 0.0 else -HUGE_VAL


def _log10_op(x):
    return _log10(x) if x > 0.0 else -HUGE_VAL


def _log2_op(x):
    return _log10(x) * _INVLOG2 if x > 0.0 else -HUGE_VAL


def _binary_test(compiler: _Compiler, el: _El):
    """FGFunction.cpp GetBinary: |x| < 1e-9 is false, |x| - 1 < 1e-9 true,
    anything else a malformed conditional (JSBSim throws)."""
    path, line = compiler.r.path, el.line

    def test(x):
        x = abs(x)
        if x < 1e-9:
            return False
        if x - 1 < 1e-9:
            return True
        raise VehicleError(path, f"malformed conditional: {x!r} is neither 0 nor 1", el.tag, line)
    return test


def _build_and(args, c, el):
    fs, test = tuple(_fn(a) for a in args), _binary_test(c, el)

    def f_and(v):
        for g in fs:
            if not test(g(v)):
                return 0.0
        return 1.0
    return f_and


def _build_or(args, c, el):
    fs, test = tuple(_fn(a) for a in args), _binary_test(c, el)

    def f_or(v):
        for g in fs:
            if test(g(v)):
                return 1.0
        return 0.0
    return f_or


def _build_not(args, c, el):
    a, test = _fn(args[0]), _binary_test(c, el)
    return lambda v: 0.0 if test(a(v)) else 1.0


def _build_ifthen(args, c, el):
    a, b, d = (_fn(x) for x in args)
    test = _binary_test(c, el)
    return lambda v: b(v) if test(a(v)) else d(v)


def _compare(op):
    return _binary(lambda x, y: 1.0 if op(x, y) else 0.0)


_OPERATORS = {
    "product": (1, None, _nary("product")),
    "sum": (1, None, _nary("sum")),
    "difference": (1, None, _nary("difference")),
    "avg": (1, None, _build_avg),
    "min": (1, None, _build_min),
    "max": (1, None, _build_max),
    "quotient": (2, 2, _binary(_quotient)),
    "pow": (2, 2, _binary(_pow)),
    "atan2": (2, 2, _binary(_atan2)),
    "fmod": (2, 2, _binary(_guarded_fmod)),
    "abs": (1, 1, _unary(abs)),
    "sin": (1, 1, _unary(_sin)),
    "cos": (1, 1, _unary(_cos)),
    "tan": (1, 1, _unary(_tan)),
    "asin": (1, 1, _unary(_asin)),
    "acos": (1, 1, _unary(_acos)),
    "atan": (1, 1, _unary(_atan)),
    "exp": (1, 1, _unary(_exp)),
    "sqrt": (1, 1, _unary(_sqrt_op)),
    "ln": (1, 1, _unary(_ln_op)),
    "log10": (1, 1, _unary(_log10_op)),
    "log2": (1, 1, _unary(_log2_op)),
    "toradians": (1, 1, _unary(lambda x: x * math.pi / 180.0)),
    "todegrees": (1, 1, _unary(lambda x: x * 180.0 / math.pi)),
    "sign": (1, 1, _unary(lambda x: -1.0 if x < 0.0 else 1.0)),
    "floor": (1, 1, _unary(_floor_fast)),
    "ceil": (1, 1, _unary(_ceil_fast)),
    "integer": (1, 1, _unary(lambda x: math.modf(x)[1])),
    "fraction": (1, 1, _unary(lambda x: math.modf(x)[0])),
    "lt": (2, 2, _compare(lambda x, y: x < y)),
    "le": (2, 2, _compare(lambda x, y: x <= y)),
    "gt": (2, 2, _compare(lambda x, y: x > y)),
    "ge": (2, 2, _compare(lambda x, y: x >= y)),
    "eq": (2, 2, _compare(lambda x, y: x == y)),
    "nq": (2, 2, _compare(lambda x, y: x != y)),
    "and": (2, None, _build_and),
    "or": (2, None, _build_or),
    "not": (1, 1, _build_not),
    "ifthen": (3, 3, _build_ifthen),
}
_PASS_THROUGH = ("product", "sum", "difference", "avg", "min", "max")  # VarArgsFn


# -- properties derived from the engine's inputs and the file, as JSBSim's
# FGAerodynamics::Run and FGAuxiliary compute them before any function runs


def _derived_qbar_area(c: _Compiler, el: _El):
    c.note_input("aero/qbar-psf", el)
    s = c.metrics["metrics/Sw-sqft"]
    return _ir(lambda v: s * v["aero/qbar-psf"], "mul", s, ("input", "aero/qbar-psf"))  # qbar_area = in.Wingarea * in.Qbar


def _derived_i2vel(length_key: str):
    # if (twovel != 0) bi2vel = in.Wingspan / twovel; JSBSim keeps the
    # previous value when Vt is exactly 0 (zero before any motion): 0 here.
    def build(c: _Compiler, el: _El):
        c.note_input("velocities/vt-fps", el)
        length = c.metrics[length_key]

        def f(v):
            twovel = 2 * v["velocities/vt-fps"]
            return length / twovel if twovel != 0 else 0.0
        return _ir(f, "i2vel", length, ("input", "velocities/vt-fps"))
    return build


def _derived_alpha_wing(c: _Compiler, el: _El):
    c.note_input("aero/alpha-rad", el)
    iw = c.metrics["metrics/iw-rad"]
    return _ir(lambda v: v["aero/alpha-rad"] + iw, "add", ("input", "aero/alpha-rad"), iw)  # alphaw = in.Alpha + in.Wingincidence


def _derived_angle(source: str, magnitude: bool, degrees: bool):
    # FGAuxiliary::Getalpha(inDegrees) = alpha*radtodeg; GetMagBeta = fabs(beta)
    def build(c: _Compiler, el: _El):
        c.note_input(source, el)
        if magnitude and degrees:
            return _ir(lambda v: abs(v[source]) * RADTODEG, "mul", ("abs", (("input", source),), None), RADTODEG)
        if magnitude:
            return _ir(lambda v: abs(v[source]), "abs", (("input", source),), None)
        return _ir(lambda v: v[source] * RADTODEG, "mul", ("input", source), RADTODEG)
    return build


# name -> (builder, computed by FGAerodynamics::Run after its pre-functions)
_DERIVED = {
    "aero/qbar-area": (_derived_qbar_area, True),
    "aero/bi2vel": (_derived_i2vel("metrics/bw-ft"), True),
    "aero/ci2vel": (_derived_i2vel("metrics/cbarw-ft"), True),
    "aero/alpha-wing-rad": (_derived_alpha_wing, True),
    "aero/alpha-deg": (_derived_angle("aero/alpha-rad", False, True), False),
    "aero/beta-deg": (_derived_angle("aero/beta-rad", False, True), False),
    "aero/mag-beta-rad": (_derived_angle("aero/beta-rad", True, False), False),
    "aero/mag-beta-deg": (_derived_angle("aero/beta-rad", True, True), False),
}


# --------------------------------------------------------------------------
# Vectors and matrices, written out in JSBSim's operation order
# (FGMatrix33::operator*(FGColumnVector3), FGColumnVector3::operator*).
# `shared`: the compiled vehicle (harness.vehicle_tape) runs the same code.


@shared
def _matvec(m, x, y, z):
    """FGMatrix33 * FGColumnVector3: each row summed left to right."""
    return (x * m[0] + y * m[1] + z * m[2],
            x * m[3] + y * m[4] + z * m[5],
            x * m[6] + y * m[7] + z * m[8])


@shared
def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@shared
def _wind_to_body(ca, sa, cb, sb):
    """FGAuxiliary::UpdateWindMatrices, row-major, from cos and sin of alpha
    and beta."""
    return (ca * cb, -ca * sb, -sa,
            sb, cb, 0.0,
            sa * cb, -sa * sb, ca)


@shared
def _stability_to_body(ca, sa):
    """FGAerodynamics::BuildStabilityTransformMatrices, row-major, from cos
    and sin of alpha."""
    return (ca, 0.0, -sa,
            0.0, 1.0, 0.0,
            sa, 0.0, ca)


def _tw2b(alpha, beta):
    return _wind_to_body(_cos(alpha), _sin(alpha), _cos(beta), _sin(beta))


def _ts2b(alpha):
    return _stability_to_body(_cos(alpha), _sin(alpha))


@shared
def _native_to_body(T, f):
    """Wind or stability axes hold drag and lift positive aft and up: both
    are negated before the transform, F = T (-D, Y, -L)."""
    return _matvec(T, f[0] * -1, f[1], f[2] * -1)


_IDENTITY = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)  # FGForce::mT for BODY


def _structural_to_body_ft(r_in, cg_in):
    """FGMassBalance::StructuralToBody: relative to the CG, inches to feet,
    x and z reversed."""
    return (INCHTOFT * (cg_in[0] - r_in[0]), INCHTOFT * (r_in[1] - cg_in[1]), INCHTOFT * (cg_in[2] - r_in[2]))


# --------------------------------------------------------------------------
# Mass properties, FGMassBalance (src/models/FGMassBalance.cpp)


def _inertia_matrix(r: _Reader, el: _El):
    """ReadInertiaMatrix, row-major: the products as JSBSim places them.  By
    default (negated_crossproduct_inertia absent or not "false") the file's
    ixy, ixz, iyz are the off-diagonal terms of the tensor in the structural
    frame; turned to body axes (x and z reversed) J = [[ixx, -ixy, ixz],
    [-ixy, iyy, -iyz], [ixz, -iyz, izz]].  With "false" they are the
    structural products of inertia: [[ixx, ixy, -ixz], [ixy, iyy, iyz],
    [-ixz, iyz, izz]]."""
    vals = {}
    for key in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz"):
        item = r.once(el, key)
        vals[key] = r.quantity(item, "SLUG*FT2") if item is not None else 0.0
    flag = el.attrib.get("negated_crossproduct_inertia")
    if flag not in (None, "true", "false"):
        r.fail(el, f"negated_crossproduct_inertia={flag!r}: write \"true\" or \"false\" (JSBSim reads anything but \"false\" as true)")
    xx, yy, zz, xy, xz, yz = (vals[k] for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz"))
    if flag == "false":
        return (xx, xy, -xz, xy, yy, yz, -xz, yz, zz)
    return (xx, -xy, xz, -xy, yy, -yz, xz, -yz, zz)


def _pointmass_inertia(mass_slug, r_in, cg_in):
    """FGMassBalance::GetPointmassInertia: m (r.r I - r r^T) about the CG."""
    v = _structural_to_body_ft(r_in, cg_in)
    sv = (mass_slug * v[0], mass_slug * v[1], mass_slug * v[2])
    xx, yy, zz = sv[0] * v[0], sv[1] * v[1], sv[2] * v[2]
    xy, xz, yz = -sv[0] * v[1], -sv[0] * v[2], -sv[1] * v[2]
    return (yy + zz, xy, xz, xy, xx + zz, yz, xz, yz, xx + yy)


def _shape_inertia(r: _Reader, form: _El, weight_lbs: float):
    """PointMass::CalculateShapeInertia: the diagonal of a tube, cylinder,
    sphere or ball of the point mass's weight (radius, length in ft)."""
    r.attrs(form, ("shape",))
    r.children(form, ("radius", "length"))
    r.no_text(form)
    shape = form.attrib.get("shape")
    needs = {"tube": ("radius", "length"), "cylinder": ("radius", "length"), "sphere": ("radius",), "ball": ("radius",)}
    if shape not in needs:
        r.fail(form, f"shape {shape!r} not supported (JSBSim ignores an unknown shape: zero inertia); known: {', '.join(needs)}")
    dims = {}
    for key in ("radius", "length"):
        item = r.once(form, key)
        if item is None and key in needs[shape]:
            r.fail(form, f"<{key}> is missing for shape {shape!r}")
        if item is not None and key not in needs[shape]:
            r.fail(item, f"a {shape} has no {key}")
        dims[key] = r.quantity(item, "FT") if item is not None else 0.0
    R, L, W = dims["radius"], dims["length"], weight_lbs
    if shape == "tube":
        ixx = (W / (SLUGTOLB)) * R * R
        iyy = (W / (SLUGTOLB * 12)) * (6 * R * R + L * L)
        izz = iyy
    elif shape == "cylinder":
        ixx = (W / (SLUGTOLB * 2)) * R * R
        iyy = (W / (SLUGTOLB * 12)) * (3 * R * R + L * L)
        izz = iyy
    elif shape == "sphere":
        ixx = iyy = izz = (W / (SLUGTOLB * 3)) * R * R * 2
    else:
        ixx = iyy = izz = (W / (SLUGTOLB * 5)) * R * R * 2
    return (ixx, 0.0, 0.0, 0.0, iyy, 0.0, 0.0, 0.0, izz)


def _add9(a, b):
    return tuple(x + y for x, y in zip(a, b))


def _read_mass_balance(r: _Reader, el: _El, declare):
    r.attrs(el, ("name", "negated_crossproduct_inertia"))
    r.children(el, ("ixx", "iyy", "izz", "ixy", "ixz", "iyz", "emptywt", "location", "pointmass", "property", "description"))
    r.no_text(el)
    declare(el)
    for key in ("ixx", "iyy", "izz"):
        r.once(el, key, required=True)
    base_J = _inertia_matrix(r, el)
    empty_lbs = r.quantity(r.once(el, "emptywt", required=True), "LBS")
    locs = [c for c in el.children if c.tag == "location"]
    cg = [c for c in locs if c.attrib.get("name") == "CG"]
    for loc in locs:
        if loc.attrib.get("name") != "CG":
            r.fail(loc, "only the CG location belongs in <mass_balance> (name=\"CG\")")
    if not cg:
        r.fail(el, "<location name=\"CG\"> is missing (required)")
    if len(cg) > 1:
        r.fail(cg[1], f"CG location given twice (first at line {cg[0].line}); JSBSim keeps the last")
    base_cg = r.triplet(cg[0], "IN", extra_attrs=("name",))
    pms = []
    names = {}
    for pm in (c for c in el.children if c.tag == "pointmass"):
        r.attrs(pm, ("name", "negated_crossproduct_inertia"))
        r.children(pm, ("weight", "location", "form", "ixx", "iyy", "izz", "ixy", "ixz", "iyz", "description"))
        r.no_text(pm)
        name = pm.attrib.get("name", "")
        if name and name in names:
            r.fail(pm, f"pointmass {name!r} given twice (first at line {names[name]})")
        names[name] = pm.line
        w = r.quantity(r.once(pm, "weight", required=True), "LBS")
        loc_el = r.once(pm, "location", required=True)
        loc = r.triplet(loc_el, "IN", extra_attrs=("name",))
        form = r.once(pm, "form")
        if form is not None:
            moi = [c for c in pm.children if c.tag in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")]
            if moi:
                r.fail(moi[0], "a pointmass with <form> takes its inertia from the shape; JSBSim ignores this")
            own = _shape_inertia(r, form, w)
        else:
            own = _inertia_matrix(r, pm)
        pms.append((w, loc, own))
    return empty_lbs, base_cg, base_J, tuple(pms)


def _mass_properties(empty_lbs, base_cg, base_J, pms):
    """FGMassBalance::Run: weight, mass, CG and the inertia about the CG,
    in JSBSim's order of operations (no tanks, gas cells or child FDMs)."""
    pm_weight = 0.0
    for w, _loc, _own in pms:
        pm_weight += w
    weight = empty_lbs + 0.0 + pm_weight + 0.0 * SLUGTOLB + 0.0
    mass = LBTOSLUG * weight
    moment = [0.0, 0.0, 0.0]  # GetPointMassMoment
    for w, loc, _own in pms:
        moment = [m + w * x for m, x in zip(moment, loc)]
    total = [empty_lbs * b + m for b, m in zip(base_cg, moment)]
    total = [t + 0.0 + 0.0 for t in total]  # tanks and gas moments
    if weight == 0.0:
        raise ValueError("zero weight")
    inv = 1.0 / weight  # FGColumnVector3::operator/ multiplies by 1/scalar
    cg = tuple(t * inv for t in total)
    J = _add9(base_J, _pointmass_inertia(LBTOSLUG * empty_lbs, base_cg, cg))
    pmJ = (0.0,) * 9
    for w, loc, own in pms:
        pmJ = _add9(pmJ, _pointmass_inertia(LBTOSLUG * w, loc, cg))
        pmJ = _add9(pmJ, own)
    J = _add9(_add9(_add9(J, pmJ), (0.0,) * 9), (0.0,) * 9)
    return weight, mass, cg, J


# --------------------------------------------------------------------------
# Metrics, FGAircraft::Load


def _read_metrics(r: _Reader, el: _El, declare):
    r.attrs(el, ("name",))
    r.children(el, ("wingarea", "wingspan", "chord", "wing_incidence", "htailarea", "htailarm",
                    "vtailarea", "vtailarm", "location", "property", "description"))
    r.no_text(el)
    declare(el)
    spec = {"wingarea": "FT2", "wingspan": "FT", "chord": "FT", "wing_incidence": "RAD",
            "htailarea": "FT2", "htailarm": "FT", "vtailarea": "FT2", "vtailarm": "FT"}
    required = ("wingarea", "wingspan", "chord")
    q = {}
    for key, unit in spec.items():
        item = r.once(el, key, required=key in required)
        q[key] = r.quantity(item, unit) if item is not None else 0.0
    points = {}
    for loc in (c for c in el.children if c.tag == "location"):
        name = loc.attrib.get("name")
        if name not in ("AERORP", "EYEPOINT", "VRP"):
            r.fail(loc, f"location name {name!r} not known in <metrics> (AERORP, EYEPOINT, VRP)")
        if name in points:
            r.fail(loc, f"{name} given twice; JSBSim keeps the last")
        points[name] = r.triplet(loc, "IN", extra_attrs=("name",))
    if "AERORP" not in points:
        r.fail(el, "<location name=\"AERORP\"> is missing (required)")
    for name in ("EYEPOINT", "VRP"):
        points.setdefault(name, (0.0, 0.0, 0.0))
    S, b, c = q["wingarea"], q["wingspan"], q["chord"]
    lbarh = lbarv = vbarh = vbarv = 0.0
    if c != 0.0:
        lbarh = q["htailarm"] / c
        lbarv = q["vtailarm"] / c
        if S != 0.0:
            vbarh = q["htailarm"] * q["htailarea"] / (c * S)
            vbarv = q["vtailarm"] * q["vtailarea"] / (b * S)
    props = {
        "metrics/Sw-sqft": S, "metrics/bw-ft": b, "metrics/cbarw-ft": c,
        "metrics/iw-rad": q["wing_incidence"], "metrics/iw-deg": q["wing_incidence"] * RADTODEG,
        "metrics/Sh-sqft": q["htailarea"], "metrics/lh-ft": q["htailarm"],
        "metrics/Sv-sqft": q["vtailarea"], "metrics/lv-ft": q["vtailarm"],
        "metrics/lh-norm": lbarh, "metrics/lv-norm": lbarv,
        "metrics/vbarh-norm": vbarh, "metrics/vbarv-norm": vbarv,
    }
    for key, name in (("AERORP", "aero-rp"), ("EYEPOINT", "eyepoint"), ("VRP", "visualrefpoint")):
        for axis, value in zip("xyz", points[key]):
            props[f"metrics/{name}-{axis}-in"] = value
    return props, points["AERORP"]


# --------------------------------------------------------------------------
# Aerodynamics and external reactions: structure


# FGAerodynamics: AxisIdx and the axis system each name implies
# (DetermineAxisSystem, ProcessAxesNameAndFrame).
_FORCE_AXES = {
    # name -> (index, {frame attribute -> force axis system})
    "DRAG": (0, {None: "wind"}), "LIFT": (2, {None: "wind"}),
    "AXIAL": (0, {None: "axial-normal"}), "NORMAL": (2, {None: "axial-normal"}),
    "X": (0, {None: "body", "BODY": "body", "WIND": "wind", "STABILITY": "stability"}),
    "Y": (1, {None: "body", "BODY": "body", "WIND": "wind", "STABILITY": "stability"}),
    "Z": (2, {None: "body", "BODY": "body", "WIND": "wind", "STABILITY": "stability"}),
}
_MOMENT_AXES = {"ROLL": 3, "PITCH": 4, "YAW": 5}
_MOMENT_FRAMES = {None: "body", "BODY": "body", "STABILITY": "stability", "WIND": "wind"}


@dataclass(frozen=True)
class _ExternalItem:
    kind: str  # "force" or "moment"
    name: str
    frame: str  # "body" or "wind"
    magnitude: object  # node
    direction: tuple  # unit vector (FGColumnVector3::Normalize)
    r_body_ft: tuple  # acting point relative to the CG, body axes


@dataclass(frozen=True)
class _Plan:
    """What one evaluation runs, in JSBSim's order."""

    defaults: Mapping[str, float]
    aero_pre: tuple
    force_axes: tuple  # 3 tuples of closures
    force_axes_cg: tuple  # 3 tuples (apply_at_cg="true")
    moment_axes: tuple  # 3 tuples
    force_frame: str
    moment_frame: str
    has_forces: bool
    aero_post: tuple
    ext_pre: tuple
    ext_items: tuple
    ext_post: tuple
    rp_body_ft: tuple


def _named_top(node, name: str | None):
    """A top-level function JSBSim caches (cacheValue): its value is stored
    under its name for the functions evaluated after it."""
    f = _fn(node)
    if name is None:
        return f

    def store(v):
        x = f(v)
        v[name] = x
        return x
    return _ir(store, "store", name, f)


# --------------------------------------------------------------------------
# The vehicle


@dataclass(frozen=True)
class Loads:
    """Forces (body axes, lbf) and moments (about the CG, body axes, ft lbf)
    of one evaluation, split as JSBSim reports them (forces/fb?-aero-lbs,
    moments/?-aero-lbsft, ...-external-..., ...-total-...), and the values
    of the properties the file defines."""

    F_aero_body_lbf: np.ndarray
    M_aero_body_ftlbf: np.ndarray
    F_external_body_lbf: np.ndarray
    M_external_body_ftlbf: np.ndarray
    F_body_lbf: np.ndarray
    M_body_ftlbf: np.ndarray
    values: Mapping[str, float]


def _frozen(a) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class Vehicle:
    """A JSBSim aircraft file, read once.  Mass properties as FGMassBalance
    forms them; `forces_moments(props)` the aerodynamic plus external force
    (body axes, lbf) and moment about the CG (body axes, ft lbf)."""

    path: Path
    name: str
    mass_slug: float
    weight_lbs: float
    inertia_slug_ft2: np.ndarray  # the tensor JSBSim uses (get_J()): [[Ixx, -Ixy, -Ixz], ...]
    cg_in: np.ndarray  # structural frame, inches
    wingarea_ft2: float
    wingspan_ft: float
    chord_ft: float
    aerorp_in: np.ndarray  # structural frame, inches
    constants: Mapping[str, float]  # metrics/* and inertia/* from the file
    input_properties: tuple[str, ...]  # what the engine must supply
    declared_properties: Mapping[str, float]  # <property value=...>: defaults, the engine may override
    defined_properties: tuple[str, ...]  # named functions and tables
    _plan: _Plan
    _readers: Mapping[str, tuple[str, int]]  # input property -> first element reading it (tag, line)
    _live: Mapping[str, object]  # live named tables and functions -> node

    # -- evaluation

    def _missing(self, key):
        tag, line = self._readers.get(key, (None, None))
        return VehicleError(self.path, f"property {key!r} was not supplied (inputs: {', '.join(self.input_properties)})", tag, line)

    def _run(self, props: Mapping[str, float]):
        """One evaluation in the order of FGAerodynamics::Run then
        FGExternalReactions::Run.  Returns the aero and external force and
        moment (12 floats) and the property values."""
        p = self._plan
        v = dict(p.defaults)
        v.update(props)
        try:
            for f in p.aero_pre:
                f(v)
            if p.has_forces:
                F, Fcg = _aero_forces_body(p.force_frame, _axis_totals(p.force_axes, v), _axis_totals(p.force_axes_cg, v), v)
            else:
                F = Fcg = (0.0, 0.0, 0.0)
            mn = _axis_totals(p.moment_axes, v)
            if p.moment_frame == "body":
                Mb = mn
            elif p.moment_frame == "stability":
                Mb = _matvec(_ts2b(v["aero/alpha-rad"]), *mn)
            else:
                Mb = _matvec(_tw2b(v["aero/alpha-rad"], v["aero/beta-rad"]), *mn)
            rx = _cross(p.rp_body_ft, F)  # vMoments = vMomentsMRCBodyXYZ + vDXYZcg*vForces
            Ma = (Mb[0] + rx[0], Mb[1] + rx[1], Mb[2] + rx[2])
            Fa = (F[0] + Fcg[0], F[1] + Fcg[1], F[2] + Fcg[2])
            for f in p.aero_post:
                f(v)
            Fe, Me = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
            if p.ext_items:
                for f in p.ext_pre:
                    f(v)
                Fe, Me = _external(p.ext_items, v)
                for f in p.ext_post:
                    f(v)
        except KeyError as exc:
            if exc.args and exc.args[0] in self._readers:
                raise self._missing(exc.args[0]) from None
            raise
        return Fa, Ma, Fe, Me, v

    def forces_moments(self, props: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
        """(F_body_lbf, M_body_ftlbf): aerodynamic plus external force in body
        axes and moment about the CG, from the input property values."""
        Fa, Ma, Fe, Me, _v = self._run(props)
        # FGAircraft::Run: aero + propulsion + ground + external + buoyant
        return (np.array((Fa[0] + Fe[0], Fa[1] + Fe[1], Fa[2] + Fe[2])),
                np.array((Ma[0] + Me[0], Ma[1] + Me[1], Ma[2] + Me[2])))

    def loads(self, props: Mapping[str, float]) -> Loads:
        """Everything of one evaluation: aero, external and total, and the
        value of every property the file defines."""
        Fa, Ma, Fe, Me, v = self._run(props)
        values = {k: v[k] for k in self.defined_properties if k in v}
        for name, node in self._live.items():
            values[name] = node(v) if callable(node) else node
        return Loads(
            F_aero_body_lbf=_frozen(Fa), M_aero_body_ftlbf=_frozen(Ma),
            F_external_body_lbf=_frozen(Fe), M_external_body_ftlbf=_frozen(Me),
            F_body_lbf=_frozen([a + e for a, e in zip(Fa, Fe)]),
            M_body_ftlbf=_frozen([a + e for a, e in zip(Ma, Me)]),
            values=MappingProxyType(values),
        )


def _axis_totals(axes, v) -> list[float]:
    """Each of the three axes' functions summed in file order from 0.0
    (FGAerodynamics::Run)."""
    totals = [0.0, 0.0, 0.0]
    for k in range(3):
        t = 0.0
        for f in axes[k]:
            t += f(v)
        totals[k] = t
    return totals


def _aero_forces_body(frame: str, fn, fcg, v):
    """FGAerodynamics::Run, the switch on forceAxisType: native forces to body
    axes."""
    if frame == "body":
        return tuple(fn), tuple(fcg)
    if frame == "axial-normal":
        return (fn[0] * -1, fn[1], fn[2] * -1), (fcg[0] * -1, fcg[1], fcg[2] * -1)
    if frame == "wind":
        T = _tw2b(v["aero/alpha-rad"], v["aero/beta-rad"])
    else:
        T = _ts2b(v["aero/alpha-rad"])
    return _native_to_body(T, fn), _native_to_body(T, fcg)


@shared
def _item_loads(is_force, T, mag, d, r):
    """FGForce::GetBodyForces of one external force or moment of magnitude
    `mag` along `d`, acting at r (body, from the CG), T its frame to body:
    (vFb, vM) with vFb = T vFn, vM = vMn + r x vFb."""
    if is_force:
        fb = _matvec(T, mag * d[0], mag * d[1], mag * d[2])
        rx = _cross(r, fb)
        return fb, (0.0 + rx[0], 0.0 + rx[1], 0.0 + rx[2])
    mn = _matvec(T, mag * d[0], mag * d[1], mag * d[2])
    fb = _matvec(T, 0.0, 0.0, 0.0)
    rx = _cross(r, fb)
    return fb, (mn[0] + rx[0], mn[1] + rx[1], mn[2] + rx[2])


def _external(items, v):
    """FGExternalReactions::Run: the sum of FGExternalForce::GetBodyForces
    and GetMoments."""
    F = [0.0, 0.0, 0.0]
    M = [0.0, 0.0, 0.0]
    T_wind = None
    for item in items:
        mag = item.magnitude(v)
        if item.frame == "wind":
            if T_wind is None:
                T_wind = _tw2b(v["aero/alpha-rad"], v["aero/beta-rad"])
            T = T_wind
        else:
            T = _IDENTITY
        fb, m = _item_loads(item.kind == "force", T, mag, item.direction, item.r_body_ft)
        for k in range(3):
            F[k] += fb[k]
            M[k] += m[k]
    return tuple(F), tuple(M)


# --------------------------------------------------------------------------
# Loading


_ROOT_CHILDREN = ("fileheader", "metrics", "mass_balance", "ground_reactions", "propulsion",
                  "aerodynamics", "external_reactions")
_NOT_MODELLED = {
    "system": "flight control systems", "autopilot": "flight control systems",
    "flight_control": "flight control systems", "buoyant_forces": "buoyant forces",
    "planet": "a planet of the vehicle file (the case gives the planet)", "child": "child FDMs",
    "input": "JSBSim input sockets", "output": "JSBSim output directives",
}


def _declarations(r: _Reader, declared: dict, where: dict):
    """FGPropertyReader::Load: <property value="...">name</property> creates
    the property with that value (0 without one)."""

    def declare(section: _El):
        for el in (c for c in section.children if c.tag == "property"):
            r.attrs(el, ("value", "persistent"))
            name = r.prop_name(el, r.leaf_text(el))
            value = 0.0
            if "value" in el.attrib:
                value = r.number_text(el, el.attrib["value"], "value attribute")
            if name in declared:
                r.fail(el, f"property {name!r} declared twice (first at line {where[name]}); JSBSim keeps the first value")
            if name in ENGINE_PROPERTIES or name in _DERIVED or name.startswith(("metrics/", "inertia/")) or name.startswith(_FORBIDDEN_PREFIXES):
                r.fail(el, f"property {name!r} is one of JSBSim's own; JSBSim would not take this value")
            declared[name] = value
            where[name] = el.line
    return declare


def _model_functions(r: _Reader, section: _El):
    """FGModelFunctions::PreLoad/PostLoad: the <function> children of a model
    section, split into pre (type absent or "pre") and post functions."""
    pre, post = [], []
    for el in (c for c in section.children if c.tag == "function"):
        kind = el.attrib.get("type", "pre")
        if kind == "pre":
            pre.append(el)
        elif kind == "post":
            post.append(el)
        else:
            r.fail(el, f"function type {kind!r} not supported (pre, post)")
    return pre, post


def _read_axes(r: _Reader, aero: _El):
    """The <axis> elements: force axis system, moment axis system, and the
    functions of each of the six axes (FGAerodynamics::Load: a later <axis>
    of the same index replaces an earlier one; refused here)."""
    force_frame = moment_frame = None
    slots: dict[int, _El] = {}
    funcs = {k: [] for k in range(6)}
    funcs_cg = {k: [] for k in range(3)}
    side_axes = []
    for ax in (c for c in aero.children if c.tag == "axis"):
        r.attrs(ax, ("name", "frame"))
        r.children(ax, ("function", "description"))
        r.no_text(ax)
        name, frame = ax.attrib.get("name"), ax.attrib.get("frame")
        if name in _MOMENT_AXES:
            idx = _MOMENT_AXES[name]
            if frame not in _MOMENT_FRAMES:
                r.fail(ax, f"frame {frame!r} not known for a moment axis (BODY, STABILITY, WIND)")
            system = _MOMENT_FRAMES[frame]
            if moment_frame not in (None, system):
                r.fail(ax, f"moment axes in mixed frames ({moment_frame} and {system}); JSBSim warns and uses the first")
            moment_frame = system
        elif name in _FORCE_AXES or name == "SIDE":
            if name == "SIDE":
                idx, systems = 1, {None: None}
                side_axes.append(ax)
            else:
                idx, systems = _FORCE_AXES[name]
            if frame not in systems:
                known = [k for k in systems if k]
                r.fail(ax, f"frame {frame!r} not supported for axis {name}" + (f" (known: {', '.join(known)})" if known else " (it takes no frame)"))
            system = systems[frame]
            if system is not None:
                if force_frame not in (None, system):
                    r.fail(ax, f"force axes of mixed systems ({force_frame} and {system}); JSBSim warns and uses the first")
                force_frame = system
        else:
            r.fail(ax, f"axis name {name!r} not known (DRAG, SIDE, LIFT, AXIAL, NORMAL, X, Y, Z, ROLL, PITCH, YAW)")
        if idx in slots:
            r.fail(ax, f"axis {name} repeats line {slots[idx].line} (the same JSBSim axis): JSBSim keeps only the last")
        slots[idx] = ax
        for f in (c for c in ax.children if c.tag == "function"):
            at_cg = f.attrib.get("apply_at_cg", "false")
            if at_cg not in ("true", "false"):
                r.fail(f, f"apply_at_cg={at_cg!r}: write \"true\" or \"false\"")
            if at_cg == "true":
                if idx >= 3:
                    r.fail(f, "apply_at_cg on a moment: JSBSim never evaluates it")
                funcs_cg[idx].append(f)
            else:
                funcs[idx].append(f)
    force_frame = force_frame or "wind"  # DetermineAxisSystem's default
    if side_axes and force_frame not in ("wind", "axial-normal"):
        r.fail(side_axes[0], f"SIDE with {force_frame} axes: JSBSim would put it on the body Y axis; write Y")
    return force_frame, moment_frame or "body", funcs, funcs_cg


def _read_external(r: _Reader, ext: _El, mass_cg):
    items = []
    names = {}
    for el in ext.children:
        if el.tag not in ("force", "moment"):
            continue
        kind = el.tag
        r.attrs(el, ("name", "frame"))
        r.children(el, ("function", "location", "direction", "description") if kind == "force" else ("function", "direction", "description"))
        r.no_text(el)
        name = el.attrib.get("name")
        if not name:
            r.fail(el, "a name is required (it names the external_reactions/<name>/... properties)")
        r.prop_name(el, f"external_reactions/{name}")
        if name in names:
            r.fail(el, f"{kind} name {name!r} repeats line {names[name]}")
        names[name] = el.line
        frame = el.attrib.get("frame")
        if frame is None:
            r.fail(el, "frame is missing: JSBSim warns and takes BODY; write frame=\"BODY\" or \"WIND\"")
        if frame in ("LOCAL", "INERTIAL"):
            r.fail(el, f"frame {frame!r} is not supported (it needs the attitude); BODY and WIND are")
        if frame not in ("BODY", "WIND"):
            r.fail(el, f"frame {frame!r} not known: JSBSim warns and takes BODY; write BODY or WIND")
        d_el = r.once(el, "direction", required=True)
        d = r.triplet(d_el, "IN")
        mag = math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
        if mag == 0.0:
            r.fail(d_el, "direction is the zero vector (the force would be zero)")
        inv = 1.0 / mag  # FGColumnVector3::Normalize
        d = (d[0] * inv, d[1] * inv, d[2] * inv)
        if kind == "force":
            loc = r.triplet(r.once(el, "location", required=True), "IN")
        else:
            loc = (0.0, 0.0, 0.0)  # vActingXYZn of a pure moment
        items.append((kind, name, frame.lower(), el, d, _structural_to_body_ft(loc, mass_cg)))
    return items


def load_vehicle(root: Path, name: str, extra_properties: Iterable[str] = ()) -> Vehicle:
    """Read aircraft/<name>/<name>.xml under `root`.  `extra_properties` are
    the properties the case supplies besides the engines' own
    (ENGINE_PROPERTIES): its open-loop inputs (fcs/..., ...).  A property the
    file reads that is none of these, nor defined or declared by the file,
    nor a metrics/ or inertia/ constant, is an error."""
    root = Path(root)
    if not re.fullmatch(r"[A-Za-z0-9_][A-Za-z0-9_.-]*", name) or name in (".", ".."):
        raise VehicleError(root / "aircraft", f"{name!r} is not the name of a folder directly under aircraft/")
    path = root / "aircraft" / name / f"{name}.xml"
    r = _Reader(path)
    doc = _parse_xml(path)
    if doc.tag != "fdm_config":
        r.fail(doc, "the root element must be <fdm_config>")
    r.attrs(doc, ("name", "version", "release", "xmlns:xsi", "xsi:noNamespaceSchemaLocation"))
    if doc.attrib.get("version") != "2.0":
        r.fail(doc, f"version {doc.attrib.get('version')!r}: JSBSim 1.3 needs version=\"2.0\"")
    r.no_text(doc)
    for child in doc.children:
        if child.tag in _NOT_MODELLED:
            r.fail(child, f"{_NOT_MODELLED[child.tag]} are not modelled by the harness")
        if child.tag not in _ROOT_CHILDREN:
            r.fail(child, f"element not known in <fdm_config> (known: {', '.join(_ROOT_CHILDREN)})")
    # JSBSim refuses to load without metrics, mass_balance or ground_reactions,
    # and without aerodynamics loads but throws on the first run ("A proper
    # axis type has NOT been selected"): all four are required.
    required = ("metrics", "mass_balance", "ground_reactions", "aerodynamics")
    sections = {tag: r.once(doc, tag, required=tag in required) for tag in _ROOT_CHILDREN}
    for tag, section in sections.items():
        if section is not None and "file" in section.attrib:
            r.fail(section, "a section in another file (file=...) is not supported")
    for tag in ("ground_reactions", "propulsion"):
        section = sections[tag]
        if section is not None:
            r.attrs(section, ())
            if section.children or section.lines:
                r.fail(section, f"<{tag}> must be empty: {'contacts' if tag == 'ground_reactions' else 'engines and tanks'} are not modelled by the harness")

    declared: dict[str, float] = {}
    declared_where: dict[str, int] = {}
    declare = _declarations(r, declared, declared_where)

    metrics, aerorp_in = _read_metrics(r, sections["metrics"], declare)
    empty_lbs, base_cg, base_J, pms = _read_mass_balance(r, sections["mass_balance"], declare)
    try:
        weight, mass, cg, J = _mass_properties(empty_lbs, base_cg, base_J, pms)
    except ValueError:
        r.fail(sections["mass_balance"], "the vehicle weighs nothing")
    inertia = {
        "inertia/mass-slugs": mass, "inertia/weight-lbs": weight, "inertia/empty-weight-lbs": empty_lbs,
        "inertia/cg-x-in": cg[0], "inertia/cg-y-in": cg[1], "inertia/cg-z-in": cg[2],
        "inertia/ixx-slugs_ft2": J[0], "inertia/iyy-slugs_ft2": J[4], "inertia/izz-slugs_ft2": J[8],
        # FGMassBalance::GetIxy, GetIxz, GetIyz: -J(1,2), +J(1,3), -J(2,3)
        "inertia/ixy-slugs_ft2": -J[1], "inertia/ixz-slugs_ft2": J[2], "inertia/iyz-slugs_ft2": -J[5],
    }
    constants = {**metrics, **inertia}

    # The model sections in JSBSim's load order (external_reactions before
    # aerodynamics), their declarations, then the functions.
    aero, ext = sections["aerodynamics"], sections["external_reactions"]
    if ext is not None:
        r.attrs(ext, ("name",))
        r.children(ext, ("property", "function", "force", "moment", "description"))
        r.no_text(ext)
        declare(ext)
    if aero is not None:
        r.attrs(aero, ("name",))
        unsupported = {"alphalimits", "hysteresis_limits", "aero_ref_pt_shift_x"}
        for child in aero.children:
            if child.tag in unsupported:
                r.fail(child, "not modelled by the harness")
        r.children(aero, ("property", "function", "axis", "description"))
        r.no_text(aero)
        declare(aero)

    supplied = frozenset(ENGINE_PROPERTIES) | frozenset(extra_properties)
    comp = _Compiler(r, constants, declared, supplied, metrics)

    # Evaluation order (FGAerodynamics::Run, then FGExternalReactions::Run).
    order: list[tuple[str, _El]] = []
    aero_pre = aero_post = ext_pre = ext_post = []
    force_frame, moment_frame = "wind", "body"
    funcs, funcs_cg = {k: [] for k in range(6)}, {k: [] for k in range(3)}
    if aero is not None:
        aero_pre, aero_post = _model_functions(r, aero)
        force_frame, moment_frame, funcs, funcs_cg = _read_axes(r, aero)
        order += [("aero-pre", f) for f in aero_pre]
        for k in range(3):
            order += [(f"force-{k}", f) for f in funcs[k]]
            order += [(f"force-cg-{k}", f) for f in funcs_cg[k]]
        for k in range(3, 6):
            order += [(f"moment-{k}", f) for f in funcs[k]]
        order += [("aero-post", f) for f in aero_post]
    ext_raw = []
    if ext is not None:
        ext_pre, ext_post = _model_functions(r, ext)
        ext_raw = _read_external(r, ext, cg)
        order += [("ext-pre", f) for f in ext_pre]
        for item in ext_raw:
            fel = r.once(item[3], "function")
            order.append(("ext-item", fel if fel is not None else item[3]))
        order += [("ext-post", f) for f in ext_post]

    # Pass 1: what the file defines.
    for i, (kind, el) in enumerate(order):
        if el.tag == "function":
            if "name" in el.attrib:
                comp.define(el, el.attrib["name"], "live" if kind == "ext-item" else "cached", i)
            comp.collect_tables(el)

    # Pass 2: compile in order.
    compiled: dict[int, object] = {}
    for i, (kind, el) in enumerate(order):
        comp.current = i
        comp.dep_stack = [-1]
        comp.in_aero_pre = kind == "aero-pre"
        if kind == "ext-item":
            if el.tag == "function":
                name = el.attrib.get("name")
                node = comp.compile_live(name)[0] if name else comp.top_function(el)
            else:  # no <function>: the magnitude is the property external_reactions/<name>/magnitude[-lbsft]
                prop = f"external_reactions/{el.attrib['name']}/magnitude" + ("" if el.tag == "force" else "-lbsft")
                if prop not in supplied:
                    r.fail(el, f"has no <function>: its magnitude is the property {prop!r}, which no one supplies")
                comp.note_input(prop, el)
                node = _input(prop)
            compiled[i] = _fn(node)
        else:
            extra = ("apply_at_cg",) if kind.startswith("force") or kind.startswith("moment") else ("type",)
            node = comp.top_function(el, extra_attrs=extra)
            compiled[i] = _named_top(node, el.attrib.get("name"))

    by_kind: dict[str, list] = {}
    for i, (kind, _el) in enumerate(order):
        by_kind.setdefault(kind, []).append(compiled[i])
    ext_nodes = by_kind.get("ext-item", [])
    ext_items = tuple(
        _ExternalItem(kind, nm, frame, node, d, rb)
        for (kind, nm, frame, _el, d, rb), node in zip(ext_raw, ext_nodes)
    )
    has_forces = any(funcs[k] or funcs_cg[k] for k in range(3))
    needs_ab = (has_forces and force_frame in ("wind", "stability")) or (moment_frame != "body" and any(funcs[k] for k in range(3, 6))) \
        or any(item.frame == "wind" for item in ext_items)
    if aero is not None and moment_frame != "body" and not any(funcs[k] for k in range(3, 6)):
        moment_frame = "body"  # no moment functions: nothing to transform
    readers = dict(comp.inputs)
    if needs_ab:  # the wind and stability transforms read the angles
        axes = [c for c in aero.children if c.tag == "axis"] if aero is not None else []
        wind_items = [item[3] for item in ext_raw if item[2] == "wind"]
        ab_el = (axes or wind_items)[0]
        for prop in ("aero/alpha-rad", "aero/beta-rad"):
            readers.setdefault(prop, (ab_el.tag, ab_el.line))
    plan = _Plan(
        defaults=MappingProxyType(dict(declared)),
        aero_pre=tuple(by_kind.get("aero-pre", [])),
        force_axes=tuple(tuple(by_kind.get(f"force-{k}", [])) for k in range(3)),
        force_axes_cg=tuple(tuple(by_kind.get(f"force-cg-{k}", [])) for k in range(3)),
        moment_axes=tuple(tuple(by_kind.get(f"moment-{k}", [])) for k in range(3, 6)),
        force_frame=force_frame,
        moment_frame=moment_frame,
        has_forces=has_forces,
        aero_post=tuple(by_kind.get("aero-post", [])),
        ext_pre=tuple(by_kind.get("ext-pre", [])),
        ext_items=ext_items,
        ext_post=tuple(by_kind.get("ext-post", [])),
        rp_body_ft=_structural_to_body_ft(aerorp_in, cg),
    )
    # every property the live items define, compiled for loads().values
    for nm in comp.live:
        if nm not in comp.live_compiled:
            comp.current = len(order)
            comp.dep_stack = [-1]
            comp.in_aero_pre = False
            comp.compile_live(nm)
    return Vehicle(
        path=path,
        name=doc.attrib.get("name", name),
        mass_slug=mass,
        weight_lbs=weight,
        inertia_slug_ft2=_frozen(np.array(J).reshape(3, 3)),
        cg_in=_frozen(cg),
        wingarea_ft2=metrics["metrics/Sw-sqft"],
        wingspan_ft=metrics["metrics/bw-ft"],
        chord_ft=metrics["metrics/cbarw-ft"],
        aerorp_in=_frozen(aerorp_in),
        constants=MappingProxyType(constants),
        input_properties=tuple(sorted(readers)),
        declared_properties=MappingProxyType(dict(declared)),
        defined_properties=tuple(sorted(comp.cached)) + tuple(sorted(comp.live)),
        _plan=plan,
        _readers=MappingProxyType(readers),
        _live=MappingProxyType({nm: comp.live_compiled[nm][0] for nm in comp.live}),
    )
