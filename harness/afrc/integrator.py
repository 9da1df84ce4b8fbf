"""Integration of the AFRC state: the TP's modified second-order Runge-Kutta
(NASA/TP-2016-218956 section 13), true midpoint RK2 and classic RK4, and the
range limits of section 14 applied after every step."""

from __future__ import annotations

import math
import warnings

import numpy as np

from harness.afrc.derivc import Params, derivc
from harness.afrc.state import LAT, LON, PSIH, QUAT, RUH

METHODS = ("tp_rk2", "rk2", "rk4")
# TP footnote 16: psi_h and theta-dot are singular at the poles; the valid
# range of the geocentric latitude is restricted to +-89.9 deg.
LATITUDE_LIMIT_RAD = math.radians(89.9)


class LatitudeLimitError(RuntimeError):
    pass


def _f(x, p):
    return np.array(derivc(x.tolist(), p))


def _wrap_pi(angle: float) -> float:
    """Into [-pi, pi) by whole turns."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def apply_range_limits(x: np.ndarray, latitude_guard: str = "error") -> None:
    """TP section 14, in place.

    1. RU_h < 0: make it positive and add pi to psi_h.
    2. psi_h and the longitude wrapped into [-pi, pi).
    3. The quaternion normalised (every step, eq. (62)).
    4. |lambda| > 89.9 deg (footnote 16): an error, or with
       latitude_guard="warn" a warning; past +-90 deg the latitude is
       reflected back from the pole and the longitude and heading turn by pi.
       (The TP writes "2 pi must be added" to the longitude; crossing a pole
       changes the longitude by pi: 2 pi would change nothing.)
    """
    if x[RUH] < 0.0:
        x[RUH] = -x[RUH]
        x[PSIH] += math.pi
    lam = x[LAT]
    if abs(lam) > LATITUDE_LIMIT_RAD:
        message = f"geocentric latitude {math.degrees(lam):.6f} deg is beyond the TP's +-89.9 deg limit (footnote 16): psi_h and the longitude rate are singular at the pole"
        if latitude_guard == "error":
            raise LatitudeLimitError(message)
        warnings.warn(message, RuntimeWarning, stacklevel=2)
        if abs(lam) > 0.5 * math.pi:
            x[LAT] = math.copysign(math.pi, lam) - lam
            x[LON] += math.pi
            x[PSIH] += math.pi
    x[PSIH] = _wrap_pi(x[PSIH])
    x[LON] = _wrap_pi(x[LON])
    q = x[QUAT]
    x[QUAT] = q / math.sqrt(float(q @ q))


class Integrator:
    """Steps one state forward by dt.  `tp_rk2` keeps the extrapolated
    derivative between steps, so one instance integrates one trajectory."""

    def __init__(self, params: Params, dt_s: float, method: str = "tp_rk2", latitude_guard: str = "error"):
        if method not in METHODS:
            raise ValueError(f"unknown AFRC integrator {method!r}; expected one of {', '.join(METHODS)}")
        self.p = params
        self.dt = dt_s
        self.method = method
        self.latitude_guard = latitude_guard
        self._f_n = None  # tp_rk2: derivative estimate at the start of the step
        self.evaluations = 0

    def step(self, x: np.ndarray) -> np.ndarray:
        dt, p = self.dt, self.p
        if self.method == "tp_rk2":
            if self._f_n is None:
                # Seed the saved derivative with one DERIVC call (the TP seeds
                # its past derivatives while in RESET, section 15).
                self._f_n = _f(x, p)
                self.evaluations += 1
            # CAUTION: the five steps of TP section 13, in this order.
            k1 = dt * self._f_n  # step 1, eq. (253): the saved derivative
            f_half = _f(x + 0.5 * k1, p)  # step 2, eqs. (254)-(256): one DERIVC call
            x_next = x + dt * f_half  # step 3, eq. (257)
            self._f_n = 1.5 * f_half - 0.5 * self._f_n  # step 4, eq. (259)
            # step 5 (extrapolating derived parameters) is not needed: the
            # outputs are computed from the end-of-step state itself.
            self.evaluations += 1
        elif self.method == "rk2":
            k1 = dt * _f(x, p)  # eq. (236)
            x_next = x + dt * _f(x + 0.5 * k1, p)  # eqs. (235), (237)
            self.evaluations += 2
        else:
            k1 = _f(x, p)
            k2 = _f(x + 0.5 * dt * k1, p)
            k3 = _f(x + 0.5 * dt * k2, p)
            k4 = _f(x + dt * k3, p)
            x_next = x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
            self.evaluations += 4
        apply_range_limits(x_next, self.latitude_guard)
        return x_next
