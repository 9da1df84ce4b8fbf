"""harness.vehicle.tape against the closures of harness.vehicle (which
tests/test_vehicle_against_jsbsim.py holds against the jsbsim wheel): the tape must give
the same forces and moments, bit for bit, on every shipped vehicle, the
lifting-body fixture and the axis-system variants, at random air data,
declared values and input schedules."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from harness.vehicle import tape as vehicle_tape
from harness.afrc.derivc import AirData
from harness.case import InputSchedule, load_case
from harness.vehicle.forces import ForceModel
from harness.vehicle import VehicleError, load_vehicle

from test_vehicle_against_jsbsim import AXIS_VARIANTS, DATA, LIFTING_BODY_INPUTS, ROOT, variant_root  # noqa: F401 (fixture)

SHIPPED = sorted(p.name for p in (ROOT / "aircraft").iterdir() if (p / f"{p.name}.xml").exists())
CASES = [("root", n) for n in SHIPPED] + [("data", "lifting_body")] + [("variants", n) for n in AXIS_VARIANTS]


def random_schedule(rng, prop: str) -> InputSchedule:
    times = np.cumsum(rng.uniform(0.1, 20.0, rng.integers(1, 6)))
    return InputSchedule(prop, tuple(times), tuple(rng.uniform(-3.0, 3.0, len(times)) * 10.0 ** rng.integers(-2, 4)),
                         str(rng.choice(["linear", "step"])))


def random_air(rng) -> AirData:
    a = rng.uniform(-4.0, 4.0, len(AirData._fields)) * 10.0 ** rng.integers(-3, 4, len(AirData._fields))
    a[rng.random(len(a)) < 0.05] = 0.0  # exact zeros: the guarded divisions, qbar 0, vt 0
    return AirData(*a)


def the_case(vehicle, inputs):
    case = load_case(ROOT / "cases" / "nesc_atmos_06.toml")
    return dataclasses.replace(case, vehicle=vehicle.name, inputs=tuple(inputs))


@pytest.mark.parametrize("kind,name", CASES, ids=[c[1] for c in CASES])
def test_tape_forces_equal_the_closures_bit_for_bit(kind, name, variant_root):  # noqa: F811
    root = {"root": ROOT, "data": DATA, "variants": variant_root}[kind]
    extra = LIFTING_BODY_INPUTS if name == "lifting_body" else ("fcs/thrust-lbs", "fcs/elevator-pos-rad", "fcs/aileron-pos-rad") if name == "hl10_rocket" else ()
    vehicle = load_vehicle(root, name, extra)
    rng = np.random.default_rng(len(name))
    # the case's inputs: the file's own inputs and, now and then, a declared property
    scheduled = [p for p in vehicle.input_properties if p in extra] + list(vehicle.declared_properties)
    for trial in range(20):
        inputs = [random_schedule(rng, p) for p in scheduled if p in extra or rng.random() < 0.5]
        case = the_case(vehicle, inputs)
        python = ForceModel(case, vehicle)
        tape = vehicle_tape.compile_vehicle(case, vehicle).tape
        for _ in range(50):
            air = random_air(rng)
            air = air._replace(t_s=rng.uniform(-5.0, 110.0))
            expected, got = python(air), vehicle_tape.forces(tuple(air), tape)
            assert np.array_equal(expected, got, equal_nan=True), (name, air, expected, got)


def test_instructions_of_constants_are_folded_into_the_initial_values():
    # The NESC sphere: its drag (qbar S CD, qbar the air data's), the move
    # into its property and its one axis sum stay; its eight empty axis
    # sums are 0.0 from the start.  The bit-for-bit test above holds the
    # folded tape to the closures on every vehicle.
    case = load_case(ROOT / "cases" / "nesc_atmos_06.toml")
    tape = vehicle_tape.compile_vehicle(case, load_vehicle(case.root, case.vehicle)).tape
    assert [int(op) for op in tape.code[:, 0]] == [vehicle_tape.PRODUCT, vehicle_tape.MOVE, vehicle_tape.SUM]
    # a brick with no aerodynamics (NESC case 2): nothing left to run
    case = load_case(ROOT / "cases" / "nesc_atmos_02.toml")
    assert len(vehicle_tape.compile_vehicle(case, load_vehicle(case.root, case.vehicle)).tape.code) == 0


def test_one_machine_code_for_every_vehicle():
    """No vehicle costs a compilation: the interpreter has one signature
    (two vehicles evaluated here, so that the test holds alone and in any
    order; it asserted 0 == 1 when run alone)."""
    rng = np.random.default_rng(7)
    for name in ("nesc_sphere", "hl10_rocket"):
        extra = ("fcs/thrust-lbs", "fcs/elevator-pos-rad", "fcs/aileron-pos-rad") if name == "hl10_rocket" else ()
        vehicle = load_vehicle(ROOT, name, extra)
        vehicle_tape.forces(tuple(random_air(rng)), vehicle_tape.compile_vehicle(the_case(vehicle, ()), vehicle).tape)
    assert len(vehicle_tape.forces.signatures) == 1


def _conditional_vehicle(tmp_path: Path, expression: str) -> Path:
    text = (ROOT / "aircraft" / "nesc_brick_damped" / "nesc_brick_damped.xml").read_text()
    text = text.replace("<property>velocities/vt-fps</property>", expression, 1)
    folder = tmp_path / "aircraft" / "cond"
    folder.mkdir(parents=True)
    (folder / "cond.xml").write_text(text)
    return tmp_path


def test_an_untaken_branch_is_not_evaluated_and_a_malformed_conditional_names_its_line(tmp_path):
    # ifthen(vt > 100, vt, not(vt)): not(vt) is malformed unless vt is 0 or 1,
    # but it is only evaluated when vt <= 100.
    expr = ("<ifthen><gt><property>velocities/vt-fps</property><value>100</value></gt>"
            "<property>velocities/vt-fps</property>"
            "<not><property>velocities/vt-fps</property></not></ifthen>")
    root = _conditional_vehicle(tmp_path, expr)
    vehicle = load_vehicle(root, "cond")
    case = the_case(vehicle, [])
    compiled = vehicle_tape.compile_vehicle(case, vehicle)
    air = AirData(*([1.0] * 14))
    for vt in (150.0, 0.0, 1.0):
        a = air._replace(vt_fps=vt)
        assert vehicle_tape.forces(tuple(a), compiled.tape) == ForceModel(case, vehicle)(a)
    with pytest.raises(VehicleError) as python_error:
        ForceModel(case, vehicle)(air._replace(vt_fps=50.0))
    with pytest.raises(vehicle_tape.MalformedConditional) as raised:
        vehicle_tape.forces(tuple(air._replace(vt_fps=50.0)), compiled.tape)
    error = compiled.error(raised.value)
    assert str(error) == str(python_error.value)
    assert error.element == "not" and "50.0 is neither 0 nor 1" in str(error)
