"""The vehicle model: the compiled plan of the aerodynamic and external
forces (FGAerodynamics, FGExternalReactions) and the immutable `Vehicle`
that evaluates it."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

import numpy as np

from harness.jit import shared
from harness.vehicle.frames import IDENTITY, cross, matvec, native_to_body, ts2b, tw2b
from harness.vehicle.functions import as_closure, with_tree
from harness.vehicle.xml import VehicleError


# --------------------------------------------------------------------------
# Aerodynamics and external reactions: structure


# FGAerodynamics: AxisIdx and the axis system each name implies
# (DetermineAxisSystem, ProcessAxesNameAndFrame).
FORCE_AXES = {
    # name -> (index, {frame attribute -> force axis system})
    "DRAG": (0, {None: "wind"}), "LIFT": (2, {None: "wind"}),
    "AXIAL": (0, {None: "axial-normal"}), "NORMAL": (2, {None: "axial-normal"}),
    "X": (0, {None: "body", "BODY": "body", "WIND": "wind", "STABILITY": "stability"}),
    "Y": (1, {None: "body", "BODY": "body", "WIND": "wind", "STABILITY": "stability"}),
    "Z": (2, {None: "body", "BODY": "body", "WIND": "wind", "STABILITY": "stability"}),
}
MOMENT_AXES = {"ROLL": 3, "PITCH": 4, "YAW": 5}
MOMENT_FRAMES = {None: "body", "BODY": "body", "STABILITY": "stability", "WIND": "wind"}


@dataclass(frozen=True)
class ExternalItem:
    kind: str  # "force" or "moment"
    name: str
    frame: str  # "body" or "wind"
    magnitude: object  # node
    direction: tuple  # unit vector (FGColumnVector3::Normalize)
    r_body_ft: tuple  # acting point relative to the CG, body axes


@dataclass(frozen=True)
class Plan:
    """What one evaluation runs, in JSBSim's order."""

    defaults: Mapping[str, float]
    aero_pre: tuple
    force_axes: tuple  # 3 tuples of closures
    force_axes_cg: tuple  # 3 tuples (apply_at_cg="true")
    moment_axes: tuple  # 3 tuples
    force_frame: str
    moment_frame: str
    has_forces: bool
    aero_post: tuple
    ext_pre: tuple
    ext_items: tuple
    ext_post: tuple
    rp_body_ft: tuple


def named_top(node, name: str | None):
    """A top-level function JSBSim caches (cacheValue): its value is stored
    under its name for the functions evaluated after it."""
    f = as_closure(node)
    if name is None:
        return f

    def store(v):
        x = f(v)
        v[name] = x
        return x
    return with_tree(store, "store", name, f)


# --------------------------------------------------------------------------
# The vehicle


@dataclass(frozen=True)
class Loads:
    """Forces (body axes, lbf) and moments (about the CG, body axes, ft lbf)
    of one evaluation, split as JSBSim reports them (forces/fb?-aero-lbs,
    moments/?-aero-lbsft, ...-external-..., ...-total-...), and the values
    of the properties the file defines."""

    F_aero_body_lbf: np.ndarray
    M_aero_body_ftlbf: np.ndarray
    F_external_body_lbf: np.ndarray
    M_external_body_ftlbf: np.ndarray
    F_body_lbf: np.ndarray
    M_body_ftlbf: np.ndarray
    values: Mapping[str, float]


