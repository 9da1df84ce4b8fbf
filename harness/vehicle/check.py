"""Does JSBSim itself load a vehicle file?  Asked in a child process, because
JSBSim can abort the interpreter on bad input (an uncaught C++ exception,
exit 134; docs/jsbsim.md), and `harness check` must survive that with a
message.

Run as `python -m harness.vehicle.check ROOT NAME`: prints one JSON line with
what JSBSim read (mass, inertia) or exits 1 with JSBSim's last words.
"""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

from harness.childio import child_environment, die_with_parent, last_words, stdout_to_stderr

_TIMEOUT_S = 60.0


class VehicleError(RuntimeError):
    pass


@dataclass(frozen=True)
class LoadedVehicle:
    """What JSBSim reports after loading the model and running its ICs."""

    jsbsim_version: str
    model_name: str
    mass_slug: float
    inertia_slug_ft2: tuple[tuple[float, float, float], ...]


def run_child(module: str, root: Path, name: str, doing: str, stdin: str | None = None, timeout_s: float = _TIMEOUT_S) -> dict:
    """`python -m module ROOT NAME` (a child that loads aircraft NAME in
    JSBSim, `load_model`), `stdin` on its standard input: the JSON of its
    last line.  VehicleError, saying what it was `doing`, if it times out,
    fails or crashes."""
    try:
        proc = subprocess.run([sys.executable, "-m", module, str(root), name], input=stdin, capture_output=True, text=True,
                              timeout=timeout_s, env=child_environment())
    except subprocess.TimeoutExpired:
        raise VehicleError(f"JSBSim did not finish {doing} within {timeout_s:.0f} s") from None
    if proc.returncode != 0:
        how = f"crashed (signal {-proc.returncode})" if proc.returncode < 0 else f"failed (exit {proc.returncode})"
        raise VehicleError(f"JSBSim {how} {doing}: {last_words(proc.stderr + proc.stdout)}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def load_model(root: str, name: str):
    """In a child (stdout already on stderr): JSBSim with aircraft `name`
    of `root` loaded, or None, said on stderr."""
    import jsbsim

    fdm = jsbsim.FGFDMExec(root, None)
    fdm.set_debug_level(0)
    if not fdm.load_model(name):
        print(f"JSBSim could not load model {name!r}", file=sys.stderr)
        return None
    return fdm


def check_loads(root: Path, name: str) -> LoadedVehicle:
    """Load aircraft/<name>/<name>.xml under `root` in JSBSim, in a child process."""
    result = run_child("harness.vehicle.check", root, name, f"loading aircraft/{name}/{name}.xml")
    return LoadedVehicle(
        jsbsim_version=result["jsbsim_version"],
        model_name=result["model_name"],
        mass_slug=result["mass_slug"],
        inertia_slug_ft2=tuple(tuple(row) for row in result["inertia_slug_ft2"]),
    )


def _child(root: str, name: str) -> int:
    die_with_parent()
    with stdout_to_stderr():
        import jsbsim

        fdm = load_model(root, name)
        if fdm is None:
            return 1
        fdm.run_ic()
        result = {
            "jsbsim_version": jsbsim.__version__,
            "model_name": fdm.get_model_name(),
            "mass_slug": fdm["inertia/mass-slugs"],
            "inertia_slug_ft2": [[float(v) for v in row] for row in fdm.get_mass_balance().get_J().tolist()],
        }
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(_child(sys.argv[1], sys.argv[2]))
