"""The function compiler: FGFunction (src/math/FGFunction.cpp) and FGTable
(src/math/FGTable.cpp) compiled once at load into closures, and the
properties a vehicle file may read."""

from __future__ import annotations

import bisect
import math
import re
from typing import Mapping

from harness.models.air_data import AIR_PROPERTIES
from harness.models.units import DEG_PER_RAD
from harness.vehicle.cmath import HUGE_VAL, INVLOG2, c_acos, c_asin, c_atan, c_atan2, c_ceil, c_cos, c_exp, c_floor, c_fmod, c_log, c_log10, c_pow, c_sin, c_sqrt, c_tan
from harness.vehicle.xml import El, Reader, TOKEN_RE, VehicleError


# --------------------------------------------------------------------------
# The properties an engine supplies (every engine computes them each
# derivative evaluation: harness.models.air_data), and the ones that come
# from elsewhere.  aero/alpha-deg, beta-deg and the like are derived
# here from the radians (see DERIVED).

ENGINE_PROPERTIES = tuple(AIR_PROPERTIES)

# Computed by JSBSim's aerodynamics or external reactions themselves (often
# from the previous frame), or outputs: a file that reads them cannot be
# evaluated from the engine's inputs.
FORBIDDEN_PREFIXES = ("forces/", "moments/", "accelerations/", "external_reactions/")
_FORBIDDEN = {
    "aero/cl-squared": "FGAerodynamics computes it from the previous frame's lift",
    "forces/lod-norm": "FGAerodynamics computes it from the previous frame's forces",
    "aero/stall-hyst-norm": "FGAerodynamics stall hysteresis (<hysteresis_limits>) is not modelled",
    "systems/stall-warn-norm": "FGAerodynamics stall warning (<alphalimits>) is not modelled",
    "aero/alpha-max-rad": "<alphalimits> is not modelled",
    "aero/alpha-min-rad": "<alphalimits> is not modelled",
}


# --------------------------------------------------------------------------
# The function compiler: FGFunction (src/math/FGFunction.cpp) and FGTable
# (src/math/FGTable.cpp), once at load, into closures f(v) -> float where v
# is the dict of property values of one evaluation.  A compiled node is a
# float (a constant, folded at load exactly as JSBSim would evaluate it) or
# a closure.  Each closure carries its tree as `closure.ir`, from which
# harness.vehicle.tape compiles the same arithmetic a second way: a tuple
# (operator, operands...) whose operands are nodes or such tuples (`with_tree`).

def with_tree(fn, *tree):
    """`fn` with its tree: ("input", name), (operator tag, args, element),
    ("table", keys, lookup), ("t1", xs, ys), ... (harness.vehicle.tape)."""
    fn.ir = tree
    return fn


def input_node(name: str):
    return with_tree(lambda v: v[name], "input", name)


def as_closure(node):
    if callable(node):
        return node
    c = node
    return with_tree(lambda v: c, "const", c)


