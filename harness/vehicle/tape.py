"""The vehicle's forces and moments, compiled.

harness.vehicle compiles a JSBSim aircraft file's function trees into Python
closures, each carrying its tree (`closure.ir`).  Here the same trees are
compiled a second way, into a tape: numpy arrays of instructions, operand
slots, constants and table data, run by one fixed interpreter compiled with
numba (harness.jit).  A vehicle is data for the same machine code, so no
vehicle costs a compilation.

Each instruction does its closure's arithmetic in the closure's order, and
the frame transforms and the external forces call the very functions
`Vehicle._run` calls, so `forces` equals `Vehicle.forces_moments` bit for
bit (tests/test_vehicle_tape.py).  Conditionals jump: a branch the closures
do not evaluate is not evaluated (a malformed conditional there is no
error).  The case's input schedules are evaluated as InputSchedule.at does.

A slot holds one value of an evaluation: an engine property, a property the
file declares or defines, a constant, or an intermediate result.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from harness.case import Case, InputSchedule
from harness.models.air_data import AIR_PROPERTIES, N_AIR_PLAIN, AirData, reads_attitude
from harness.jit import njit
from harness.vehicle.cmath import HUGE_VAL, INVLOG2
from harness.vehicle.frames import IDENTITY, cross, matvec, native_to_body, stability_to_body, wind_to_body
from harness.vehicle.model import Vehicle, item_loads
from harness.vehicle.xml import VehicleError

# -- opcodes: an instruction is (op, out, a, b, c) --------------------------
MOVE, MUL, ADD, I2VEL = 0, 1, 2, 3  # out = a; a*b; a+b; length a / (2 vt b)
PRODUCT, SUM, DIFFERENCE, AVG, MIN, MAX = 4, 5, 6, 7, 8, 9  # over args[a : a + b]
QUOTIENT, POW, ATAN2, FMOD = 10, 11, 12, 13  # out = f(a, b)
LT, LE, GT, GE, EQ, NQ = 14, 15, 16, 17, 18, 19
NOT, JUMP_FALSE, JUMP_TRUE, JUMP = 20, 21, 22, 23  # jumps: test slot a, go to b
TABLE = 24  # out = lookup at data[c] with the keys args[a : a + b]
ABS, SIN, COS, TAN, ASIN, ACOS, ATAN, EXP, SQRT, LN, LOG10, LOG2 = range(25, 37)  # out = f(a)
TORADIANS, TODEGREES, SIGN, FLOOR, CEIL, INTEGER, FRACTION = range(37, 44)

_NARY = {"product": PRODUCT, "sum": SUM, "difference": DIFFERENCE, "avg": AVG, "min": MIN, "max": MAX}
_BINARY = {"quotient": QUOTIENT, "pow": POW, "atan2": ATAN2, "fmod": FMOD, "lt": LT, "le": LE, "gt": GT, "ge": GE,
           "eq": EQ, "nq": NQ, "mul": MUL, "add": ADD}
_UNARY = {"abs": ABS, "sin": SIN, "cos": COS, "tan": TAN, "asin": ASIN, "acos": ACOS, "atan": ATAN, "exp": EXP,
          "sqrt": SQRT, "ln": LN, "log10": LOG10, "log2": LOG2, "toradians": TORADIANS, "todegrees": TODEGREES,
          "sign": SIGN, "floor": FLOOR, "ceil": CEIL, "integer": INTEGER, "fraction": FRACTION}
# table data: [T1, n, xs, ys], [T2, nrows, ncols, rows, cols, values row by row],
# [TND, n, index of its key, breakpoints, data offsets of the subtables]
T1, T2, TND = 1.0, 2.0, 3.0
_FORCE_FRAMES = {"body": 0, "axial-normal": 1, "wind": 2, "stability": 3}
_MOMENT_FRAMES = {"body": 0, "stability": 1, "wind": 2}
# plan: has_forces, force frame, moment frame, then slots
HAS_FORCES, FORCE_FRAME, MOMENT_FRAME, FN, FCG, MN, ALPHA, BETA = 0, 1, 2, 3, 6, 9, 12, 13


class MalformedConditional(Exception):
    """Raised by the compiled interpreter: (instruction, |value|)."""


class Tape(NamedTuple):
    code: np.ndarray  # (n, 5) int64: op, out, a, b, c
    args: np.ndarray  # int64 operand slots of the n-ary instructions and tables
    data: np.ndarray  # float64 table data
    init: np.ndarray  # float64 initial slot values: constants, declared defaults
    air_slot: np.ndarray  # int64: the slot of each AirData field
    schedules: np.ndarray  # (m, 4) int64: slot, is_step, offset in schedule_data, count
    schedule_data: np.ndarray  # float64: each schedule's times then values
    plan: np.ndarray  # int64, indexed by HAS_FORCES ... BETA
    rp_body_ft: np.ndarray  # float64 (3,): aero reference point from the CG
    ext_int: np.ndarray  # (k, 3) int64: is_force, is_wind, magnitude slot
    ext_vec: np.ndarray  # (k, 6) float64: direction, acting point from the CG
    keys: np.ndarray  # float64 scratch for table keys


class CompiledVehicle:
    """A vehicle and a case's inputs as a `Tape`, with what turns an error
    of the interpreter back into the file's element and line."""

    def __init__(self, path, tape: Tape, sources: list):
        self.path = path
        self.tape = tape
        self.sources = sources  # per instruction: (tag, line) or None

    def error(self, exc: MalformedConditional) -> VehicleError:
        pc, x = exc.args
        tag, line = self.sources[pc]
        return VehicleError(self.path, f"malformed conditional: {x!r} is neither 0 nor 1", tag, line)


