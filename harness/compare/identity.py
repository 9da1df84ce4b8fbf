"""The t = 0 identity check: before a comparison means anything, the AFRC
engine and JSBSim must start from the same state with the same vehicle.

Compared at t = 0 (row 0 of each trajectory, and the mass properties each
side read from the one aircraft file): ECEF position, Earth-relative
velocity, ECEF->body attitude, inertial body rates, mass, CG, inertia, and
the aerodynamic and external forces and moments.  Limits (the issue): 1e-6 ft,
1e-9 ft/s, 1e-12 rad (and rad/s), 1e-9 relative.  In a trimmed case
([trim]) JSBSim's own accelerations at t = 0 are held to the truth's of the
case as flown too (zero when the trim is what flies; harness.models.steady:
LEVEL_LIMITS).  A case excuses a
quantity with a reason in its [identity] table.
"""

from __future__ import annotations

import math

import numpy as np

from harness.models import rotations, steady
from harness.case import IDENTITY_QUANTITIES as QUANTITIES, IDENTITY_TRIM_QUANTITIES as TRIM_QUANTITIES, Case
_XYZ = ("X", "Y", "Z")
_LMN = ("L", "M", "N")


def _vec(row, prefix, axes):
    return np.array([row[f"{prefix}{a}"] for a in axes], dtype=float)


def _relative(a, b, floor=0.0):
    """max |a - b| / max(|a|, |b|, floor), 0 when all are 0.  The floor keeps
    round-off on a zero quantity from reading as a 100 % difference: forces
    are measured against the vehicle's weight, moments against its weight
    times its reference length (a 1e-9 relative difference of a force is
    then 1e-9 of the weight at the least)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    scale = max(np.max(np.abs(a)), np.max(np.abs(b)), floor)
    return float(np.max(np.abs(a - b)) / scale) if scale > 0 else 0.0


def check(case: Case, vehicle, afrc_frame, jsbsim_frame) -> list[dict]:
    """One row per quantity: the difference, its limit and unit, and whether
    it passes (or why a difference is expected)."""
    a, j = afrc_frame.iloc[0], jsbsim_frame.iloc[0]
    info = jsbsim_frame.attrs["jsbsim"]
    weight_lbf = vehicle.weight_lbs
    moment_ftlbf = weight_lbf * max(vehicle.wingspan_ft, vehicle.chord_ft, 1.0)
    qa = _vec(a, "quatEcefToBody_", "0123")
    qj = _vec(j, "quatEcefToBody_", "0123")
    rows = [
        ("position", float(np.linalg.norm(_vec(a, "gePosition_ft_", _XYZ) - _vec(j, "gePosition_ft_", _XYZ))), 1e-6, "ft"),
        ("velocity", float(np.linalg.norm(_vec(a, "feVelocity_ft_s_", _XYZ) - _vec(j, "feVelocity_ft_s_", _XYZ))), 1e-9, "ft/s"),
        ("attitude", float(rotations.attitude_error_rad(qa, qj)), 1e-12, "rad"),
        ("rates", math.radians(float(np.max(np.abs(_vec(a, "bodyAngularRateWrtEi_deg_s_", ("Roll", "Pitch", "Yaw")) - _vec(j, "bodyAngularRateWrtEi_deg_s_", ("Roll", "Pitch", "Yaw")))))), 1e-12, "rad/s"),
        ("mass", _relative(vehicle.mass_slug, info["mass_slug"]), 1e-9, "relative"),
        ("cg", _relative(vehicle.cg_in, info["cg_in"]), 1e-9, "relative"),
        ("inertia", _relative(vehicle.inertia_slug_ft2, info["inertia_slug_ft2"]), 1e-9, "relative"),
        ("aero_force", _relative(_vec(a, "aero_bodyForce_lbf_", _XYZ), _vec(j, "aero_bodyForce_lbf_", _XYZ), weight_lbf), 1e-9, "relative"),
        ("aero_moment", _relative(_vec(a, "aero_bodyMoment_ftlbf_", _LMN), _vec(j, "aero_bodyMoment_ftlbf_", _LMN), moment_ftlbf), 1e-9, "relative"),
        ("external_force", _relative(_vec(a, "external_bodyForce_lbf_", _XYZ), _vec(j, "external_bodyForce_lbf_", _XYZ), weight_lbf), 1e-9, "relative"),
        ("external_moment", _relative(_vec(a, "external_bodyMoment_ftlbf_", _LMN), _vec(j, "external_bodyMoment_ftlbf_", _LMN), moment_ftlbf), 1e-9, "relative"),
    ]
    trimmed = case.trim is not None and bool(case.trim.solved)
    if trimmed:  # JSBSim's own accelerations at t = 0 against the truth's (zero where the trim is what flies)
        ini, acc = case.initial, info["accelerations"]
        residuals = steady.level_residuals_body(rotations.dcm_from_euler(*ini.euler_ned_rad), acc["uvw_fps"], acc["uvw_dot_fps2"],
                                                acc["pqr_eb_rad_s"], acc["pqr_dot_ib_rad_s2"][1], ini.lat_gd_rad, ini.alt_gd_ft, case.planet)
        rows += [(name, abs(float(r) - truth), limit, unit)
                 for name, r, (_n, truth, _u), limit, (_n2, unit) in zip(TRIM_QUANTITIES, residuals, case.trim.start, steady.LEVEL_LIMITS,
                                                                        steady.LEVEL_RESIDUALS)]
    out = []
    for name, diff, limit, unit in rows:
        reason = case.identity.get(name)
        out.append({"quantity": name, "difference": diff, "limit": limit, "unit": unit, "passed": diff <= limit, "expected": reason})
    assert [r['quantity'] for r in out] == list(QUANTITIES) + (list(TRIM_QUANTITIES) if trimmed else [])
    return out


def failures(rows) -> list[dict]:
    return [r for r in rows if not r["passed"] and not r["expected"]]


def describe(rows) -> str:
    """Failed rows in one line: quantity, difference and limit each."""
    return ", ".join(f"{r['quantity']} {r['difference']:.3g} {r['unit']} > {r['limit']:.0e}" for r in rows)


def table(rows) -> str:
    lines = [f"  {'t=0 identity':<24} {'afrc - jsbsim':>14} {'limit':>9}  unit"]
    for r in rows:
        verdict = "ok" if r["passed"] else (f"expected: {r['expected']}" if r["expected"] else "FAILS")
        lines.append(f"  {r['quantity']:<24} {r['difference']:>14.3g} {r['limit']:>9.0e}  {r['unit']:<8} {verdict}")
    return "\n".join(lines)