class Compiler:
    """Compiles the function trees of one file.  A property the file defines
    is cached (a top-level function JSBSim evaluates once a frame with
    cacheValue: aerodynamics pre/post/axis functions, external_reactions
    pre/post), kept with its position in JSBSim's evaluation order, or live
    (a named <table>, an external force's function: tied to GetValue, so
    JSBSim evaluates it afresh whenever it is read).  Reading a cached one
    before its position would read the previous frame's value in JSBSim:
    refused."""

    def __init__(self, reader: Reader, constants: Mapping[str, float], declared: Mapping[str, float],
                 supplied: frozenset, metrics: Mapping[str, float]):
        self.r = reader
        self.constants = constants
        self.declared = declared
        self.supplied = supplied
        self.metrics = metrics
        self.cached: dict[str, tuple[int, El]] = {}  # name -> (order, element)
        self.live: dict[str, El] = {}  # name -> element (<table> or <function>)
        self.live_compiled: dict[str, tuple[object, int]] = {}  # name -> (node, max cached dependency)
        self.in_progress: set[str] = set()
        self.current = 0  # position in the evaluation order being compiled
        self.in_aero_pre = False
        self.dep_stack: list[int] = [-1]
        self.inputs: dict[str, tuple[str, int]] = {}  # engine property -> first reader (tag, line)

    # -- definitions

    def define(self, name_el: El, name: str, kind: str, order: int = 0):
        name = self.r.prop_name(name_el, name)
        if name in self.cached or name in self.live:
            first = self.cached[name][1] if name in self.cached else self.live[name]
            self.r.fail(name_el, f"property {name!r} is defined twice (first at line {first.line}); JSBSim refuses to bind it again")
        if name in self.declared:
            self.r.fail(name_el, f"property {name!r} is also declared with <property>; JSBSim would tie the declaration to this function")
        if name in self.constants or name in ENGINE_PROPERTIES or name in DERIVED or name in _FORBIDDEN or name.startswith(FORBIDDEN_PREFIXES):
            self.r.fail(name_el, f"property {name!r} is one of JSBSim's own; a function cannot define it")
        if kind == "cached":
            self.cached[name] = (order, name_el)
        else:
            self.live[name] = name_el

    def collect_tables(self, el: El):
        """Register every named <table> inside a function tree (live)."""
        for child in el.children:
            if child.tag in ("table", "t") and "name" in child.attrib:
                self.define(child, child.attrib["name"], "live")
            self.collect_tables(child)

    # -- references

    def note_input(self, name: str, el: El):
        self.inputs.setdefault(name, (el.tag, el.line))

    def reference(self, name: str, el: El):
        """The node reading property `name` at element `el`."""
        if name in self.cached:
            order, def_el = self.cached[name]
            if order >= self.current:
                self.r.fail(el, f"reads {name!r} (line {def_el.line}) before JSBSim evaluates it this frame: JSBSim would use the previous frame's value")
            self.dep_stack[-1] = max(self.dep_stack[-1], order)
            return input_node(name)
        if name in self.live:
            node, dep = self.compile_live(name)
            if dep >= self.current:
                self.r.fail(el, f"reads {name!r}, which depends on a function JSBSim evaluates later this frame (previous frame's value)")
            self.dep_stack[-1] = max(self.dep_stack[-1], dep)
            return node
        if name in self.declared:
            return input_node(name)
        if name in self.constants:
            return self.constants[name]
        if name in DERIVED:
            build, from_aero_run = DERIVED[name]
            if from_aero_run and self.in_aero_pre:
                self.r.fail(el, f"reads {name!r} in an <aerodynamics> pre-function: FGAerodynamics::Run updates it after the pre-functions (previous frame's value)")
            return build(self, el)
        if name in _FORBIDDEN:
            self.r.fail(el, f"reads {name!r}: {_FORBIDDEN[name]}")
        if name.startswith(FORBIDDEN_PREFIXES):
            self.r.fail(el, f"reads {name!r}: computed by JSBSim from the forces themselves (not an input)")
        if name.startswith(("metrics/", "inertia/")):
            self.r.fail(el, f"reads {name!r}: not a property this reader knows under {name.split('/')[0]}/")
        if name not in self.supplied:
            self.r.fail(el, f"reads {name!r}, which no one supplies (engines supply {', '.join(ENGINE_PROPERTIES)}; declare it with <property> or give it as an input of the case)")
        self.note_input(name, el)
        return input_node(name)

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

    def top_function(self, el: El, extra_attrs=()):
        """A <function>: optional <description>, exactly one argument
        (FGFunction::FGFunction: CheckMinArguments 1, CheckMaxArguments 1)."""
        self.r.attrs(el, ("name", *extra_attrs))
        self.r.no_text(el)
        args = [c for c in el.children if c.tag != "description"]
        if len(args) != 1:
            self.r.fail(el, f"a <function> takes exactly one argument, got {len(args)}")
        return self.node(args[0])

    def node(self, el: El):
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
            return with_tree(lambda v: node(v) * -1.0, "mul", node, -1.0)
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
        return with_tree(node, tag, tuple(args), el)

    # -- tables

    def table(self, el: El):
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
                key = key * sign if not callable(key) else (lambda k: with_tree(lambda v: k(v) * -1.0, "mul", k, -1.0))(key)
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
        keys = tuple(as_closure(axes[a]) for a in range(dims))
        if dims == 1:
            (k0,) = keys
            return with_tree(lambda v: lookup((k0(v),)), "table", keys, lookup)
        if dims == 2:
            k0, k1 = keys
            return with_tree(lambda v: lookup((k0(v), k1(v))), "table", keys, lookup)
        return with_tree(lambda v: lookup(tuple(k(v) for k in keys)), "table", keys, lookup)

    def nd_table(self, el: El, datas: list[El]):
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

    def leaf_table(self, td: El, attrs=()):
        """A <tableData> of numbers: 1-D (two columns) or 2-D (a first line of
        column breakpoints), FGTable.cpp InferLeafDimension."""
        r = self.r
        r.attrs(td, attrs)
        r.children(td, ())
        rows = []
        for i, line in enumerate(td.lines):
            tokens = line.split()
            for tok in tokens:
                if not TOKEN_RE.match(tok):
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