# --------------------------------------------------------------------------
# From the closures' trees to a tape


class _Builder:
    def __init__(self):
        self.init: list[float] = []
        self.names: dict[str, int] = {}
        self.code: list[list[int]] = []
        self.sources: list = []
        self.args: list[int] = []
        self.data: list[float] = []
        self.tables: dict[int, int] = {}  # id(lookup) -> data offset
        self.one, self.zero = self.const(1.0), self.const(0.0)

    def const(self, value: float) -> int:
        self.init.append(float(value))
        return len(self.init) - 1

    def named(self, name: str) -> int:
        if name not in self.names:
            self.names[name] = self.const(0.0)
        return self.names[name]

    def op(self, op: int, out: int, a: int = 0, b: int = 0, c: int = 0, source=None) -> int:
        self.code.append([op, out, a, b, c])
        self.sources.append(source)
        return len(self.code) - 1

    def arg_list(self, slots) -> tuple[int, int]:
        start = len(self.args)
        self.args.extend(slots)
        return start, len(slots)

    def emit(self, node) -> int:
        """The slot holding the node's value once its instructions have run."""
        if not callable(node) and not isinstance(node, tuple):
            return self.const(node)
        tree = node.ir if callable(node) else node
        kind = tree[0]
        if kind == "const":
            return self.const(tree[1])
        if kind == "input":
            return self.named(tree[1])
        if kind == "store":
            _, name, f = tree
            self.op(MOVE, self.named(name), self.emit(f))
            return self.named(name)
        if kind == "table":
            _, keys, lookup = tree
            start, n = self.arg_list([self.emit(k) for k in keys])
            return self.op_out(TABLE, start, n, self.table(lookup))
        if kind == "i2vel":
            return self.op_out(I2VEL, self.emit(tree[1]), self.emit(tree[2]))
        if kind in ("mul", "add"):
            return self.op_out(_BINARY[kind], self.emit(tree[1]), self.emit(tree[2]))
        args, el = tree[1], tree[2]
        source = (el.tag, el.line) if el is not None else None
        if kind in _NARY:
            start, n = self.arg_list([self.emit(a) for a in args])
            return self.op_out(_NARY[kind], start, n)
        if kind in _BINARY:
            return self.op_out(_BINARY[kind], self.emit(args[0]), self.emit(args[1]))
        if kind in _UNARY:
            return self.op_out(_UNARY[kind], self.emit(args[0]))
        if kind == "not":
            out = self.const(0.0)
            self.op(NOT, out, self.emit(args[0]), source=source)
            return out
        if kind == "ifthen":
            out = self.const(0.0)
            to_else = self.op(JUMP_FALSE, 0, self.emit(args[0]), source=source)
            self.op(MOVE, out, self.emit(args[1]))
            to_end = self.op(JUMP, 0)
            self.code[to_else][3] = len(self.code)
            self.op(MOVE, out, self.emit(args[2]))
            self.code[to_end][3] = len(self.code)
            return out
        if kind in ("and", "or"):
            # and: the first false argument decides 0, else 1; or: the first true, 1
            out = self.const(0.0)
            jump, decided, otherwise = (JUMP_FALSE, self.zero, self.one) if kind == "and" else (JUMP_TRUE, self.one, self.zero)
            exits = [self.op(jump, 0, self.emit(a), source=source) for a in args]
            self.op(MOVE, out, otherwise)
            to_end = self.op(JUMP, 0)
            for i in exits:
                self.code[i][3] = len(self.code)
            self.op(MOVE, out, decided)
            self.code[to_end][3] = len(self.code)
            return out
        raise ValueError(f"no tape instruction for {kind!r}")

    def op_out(self, op: int, a: int = 0, b: int = 0, c: int = 0) -> int:
        out = self.const(0.0)
        self.op(op, out, a, b, c)
        return out

    def sum_of(self, fs) -> int:
        """t = 0.0; t += f(v) for each, as Vehicle._run sums an axis."""
        start, n = self.arg_list([self.emit(f) for f in fs])
        return self.op_out(SUM, start, n)

    def table(self, lookup) -> int:
        if id(lookup) in self.tables:
            return self.tables[id(lookup)]
        kind, *rest = lookup.ir
        if kind == "t1":
            xs, ys = rest
            block = [T1, len(xs), *xs, *ys]
        elif kind == "t2":
            rows, cols, vals = rest
            block = [T2, len(rows), len(cols), *rows, *cols, *(x for row in vals for x in row)]
        else:
            bps, subs, outer = rest
            block = [TND, len(bps), outer, *bps, *(self.table(sub) for sub in subs)]
        self.tables[id(lookup)] = len(self.data)
        self.data.extend(float(x) for x in block)
        return self.tables[id(lookup)]


