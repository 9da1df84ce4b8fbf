"""numba as the harness uses it.

`njit` compiles a function once per argument types and caches the machine
code on disk, so a new process loads it instead of compiling again.
fastmath stays off: the compiled code does IEEE arithmetic in the source's
order, without reassociation or fused multiply-adds, and calls the same
libm as CPython's `math` module.

The cache is keyed on the whole package's source (`SOURCE_KEY`, a sha256
of every harness/*.py): numba's own key is the modification time of the
file that holds the jitted function, so a kernel that inlines a `shared`
function of another file (the AFRC loop inlines gravity, geodesy, the
vehicle) kept running the old code after that file changed, and a file
reverted to an earlier version matched no key at all.  Now any change to
any source compiles afresh, into `numba-<key>` beside the others; folders
of other keys unused for an hour are removed.

`shared` marks a function that is plain Python when called from Python (so
it also serves numpy arrays) and is compiled into any jitted function that
calls it: one source for both.  numba is imported at the first `njit`, not
before: a module of `shared` functions alone (the vehicle reader, which
`harness check` runs) costs no numba import (0.15-0.25 s); the functions
marked before then are registered with numba at that moment, before any
jitted function can be compiled.
"""

from __future__ import annotations

import functools
import hashlib
import os
import shutil
import time
import types
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent
STALE_AFTER_S = 3600.0  # another key's folder unused this long is removed (a process of that source may still be running)


def source_key(package: Path = PACKAGE) -> str:
    """sha256 (16 hex digits) of every .py file under `package`, by relative path."""
    digest = hashlib.sha256()
    for path in sorted(package.rglob("*.py")):
        digest.update(path.relative_to(package).as_posix().encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()[:16]


def _cache_root() -> Path:
    """Where the compiled code goes: the package's __pycache__, or, where
    that is not writable (an installed package), the user's cache."""
    root = PACKAGE / "__pycache__"
    try:
        root.mkdir(exist_ok=True)
        if os.access(root, os.W_OK):
            return root
    except OSError:
        pass
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "harness"


SOURCE_KEY = source_key()
CACHE_DIR = _cache_root() / f"numba-{SOURCE_KEY}"


def _remove_stale(root: Path) -> None:
    now = time.time()
    for other in root.glob("numba-*"):
        try:
            if other != CACHE_DIR and now - other.stat().st_mtime > STALE_AFTER_S:
                shutil.rmtree(other, ignore_errors=True)
        except OSError:
            pass


try:
    CACHE_DIR.mkdir(parents=True, exist_ok=True)
    os.utime(CACHE_DIR)  # in use: not stale for another key's process
except OSError:
    pass  # numba then finds a place of its own
_remove_stale(CACHE_DIR.parent)


def _code_digest(code) -> str:
    """sha256 of a code object's bytecode, names and constants (nested code
    included), the same in every process (marshal's output is not: it marks
    objects by their reference counts, and sets of strings have the process's
    hash order)."""
    digest = hashlib.sha256(code.co_code)
    digest.update(repr((code.co_names, code.co_varnames, code.co_freevars)).encode())
    for const in code.co_consts:
        if isinstance(const, types.CodeType):
            digest.update(_code_digest(const).encode())
        elif isinstance(const, frozenset):
            digest.update(repr(sorted(map(repr, const))).encode())
        else:
            digest.update(repr(const).encode())
    return digest.hexdigest()


def _closure_digest(fn) -> str:
    """sha256 of what a closure captures, the same in every process: a
    captured jitted function by its Python function's name, code and own
    captures, anything else by numba's pickle of it."""
    digest = hashlib.sha256()
    for cell in fn.__closure__ or ():
        value = getattr(cell.cell_contents, "py_func", cell.cell_contents)
        if isinstance(value, types.FunctionType):
            digest.update(f"{value.__module__}.{value.__qualname__}".encode())
            digest.update(_code_digest(value.__code__).encode())
            digest.update(_closure_digest(value).encode())
        else:
            from numba.core import serialize

            digest.update(serialize.dumps(value))
    return digest.hexdigest()


@functools.cache
def _numba():
    """numba, imported once, with every `shared` function so far registered."""
    import numba
    from numba.extending import register_jitable

    while _PENDING:
        register_jitable(_PENDING.pop())
    return numba


@functools.cache
def _closure_cache():
    from numba.core.caching import FunctionCache

    class ClosureCache(FunctionCache):
        """numba's cache of a closure, keyed so that a new process finds it.
        numba keys a closure on the pickle of what it captures, and a captured
        jitted function pickles with a random uuid (numba issue #6264): each
        process compiled the AFRC loop again (3.4 s) and added a copy to the
        cache.  Here a captured function counts by its code; the rest of the
        key is numba's (the signature, the machine, the closure's bytecode)."""

        def _index_key(self, sig, codegen):
            code = hashlib.sha256(self._py_func.__code__.co_code).hexdigest()
            return (sig, codegen.magic_tuple(), (code, _closure_digest(self._py_func)))

    return ClosureCache


def njit(fn):
    """numba.njit(cache=True) with the cache in CACHE_DIR (numba reads its
    CACHE_DIR when the function is decorated; it is set for that moment only,
    leaving a caller's own numba functions where they were), a closure's
    cache keyed by its captures' code (_closure_cache)."""
    numba = _numba()
    saved = numba.config.CACHE_DIR
    numba.config.CACHE_DIR = str(CACHE_DIR)
    try:
        dispatcher = numba.njit(cache=True)(fn)
        if fn.__closure__:
            dispatcher._cache = _closure_cache()(fn)
        return dispatcher
    finally:
        numba.config.CACHE_DIR = saved


def vector_call(dispatcher, y_sample, model_sample):
    """call(t, y, model) = dispatcher(t, y, model) for a float t, a float64
    vector y and a `model` of model_sample's types, running the machine
    code compiled for those types without numba's dispatch, which types
    every argument again on every call: on the reference's right-hand
    side, whose model is a namedtuple of arrays and the vehicle tape, 4 us
    of a 7-us call (NESC case 6), 7,800 calls a case from scipy's
    integrator.  A y of another kind (a strided, read-only or float32
    array, which that code would misread) goes through the dispatcher; the
    caller keeps the model's types (harness.engines.reference.
    ReferenceModel: floats replaced by floats).  y_sample: a state the
    function can be called at (it is, once, to compile or load it)."""
    if not hasattr(dispatcher, "overloads"):  # NUMBA_DISABLE_JIT (the mutation check): njit gave the Python function
        return dispatcher
    import numpy as np

    sample = (0.0, np.array(y_sample, dtype=np.float64), model_sample)  # a fresh C-contiguous, writeable float64 vector
    dispatcher(*sample)
    entry = dispatcher.overloads[tuple(dispatcher.typeof_pyval(a) for a in sample)].entry_point
    float64 = np.dtype(np.float64)

    def call(t, y, model):
        if type(y) is np.ndarray and y.dtype is float64 and y.ndim == 1 and y.flags.c_contiguous and y.flags.writeable:
            return entry(t, y, model)
        return dispatcher(t, y, model)

    return call


_PENDING: list = []  # `shared` functions marked before numba was imported


def shared(fn):
    """numba.extending.register_jitable, at once if numba is imported, else
    at its import (_numba); `fn` itself is returned either way."""
    if _numba.cache_info().currsize:
        from numba.extending import register_jitable

        return register_jitable(fn)
    _PENDING.append(fn)
    return fn