def _increasing(r: Reader, el: El, xs, what: str):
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

    return with_tree(lookup, "t1", xs, ys)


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

    return with_tree(lookup, "t2", rows, cols, vals)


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

    return with_tree(lookup, "tnd", bps, subs, outer)


# -- operators: (min args, max args or None, builder(args, compiler, element))


def _nary(op: str):
    """product, sum, difference (FGFunction.cpp lambdas): a left fold, in the
    file's order; product from 1.0, sum from 0.0, difference from the first."""

    def build(args, _c, _el):
        fs = tuple(as_closure(a) for a in args)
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
    fs = tuple(as_closure(a) for a in args)
    n = len(fs)

    def avg(v):
        t = 0.0
        for g in fs:
            t += g(v)
        return t / n
    return avg


def _build_min(args, _c, _el):
    fs = tuple(as_closure(a) for a in args)

    def fmin(v):
        m = HUGE_VAL
        for g in fs:
            x = g(v)
            if x < m:
                m = x
        return m
    return fmin


def _build_max(args, _c, _el):
    fs = tuple(as_closure(a) for a in args)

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
        a = as_closure(args[0])
        return lambda v: fn(a(v))
    return build


def _binary(fn):
    def build(args, _c, _el):
        a, b = as_closure(args[0]), as_closure(args[1])
        return lambda v: fn(a(v), b(v))
    return build


def _quotient(x, y):
    return x / y if y != 0.0 else HUGE_VAL  # FGFunction.cpp "quotient"


def _guarded_fmod(x, y):
    return c_fmod(x, y) if y != 0.0 else HUGE_VAL


def _sqrt_op(x):
    return c_sqrt(x) if x >= 0.0 else -HUGE_VAL


def _ln_op(x):
    return c_log(x) if x > 0.0 else -HUGE_VAL


def _log10_op(x):
    return c_log10(x) if x > 0.0 else -HUGE_VAL


def _log2_op(x):
    return c_log10(x) * INVLOG2 if x > 0.0 else -HUGE_VAL


def _binary_test(compiler: Compiler, el: El):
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
    fs, test = tuple(as_closure(a) for a in args), _binary_test(c, el)

    def f_and(v):
        for g in fs:
            if not test(g(v)):
                return 0.0
        return 1.0
    return f_and


def _build_or(args, c, el):
    fs, test = tuple(as_closure(a) for a in args), _binary_test(c, el)

    def f_or(v):
        for g in fs:
            if test(g(v)):
                return 1.0
        return 0.0
    return f_or


def _build_not(args, c, el):
    a, test = as_closure(args[0]), _binary_test(c, el)
    return lambda v: 0.0 if test(a(v)) else 1.0