def _operands(ins, args: list[int]) -> list[int]:
    """The slots instruction `ins` reads."""
    op, _out, a, b, _c = ins
    if op == TABLE or PRODUCT <= op <= MAX:
        return args[a : a + b]
    if op in (MOVE, NOT, JUMP_FALSE, JUMP_TRUE) or op >= ABS:
        return [a]
    if op == JUMP:
        return []
    return [a, b]  # MUL, ADD, I2VEL, QUOTIENT ... NQ


def _fold(b: _Builder, variable: set[int]) -> None:
    """Constant folding: an instruction ahead of the first jump whose
    operands are all constants (slots no instruction, air datum or input
    schedule writes, or the results of instructions folded before it), and
    whose result slot nothing else writes, is run once here by the
    interpreter itself (`_run`, the same machine code, so the same bits)
    and becomes its slot's initial value.  A vehicle's empty axis sums,
    its constant products and tables of constants cost a derivative
    nothing then: 8 of the NESC sphere's 11 instructions."""
    writes: dict[int, int] = {}
    for ins in b.code:
        if ins[0] not in (JUMP_FALSE, JUMP_TRUE, JUMP):
            writes[ins[1]] = writes.get(ins[1], 0) + 1
    changing = set(variable) | set(writes)
    first_jump = next((pc for pc, ins in enumerate(b.code) if ins[0] in (NOT, JUMP_FALSE, JUMP_TRUE, JUMP)), len(b.code))
    init, args, data = np.array(b.init, dtype=float), _i64(b.args), np.array(b.data, dtype=float)
    keys = np.zeros(max([1] + [ins[3] for ins in b.code if ins[0] == TABLE]))
    keep = []
    for pc, ins in enumerate(b.code):
        out = ins[1]
        if pc < first_jump and writes[out] == 1 and out not in variable and not set(_operands(ins, b.args)) & changing:
            _run(init, _i64([ins], 5), args, data, keys)
            changing.discard(out)
        else:
            keep.append(pc)
    dropped = len(b.code) - len(keep)
    for pc in keep:
        if b.code[pc][0] in (JUMP_FALSE, JUMP_TRUE, JUMP):
            b.code[pc][3] -= dropped  # every jump and its target lie past the folded ones
    b.code, b.sources, b.init = [b.code[pc] for pc in keep], [b.sources[pc] for pc in keep], init.tolist()


