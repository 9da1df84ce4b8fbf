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
calls it: one source for both.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import time
from pathlib import Path

import numba
from numba.extending import register_jitable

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


def njit(fn):
    """numba.njit(cache=True) with the cache in CACHE_DIR (numba reads its
    CACHE_DIR when the function is decorated; it is set for that moment only,
    leaving a caller's own numba functions where they were)."""
    saved = numba.config.CACHE_DIR
    numba.config.CACHE_DIR = str(CACHE_DIR)
    try:
        return numba.njit(cache=True)(fn)
    finally:
        numba.config.CACHE_DIR = saved


shared = register_jitable
