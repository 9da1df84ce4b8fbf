"""harness explain: every integrator has the order its theory gives, the
model switches do what their names say, JSBSim's integrators on the truth's
ECI states reproduce JSBSim, and the attribution leaves a stated residual."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from harness.afrc import derivc, multistep
from harness.afrc.state import N_STATES
from harness.case import load_case
from harness.explain import explain, variant, worst_difference
from harness.models import gravity, planet
from harness.pipeline import fly, load

ROOT = Path(__file__).resolve().parent.parent


def _brick(seconds=5.0, dt_s=0.01):
    """NESC case 2's tumbling brick (no aerodynamics: torque-free, smooth),
    shortened, at a coarse step so that every method is above round-off."""
    case = load_case(ROOT / "cases" / "nesc_atmos_02.toml")
    return dataclasses.replace(case, duration_s=seconds, dt_s=dt_s, output_dt_s=0.1)


def _flown(case, engine):
    case, vehicle, names = load(case, [engine])
    result = fly(case, vehicle, names)
    assert not result.failures, result.failures
    return result.frames[engine]


def _attitude_orders(case, engine, **changes):
    rungs = [_flown(variant(case, dt_s=case.dt_s / k, **changes), engine) for k in (1, 2, 4)]
    d = [worst_difference(rungs[i], rungs[i + 1], case.planet)["attitude_error_rad"] for i in range(2)]
    return math.log2(d[0] / d[1])


@pytest.mark.parametrize("method, order", [("tp_rk2", 2), ("rk2", 2), ("rk4", 4)])
def test_afrc_integrators_have_their_order(method, order):
    # TP section 13 (modified RK2), eqs. (235)-(237) (midpoint), classical RK4
    assert abs(_attitude_orders(_brick(), "afrc", afrc_method=method) - order) < 0.15


@pytest.mark.parametrize("method", ["rect-euler", "trapezoidal", "ab2", "ab3", "ab4", "ab5", "buss1"])
def test_jsbsim_integrators_on_the_truth_have_their_order_in_jsbsim(method):
    """JSBSim's methods (FGPropagate::Integrate) on the reference's ECI
    states: rect-Euler first order; JSBSim's "trapezoidal" dt/2 (f_n +
    f_n-1) first order (it is not the trapezoidal rule); Buss1 first order
    (the rate held over the step); AB2 second; AB3-AB5 second as JSBSim
    starts them, their history filled with copies of the first derivative
    (multistep.ORDERS)."""
    rotational = {"rate_rotational": method if method != "buss1" else "ab2", "position_rotational": method}
    jsbsim = {**_brick().integrators.jsbsim, **rotational}
    observed = _attitude_orders(_brick(), "reference", reference_method="jsbsim", jsbsim=jsbsim)
    assert abs(observed - multistep.ORDERS[method]) < 0.15, observed


@pytest.mark.jsbsim
@pytest.mark.parametrize("method", ["rect-euler", "ab2", "ab4"])
def test_jsbsim_itself_has_the_orders_the_emulation_has(method):
    """JSBSim 1.3.3 itself, the same methods on its rotation: rect-Euler
    first order, AB2 and AB4 second (measured 1.000, 1.998, 1.999)."""
    jsbsim = {**_brick().integrators.jsbsim, "rate_rotational": method, "position_rotational": method}
    assert abs(_attitude_orders(_brick(), "jsbsim", jsbsim=jsbsim) - multistep.ORDERS[method]) < 0.15


@pytest.mark.jsbsim
def test_jsbsim_integrators_on_the_truth_reproduce_jsbsim():
    """The truth's equations flown with JSBSim's default integrators at the
    case's dt reproduce JSBSim itself: on the brick the attitude gap that
    JSBSim's rect-Euler rotation opens (2.6e-3 rad after 5 s at 0.01 s)
    closes to round-off (measured 3e-12 rad)."""
    case = _brick()
    jsbsim = _flown(case, "jsbsim")
    truth = _flown(case, "reference")
    emulated = _flown(variant(case, reference_method="jsbsim"), "reference")
    gap = worst_difference(jsbsim, truth, case.planet)["attitude_error_rad"]
    left = worst_difference(jsbsim, emulated, case.planet)["attitude_error_rad"]
    assert gap > 1e-3
    assert left < 1e-9 * gap / 1e-3  # a millionth of the gap


def test_jsbsim_integrators_and_its_held_wind_on_the_truth_reproduce_jsbsim_in_a_shear():
    """NESC case 8, the sphere in a wind shear, 5 s: JSBSim's driver sets
    the wind of the height one step late ([models] wind_sampling = "held");
    the truth with JSBSim's integrators and that wind reproduces JSBSim to
    round-off (measured 5.5e-10 ft), where the truth, and the emulation
    with the continuous wind, are 1.04e-4 ft from it."""
    case = dataclasses.replace(load_case(ROOT / "cases" / "nesc_atmos_08.toml"), duration_s=5.0, recorded=(), band=None, tolerances=())
    jsbsim = _flown(case, "jsbsim")
    gaps = {name: worst_difference(jsbsim, _flown(variant(case, reference_method=method, **models), "reference"), case.planet)["position_error_ft"]
            for name, method, models in (("truth", "dop853", {}), ("continuous", "jsbsim", {}), ("held", "jsbsim", {"wind_sampling": "held"}))}
    assert gaps["truth"] > 5e-5 and gaps["continuous"] > 5e-5, gaps
    assert gaps["held"] < 1e-5 * gaps["truth"], gaps


def test_the_switches_are_the_documents_choices():
    # gravity_formula = "jsbsim": FGInertial's J2 arrangement, the same field
    # as TP eqs. (104)-(110) with J2 alone: round-off apart (1e-15 relative)
    wgs = planet.preset("wgs84")
    for lat_deg in (0.0, 35.0, 60.0, 89.0):
        tp = gravity.gravity_lv_kernel(wgs.semimajor_ft + 1e5, math.radians(lat_deg), wgs.gm_ft3_s2, wgs.semimajor_ft, np.array([wgs.j[0]]))
        js = gravity.gravity_lv_jsbsim(wgs.semimajor_ft + 1e5, math.radians(lat_deg), wgs.gm_ft3_s2, wgs.semimajor_ft, wgs.j[0])
        assert abs(tp[0] - js[0]) <= 1e-15 * abs(tp[1]) and abs(tp[1] - js[1]) <= 1e-15 * abs(tp[1])
    # input_sampling = "held": the force model's clock stops at the last
    # multiple of dt, mid-step evaluations included; a time 1e-12 s short of
    # a step point is the summed time's round-off (1e-6 of a step is allowed)
    params = derivc.Params(wgs.semimajor_ft, wgs.semiminor_ft, wgs.gm_ft3_s2, wgs.rotation_rad_s, (), 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0,
                           (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), None, hold_dt_s=0.005)
    x = np.zeros(N_STATES)
    x[4], x[7], x[11] = 1e9, 1.0, 1e4  # RU_h, a unit quaternion, 10,000 ft
    for t, held in ((0.0125, 0.010), (0.0149, 0.010), (0.015 - 1e-12, 0.015), (0.015, 0.015)):
        x[0] = t
        assert derivc.airmass(x, params.constants())[0][0] == pytest.approx(held, abs=1e-15)


@pytest.mark.slow  # end to end through the command line; CI runs it (pytest -m slow)
@pytest.mark.jsbsim
def test_explain_attributes_the_wind_of_case_8_and_caches_its_flights(tmp_path):
    """NESC case 8 (a sheared wind) shortened to 1 s: JSBSim - afrc is
    first order in dt and the wind switch (the wind reaching JSBSim one
    step late: none in its t = 0 derivative) takes it to under 5 % of the
    gap; the integration switch (JSBSim's integrators) moves little.  A
    second run flies nothing: every flight comes from the cache."""
    text = (ROOT / "cases" / "nesc_atmos_08.toml").read_text().replace("duration_s = 30.0", "duration_s = 1.0")
    (tmp_path / "aircraft").symlink_to(ROOT / "aircraft")
    (tmp_path / "cases").mkdir()
    path = tmp_path / "cases" / "nesc_atmos_08.toml"
    path.write_text(text)
    out = tmp_path / "explain"
    done = subprocess.run([sys.executable, "-m", "harness", "explain", str(path), "--out", str(out)],
                          capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert done.returncode == 0, done.stderr
    # explain.rrd: the gap after every switch, three quantities, both orders
    from test_recording import Recording

    explained = Recording(out / "explain.rrd")
    entities = {e for e in explained.entities if e.startswith("/explain/") and e != "/explain/summary"}
    assert len(entities) == 2 * 4 * 3, sorted(entities)
    result = json.loads((out / "explain.json").read_text())
    assert result["case_sha256"] == hashlib.sha256(path.read_bytes()).hexdigest()
    # the explanation is its own tab, in explain.rrd and in the recording of a run of the same case file beside it
    from harness.sinks.explanation import markdown

    assert explained.static["/explain/summary"]["TextDocument:text"] == [markdown(result, {})]
    flown = subprocess.run([sys.executable, "-m", "harness", "run", str(path), "--out", str(tmp_path), "--engines", "afrc,jsbsim", "-q"],
                           capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert flown.returncode == 0, flown.stderr
    run = Recording(tmp_path / "run.rrd")
    assert run.static["/explain/summary"]["TextDocument:text"] == [markdown(result, {})]
    assert any(row.get("ViewBlueprint:display_name") == ["explain"] for row in run.blueprint_rows)
    a = result["attribution"]
    forward = {r["cause"]: r for r in a["forward"]}
    assert a["gap"]["position_error_ft"]["max"] > 1e-5
    assert forward["wind sampling"]["moves"]["position_error_ft"]["max"] > 0.9 * a["gap"]["position_error_ft"]["max"]
    assert a["residual_fraction"]["position_error_ft"] < 0.05
    jsbsim = next(e for e in result["convergence"] if e["engine"] == "jsbsim (case's integrators)")
    assert abs(jsbsim["quantities"]["position_error_ft"]["observed_orders"][-1] - 1.0) < 0.15
    for name in ("explain.md", "waterfall.png", "convergence.png"):
        assert (out / name).is_file()
    # what `harness report --explain` adds to the case's section
    from harness.sinks.report import explain_blocks

    kinds = [kind for kind, _ in explain_blocks(result)]
    assert kinds.count("plot") == 2 and "table" in kinds
    cached = sorted((out / "cache").glob("*.parquet"))
    again = subprocess.run([sys.executable, "-m", "harness", "explain", str(path), "--out", str(out), "--no-recording"],
                           capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert again.returncode == 0 and sorted((out / "cache").glob("*.parquet")) == cached
    assert json.loads((out / "explain.json").read_text()) == result


def test_an_unknown_pair_is_unusable_input(tmp_path):
    # from another folder: the default cache (out/explain-cache) is made before the pair is judged
    done = subprocess.run([sys.executable, "-m", "harness", "explain", str(ROOT / "cases" / "nesc_atmos_06.toml"), "--pair", "afrc-reference"],
                          capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert done.returncode == 2 and "afrc-jsbsim" in done.stderr and "Traceback" not in done.stderr


def test_an_emulated_integrator_jsbsim_has_not_is_refused():
    with pytest.raises(multistep.EmulationError, match="buss2"):
        multistep.check_methods({"position_rotational": "buss2"})
    assert explain  # the module's entry point is importable without flying
