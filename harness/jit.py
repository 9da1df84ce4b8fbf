"""numba as the harness uses it.

`njit` compiles a function once per argument types and caches the machine
code on disk beside the module (numba's cache=True), so a new process loads
it instead of compiling again.  fastmath stays off: the compiled code does
IEEE arithmetic in the source's order, without reassociation or fused
multiply-adds, and calls the same libm as CPython's `math` module.

`shared` marks a function that is plain Python when called from Python (so
it also serves numpy arrays) and is compiled into any jitted function that
calls it: one source for both.
"""

from __future__ import annotations

import numba
from numba.extending import register_jitable


def njit(fn):
    return numba.njit(cache=True)(fn)


shared = register_jitable
