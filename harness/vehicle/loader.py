"""One JSBSim aircraft file for every engine.

`load_vehicle(root, name)` reads `root/aircraft/<name>/<name>.xml`, the very
file JSBSim loads, and returns an immutable `Vehicle`: mass, CG and inertia
(with point masses), the reference geometry, and the aerodynamic and external
forces and moments compiled once into Python closures.
`Vehicle.forces_moments(props)` evaluates them from the values of the input
properties the engine supplies (a dict of JSBSim property name -> float).

Every rule below is JSBSim 1.3.3's, read from its source (file and function
cited at each place) and held against the jsbsim wheel by
tests/test_vehicle_against_jsbsim.py.  Anything this reader does not reproduce exactly --
an unknown element, attribute, operator, axis, frame or unit, a property no
one supplies, a reference JSBSim would resolve to the previous frame's value
-- raises `VehicleError` naming the file, the element and its line: never a
silent zero.  The XML is parsed without any DTD: a DOCTYPE (and so every
entity declaration, internal or external) is refused before it is read.

Frames: structural (inches, x aft, y right, z up) for locations; body
(x forward, y right, z down; ft, lbf, ft lbf) for forces and moments, the
moment taken about the CG.  Units inside are ft, slug, s, rad, lbf.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from types import MappingProxyType
from typing import Iterable

import numpy as np

from harness.case import Case, CaseError, empty_weight_lbs
from harness.models.units import DEG_PER_RAD
from harness.vehicle.frames import structural_to_body_ft
from harness.vehicle.functions import Compiler, DERIVED, ENGINE_PROPERTIES, FORBIDDEN_PREFIXES, as_closure, input_node
from harness.vehicle.mass import mass_properties, read_mass_balance
from harness.vehicle.model import ExternalItem, FORCE_AXES, MOMENT_AXES, MOMENT_FRAMES, Plan, Vehicle, frozen, named_top
from harness.vehicle.xml import El, Reader, VehicleError, parse_xml


# --------------------------------------------------------------------------
# Metrics, FGAircraft::Load


def _read_metrics(r: Reader, el: El, declare):
    r.attrs(el, ("name",))
    r.children(el, ("wingarea", "wingspan", "chord", "wing_incidence", "htailarea", "htailarm",
                    "vtailarea", "vtailarm", "location", "property", "description"))
    r.no_text(el)
    declare(el)
    spec = {"wingarea": "FT2", "wingspan": "FT", "chord": "FT", "wing_incidence": "RAD",
            "htailarea": "FT2", "htailarm": "FT", "vtailarea": "FT2", "vtailarm": "FT"}
    required = ("wingarea", "wingspan", "chord")
    q = {}
    for key, unit in spec.items():
        item = r.once(el, key, required=key in required)
        q[key] = r.quantity(item, unit) if item is not None else 0.0
    points = {}
    for loc in (c for c in el.children if c.tag == "location"):
        name = loc.attrib.get("name")
        if name not in ("AERORP", "EYEPOINT", "VRP"):
            r.fail(loc, f"location name {name!r} not known in <metrics> (AERORP, EYEPOINT, VRP)")
        if name in points:
            r.fail(loc, f"{name} given twice; JSBSim keeps the last")
        points[name] = r.triplet(loc, "IN", extra_attrs=("name",))
    if "AERORP" not in points:
        r.fail(el, "<location name=\"AERORP\"> is missing (required)")
    for name in ("EYEPOINT", "VRP"):
        points.setdefault(name, (0.0, 0.0, 0.0))
    S, b, c = q["wingarea"], q["wingspan"], q["chord"]
    lbarh = lbarv = vbarh = vbarv = 0.0
    if c != 0.0:
        lbarh = q["htailarm"] / c
        lbarv = q["vtailarm"] / c
        if S != 0.0:
            vbarh = q["htailarm"] * q["htailarea"] / (c * S)
            vbarv = q["vtailarm"] * q["vtailarea"] / (b * S)
    props = {
        "metrics/Sw-sqft": S, "metrics/bw-ft": b, "metrics/cbarw-ft": c,
        "metrics/iw-rad": q["wing_incidence"], "metrics/iw-deg": q["wing_incidence"] * DEG_PER_RAD,
        "metrics/Sh-sqft": q["htailarea"], "metrics/lh-ft": q["htailarm"],
        "metrics/Sv-sqft": q["vtailarea"], "metrics/lv-ft": q["vtailarm"],
        "metrics/lh-norm": lbarh, "metrics/lv-norm": lbarv,
        "metrics/vbarh-norm": vbarh, "metrics/vbarv-norm": vbarv,
    }
    for key, name in (("AERORP", "aero-rp"), ("EYEPOINT", "eyepoint"), ("VRP", "visualrefpoint")):
        for axis, value in zip("xyz", points[key]):
            props[f"metrics/{name}-{axis}-in"] = value
    return props, points["AERORP"]


# --------------------------------------------------------------------------
# Loading


_ROOT_CHILDREN = ("fileheader", "metrics", "mass_balance", "ground_reactions", "propulsion",
                  "aerodynamics", "external_reactions")
_NOT_MODELLED = {
    "system": "flight control systems", "autopilot": "flight control systems",
    "flight_control": "flight control systems", "buoyant_forces": "buoyant forces",
    "planet": "a planet of the vehicle file (the case gives the planet)", "child": "child FDMs",
    "input": "JSBSim input sockets", "output": "JSBSim output directives",
}


def _declarations(r: Reader, declared: dict, where: dict):
    """FGPropertyReader::Load: <property value="...">name</property> creates
    the property with that value (0 without one)."""

    def declare(section: El):
        for el in (c for c in section.children if c.tag == "property"):
            r.attrs(el, ("value", "persistent"))
            name = r.prop_name(el, r.leaf_text(el))
            value = 0.0
            if "value" in el.attrib:
                value = r.number_text(el, el.attrib["value"], "value attribute")
            if name in declared:
                r.fail(el, f"property {name!r} declared twice (first at line {where[name]}); JSBSim keeps the first value")
            if name in ENGINE_PROPERTIES or name in DERIVED or name.startswith(("metrics/", "inertia/")) or name.startswith(FORBIDDEN_PREFIXES):
                r.fail(el, f"property {name!r} is one of JSBSim's own; JSBSim would not take this value")
            declared[name] = value
            where[name] = el.line
    return declare


def _model_functions(r: Reader, section: El):
    """FGModelFunctions::PreLoad/PostLoad: the <function> children of a model
    section, split into pre (type absent or "pre") and post functions."""
    pre, post = [], []
    for el in (c for c in section.children if c.tag == "function"):
        kind = el.attrib.get("type", "pre")
        if kind == "pre":
            pre.append(el)
        elif kind == "post":
            post.append(el)
        else:
            r.fail(el, f"function type {kind!r} not supported (pre, post)")
    return pre, post


def _read_axes(r: Reader, aero: El):
    """The <axis> elements: force axis system, moment axis system, and the
    functions of each of the six axes (FGAerodynamics::Load: a later <axis>
    of the same index replaces an earlier one; refused here)."""
    force_frame = moment_frame = None
    slots: dict[int, El] = {}
    funcs = {k: [] for k in range(6)}
    funcs_cg = {k: [] for k in range(3)}
    side_axes = []
    for ax in (c for c in aero.children if c.tag == "axis"):
        r.attrs(ax, ("name", "frame"))
        r.children(ax, ("function", "description"))
        r.no_text(ax)
        name, frame = ax.attrib.get("name"), ax.attrib.get("frame")
        if name in MOMENT_AXES:
            idx = MOMENT_AXES[name]
            if frame not in MOMENT_FRAMES:
                r.fail(ax, f"frame {frame!r} not known for a moment axis (BODY, STABILITY, WIND)")
            system = MOMENT_FRAMES[frame]
            if moment_frame not in (None, system):
                r.fail(ax, f"moment axes in mixed frames ({moment_frame} and {system}); JSBSim warns and uses the first")
            moment_frame = system
        elif name in FORCE_AXES or name == "SIDE":
            if name == "SIDE":
                idx, systems = 1, {None: None}
                side_axes.append(ax)
            else:
                idx, systems = FORCE_AXES[name]
            if frame not in systems:
                known = [k for k in systems if k]
                r.fail(ax, f"frame {frame!r} not supported for axis {name}" + (f" (known: {', '.join(known)})" if known else " (it takes no frame)"))
            system = systems[frame]
            if system is not None:
                if force_frame not in (None, system):
                    r.fail(ax, f"force axes of mixed systems ({force_frame} and {system}); JSBSim warns and uses the first")
                force_frame = system
        else:
            r.fail(ax, f"axis name {name!r} not known (DRAG, SIDE, LIFT, AXIAL, NORMAL, X, Y, Z, ROLL, PITCH, YAW)")
        if idx in slots:
            r.fail(ax, f"axis {name} repeats line {slots[idx].line} (the same JSBSim axis): JSBSim keeps only the last")
        slots[idx] = ax
        for f in (c for c in ax.children if c.tag == "function"):
            at_cg = f.attrib.get("apply_at_cg", "false")
            if at_cg not in ("true", "false"):
                r.fail(f, f"apply_at_cg={at_cg!r}: write \"true\" or \"false\"")
            if at_cg == "true":
                if idx >= 3:
                    r.fail(f, "apply_at_cg on a moment: JSBSim never evaluates it")
                funcs_cg[idx].append(f)
            else:
                funcs[idx].append(f)
    force_frame = force_frame or "wind"  # DetermineAxisSystem's default
    if side_axes and force_frame not in ("wind", "axial-normal"):
        r.fail(side_axes[0], f"SIDE with {force_frame} axes: JSBSim would put it on the body Y axis; write Y")
    return force_frame, moment_frame or "body", funcs, funcs_cg


def _read_external(r: Reader, ext: El, mass_cg):
    items = []
    names = {}
    for el in ext.children:
        if el.tag not in ("force", "moment"):
            continue
        kind = el.tag
        r.attrs(el, ("name", "frame"))
        r.children(el, ("function", "location", "direction", "description") if kind == "force" else ("function", "direction", "description"))
        r.no_text(el)
        name = el.attrib.get("name")
        if not name:
            r.fail(el, "a name is required (it names the external_reactions/<name>/... properties)")
        r.prop_name(el, f"external_reactions/{name}")
        if name in names:
            r.fail(el, f"{kind} name {name!r} repeats line {names[name]}")
        names[name] = el.line
        frame = el.attrib.get("frame")
        if frame is None:
            r.fail(el, "frame is missing: JSBSim warns and takes BODY; write frame=\"BODY\" or \"WIND\"")
        if frame in ("LOCAL", "INERTIAL"):
            r.fail(el, f"frame {frame!r} is not supported (it needs the attitude); BODY and WIND are")
        if frame not in ("BODY", "WIND"):
            r.fail(el, f"frame {frame!r} not known: JSBSim warns and takes BODY; write BODY or WIND")
        d_el = r.once(el, "direction", required=True)
        d = r.triplet(d_el, "IN")
        mag = math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
        if mag == 0.0:
            r.fail(d_el, "direction is the zero vector (the force would be zero)")
        inv = 1.0 / mag  # FGColumnVector3::Normalize
        d = (d[0] * inv, d[1] * inv, d[2] * inv)
        if kind == "force":
            loc = r.triplet(r.once(el, "location", required=True), "IN")
        else:
            loc = (0.0, 0.0, 0.0)  # vActingXYZn of a pure moment
        items.append((kind, name, frame.lower(), el, d, structural_to_body_ft(loc, mass_cg)))
    return items


def _read_document(root: Path, name: str):
    """The file's path, its reader, its root element and its sections
    (FGFDMExec::LoadModel: which sections JSBSim needs, which the harness
    models)."""
    root = Path(root)
    if not re.fullmatch(r"[A-Za-z0-9_][A-Za-z0-9_.-]*", name) or name in (".", ".."):
        raise VehicleError(root / "aircraft", f"{name!r} is not the name of a folder directly under aircraft/")
    path = root / "aircraft" / name / f"{name}.xml"
    r = Reader(path)
    doc = parse_xml(path)
    if doc.tag != "fdm_config":
        r.fail(doc, "the root element must be <fdm_config>")
    r.attrs(doc, ("name", "version", "release", "xmlns:xsi", "xsi:noNamespaceSchemaLocation"))
    if doc.attrib.get("version") != "2.0":
        r.fail(doc, f"version {doc.attrib.get('version')!r}: JSBSim 1.3 needs version=\"2.0\"")
    r.no_text(doc)
    for child in doc.children:
        if child.tag in _NOT_MODELLED:
            r.fail(child, f"{_NOT_MODELLED[child.tag]} are not modelled by the harness")
        if child.tag not in _ROOT_CHILDREN:
            r.fail(child, f"element not known in <fdm_config> (known: {', '.join(_ROOT_CHILDREN)})")
    # JSBSim refuses to load without metrics, mass_balance or ground_reactions,
    # and without aerodynamics loads but throws on the first run ("A proper
    # axis type has NOT been selected"): all four are required.
    required = ("metrics", "mass_balance", "ground_reactions", "aerodynamics")
    sections = {tag: r.once(doc, tag, required=tag in required) for tag in _ROOT_CHILDREN}
    for tag, section in sections.items():
        if section is not None and "file" in section.attrib:
            r.fail(section, "a section in another file (file=...) is not supported")
    for tag in ("ground_reactions", "propulsion"):
        section = sections[tag]
        if section is not None:
            r.attrs(section, ())
            if section.children or section.lines:
                r.fail(section, f"<{tag}> must be empty: {'contacts' if tag == 'ground_reactions' else 'engines and tanks'} are not modelled by the harness")
    return path, r, doc, sections


def _inertia_constants(mass, weight, empty_lbs, cg, J) -> dict:
    """The inertia/ properties FGMassBalance binds."""
    return {
        "inertia/mass-slugs": mass, "inertia/weight-lbs": weight, "inertia/empty-weight-lbs": empty_lbs,
        "inertia/cg-x-in": cg[0], "inertia/cg-y-in": cg[1], "inertia/cg-z-in": cg[2],
        "inertia/ixx-slugs_ft2": J[0], "inertia/iyy-slugs_ft2": J[4], "inertia/izz-slugs_ft2": J[8],
        # FGMassBalance::GetIxy, GetIxz, GetIyz: -J(1,2), +J(1,3), -J(2,3)
        "inertia/ixy-slugs_ft2": -J[1], "inertia/ixz-slugs_ft2": J[2], "inertia/iyz-slugs_ft2": -J[5],
    }


def _open_models(r: Reader, aero: El | None, ext: El | None, declare) -> None:
    """The model sections in JSBSim's load order (external_reactions before
    aerodynamics): their elements checked, their declarations made."""
    if ext is not None:
        r.attrs(ext, ("name",))
        r.children(ext, ("property", "function", "force", "moment", "description"))
        r.no_text(ext)
        declare(ext)
    if aero is not None:
        r.attrs(aero, ("name",))
        unsupported = {"alphalimits", "hysteresis_limits", "aero_ref_pt_shift_x"}
        for child in aero.children:
            if child.tag in unsupported:
                r.fail(child, "not modelled by the harness")
        r.children(aero, ("property", "function", "axis", "description"))
        r.no_text(aero)
        declare(aero)


class _Order:
    """Every function of the model sections in evaluation order
    (FGAerodynamics::Run, then FGExternalReactions::Run): `items` are
    (kind, element), with the aerodynamic axes and the external items
    they came from."""

    def __init__(self, r: Reader, aero: El | None, ext: El | None, cg):
        self.items: list[tuple[str, El]] = []
        self.force_frame, self.moment_frame = "wind", "body"
        self.funcs, self.funcs_cg = {k: [] for k in range(6)}, {k: [] for k in range(3)}
        if aero is not None:
            aero_pre, aero_post = _model_functions(r, aero)
            self.force_frame, self.moment_frame, self.funcs, self.funcs_cg = _read_axes(r, aero)
            self.items += [("aero-pre", f) for f in aero_pre]
            for k in range(3):
                self.items += [(f"force-{k}", f) for f in self.funcs[k]]
                self.items += [(f"force-cg-{k}", f) for f in self.funcs_cg[k]]
            for k in range(3, 6):
                self.items += [(f"moment-{k}", f) for f in self.funcs[k]]
            self.items += [("aero-post", f) for f in aero_post]
        self.ext_raw = []
        if ext is not None:
            ext_pre, ext_post = _model_functions(r, ext)
            self.ext_raw = _read_external(r, ext, cg)
            self.items += [("ext-pre", f) for f in ext_pre]
            for item in self.ext_raw:
                fel = r.once(item[3], "function")
                self.items.append(("ext-item", fel if fel is not None else item[3]))
            self.items += [("ext-post", f) for f in ext_post]


def _compile(r: Reader, comp: Compiler, order: _Order, supplied) -> dict[str, list]:
    """Two passes over the functions in order: what the file defines, then
    each compiled; the compiled nodes by kind, in order."""
    for i, (kind, el) in enumerate(order.items):
        if el.tag == "function":
            if "name" in el.attrib:
                comp.define(el, el.attrib["name"], "live" if kind == "ext-item" else "cached", i)
            comp.collect_tables(el)
    compiled: dict[int, object] = {}
    for i, (kind, el) in enumerate(order.items):
        comp.current = i
        comp.dep_stack = [-1]
        comp.in_aero_pre = kind == "aero-pre"
        if kind == "ext-item":
            if el.tag == "function":
                name = el.attrib.get("name")
                node = comp.compile_live(name)[0] if name else comp.top_function(el)
            else:  # no <function>: the magnitude is the property external_reactions/<name>/magnitude[-lbsft]
                prop = f"external_reactions/{el.attrib['name']}/magnitude" + ("" if el.tag == "force" else "-lbsft")
                if prop not in supplied:
                    r.fail(el, f"has no <function>: its magnitude is the property {prop!r}, which no one supplies")
                comp.note_input(prop, el)
                node = input_node(prop)
            compiled[i] = as_closure(node)
        else:
            extra = ("apply_at_cg",) if kind.startswith("force") or kind.startswith("moment") else ("type",)
            node = comp.top_function(el, extra_attrs=extra)
            compiled[i] = named_top(node, el.attrib.get("name"))
    by_kind: dict[str, list] = {}
    for i, (kind, _el) in enumerate(order.items):
        by_kind.setdefault(kind, []).append(compiled[i])
    return by_kind


def _plan(order: _Order, by_kind: dict, aero: El | None, declared: dict, readers: dict, aerorp_in, cg) -> Plan:
    """The force plan Vehicle evaluates; `readers` gains the wind and
    stability transforms' angles where they are read."""
    ext_items = tuple(
        ExternalItem(kind, nm, frame, node, d, rb)
        for (kind, nm, frame, _el, d, rb), node in zip(order.ext_raw, by_kind.get("ext-item", []))
    )
    funcs, funcs_cg, force_frame, moment_frame = order.funcs, order.funcs_cg, order.force_frame, order.moment_frame
    has_forces = any(funcs[k] or funcs_cg[k] for k in range(3))
    needs_ab = (has_forces and force_frame in ("wind", "stability")) or (moment_frame != "body" and any(funcs[k] for k in range(3, 6))) \
        or any(item.frame == "wind" for item in ext_items)
    if aero is not None and moment_frame != "body" and not any(funcs[k] for k in range(3, 6)):
        moment_frame = "body"  # no moment functions: nothing to transform
    if needs_ab:  # the wind and stability transforms read the angles
        axes = [c for c in aero.children if c.tag == "axis"] if aero is not None else []
        wind_items = [item[3] for item in order.ext_raw if item[2] == "wind"]
        ab_el = (axes or wind_items)[0]
        for prop in ("aero/alpha-rad", "aero/beta-rad"):
            readers.setdefault(prop, (ab_el.tag, ab_el.line))
    return Plan(
        defaults=MappingProxyType(dict(declared)),
        aero_pre=tuple(by_kind.get("aero-pre", [])),
        force_axes=tuple(tuple(by_kind.get(f"force-{k}", [])) for k in range(3)),
        force_axes_cg=tuple(tuple(by_kind.get(f"force-cg-{k}", [])) for k in range(3)),
        moment_axes=tuple(tuple(by_kind.get(f"moment-{k}", [])) for k in range(3, 6)),
        force_frame=force_frame,
        moment_frame=moment_frame,
        has_forces=has_forces,
        aero_post=tuple(by_kind.get("aero-post", [])),
        ext_pre=tuple(by_kind.get("ext-pre", [])),
        ext_items=ext_items,
        ext_post=tuple(by_kind.get("ext-post", [])),
        rp_body_ft=structural_to_body_ft(aerorp_in, cg),
    )


