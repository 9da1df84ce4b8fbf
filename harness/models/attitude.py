"""The attitude a closed-loop vehicle reads (its control laws' Euler angles),
as JSBSim's properties hold it: attitude/phi-rad, theta-rad, psi-rad, the
3-2-1 Euler angles from JSBSim's local frame, the geodetic NED frame, to
body (FGQuaternion::ComputeDerivedUnconditional: psi wrapped to [0, 2 pi)).
Compiled engines call `euler_321_wrapped` on the NED -> body matrix they
form (harness.afrc.derivc.airmass, harness.engines.eci.frames)."""

from __future__ import annotations

import math

from harness.jit import shared


@shared
def euler_321_wrapped(T):
    """(phi, theta, psi) rad of a NED -> body matrix (rows of tuples): TP eqs.
    (67)-(69) on the matrix (phi = atan2(T23, T33), theta = atan2(-T13,
    sqrt(T11^2 + T12^2)), psi = atan2(T12, T11)), psi in [0, 2 pi) as
    JSBSim's.  At theta = +-90 deg (T11 = T12 = 0) phi and psi are not
    defined; these return atan2's values there."""
    phi = math.atan2(T[1][2], T[2][2])
    theta = math.atan2(-T[0][2], math.sqrt(T[0][0] * T[0][0] + T[0][1] * T[0][1]))
    psi = math.atan2(T[0][1], T[0][0])
    if psi < 0.0:
        psi += 2.0 * math.pi
    return phi, theta, psi


@shared
def wrap_pi(angle_rad):
    """An angle in (-pi, pi] (JSBSim's position/long-gc-rad)."""
    return math.atan2(math.sin(angle_rad), math.cos(angle_rad))
