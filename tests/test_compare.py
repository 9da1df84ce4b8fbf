"""The comparison: trajectory differences and same-point model differences,
checked against constructions whose answer is known independently."""

from __future__ import annotations

import dataclasses
import functools
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import oracles
from harness import compare, engines
from harness.engines import jsbsim as engine_jsbsim
from harness.models import planet, rotations
from harness.case import load_case
from harness.engines import pairs
from harness.vehicle import load_vehicle

pytestmark = pytest.mark.jsbsim  # these run JSBSim

ROOT = Path(__file__).resolve().parent.parent
WGS84 = planet.preset("wgs84")


@functools.cache
def j8_case_flown():
    # NESC case 9 (the cannonball) on the TP's WGS-84 planet with the AFRC
    # engine in J8 mode; JSBSim can only fly J2: a deliberate model difference.
    case = load_case(ROOT / "cases" / "nesc_atmos_09.toml")
    case = dataclasses.replace(case, planet=WGS84, gravity="J8", duration_s=5.0)
    vehicle = load_vehicle(case.root, case.vehicle)
    return case, engines.ENGINES["afrc"](case, vehicle), engine_jsbsim.run_jsbsim(case)


def _gradient(p, degree):
    js = {n: jn for n, jn in zip(range(2, degree + 1), WGS84.zonal(degree))}
    return np.array([float(v) for v in oracles.potential_gradient(*p, WGS84.gm_ft3_s2, WGS84.semimajor_ft, js)])