def physical_problem(mass_slug: float, J) -> str | None:
    """Why a mass and inertia tensor about the CG (slug, slug ft^2, JSBSim's
    row-major J) are no rigid body, or None.  A rigid body has a positive
    mass and a positive-definite inertia tensor whose principal moments
    obey the triangle inequality (I1 + I2 >= I3: each is a sum of two
    non-negative second moments).  Relative slack 1e-9 for round-off."""
    if not mass_slug > 0.0:
        return f"the mass is {mass_slug:.6g} slug: a vehicle needs a positive mass"
    tensor = np.array(J, dtype=float).reshape(3, 3)
    if not np.all(np.isfinite(tensor)):
        return "the inertia tensor is not finite"
    principal = np.linalg.eigvalsh(0.5 * (tensor + tensor.T))
    if not principal[0] > 0.0:
        return f"the inertia tensor is not positive definite (principal moments {', '.join(f'{p:.6g}' for p in principal)} slug ft^2)"
    if principal[0] + principal[1] < principal[2] * (1.0 - 1e-9):
        return (f"the principal moments {', '.join(f'{p:.6g}' for p in principal)} slug ft^2 break the triangle inequality "
                f"({principal[0]:.6g} + {principal[1]:.6g} < {principal[2]:.6g}): no rigid body has them")
    return None


