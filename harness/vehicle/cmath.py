"""Math with C semantics for the vehicle's functions: Python's math module
calls the same libm as the JSBSim wheel but raises where C returns inf or
nan; then libm itself is asked (ctypes)."""

from __future__ import annotations

import ctypes
import ctypes.util
import math





HUGE_VAL = math.inf  # <cmath> HUGE_VAL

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


c_sin = _with_c_fallback(math.sin, "sin")
c_cos = _with_c_fallback(math.cos, "cos")
c_tan = _with_c_fallback(math.tan, "tan")
c_asin = _with_c_fallback(math.asin, "asin")
c_acos = _with_c_fallback(math.acos, "acos")
c_atan = _with_c_fallback(math.atan, "atan")
c_exp = _with_c_fallback(math.exp, "exp")
c_log = _with_c_fallback(math.log, "log")
c_log10 = _with_c_fallback(math.log10, "log10")
c_pow = _with_c_fallback(math.pow, "pow", 2)
c_atan2 = _with_c_fallback(math.atan2, "atan2", 2)
c_fmod = _with_c_fallback(math.fmod, "fmod", 2)
c_sqrt = _with_c_fallback(math.sqrt, "sqrt")
INVLOG2 = 1.0 / math.log10(2.0)  # FGFunction.cpp invlog2val


def c_floor(x):
    """C floor: Python's math.floor returns an int and loses -0.0."""
    if x != x or math.isinf(x) or x == 0.0:
        return x
    r = float(math.floor(x))
    return math.copysign(0.0, x) if r == 0.0 else r


def c_ceil(x):
    if x != x or math.isinf(x) or x == 0.0:
        return x
    r = float(math.ceil(x))
    return math.copysign(0.0, x) if r == 0.0 else r