def test_deliberate_j8_vs_j2_shows_in_the_same_point_gravity():
    case, afrc, jsbsim = j8_case_flown()
    model_a = compare.model_differences(afrc, case.planet)
    model_j = compare.model_differences(jsbsim, case.planet)
    g_scale = 32.2
    # the AFRC engine flies J8, JSBSim J2 (+dJ2): each at round-off from its model
    assert model_a["gravity/engine-J8_ftps2"].max() < 1e-13 * g_scale
    assert model_j["gravity/engine-J2_ftps2"].max() < 1e-13 * g_scale
    assert model_j["gravity/engine-jsbsim_ftps2"].max() < 1e-13 * g_scale
    # the J8 - J2 difference has the size of the J3..J8 terms, computed
    # independently from the 50-digit gradient of the potential
    for k in (0, len(afrc) // 2, len(afrc) - 1):
        p = afrc[[f"gePosition_ft_{a}" for a in "XYZ"]].iloc[k].to_numpy()
        expected = np.linalg.norm(_gradient(p, 8) - _gradient(p, 2))
        assert model_a["gravity/J8-J2_ftps2"].iloc[k] == pytest.approx(expected, rel=1e-9)
        assert model_a["gravity/engine-J2_ftps2"].iloc[k] == pytest.approx(expected, rel=1e-9)
        assert 1e-5 < expected < 1e-3  # ft/s^2: 3e-7 .. 3e-5 of g at the equator
    # at t = 0 both engines stand at the same point: the trajectory gravity
    # difference IS the model difference there
    diff = compare.trajectory_differences(afrc, jsbsim, case.planet)
    g_diff0 = np.linalg.norm(diff[[f"gravity_ecef_ftps2_{a}" for a in "XYZ"]].iloc[0].to_numpy())
    assert g_diff0 == pytest.approx(model_a["gravity/J8-J2_ftps2"].iloc[0], rel=1e-6)


def test_j2_against_j2_same_point_difference_is_round_off():
    case = load_case(ROOT / "cases" / "nesc_atmos_09.toml")
    case = dataclasses.replace(case, duration_s=2.0)
    afrc = engines.ENGINES["afrc"](case, load_vehicle(case.root, case.vehicle))
    model = compare.model_differences(afrc, case.planet)
    assert model["gravity/engine-J2_ftps2"].max() < 1e-13 * 32.2
    assert model["gravity/J2-jsbsim_ftps2"].max() < 1e-13 * 32.2  # one model, two formulas
    assert model["gravity/J8-J2_ftps2"].max() == 0.0  # the nesc planet has no J3..J8


def _frame(case):
    return engines.ENGINES["reference"](case, load_vehicle(case.root, case.vehicle))


@functools.cache
def cannonball():
    case = load_case(ROOT / "cases" / "nesc_atmos_09.toml")
    return case, _frame(dataclasses.replace(case, duration_s=3.0))


def test_self_difference_is_zero():
    case, b = cannonball()
    diff = compare.trajectory_differences(b, b, case.planet)
    # q* (x) q carries the round-off of its products: 1.1e-16 rad at worst
    assert diff["attitude_error_rad"].max() <= 4 * np.finfo(float).eps
    assert (diff.drop(columns=["time", "attitude_error_rad"]).abs().to_numpy() == 0.0).all()


def test_position_decomposition_of_a_known_shift():
    # Move a copy of the trajectory by 1 ft radially, 2 ft along, 3 ft across
    # (in the frame built independently here from r and the inertial
    # velocity): the decomposition must return exactly those.
    case, b = cannonball()
    a = b.copy()
    r = b[[f"gePosition_ft_{k}" for k in "XYZ"]].to_numpy()
    v_in = b[[f"eiVelocity_ft_s_{k}" for k in "XYZ"]].to_numpy()
    angle = case.planet.rotation_rad_s * b["time"].to_numpy()
    v_ecef = np.einsum("nij,nj->ni", rotations.T_eci2ecef(angle), v_in)
    up = r / np.linalg.norm(r, axis=1, keepdims=True)
    cross = np.cross(r, v_ecef)
    cross /= np.linalg.norm(cross, axis=1, keepdims=True)
    along = np.cross(cross, up)
    shifted = r + 1.0 * up + 2.0 * along + 3.0 * cross
    for k, axis in enumerate("XYZ"):
        a[f"gePosition_ft_{axis}"] = shifted[:, k]
    diff = compare.trajectory_differences(a, b, case.planet)
    np.testing.assert_allclose(diff["position_radial_ft"], 1.0, rtol=0, atol=1e-8)
    np.testing.assert_allclose(diff["position_along_ft"], 2.0, rtol=0, atol=1e-8)
    np.testing.assert_allclose(diff["position_cross_ft"], 3.0, rtol=0, atol=1e-8)
    np.testing.assert_allclose(diff["position_error_ft"], math.sqrt(14.0), rtol=0, atol=1e-8)


def test_attitude_error_and_euler_wrap():
    case, b = cannonball()
    a = b.copy()
    q = b[[f"quatEcefToBody_{k}" for k in range(4)]].to_numpy()
    angle = 1e-12
    dq = np.array([math.cos(angle / 2), 0.0, math.sin(angle / 2), 0.0])
    qa = rotations.quat_multiply(q, dq)
    for k in range(4):
        a[f"quatEcefToBody_{k}"] = -qa[:, k]  # the other sign: the same attitude
    a["eulerAngle_deg_Yaw"] = 359.9
    b = b.copy()
    b["eulerAngle_deg_Yaw"] = 0.1
    diff = compare.trajectory_differences(a, b, case.planet)
    np.testing.assert_allclose(diff["attitude_error_rad"], angle, rtol=0, atol=4 * np.finfo(float).eps)  # the formula's floor
    np.testing.assert_allclose(diff["euler_deg_Yaw"], -0.2, rtol=0, atol=1e-10)


def test_metrics():
    frame = pd.DataFrame({"time": [0.0, 0.1, 0.2, 0.3], "x": [1.0, -4.0, 2.0, 1.0]})
    m = compare.metrics(frame)["x"]
    assert m == {"max": 4.0, "t_max": 0.1, "final": 1.0, "rms": math.sqrt(22.0 / 4.0)}


def test_pairs_and_common_times():
    assert pairs(["afrc", "reference", "jsbsim"]) == [("afrc", "jsbsim"), ("afrc", "reference"), ("jsbsim", "reference")]
    assert pairs(["afrc"]) == []
    assert pairs(["afrc", "reference", "jsbsim", "flightpath"]) == [
        ("afrc", "jsbsim"), ("afrc", "reference"), ("jsbsim", "reference"), ("flightpath", "reference"), ("afrc", "flightpath"), ("jsbsim", "flightpath")]
    assert pairs(["flightpath", "reference"]) == [("flightpath", "reference")]
    a = pd.DataFrame({"time": [0.0, 0.1, 0.2, 0.3]})
    b = pd.DataFrame({"time": [0.1 + 1e-12, 0.3, 0.5]})
    ca, cb = compare.common_times(a, b)
    assert list(ca["time"]) == [0.1, 0.3] and len(cb) == 2
    with pytest.raises(ValueError, match="share no output time"):
        compare.common_times(a, pd.DataFrame({"time": [5.0]}))