def _i64(rows, width=None) -> np.ndarray:
    a = np.array(rows, dtype=np.int64)
    return a.reshape(-1, width) if width else a


def compile_vehicle(case: Case, vehicle: Vehicle) -> CompiledVehicle:
    """The tape of `vehicle` fed by the engine's air data and `case`'s input
    schedules (which override the air data and the declared values, as in
    harness.engines.common.ForceModel)."""
    b = _Builder()
    for name, value in vehicle.declared_properties.items():
        b.init[b.named(name)] = value
    # The AirData field each engine property reads (a probe of the getters).
    probe = AirData(*range(len(AirData._fields)))
    air_slot = [0] * len(AirData._fields)
    for name, get in AIR_PROPERTIES.items():
        air_slot[get(probe)] = b.named(name)
    if not reads_attitude(vehicle.input_properties):
        air_slot = air_slot[:N_AIR_PLAIN]  # the engines leave the attitude NaN: nothing to copy each evaluation
    schedules, schedule_data = [], []
    for s in case.inputs:
        data, is_step = schedule_array(s)
        schedules.append([b.named(s.property), is_step, len(schedule_data), len(s.time_s)])
        schedule_data.extend(data)

    # In the order of Vehicle._run.
    p = vehicle.plan
    for f in p.aero_pre:
        b.emit(f)
    fn = fcg = (b.zero,) * 3
    if p.has_forces:
        fn, fcg = zip(*((b.sum_of(p.force_axes[k]), b.sum_of(p.force_axes_cg[k])) for k in range(3)))
    mn = [b.sum_of(p.moment_axes[k]) for k in range(3)]
    for f in p.aero_post:
        b.emit(f)
    ext_int, ext_vec = [], []
    if p.ext_items:
        for f in p.ext_pre:
            b.emit(f)
        for item in p.ext_items:
            ext_int.append([item.kind == "force", item.frame == "wind", b.emit(item.magnitude)])
            ext_vec.append([*item.direction, *item.r_body_ft])
        for f in p.ext_post:
            b.emit(f)
    plan = [p.has_forces, _FORCE_FRAMES[p.force_frame], _MOMENT_FRAMES[p.moment_frame], *fn, *fcg, *mn,
            b.named("aero/alpha-rad"), b.named("aero/beta-rad")]
    _fold(b, set(air_slot) | {s[0] for s in schedules})
    n_keys = max([1] + [n for op, _out, _a, n, _c in b.code if op == TABLE])
    tape = Tape(
        code=_i64(b.code, 5), args=_i64(b.args), data=np.array(b.data, dtype=float), init=np.array(b.init, dtype=float),
        air_slot=_i64(air_slot), schedules=_i64(schedules, 4), schedule_data=np.array(schedule_data, dtype=float),
        plan=_i64(plan), rp_body_ft=np.array(p.rp_body_ft, dtype=float), ext_int=_i64(ext_int, 3),
        ext_vec=np.array(ext_vec, dtype=float).reshape(-1, 6), keys=np.zeros(n_keys),
    )
    return CompiledVehicle(vehicle.path, tape, b.sources)


# --------------------------------------------------------------------------
# The interpreter


@njit
def _test(x, pc):
    """harness.vehicle._binary_test: |x| < 1e-9 false, |x| - 1 < 1e-9 true,
    anything else malformed."""
    x = abs(x)
    if x < 1e-9:
        return False
    if x - 1 < 1e-9:
        return True
    raise MalformedConditional(pc, x)


@njit
def _search(data, start, n, key):
    """bisect.bisect_left(xs, key, 1, n - 1) on xs = data[start : start + n]."""
    r = 1
    while r < n - 1 and data[start + r] < key:
        r += 1
    return r


@njit
def _constrain(x):
    return 0.0 if x < 0.0 else (1.0 if x > 1.0 else x)


