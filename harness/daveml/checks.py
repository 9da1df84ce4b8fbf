"""The static check cases of DAVE-ML files (S-119 5.6 checkData), run three
ways against the values and tolerances the files state:
  - `direct`: the models evaluated as S-119 defines them (harness.daveml.evaluate);
  - `harness`: the converted JSBSim file read by harness.vehicle, the reader
    every Python engine flies;
  - `jsbsim`: the converted file in JSBSim itself, through its property
    interface (inputs set, run_ic, outputs read), in a child process.
The last two run the check build of the file (`to_jsbsim(bind=False)`):
the same functions, with every input a property the check sets directly
instead of the engine's state it reads when flying.

`python -m harness.daveml.checks ROOT NAME` is that child: JSON of the
shots on stdin, the values JSBSim computed on stdout."""

from __future__ import annotations

import json
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

from harness.childio import die_with_parent, stdout_to_stderr
from harness.daveml.evaluate import evaluate
from harness.daveml.jsbsim import Signal, to_jsbsim
from harness.daveml.model import DaveMLError, Model
from harness.vehicle.check import load_model, run_child



@dataclass(frozen=True)
class CheckShot:
    """One static shot in the converted file's property names."""

    file: str
    shot: str
    inputs: dict  # property -> value
    outputs: dict  # property -> (value, tolerance, AIAA name)
    internal: dict  # property -> value


def check_shots(models: list[Model]) -> list[CheckShot]:
    """Every staticShot of `models`, keyed by the check build's properties."""
    out = []
    for m in models:
        for s in m.shots:
            inputs = {}
            for name, value in s.inputs.items():
                var_id = m.var_id(name)
                if not m.variables[var_id].is_input:
                    raise DaveMLError(m.path, f"check input {name!r} of shot {s.name!r} is not an input (isInput)", "staticShot", s.line)
                inputs[Signal(m, var_id).input_prop] = value
            outputs = {Signal(m, m.var_id(n)).prop: (v, t, n) for n, (v, t) in s.outputs.items()}
            internal = {Signal(m, k).prop: v for k, v in s.internal.items()}
            out.append(CheckShot(m.path.name, s.name, inputs, outputs, internal))
    return out


def to_json(shots: list[CheckShot]) -> str:
    return json.dumps([{"file": s.file, "shot": s.shot, "inputs": s.inputs,
                        "outputs": {k: {"value": v, "tol": t, "name": n} for k, (v, t, n) in s.outputs.items()},
                        "internal": s.internal} for s in shots], indent=1) + "\n"


def from_json(text: str) -> list[CheckShot]:
    return [CheckShot(d["file"], d["shot"], d["inputs"], {k: (o["value"], o["tol"], o["name"]) for k, o in d["outputs"].items()},
                      d["internal"]) for d in json.loads(text)]


def direct_values(models: list[Model], shots: list[CheckShot]) -> list[dict]:
    """Each shot's properties by the direct S-119 evaluation."""
    by_file = {m.path.name: m for m in models}
    out = []
    for s in shots:
        m = by_file[s.file]
        prefix = f"daveml/{m.path.stem}/input/"
        values = evaluate(m, {k[len(prefix):]: v for k, v in s.inputs.items()})
        out.append({Signal(m, k).prop: v for k, v in values.items()})
    return out


def _check_build(models: list[Model], name: str, settings: dict, folder: Path) -> Path:
    """The check build: every input a property the check sets, the constants
    the file's (no --input: a check case holds the file as it is)."""
    (folder / "aircraft" / name).mkdir(parents=True, exist_ok=True)
    (folder / "aircraft" / name / f"{name}.xml").write_text(to_jsbsim(models, name, settings, bind=False))
    return folder


def harness_values(models: list[Model], settings: dict, shots: list[CheckShot]) -> list[dict]:
    """Each shot's properties from the check build read by harness.vehicle."""
    from harness.vehicle.loader import load_vehicle

    with tempfile.TemporaryDirectory() as tmp:
        root = _check_build(models, "daveml_check", settings, Path(tmp))
        vehicle = load_vehicle(root, "daveml_check")
    still = {p: 0.0 for p in vehicle.input_properties}  # only the axes read the engine (qbar): no flight
    return [dict(vehicle.loads({**still, **s.inputs}).values) for s in shots]


def jsbsim_values(models: list[Model], settings: dict, shots: list[CheckShot]) -> list[dict]:
    """Each shot's properties from the check build in JSBSim, in a child process
    (JSBSim can abort the interpreter on a file it rejects)."""
    with tempfile.TemporaryDirectory() as tmp:
        root = _check_build(models, "daveml_check", settings, Path(tmp))
        request = json.dumps([{"inputs": s.inputs, "read": sorted({*s.outputs, *s.internal})} for s in shots])
        return run_child("harness.daveml.checks", root, "daveml_check", "running the check cases", stdin=request, timeout_s=120.0)


@dataclass(frozen=True)
class Worst:
    """The worst output of one file's shots in one evaluator."""

    file: str
    shots: int
    outputs: int  # checked values
    error: float  # the largest |value - expected|
    ratio: float  # the largest |value - expected| / tol
    where: str  # shot and signal of the largest ratio


def worst(shots: list[CheckShot], values: list[dict]) -> list[Worst]:
    """Per file, the largest error against the stated tolerances."""
    rows: dict[str, list] = {}
    for s, got in zip(shots, values):
        row = rows.setdefault(s.file, [0, 0, 0.0, 0.0, ""])
        row[0] += 1
        for prop, (value, tol, name) in s.outputs.items():
            err = abs(got[prop] - value)
            row[1] += 1
            row[2] = max(row[2], err)
            ratio = err / tol if tol > 0 else (0.0 if err == 0 else float("inf"))
            if ratio >= row[3]:
                row[3], row[4] = ratio, f"{s.shot}: {name}"
    return [Worst(f, *r) for f, r in rows.items()]


def _child(root: str, name: str) -> int:
    die_with_parent()
    request = json.loads(sys.stdin.read())
    with stdout_to_stderr():
        fdm = load_model(root, name)
        if fdm is None:
            return 1
        out = []
        for shot in request:
            for prop, value in shot["inputs"].items():
                fdm[prop] = value
            fdm.run_ic()  # runs every model once: the aerodynamics functions see the inputs
            out.append({prop: fdm[prop] for prop in shot["read"]})
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(_child(sys.argv[1], sys.argv[2]))
