"""The compiled code is the source's (issue 19, 3): numba keyed its cache
on the modification time of the jitted function's own file, so with a 0.1 %
change to the J2 term in harness/models/gravity.py every test_afrc_compiled
test still passed on the old machine code.  harness.jit keys it on the whole
package's source."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import numba
import numpy as np
import pytest

from harness import jit

ROOT = Path(__file__).resolve().parent.parent


def _copy_package(tmp_path) -> Path:
    dest = tmp_path / "harness"
    shutil.copytree(ROOT / "harness", dest, ignore=shutil.ignore_patterns("__pycache__"))
    return dest


@pytest.mark.kernel
def test_the_key_follows_every_source_file_and_comes_back_with_it(tmp_path):
    package = _copy_package(tmp_path)
    key = jit.source_key(package)
    assert key == jit.source_key(ROOT / "harness") == jit.SOURCE_KEY
    for name in ("models/gravity.py", "vehicle/tape.py", "afrc/derivc.py"):  # files a kernel inlines, not the kernel's own
        path = package / name
        text = path.read_text()
        path.write_text(text.replace("1.0", "1.001", 1))
        assert jit.source_key(package) != key, name
        path.write_text(text)
        assert jit.source_key(package) == key, name


@pytest.mark.kernel
def test_the_cache_lives_under_the_key_and_the_callers_numba_is_untouched():
    assert jit.CACHE_DIR.name == f"numba-{jit.SOURCE_KEY}"
    before = numba.config.CACHE_DIR
    square = jit.njit(lambda x: x * x)
    assert square(3.0) == 9.0 and numba.config.CACHE_DIR == before
    assert str(square._cache._cache_path).startswith(str(jit.CACHE_DIR))


PROBE = """
import sys
from harness.engines import ENGINES
from harness.case import load_case
from harness.vehicle import load_vehicle
import dataclasses
case = load_case(sys.argv[1])
case = dataclasses.replace(case, duration_s=1.0)
frame = ENGINES["afrc"].fly(case, load_vehicle(case.root, case.vehicle))
print(repr(float(frame["altitudeMsl_ft"].iloc[-1])))
"""


@pytest.mark.slow
def test_an_edited_model_runs_edited_and_a_reverted_one_runs_as_before(tmp_path):
    # The compiled AFRC loop in a copy of the package: fly, change gravity's
    # J2 by 0.1 %, fly (it must fly the change), put it back, fly (the first
    # result, bit for bit).  Three compilations: about half a minute.
    package = _copy_package(tmp_path)
    (tmp_path / "cases").symlink_to(ROOT / "cases")
    (tmp_path / "aircraft").symlink_to(ROOT / "aircraft")
    gravity = package / "models" / "gravity.py"
    text = gravity.read_text()

    def fly():
        proc = subprocess.run([sys.executable, "-c", PROBE, str(tmp_path / "cases" / "nesc_atmos_06.toml")], cwd=tmp_path,
                              capture_output=True, text=True, timeout=300, env={"PYTHONPATH": str(tmp_path), "PATH": "/usr/bin:/bin"})
        assert proc.returncode == 0, proc.stderr
        return float(proc.stdout.split()[-1])

    first = fly()
    edited = text.replace("def tp_brackets(s, rho, zonal):", "def tp_brackets(s, rho, zonal):\n    zonal = zonal * 1.001", 1)
    assert edited != text
    gravity.write_text(edited)
    changed = fly()
    gravity.write_text(text)
    again = fly()
    assert changed != first  # 0.1 % of every zonal term: about 1e-5 ft of a 1 s drop
    assert again == first


LOADS = PROBE + """
from harness.afrc import compiled
from harness.vehicle import tape
kernel = compiled.kernel(tape.forces)
print(sum(kernel.fly.stats.cache_misses.values()), sum(kernel.fly.stats.cache_hits.values()))
"""


def test_a_new_process_loads_the_compiled_loop_instead_of_compiling_it():
    # numba keyed a closure's cache on the pickle of what it captures, and a
    # captured jitted function pickles with a random uuid (numba issue
    # #6264): every process compiled the AFRC loop again (3.4 s a run, and
    # a new copy in the cache each time).  The first process here may
    # compile; the second must load it.
    def fly():
        proc = subprocess.run([sys.executable, "-c", LOADS, str(ROOT / "cases" / "nesc_atmos_06.toml")], cwd=ROOT,
                              capture_output=True, text=True, timeout=300)
        assert proc.returncode == 0, proc.stderr
        altitude, misses, hits = proc.stdout.split()[-3:]
        return float(altitude), int(misses), int(hits)

    first = fly()
    again = fly()
    assert again[1:] == (0, 1) and again[0] == first[0]


def test_a_vector_the_machine_code_would_misread_goes_through_numbas_dispatch():
    """A strided or read-only y (not the C-contiguous, writeable float64
    vector the bound code was compiled for) is dispatched: its own
    specialisation is compiled, and the values are right."""

    @numba.njit
    def f(t, y, model):
        return y * model[0] + t

    call = jit.vector_call(f, np.ones(3), (2.0,))
    assert len(f.signatures) == 1
    wide = np.arange(6.0)
    read_only = np.arange(3.0)
    read_only.flags.writeable = False
    for y, want in ((wide[::2], [1.0, 5.0, 9.0]), (read_only, [1.0, 3.0, 5.0]), (np.arange(3.0), [1.0, 3.0, 5.0])):
        np.testing.assert_array_equal(call(1.0, y, (2.0,)), want)
    assert len(f.signatures) == 3  # the strided and the read-only one, each compiled by the dispatcher
