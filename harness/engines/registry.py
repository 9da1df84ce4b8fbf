"""Every engine once, with what it can do.  The case validator, the
pipeline, the comparison pairs, the recording and the report read it here;
adding an engine is an entry below and the engine's own module.

This module is data: it imports nothing from the harness, so every layer
may read it (the case validator below the engines included).  An engine's
code is imported only when it flies (`Engine.fly`).
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Callable


@dataclass(frozen=True)
class Engine:
    name: str
    runner: str  # "module:function", function(case, vehicle, timing=None, on_rows=None) -> DataFrame
    title: str  # what it is, in a few words
    attitude: bool  # flies the rotational equations (a 6-DOF engine)
    point_mass: bool  # flies a point mass whose attitude the case prescribes ([point_mass])
    streams_rows: bool  # hands its rows to a live viewer while it flies (harness.engines.common.RowStream)
    step: str  # "fixed" (the case's dt_s) or "adaptive" (error-controlled)
    color_rgb: tuple[int, int, int]  # one fixed colour in every plot and recording
    line: tuple[str, float] = ("-", 1.4)  # matplotlib style and width in points, drawn in registry order (harness.sinks.palette)
    judge: int | None = None  # as the second of a pair (a - judge): its rank in the pair order; None: never
    compared_with: tuple[str, ...] = ()  # the judges this engine is compared with, when both fly
    settings: Callable[[object], str] = lambda case: ""  # its integrator settings in a case, for the report
    starter: str = ""  # "module:function", function(case): an engine in another process starts flying before the others fly

    def fly(self, case, vehicle, timing=None, on_rows=None):
        module, function = self.runner.split(":")
        return getattr(importlib.import_module(module), function)(case, vehicle, timing, on_rows=on_rows)

    def start(self, case) -> None:
        """Begin the flight `fly` will then collect, where the engine can
        (`starter`); nothing otherwise."""
        if self.starter:
            module, function = self.starter.split(":")
            getattr(importlib.import_module(module), function)(case)

    __call__ = fly


ENGINES: dict[str, Engine] = {
    e.name: e
    for e in (
        Engine("afrc", "harness.engines.afrc:run_afrc", "NASA/TP-2016-218956, the TP's modified RK2",
               attitude=True, point_mass=False, streams_rows=True, step="fixed", color_rgb=(31, 119, 180), line=("-", 3.0),
               compared_with=("jsbsim", "reference", "flightpath"),
               settings=lambda case: f"TP method {case.integrators.afrc_method}"),
        Engine("reference", "harness.engines.reference:run_reference", "ECI Cartesian truth, scipy DOP853",
               attitude=True, point_mass=True, streams_rows=True, step="adaptive", color_rgb=(44, 160, 44), line=("-", 1.9), judge=1,
               settings=lambda case: f"scipy DOP853, rtol {case.integrators.reference_rtol:g}, atol {case.integrators.reference_atol_ft:g} ft"),
        Engine("jsbsim", "harness.engines.jsbsim:run_jsbsim", "JSBSim 1.3 in a child process",
               attitude=True, point_mass=False, streams_rows=False, step="fixed", color_rgb=(255, 127, 14), line=("--", 1.4), judge=0,
               compared_with=("reference", "flightpath"), starter="harness.engines.jsbsim:start_jsbsim",
               settings=lambda case: ", ".join(f"{k} {v}" for k, v in case.integrators.jsbsim.items())),
        Engine("flightpath", "harness.engines.flightpath:run_flightpath", "point-mass flight-path equations, RK4",
               attitude=False, point_mass=True, streams_rows=True, step="fixed", color_rgb=(148, 103, 189), line=(":", 1.4), judge=2,
               compared_with=("reference",), settings=lambda case: f"RK4 at dt {case.dt_s:g} s"),
    )
}  # fmt: skip

# The engines that fly a point mass with a prescribed attitude.
POINT_MASS_ENGINES = tuple(n for n, e in ENGINES.items() if e.point_mass)


def check_engines(names) -> None:
    """ValueError naming what is wrong with a list of engine names (an
    empty one, a name twice, an unknown name)."""
    names = list(names)
    if not names or any(not n for n in names):
        raise ValueError(f"--engines: an empty engine name (available: {', '.join(ENGINES)})")
    twice = sorted({e for e in names if names.count(e) > 1})
    if twice:
        raise ValueError(f"--engines: {', '.join(twice)} named twice")
    unknown = [e for e in names if e not in ENGINES]
    if unknown:
        raise ValueError(f"--engines: {', '.join(unknown)} not available (available: {', '.join(ENGINES)})")


def pairs(flown) -> list[tuple[str, str]]:
    """The comparisons of a run, each (a, judge) with both flown: by the
    judge's rank (afrc - jsbsim first, then every engine against the
    reference truth, then the 6-DOF engines against the point-mass
    flightpath, their third opinion on the translation), within a judge in
    the order the engines flew."""
    flown = list(flown)
    judges = sorted((ENGINES[j] for j in flown if ENGINES[j].judge is not None), key=lambda e: e.judge)
    return [(a, j.name) for j in judges for a in flown if j.name in ENGINES[a].compared_with]


# The pair the t = 0 identity check holds to one state and vehicle
# (harness.compare.identity): the reimplementation and the simulation under
# test.
IDENTITY_PAIR = ("afrc", "jsbsim")


def model_engine(flown) -> str:
    """The trajectory the same-point model differences are evaluated along:
    afrc's where it flew (its positions are the TP's), else the first
    flown."""
    flown = list(flown)
    return IDENTITY_PAIR[0] if IDENTITY_PAIR[0] in flown else flown[0]