@njit
def _lookup(data, off, keys):
    """harness.vehicle._lookup_1d, _lookup_2d and _nd_lookup."""
    kind = data[off]
    if kind == T1:
        n = int(data[off + 1])
        xs, ys = off + 2, off + 2 + n
        key = keys[0]
        if key <= data[xs]:
            return data[ys]
        if key >= data[xs + n - 1]:
            return data[ys + n - 1]
        r = _search(data, xs, n, key)
        x0 = data[xs + r - 1]
        y0 = data[ys + r - 1]
        return (key - x0) / (data[xs + r] - x0) * (data[ys + r] - y0) + y0
    if kind == T2:
        nr, nc = int(data[off + 1]), int(data[off + 2])
        rows, cols = off + 3, off + 3 + nr
        vals = cols + nc
        row_key, col_key = keys[0], keys[1]
        c = _search(data, cols, nc, col_key)
        x0 = data[cols + c - 1]
        cf = _constrain((col_key - x0) / (data[cols + c] - x0))
        if nr == 1:
            y0 = data[vals + c - 1]
            return cf * (data[vals + c] - y0) + y0
        r = _search(data, rows, nr, row_key)
        x0 = data[rows + r - 1]
        rf = _constrain((row_key - x0) / (data[rows + r] - x0))
        lo, hi = vals + (r - 1) * nc, vals + r * nc
        col1 = rf * data[hi + c - 1] + (1.0 - rf) * data[lo + c - 1]
        col2 = rf * data[hi + c] + (1.0 - rf) * data[lo + c]
        return cf * (col2 - col1) + col1
    n, outer = int(data[off + 1]), int(data[off + 2])
    bps, subs = off + 3, off + 3 + n
    key = keys[outer]
    if key <= data[bps]:
        return _lookup(data, int(data[subs]), keys)
    if key >= data[bps + n - 1]:
        return _lookup(data, int(data[subs + n - 1]), keys)
    r = _search(data, bps, n, key)
    x0 = data[bps + r - 1]
    factor = (key - x0) / (data[bps + r] - x0)
    y0 = _lookup(data, int(data[subs + r - 1]), keys)
    return factor * (_lookup(data, int(data[subs + r]), keys) - y0) + y0


@njit
def _unary(op, x):
    """The unary operators of harness.vehicle._OPERATORS, C semantics."""
    if op == ABS:
        return abs(x)
    if op == SIN:
        return math.sin(x)
    if op == COS:
        return math.cos(x)
    if op == TAN:
        return math.tan(x)
    if op == ASIN:
        return math.asin(x)
    if op == ACOS:
        return math.acos(x)
    if op == ATAN:
        return math.atan(x)
    if op == EXP:
        return math.exp(x)
    if op == SQRT:
        return math.sqrt(x) if x >= 0.0 else -HUGE_VAL
    if op == LN:
        return math.log(x) if x > 0.0 else -HUGE_VAL
    if op == LOG10:
        return math.log10(x) if x > 0.0 else -HUGE_VAL
    if op == LOG2:
        return math.log10(x) * INVLOG2 if x > 0.0 else -HUGE_VAL
    if op == TORADIANS:
        return x * math.pi / 180.0
    if op == TODEGREES:
        return x * 180.0 / math.pi
    if op == SIGN:
        return -1.0 if x < 0.0 else 1.0
    if op == FLOOR:
        return np.floor(x)  # C floor, -0.0 kept
    if op == CEIL:
        return np.ceil(x)
    if op == INTEGER:
        return np.trunc(x)  # math.modf(x)[1]
    # FRACTION, math.modf(x)[0]: the sign of x, 0 for an infinity
    return math.copysign(0.0 if math.isinf(x) else x - np.trunc(x), x)