def frozen(a) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class Vehicle:
    """A JSBSim aircraft file, read once.  Mass properties as FGMassBalance
    forms them; `forces_moments(props)` the aerodynamic plus external force
    (body axes, lbf) and moment about the CG (body axes, ft lbf)."""

    path: Path
    name: str
    mass_slug: float
    weight_lbs: float
    inertia_slug_ft2: np.ndarray  # the tensor JSBSim uses (get_J()): [[Ixx, -Ixy, -Ixz], ...]
    cg_in: np.ndarray  # structural frame, inches
    wingarea_ft2: float
    wingspan_ft: float
    chord_ft: float
    aerorp_in: np.ndarray  # structural frame, inches
    constants: Mapping[str, float]  # metrics/* and inertia/* from the file
    input_properties: tuple[str, ...]  # what the engine must supply
    declared_properties: Mapping[str, float]  # <property value=...>: defaults, the engine may override
    defined_properties: tuple[str, ...]  # named functions and tables
    plan: Plan
    _readers: Mapping[str, tuple[str, int]]  # input property -> first element reading it (tag, line)
    _live: Mapping[str, object]  # live named tables and functions -> node

    # -- evaluation

    def _missing(self, key):
        tag, line = self._readers.get(key, (None, None))
        return VehicleError(self.path, f"property {key!r} was not supplied (inputs: {', '.join(self.input_properties)})", tag, line)

    def _run(self, props: Mapping[str, float]):
        """One evaluation in the order of FGAerodynamics::Run then
        FGExternalReactions::Run.  Returns the aero and external force and
        moment (12 floats) and the property values."""
        p = self.plan
        v = dict(p.defaults)
        v.update(props)
        try:
            for f in p.aero_pre:
                f(v)
            if p.has_forces:
                F, Fcg = _aero_forces_body(p.force_frame, _axis_totals(p.force_axes, v), _axis_totals(p.force_axes_cg, v), v)
            else:
                F = Fcg = (0.0, 0.0, 0.0)
            mn = _axis_totals(p.moment_axes, v)
            if p.moment_frame == "body":
                Mb = mn
            elif p.moment_frame == "stability":
                Mb = matvec(ts2b(v["aero/alpha-rad"]), *mn)
            else:
                Mb = matvec(tw2b(v["aero/alpha-rad"], v["aero/beta-rad"]), *mn)
            rx = cross(p.rp_body_ft, F)  # vMoments = vMomentsMRCBodyXYZ + vDXYZcg*vForces
            Ma = (Mb[0] + rx[0], Mb[1] + rx[1], Mb[2] + rx[2])
            Fa = (F[0] + Fcg[0], F[1] + Fcg[1], F[2] + Fcg[2])
            for f in p.aero_post:
                f(v)
            Fe, Me = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
            if p.ext_items:
                for f in p.ext_pre:
                    f(v)
                Fe, Me = _external(p.ext_items, v)
                for f in p.ext_post:
                    f(v)
        except KeyError as exc:
            if exc.args and exc.args[0] in self._readers:
                raise self._missing(exc.args[0]) from None
            raise
        return Fa, Ma, Fe, Me, v

    def forces_moments(self, props: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
        """(F_body_lbf, M_body_ftlbf): aerodynamic plus external force in body
        axes and moment about the CG, from the input property values."""
        Fa, Ma, Fe, Me, _v = self._run(props)
        # FGAircraft::Run: aero + propulsion + ground + external + buoyant
        return (np.array((Fa[0] + Fe[0], Fa[1] + Fe[1], Fa[2] + Fe[2])),
                np.array((Ma[0] + Me[0], Ma[1] + Me[1], Ma[2] + Me[2])))

    def loads(self, props: Mapping[str, float]) -> Loads:
        """Everything of one evaluation: aero, external and total, and the
        value of every property the file defines."""
        Fa, Ma, Fe, Me, v = self._run(props)
        values = {k: v[k] for k in self.defined_properties if k in v}
        for name, node in self._live.items():
            values[name] = node(v) if callable(node) else node
        return Loads(
            F_aero_body_lbf=frozen(Fa), M_aero_body_ftlbf=frozen(Ma),
            F_external_body_lbf=frozen(Fe), M_external_body_ftlbf=frozen(Me),
            F_body_lbf=frozen([a + e for a, e in zip(Fa, Fe)]),
            M_body_ftlbf=frozen([a + e for a, e in zip(Ma, Me)]),
            values=MappingProxyType(values),
        )


def _axis_totals(axes, v) -> list[float]:
    """Each of the three axes' functions summed in file order from 0.0
    (FGAerodynamics::Run)."""
    totals = [0.0, 0.0, 0.0]
    for k in range(3):
        t = 0.0
        for f in axes[k]:
            t += f(v)
        totals[k] = t
    return totals


def _aero_forces_body(frame: str, fn, fcg, v):
    """FGAerodynamics::Run, the switch on forceAxisType: native forces to body
    axes."""
    if frame == "body":
        return tuple(fn), tuple(fcg)
    if frame == "axial-normal":
        return (fn[0] * -1, fn[1], fn[2] * -1), (fcg[0] * -1, fcg[1], fcg[2] * -1)
    if frame == "wind":
        T = tw2b(v["aero/alpha-rad"], v["aero/beta-rad"])
    else:
        T = ts2b(v["aero/alpha-rad"])
    return native_to_body(T, fn), native_to_body(T, fcg)


@shared
def item_loads(is_force, T, mag, d, r):
    """FGForce::GetBodyForces of one external force or moment of magnitude
    `mag` along `d`, acting at r (body, from the CG), T its frame to body:
    (vFb, vM) with vFb = T vFn, vM = vMn + r x vFb."""
    if is_force:
        fb = matvec(T, mag * d[0], mag * d[1], mag * d[2])
        rx = cross(r, fb)
        return fb, (0.0 + rx[0], 0.0 + rx[1], 0.0 + rx[2])
    mn = matvec(T, mag * d[0], mag * d[1], mag * d[2])
    fb = matvec(T, 0.0, 0.0, 0.0)
    rx = cross(r, fb)
    return fb, (mn[0] + rx[0], mn[1] + rx[1], mn[2] + rx[2])


def _external(items, v):
    """FGExternalReactions::Run: the sum of FGExternalForce::GetBodyForces
    and GetMoments."""
    F = [0.0, 0.0, 0.0]
    M = [0.0, 0.0, 0.0]
    T_wind = None
    for item in items:
        mag = item.magnitude(v)
        if item.frame == "wind":
            if T_wind is None:
                T_wind = tw2b(v["aero/alpha-rad"], v["aero/beta-rad"])
            T = T_wind
        else:
            T = IDENTITY
        fb, m = item_loads(item.kind == "force", T, mag, item.direction, item.r_body_ft)
        for k in range(3):
            F[k] += fb[k]
            M[k] += m[k]
    return tuple(F), tuple(M)