def load_vehicle(root: Path, name: str, extra_properties: Iterable[str] = (), empty_mass_slug: float | None = None) -> Vehicle:
    """Read aircraft/<name>/<name>.xml under `root`.  `extra_properties` are
    the properties the case supplies besides the engines' own
    (ENGINE_PROPERTIES): its open-loop inputs (fcs/..., ...).  A property the
    file reads that is none of these, nor defined or declared by the file,
    nor a metrics/ or inertia/ constant, is an error.  `empty_mass_slug`
    replaces the file's <emptywt> (a case's [vehicle]), as JSBSim's copy of
    the file has it (harness.engines.jsbsim_child.aircraft_root)."""
    path, r, doc, sections = _read_document(root, name)
    declared: dict[str, float] = {}
    declared_where: dict[str, int] = {}
    declare = _declarations(r, declared, declared_where)

    metrics, aerorp_in = _read_metrics(r, sections["metrics"], declare)
    empty_lbs, base_cg, base_J, pms = read_mass_balance(r, sections["mass_balance"], declare)
    if empty_mass_slug is not None:
        empty_lbs = empty_weight_lbs(empty_mass_slug)
    try:
        weight, mass, cg, J = mass_properties(empty_lbs, base_cg, base_J, pms)
    except ValueError:
        r.fail(sections["mass_balance"], "the vehicle weighs nothing")
    problem = physical_problem(mass, J)
    if problem:
        r.fail(sections["mass_balance"], problem)
    constants = {**metrics, **_inertia_constants(mass, weight, empty_lbs, cg, J)}

    aero, ext = sections["aerodynamics"], sections["external_reactions"]
    _open_models(r, aero, ext, declare)
    supplied = frozenset(ENGINE_PROPERTIES) | frozenset(extra_properties)
    comp = Compiler(r, constants, declared, supplied, metrics)
    order = _Order(r, aero, ext, cg)
    by_kind = _compile(r, comp, order, supplied)
    readers = dict(comp.inputs)
    plan = _plan(order, by_kind, aero, declared, readers, aerorp_in, cg)
    # every property the live items define, compiled for loads().values
    # (after the readers are taken: the force plan does not read them)
    for nm in comp.live:
        if nm not in comp.live_compiled:
            comp.current = len(order.items)
            comp.dep_stack = [-1]
            comp.in_aero_pre = False
            comp.compile_live(nm)
    return Vehicle(
        path=path,
        name=doc.attrib.get("name", name),
        mass_slug=mass,
        weight_lbs=weight,
        inertia_slug_ft2=frozen(np.array(J).reshape(3, 3)),
        cg_in=frozen(cg),
        wingarea_ft2=metrics["metrics/Sw-sqft"],
        wingspan_ft=metrics["metrics/bw-ft"],
        chord_ft=metrics["metrics/cbarw-ft"],
        aerorp_in=frozen(aerorp_in),
        constants=MappingProxyType(constants),
        input_properties=tuple(sorted(readers)),
        declared_properties=MappingProxyType(dict(declared)),
        defined_properties=tuple(sorted(comp.cached)) + tuple(sorted(comp.live)),
        plan=plan,
        _readers=MappingProxyType(readers),
        _live=MappingProxyType({nm: comp.live_compiled[nm][0] for nm in comp.live}),
    )


def vehicle_for(case: Case) -> Vehicle:
    """The case's vehicle as the harness reads it, its inputs supplied;
    CaseError for an input the aircraft file reads nowhere (a schedule on
    fcs/no-such flew nothing, silently), and for a file the reader refuses,
    naming the case before the file: the case's [[inputs]] supply its
    properties, so a renamed input is refused in the aircraft file (and in
    `harness check cases/` that line alone did not say which case)."""
    try:
        vehicle = load_vehicle(case.root, case.vehicle, [s.property for s in case.inputs], case.vehicle_overrides.empty_mass_slug)
    except VehicleError as exc:
        raise CaseError(case.path, "case.vehicle", str(exc)) from None
    used = set(vehicle.input_properties) | set(vehicle.declared_properties)
    for i, schedule in enumerate(case.inputs):
        if schedule.property not in used:
            raise CaseError(case.path, f"inputs[{i}].property", f"{schedule.property!r} is read by nothing in "
                            f"aircraft/{case.vehicle}/{case.vehicle}.xml (it reads: {', '.join(sorted(used)) or 'no input'})")
    return vehicle