@njit
def _binary(op, x, y):
    if op == MUL:
        return x * y
    if op == ADD:
        return x + y
    if op == QUOTIENT:
        return x / y if y != 0.0 else HUGE_VAL
    if op == POW:
        return math.pow(x, y)
    if op == ATAN2:
        return math.atan2(x, y)
    if op == FMOD:
        return np.fmod(x, y) if y != 0.0 else HUGE_VAL  # C fmod
    if op == LT:
        return 1.0 if x < y else 0.0
    if op == LE:
        return 1.0 if x <= y else 0.0
    if op == GT:
        return 1.0 if x > y else 0.0
    if op == GE:
        return 1.0 if x >= y else 0.0
    if op == EQ:
        return 1.0 if x == y else 0.0
    return 1.0 if x != y else 0.0  # NQ


@njit
def _nary(op, v, args, start, n):
    """product, sum, difference, avg, min, max: left folds in file order."""
    if op == PRODUCT:
        t = 1.0
        for i in range(start, start + n):
            t *= v[args[i]]
        return t
    if op == SUM or op == AVG:
        t = 0.0
        for i in range(start, start + n):
            t += v[args[i]]
        return t if op == SUM else t / n
    if op == DIFFERENCE:
        t = v[args[start]]
        for i in range(start + 1, start + n):
            t -= v[args[i]]
        return t
    m = HUGE_VAL if op == MIN else -HUGE_VAL
    for i in range(start, start + n):
        x = v[args[i]]
        if (op == MIN and x < m) or (op == MAX and x > m):
            m = x
    return m


@njit
def _run(v, code, args, data, keys):
    pc = 0
    while pc < code.shape[0]:
        op, out, a, b, c = code[pc, 0], code[pc, 1], code[pc, 2], code[pc, 3], code[pc, 4]
        if op == MOVE:
            v[out] = v[a]
        elif op == I2VEL:
            # if (twovel != 0) bi2vel = in.Wingspan / twovel, else 0 (harness.vehicle)
            twovel = 2 * v[b]
            v[out] = v[a] / twovel if twovel != 0 else 0.0
        elif op >= PRODUCT and op <= MAX:
            v[out] = _nary(op, v, args, a, b)
        elif op <= NQ:  # MUL, ADD, QUOTIENT ... NQ
            v[out] = _binary(op, v[a], v[b])
        elif op == NOT:
            v[out] = 0.0 if _test(v[a], pc) else 1.0
        elif op == JUMP_FALSE or op == JUMP_TRUE:
            if _test(v[a], pc) == (op == JUMP_TRUE):
                pc = b
                continue
        elif op == JUMP:
            pc = b
            continue
        elif op == TABLE:
            for i in range(b):
                keys[i] = v[args[a + i]]
            v[out] = _lookup(data, c, keys)
        else:
            v[out] = _unary(op, v[a])
        pc += 1


def schedule_array(schedule: InputSchedule | None) -> tuple[np.ndarray, int]:
    """A schedule as schedule_at reads it: its times then its values, and
    1 if it is held between breakpoints (step), 0 if linear.  None: a
    schedule of 0 at all times."""
    if schedule is None:
        return np.zeros(2), 0
    return np.array((*schedule.time_s, *schedule.value), dtype=float), int(schedule.interpolation == "step")


