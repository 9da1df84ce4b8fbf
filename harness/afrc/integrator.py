"""Integration of the AFRC state: the TP's modified second-order Runge-Kutta
(NASA/TP-2016-218956 section 13), true midpoint RK2 and classic RK4, and the
range limits of section 14 applied after every step.

The step is written once (`make_step`) around a derivative function: here
around `derivc` with a Python force model (`Integrator`), and compiled
around the compiled vehicle in harness.afrc.compiled."""

from __future__ import annotations

import math
import warnings

import numpy as np

from harness.afrc.derivc import Params, derivc
from harness.afrc.state import E0, E1, E2, E3, LAT, LON, PSIH, RUH
from harness.jit import njit, shared

METHODS = ("tp_rk2", "rk2", "rk4")  # the index is the method's code in `make_step`
TP_RK2, RK2, RK4 = range(3)
# TP footnote 16: psi_h and theta-dot are singular at the poles; the valid
# range of the geocentric latitude is restricted to +-89.9 deg.
LATITUDE_LIMIT_RAD = math.radians(89.9)


class LatitudeLimitError(RuntimeError):
    pass


def make_step(derivative):
    """step(x, f_n, dt, method, model, work) -> evaluations, for
    derivative(x, model) -> xdot: one step of `method` from x, in place (x
    becomes x_next).  `f_n` is tp_rk2's saved derivative at the start of the
    step, replaced by the next one (seeded by the caller with one
    derivative call; the TP seeds its past derivatives while in RESET,
    section 15); the other methods leave it.  `work`: scratch of len(x).
    Element by element: each element is the expression of the array form
    (x + 0.5 * k1, ...), so the same bits, without an array a term."""

    def step(x, f_n, dt, method, model, work):
        n = x.shape[0]
        if method == TP_RK2:
            # CAUTION: the five steps of TP section 13, in this order.
            for i in range(n):
                work[i] = x[i] + 0.5 * (dt * f_n[i])  # step 1, eq. (253): k1 = dt f_n, the saved derivative
            f_half = derivative(work, model)  # step 2, eqs. (254)-(256): one DERIVC call
            for i in range(n):
                x[i] = x[i] + dt * f_half[i]  # step 3, eq. (257)
                f_n[i] = 1.5 * f_half[i] - 0.5 * f_n[i]  # step 4, eq. (259)
            # step 5 (extrapolating derived parameters) is not needed: the
            # outputs are computed from the end-of-step state itself.
            return 1
        if method == RK2:
            k1 = derivative(x, model)
            for i in range(n):
                work[i] = x[i] + 0.5 * (dt * k1[i])  # eq. (236)
            k2 = derivative(work, model)
            for i in range(n):
                x[i] = x[i] + dt * k2[i]  # eqs. (235), (237)
            return 2
        half = 0.5 * dt
        k1 = derivative(x, model)
        for i in range(n):
            work[i] = x[i] + half * k1[i]
        k2 = derivative(work, model)
        for i in range(n):
            work[i] = x[i] + half * k2[i]
        k3 = derivative(work, model)
        for i in range(n):
            work[i] = x[i] + dt * k3[i]
        k4 = derivative(work, model)
        sixth = dt / 6.0
        for i in range(n):
            x[i] = x[i] + sixth * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        return 4

    return step


@shared
def _wrap_pi(angle: float) -> float:
    """Into [-pi, pi) by whole turns; an angle already inside is returned
    as it is.  (Always computing (angle + pi) % 2 pi - pi rounds every angle
    to a multiple of ulp(pi) = 4.4e-16 rad, 9.3e-9 ft of longitude at the
    equator, at every step: an increment under half of it is lost.  Found by
    the NESC band on case 1, whose Coriolis drift moves the longitude by
    less than that per step for the first 45 steps: the longitude wandered
    6e-7 ft from the truth, 3x the SIMs' spread, at any dt.)"""
    if -math.pi <= angle < math.pi:
        return angle
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


@njit
def range_limits(x, warn: bool) -> bool:
    """TP section 14, in place; True if the latitude is beyond the limit.

    1. RU_h < 0: make it positive and add pi to psi_h.
    2. psi_h and the longitude wrapped into [-pi, pi).
    3. The quaternion normalised (every step, eq. (62)).
    4. |lambda| > 89.9 deg (footnote 16): the state is left there (after 1)
       for the caller's error, or with `warn` flown on: past +-90 deg the
       latitude is reflected back from the pole and the longitude and
       heading turn by pi.  (The TP writes "2 pi must be added" to the
       longitude; crossing a pole changes the longitude by pi: 2 pi would
       change nothing.)
    """
    if x[RUH] < 0.0:
        x[RUH] = -x[RUH]
        x[PSIH] += math.pi
    lam = x[LAT]
    beyond = abs(lam) > LATITUDE_LIMIT_RAD
    if beyond:
        if not warn:
            return True
        if abs(lam) > 0.5 * math.pi:
            x[LAT] = math.copysign(math.pi, lam) - lam
            x[LON] += math.pi
            x[PSIH] += math.pi
    x[PSIH] = _wrap_pi(x[PSIH])
    x[LON] = _wrap_pi(x[LON])
    # |q| summed in a fixed order (numpy's q @ q depends on the BLAS kernel)
    norm = math.sqrt(x[E0] * x[E0] + x[E1] * x[E1] + x[E2] * x[E2] + x[E3] * x[E3])
    for i in range(E0, E3 + 1):
        x[i] = x[i] / norm
    return beyond


def latitude_message(lat_gc_rad: float) -> str:
    return f"geocentric latitude {math.degrees(lat_gc_rad):.6f} deg is beyond the TP's +-89.9 deg limit (footnote 16): psi_h and the longitude rate are singular at the pole"


def apply_range_limits(x: np.ndarray, latitude_guard: str = "error") -> None:
    """`range_limits`: beyond the latitude limit a LatitudeLimitError, or
    with latitude_guard="warn" a warning."""
    lam = x[LAT]
    if range_limits(x, latitude_guard == "warn"):
        if latitude_guard == "error":
            raise LatitudeLimitError(latitude_message(lam))
        warnings.warn(latitude_message(lam), RuntimeWarning, stacklevel=2)


_step = make_step(derivc)


def method_code(method: str) -> int:
    if method not in METHODS:
        raise ValueError(f"unknown AFRC integrator {method!r}; expected one of {', '.join(METHODS)}")
    return METHODS.index(method)


class Integrator:
    """Steps one state forward by dt with the Python force model of
    `params`.  `tp_rk2` keeps the extrapolated derivative between steps, so
    one instance integrates one trajectory."""

    def __init__(self, params: Params, dt_s: float, method: str = "tp_rk2", latitude_guard: str = "error"):
        self.code = method_code(method)
        self.p = params
        self.dt = dt_s
        self.method = method
        self.latitude_guard = latitude_guard
        self._f_n = None  # tp_rk2: derivative estimate at the start of the step
        self.evaluations = 0

    def step(self, x: np.ndarray) -> np.ndarray:
        if self.code == TP_RK2 and self._f_n is None:
            self._f_n = derivc(x, self.p)
            self.evaluations += 1
        x_next = np.array(x, dtype=float)
        self.evaluations += _step(x_next, self._f_n, self.dt, self.code, self.p, np.empty_like(x_next))
        apply_range_limits(x_next, self.latitude_guard)
        return x_next