def _build_ifthen(args, c, el):
    a, b, d = (as_closure(x) for x in args)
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
    "pow": (2, 2, _binary(c_pow)),
    "atan2": (2, 2, _binary(c_atan2)),
    "fmod": (2, 2, _binary(_guarded_fmod)),
    "abs": (1, 1, _unary(abs)),
    "sin": (1, 1, _unary(c_sin)),
    "cos": (1, 1, _unary(c_cos)),
    "tan": (1, 1, _unary(c_tan)),
    "asin": (1, 1, _unary(c_asin)),
    "acos": (1, 1, _unary(c_acos)),
    "atan": (1, 1, _unary(c_atan)),
    "exp": (1, 1, _unary(c_exp)),
    "sqrt": (1, 1, _unary(_sqrt_op)),
    "ln": (1, 1, _unary(_ln_op)),
    "log10": (1, 1, _unary(_log10_op)),
    "log2": (1, 1, _unary(_log2_op)),
    "toradians": (1, 1, _unary(lambda x: x * math.pi / 180.0)),
    "todegrees": (1, 1, _unary(lambda x: x * 180.0 / math.pi)),
    "sign": (1, 1, _unary(lambda x: -1.0 if x < 0.0 else 1.0)),
    "floor": (1, 1, _unary(c_floor)),
    "ceil": (1, 1, _unary(c_ceil)),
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


def _derived_qbar_area(c: Compiler, el: El):
    c.note_input("aero/qbar-psf", el)
    s = c.metrics["metrics/Sw-sqft"]
    return with_tree(lambda v: s * v["aero/qbar-psf"], "mul", s, ("input", "aero/qbar-psf"))  # qbar_area = in.Wingarea * in.Qbar


def _derived_i2vel(length_key: str):
    # if (twovel != 0) bi2vel = in.Wingspan / twovel; JSBSim keeps the
    # previous value when Vt is exactly 0 (zero before any motion): 0 here.
    def build(c: Compiler, el: El):
        c.note_input("velocities/vt-fps", el)
        length = c.metrics[length_key]

        def f(v):
            twovel = 2 * v["velocities/vt-fps"]
            return length / twovel if twovel != 0 else 0.0
        return with_tree(f, "i2vel", length, ("input", "velocities/vt-fps"))
    return build


def _derived_alpha_wing(c: Compiler, el: El):
    c.note_input("aero/alpha-rad", el)
    iw = c.metrics["metrics/iw-rad"]
    return with_tree(lambda v: v["aero/alpha-rad"] + iw, "add", ("input", "aero/alpha-rad"), iw)  # alphaw = in.Alpha + in.Wingincidence


def _derived_angle(source: str, magnitude: bool, degrees: bool):
    # FGAuxiliary::Getalpha(inDegrees) = alpha*radtodeg; GetMagBeta = fabs(beta)
    def build(c: Compiler, el: El):
        c.note_input(source, el)
        if magnitude and degrees:
            return with_tree(lambda v: abs(v[source]) * DEG_PER_RAD, "mul", ("abs", (("input", source),), None), DEG_PER_RAD)
        if magnitude:
            return with_tree(lambda v: abs(v[source]), "abs", (("input", source),), None)
        return with_tree(lambda v: v[source] * DEG_PER_RAD, "mul", ("input", source), DEG_PER_RAD)
    return build


# name -> (builder, computed by FGAerodynamics::Run after its pre-functions)
DERIVED = {
    "aero/qbar-area": (_derived_qbar_area, True),
    "aero/bi2vel": (_derived_i2vel("metrics/bw-ft"), True),
    "aero/ci2vel": (_derived_i2vel("metrics/cbarw-ft"), True),
    "aero/alpha-wing-rad": (_derived_alpha_wing, True),
    "aero/alpha-deg": (_derived_angle("aero/alpha-rad", False, True), False),
    "aero/beta-deg": (_derived_angle("aero/beta-rad", False, True), False),
    "aero/mag-beta-rad": (_derived_angle("aero/beta-rad", True, False), False),
    "aero/mag-beta-deg": (_derived_angle("aero/beta-rad", True, True), False),
}