@njit
def one_schedule_at(t, data, is_step):
    """schedule_at of an array that holds one schedule (schedule_array's)."""
    return schedule_at(t, data, 0, len(data) // 2, is_step)


@njit
def schedule_at(t, data, off, n, is_step):
    """harness.case.InputSchedule.at: held beyond the ends, else stepped or
    linear from the last breakpoint at or before t."""
    times, values = off, off + n
    if t <= data[times]:
        return data[values]
    if t >= data[times + n - 1]:
        return data[values + n - 1]
    k = 0
    while data[times + k + 1] <= t:  # bisect_right - 1
        k += 1
    if is_step:
        return data[values + k]
    frac = (t - data[times + k]) / (data[times + k + 1] - data[times + k])
    return data[values + k] + frac * (data[values + k + 1] - data[values + k])


@njit
def forces(air, tape):
    """(Fx, Fy, Fz lbf, L, M, N ft lbf), body axes, about the CG, from the
    air data (the fields of AirData, in order): harness.engines.common.ForceModel."""
    Fa, Ma, Fe, Me = load_parts(air, tape)
    # FGAircraft::Run: aero + external
    return (Fa[0] + Fe[0], Fa[1] + Fe[1], Fa[2] + Fe[2], Ma[0] + Me[0], Ma[1] + Me[1], Ma[2] + Me[2])


@njit
def loads_at(air_rows, tape):
    """`load_parts` at each row of air data (n, the fields of AirData): an
    (n, 12) array of the aerodynamic force and moment, then the external
    ones, as the trajectory columns take them."""
    out = np.empty((air_rows.shape[0], 12))
    for i in range(air_rows.shape[0]):
        Fa, Ma, Fe, Me = load_parts(air_rows[i], tape)
        for k in range(3):
            out[i, k], out[i, 3 + k], out[i, 6 + k], out[i, 9 + k] = Fa[k], Ma[k], Fe[k], Me[k]
    return out


@njit
def load_parts(air, tape):
    """(F_aero, M_aero, F_external, M_external), body axes, lbf and ft lbf,
    about the CG, from the air data: Vehicle.loads' four."""
    v = tape.init.copy()
    air_slot, schedules, schedule_data = tape.air_slot, tape.schedules, tape.schedule_data
    for i in range(len(air_slot)):
        v[air_slot[i]] = air[i]
    for j in range(schedules.shape[0]):
        slot, is_step, off, n = schedules[j, 0], schedules[j, 1], schedules[j, 2], schedules[j, 3]
        v[slot] = schedule_at(air[0], schedule_data, off, n, is_step)
    _run(v, tape.code, tape.args, tape.data, tape.keys)

    # Vehicle._run from the axis sums on
    p = tape.plan
    alpha, beta = v[p[ALPHA]], v[p[BETA]]
    F = Fcg = (0.0, 0.0, 0.0)
    if p[HAS_FORCES]:
        fn = (v[p[FN]], v[p[FN + 1]], v[p[FN + 2]])
        fcg = (v[p[FCG]], v[p[FCG + 1]], v[p[FCG + 2]])
        frame = p[FORCE_FRAME]
        if frame == 0:
            F, Fcg = fn, fcg
        elif frame == 1:
            F, Fcg = (fn[0] * -1, fn[1], fn[2] * -1), (fcg[0] * -1, fcg[1], fcg[2] * -1)
        else:
            if frame == 2:
                T = wind_to_body(math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta))
            else:
                T = stability_to_body(math.cos(alpha), math.sin(alpha))
            F, Fcg = native_to_body(T, fn), native_to_body(T, fcg)
    mn = (v[p[MN]], v[p[MN + 1]], v[p[MN + 2]])
    if p[MOMENT_FRAME] == 0:
        Mb = mn
    elif p[MOMENT_FRAME] == 1:
        Mb = matvec(stability_to_body(math.cos(alpha), math.sin(alpha)), mn[0], mn[1], mn[2])
    else:
        Mb = matvec(wind_to_body(math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)), mn[0], mn[1], mn[2])
    rp_body_ft = tape.rp_body_ft
    rp = (rp_body_ft[0], rp_body_ft[1], rp_body_ft[2])
    rx = cross(rp, F)
    Ma = (Mb[0] + rx[0], Mb[1] + rx[1], Mb[2] + rx[2])
    Fa = (F[0] + Fcg[0], F[1] + Fcg[1], F[2] + Fcg[2])

    # harness.vehicle._external
    fe0 = fe1 = fe2 = me0 = me1 = me2 = 0.0
    ext_int, ext_vec = tape.ext_int, tape.ext_vec
    for j in range(ext_int.shape[0]):
        is_force, is_wind, slot = ext_int[j, 0], ext_int[j, 1], ext_int[j, 2]
        T = wind_to_body(math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)) if is_wind else IDENTITY
        fb, m = item_loads(is_force != 0, T, v[slot], (ext_vec[j, 0], ext_vec[j, 1], ext_vec[j, 2]), (ext_vec[j, 3], ext_vec[j, 4], ext_vec[j, 5]))
        fe0, fe1, fe2 = fe0 + fb[0], fe1 + fb[1], fe2 + fb[2]
        me0, me1, me2 = me0 + m[0], me1 + m[1], me2 + m[2]
    return Fa, Ma, (fe0, fe1, fe2), (me0, me1, me2)
