"""A DAVE-ML model evaluated directly, as S-119 defines it: the harness's
own reading of the standard, independent of the JSBSim file the converter
writes (harness.daveml.jsbsim) and of JSBSim's FGTable and FGFunction.

`evaluate(model, inputs)` returns the value of every variable from the
values of its inputs (keyed by varID; an input not given takes its
initialValue).  Rules (S-119 section 5): a variable is limited to its
minValue/maxValue after it is computed; a table input is limited to its
independentVarRef min/max, then held at the end breakpoints (extrapolate
"neither") or extended along the end segments ("min", "max", "both");
interpolation is multilinear."""

from __future__ import annotations

import math

from harness.daveml.model import DaveMLError, Function, Model


def evaluate(model: Model, inputs: dict, wanted=None) -> dict:
    """Every variable's value (or those `wanted` and what they read), keyed
    by varID."""
    for key in inputs:
        if key not in model.variables or not model.variables[key].is_input:
            raise DaveMLError(model.path, f"{key!r} is not an input of the model (isInput)")
    by_output = {f.output: f for f in model.functions}
    values: dict[str, float] = {}
    pending: set[str] = set()

    def value(var_id: str) -> float:
        if var_id in values:
            return values[var_id]
        if var_id in pending:
            raise DaveMLError(model.path, f"variable {var_id!r} depends on itself", "variableDef", model.variables[var_id].line)
        pending.add(var_id)
        v = model.variables[var_id]
        if v.is_input and var_id in inputs:
            x = float(inputs[var_id])
        elif v.calculation is not None:
            x = _expr(v.calculation, value)
        elif var_id in by_output:
            x = _lookup(model, by_output[var_id], value)
        elif v.initial is not None:
            x = v.initial
        else:
            raise DaveMLError(model.path, f"variable {var_id!r} has no value: no input given, no calculation, "
                                          "no function and no initialValue", "variableDef", v.line)
        if v.minimum is not None and x < v.minimum:
            x = v.minimum
        if v.maximum is not None and x > v.maximum:
            x = v.maximum
        pending.discard(var_id)
        values[var_id] = x
        return x

    for var_id in model.variables if wanted is None else wanted:
        value(var_id)
    return values


def _lookup(model: Model, f: Function, value) -> float:
    """Multilinear interpolation on the grid (S-119 5.3, 5.5.1)."""
    fractions = []  # per axis: (lower index, weight of the upper point)
    for axis, bps in zip(f.axes, f.table.breakpoints):
        if axis.interpolate != "linear":
            raise DaveMLError(model.path, f"interpolate={axis.interpolate!r} is not evaluated (linear)", "independentVarRef", axis.line)
        x = value(axis.var_id)
        if axis.minimum is not None and x < axis.minimum:
            x = axis.minimum
        if axis.maximum is not None and x > axis.maximum:
            x = axis.maximum
        if x < bps[0] and axis.extrapolate in ("neither", "max"):
            x = bps[0]
        if x > bps[-1] and axis.extrapolate in ("neither", "min"):
            x = bps[-1]
        i = 0
        while i < len(bps) - 2 and x > bps[i + 1]:
            i += 1
        fractions.append((i, (x - bps[i]) / (bps[i + 1] - bps[i])))
    sizes = [len(b) for b in f.table.breakpoints]
    total = 0.0
    for corner in range(2 ** len(sizes)):
        weight, index = 1.0, 0
        for k, (i, w) in enumerate(fractions):
            upper = (corner >> k) & 1
            weight *= w if upper else 1.0 - w
            index = index * sizes[k] + i + upper
        total += weight * f.table.data[index]
    return total


def _truth(x: float) -> bool:
    return x != 0.0


def _expr(e: tuple, value) -> float:
    op = e[0]
    if op == "ci":
        return value(e[1])
    if op == "cn":
        return e[1]
    if op == "piecewise":
        for piece in e[2:-1]:
            if _truth(_expr(piece[1], value)):
                return _expr(piece[0], value)
        return _expr(e[-1], value)
    args = [_expr(a, value) for a in e[2:]]
    if op == "plus":
        return sum(args)
    if op == "times":
        return math.prod(args)
    if op == "minus":
        return -args[0] if len(args) == 1 else args[0] - args[1]
    if op in _BINARY:
        return _BINARY[op](*args)
    if op in _UNARY:
        return _UNARY[op](args[0])
    if op == "max":
        return max(args)
    if op == "min":
        return min(args)
    if op == "and":
        return 1.0 if all(_truth(a) for a in args) else 0.0
    if op == "or":
        return 1.0 if any(_truth(a) for a in args) else 0.0
    raise AssertionError(f"operator {op!r} not evaluated")  # model.OPERATORS and this function list the same set


_BINARY = {
    "divide": lambda a, b: a / b,
    "power": math.pow,
    "quotient": lambda a, b: float(math.trunc(a / b)),
    "rem": math.fmod,
    "atan2": math.atan2,
    "lt": lambda a, b: float(a < b), "leq": lambda a, b: float(a <= b),
    "gt": lambda a, b: float(a > b), "geq": lambda a, b: float(a >= b),
    "eq": lambda a, b: float(a == b), "neq": lambda a, b: float(a != b),
}
_UNARY = {
    "abs": abs, "sin": math.sin, "cos": math.cos, "tan": math.tan, "arcsin": math.asin, "arccos": math.acos,
    "arctan": math.atan, "exp": math.exp, "ln": math.log, "log": math.log10, "root": math.sqrt,
    "floor": lambda a: float(math.floor(a)), "ceiling": lambda a: float(math.ceil(a)),
    "not": lambda a: 0.0 if _truth(a) else 1.0,
}
