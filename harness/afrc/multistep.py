"""JSBSim's arrangement of integrators, for any state split into its four
groups: on the TP's states (`[integrator.afrc] method = "jsbsim"`) and on
the reference's ECI states, which are JSBSim's own (`[integrator.reference]
method = "jsbsim"`): the integrator rung of `harness explain`.

JSBSim 1.3 (FGPropagate::Run, FGPropagate::Integrate) advances four groups
of states, each by its own method, from the derivatives at the start of the
step and, for the Adams-Bashforth methods, at the starts of the steps
before; FGPropagate::InitializeDerivatives fills that history with copies
of the first derivative.  Here the same methods advance the matching
groups of the TP's state (harness.afrc.state), from the TP's own
derivative (harness.afrc.compiled):

  rotational rate         p, q, r            JSBSim: vPQRi, the same body rates
  translational rate      RU_h, psi_h, W_h   JSBSim: the ECI velocity
  rotational position     e0..e3 (q_lv2b)    JSBSim: the ECI->body quaternion
  translational position  dR, lambda, theta  JSBSim: the ECI position

The methods' coefficients are FGPropagate::Integrate's.  The states are not
JSBSim's, so the truncation error is JSBSim's in kind and order, not to the
digit: `harness explain` measures what is left.
"""

from __future__ import annotations

import math

import numpy as np

from harness.afrc.state import DR, E0, E3, LAT, LON, P, PSIH, R, RUH, WH

TP_GROUPS = {
    "rate_rotational": slice(P, R + 1),
    "rate_translational": slice(RUH, WH + 1),
    "position_rotational": slice(E0, E3 + 1),
    "position_translational": slice(DR, LON + 1),
}
assert LAT in range(DR, LON + 1) and PSIH in range(RUH, WH + 1)
# The reference's y (harness.engines.reference): JSBSim's own states.
ECI_GROUPS = {
    "position_translational": slice(0, 3),  # r_eci
    "rate_translational": slice(3, 6),  # v_eci
    "position_rotational": slice(6, 10),  # q_eci2b
    "rate_rotational": slice(10, 13),  # w_ib_b
}

# FGPropagate::Integrate: x += dt * sum(c_k f_{n-k})
COEFFICIENTS = {
    "rect-euler": (1.0,),
    "trapezoidal": (0.5, 0.5),  # JSBSim's "trapezoidal": dt/2 (f_n + f_{n-1})
    "ab2": (1.5, -0.5),
    "ab3": (23.0 / 12.0, -16.0 / 12.0, 5.0 / 12.0),
    "ab4": (55.0 / 24.0, -59.0 / 24.0, 37.0 / 24.0, -9.0 / 24.0),
    "ab5": (1901.0 / 720.0, -1387.0 / 360.0, 109.0 / 30.0, -637.0 / 360.0, 251.0 / 720.0),
}
# The global order each method has in JSBSim: the Adams-Bashforth history
# starts as copies of the first derivative, so the first steps are Euler
# steps and AB3-AB5 are second order overall; JSBSim's "trapezoidal",
# dt/2 (f_n + f_n-1), is first order (sum of k c_k is +1/2, not -1/2).
# Pinned by tests/test_explain.py.
ORDERS = {"rect-euler": 1, "trapezoidal": 1, "ab2": 2, "ab3": 2, "ab4": 2, "ab5": 2, "buss1": 1, "buss2": 2, "local-linearization": 2}
HISTORY = 5  # FGPropagate keeps five past derivatives


class EmulationError(ValueError):
    pass


def check_methods(methods: dict) -> None:
    """Every group's method is one this emulation flies."""
    for group, name in methods.items():
        if name in COEFFICIENTS or (name == "buss1" and group == "position_rotational"):
            continue
        raise EmulationError(f"[integrator.jsbsim] {group} = {name!r} is not emulated "
                             f"(emulated: {', '.join(COEFFICIENTS)}, and buss1 for position_rotational)")


def _quat_mul(a, b):
    a0, a1, a2, a3 = a
    b0, b1, b2, b3 = b
    return np.array([a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3, a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
                     a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1, a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0])


def _buss1(q, q_dot, dt):
    """Buss's first-order method (FGPropagate eBuss1): q exp(dt/2 w) with
    the body rate w relative to the quaternion's frame held over the step.
    TP eq. (64) is q_dot = 1/2 q (x) [0, w], so [0, w] = 2 conj(q) (x) q_dot."""
    w = 2.0 * _quat_mul(q * np.array([1.0, -1.0, -1.0, -1.0]), q_dot)[1:] / (q @ q)
    half = 0.5 * dt * w
    angle = math.sqrt(half @ half)
    if angle == 0.0:
        return q.copy()
    return _quat_mul(q, np.concatenate([[math.cos(angle)], math.sin(angle) * half / angle]))


class Multistep:
    """One trajectory's JSBSim-arranged integration: `step(x, f, dt)` with f
    the derivative at x, after which the history holds f.  `groups` maps
    the four groups to slices of x; a `time_index` state advances by dt."""

    def __init__(self, methods: dict, groups: dict, time_index: int | None = None):
        check_methods(methods)
        self.methods = dict(methods)
        self.groups = groups
        self.time_index = time_index
        self.history: list[np.ndarray] = []

    def step(self, x: np.ndarray, f: np.ndarray, dt: float) -> np.ndarray:
        if not self.history:
            self.history = [f] * HISTORY  # InitializeDerivatives: copies of the first
        else:
            self.history = [f] + self.history[:-1]
        x_next = x.copy()
        if self.time_index is not None:
            x_next[self.time_index] = x[self.time_index] + dt
        for group, name in self.methods.items():
            s = self.groups[group]
            if name == "buss1":
                x_next[s] = _buss1(x[s], f[s], dt)
                continue
            increment = sum(c * h[s] for c, h in zip(COEFFICIENTS[name], self.history))
            x_next[s] = x[s] + dt * increment
        return x_next
