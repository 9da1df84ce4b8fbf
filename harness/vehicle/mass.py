"""Mass properties as FGMassBalance forms them (src/models/FGMassBalance.cpp)."""

from __future__ import annotations



from harness.models.units import JSBSIM_LBS_PER_SLUG, JSBSIM_SLUG_PER_LBS
from harness.vehicle.frames import structural_to_body_ft
from harness.vehicle.xml import El, Reader


# --------------------------------------------------------------------------
# Mass properties, FGMassBalance (src/models/FGMassBalance.cpp)


def _inertia_matrix(r: Reader, el: El):
    """ReadInertiaMatrix, row-major: the products as JSBSim places them.  By
    default (negated_crossproduct_inertia absent or not "false") the file's
    ixy, ixz, iyz are the off-diagonal terms of the tensor in the structural
    frame; turned to body axes (x and z reversed) J = [[ixx, -ixy, ixz],
    [-ixy, iyy, -iyz], [ixz, -iyz, izz]].  With "false" they are the
    structural products of inertia: [[ixx, ixy, -ixz], [ixy, iyy, iyz],
    [-ixz, iyz, izz]]."""
    vals = {}
    for key in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz"):
        item = r.once(el, key)
        vals[key] = r.quantity(item, "SLUG*FT2") if item is not None else 0.0
    flag = el.attrib.get("negated_crossproduct_inertia")
    if flag not in (None, "true", "false"):
        r.fail(el, f"negated_crossproduct_inertia={flag!r}: write \"true\" or \"false\" (JSBSim reads anything but \"false\" as true)")
    xx, yy, zz, xy, xz, yz = (vals[k] for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz"))
    if flag == "false":
        return (xx, xy, -xz, xy, yy, yz, -xz, yz, zz)
    return (xx, -xy, xz, -xy, yy, -yz, xz, -yz, zz)


def _pointmass_inertia(mass_slug, r_in, cg_in):
    """FGMassBalance::GetPointmassInertia: m (r.r I - r r^T) about the CG."""
    v = structural_to_body_ft(r_in, cg_in)
    sv = (mass_slug * v[0], mass_slug * v[1], mass_slug * v[2])
    xx, yy, zz = sv[0] * v[0], sv[1] * v[1], sv[2] * v[2]
    xy, xz, yz = -sv[0] * v[1], -sv[0] * v[2], -sv[1] * v[2]
    return (yy + zz, xy, xz, xy, xx + zz, yz, xz, yz, xx + yy)


def _shape_inertia(r: Reader, form: El, weight_lbs: float):
    """PointMass::CalculateShapeInertia: the diagonal of a tube, cylinder,
    sphere or ball of the point mass's weight (radius, length in ft)."""
    r.attrs(form, ("shape",))
    r.children(form, ("radius", "length"))
    r.no_text(form)
    shape = form.attrib.get("shape")
    needs = {"tube": ("radius", "length"), "cylinder": ("radius", "length"), "sphere": ("radius",), "ball": ("radius",)}
    if shape not in needs:
        r.fail(form, f"shape {shape!r} not supported (JSBSim ignores an unknown shape: zero inertia); known: {', '.join(needs)}")
    dims = {}
    for key in ("radius", "length"):
        item = r.once(form, key)
        if item is None and key in needs[shape]:
            r.fail(form, f"<{key}> is missing for shape {shape!r}")
        if item is not None and key not in needs[shape]:
            r.fail(item, f"a {shape} has no {key}")
        dims[key] = r.quantity(item, "FT") if item is not None else 0.0
    R, L, W = dims["radius"], dims["length"], weight_lbs
    if shape == "tube":
        ixx = (W / (JSBSIM_LBS_PER_SLUG)) * R * R
        iyy = (W / (JSBSIM_LBS_PER_SLUG * 12)) * (6 * R * R + L * L)
        izz = iyy
    elif shape == "cylinder":
        ixx = (W / (JSBSIM_LBS_PER_SLUG * 2)) * R * R
        iyy = (W / (JSBSIM_LBS_PER_SLUG * 12)) * (3 * R * R + L * L)
        izz = iyy
    elif shape == "sphere":
        ixx = iyy = izz = (W / (JSBSIM_LBS_PER_SLUG * 3)) * R * R * 2
    else:
        ixx = iyy = izz = (W / (JSBSIM_LBS_PER_SLUG * 5)) * R * R * 2
    return (ixx, 0.0, 0.0, 0.0, iyy, 0.0, 0.0, 0.0, izz)


def _add9(a, b):
    return tuple(x + y for x, y in zip(a, b))


def read_mass_balance(r: Reader, el: El, declare):
    r.attrs(el, ("name", "negated_crossproduct_inertia"))
    r.children(el, ("ixx", "iyy", "izz", "ixy", "ixz", "iyz", "emptywt", "location", "pointmass", "property", "description"))
    r.no_text(el)
    declare(el)
    for key in ("ixx", "iyy", "izz"):
        r.once(el, key, required=True)
    base_J = _inertia_matrix(r, el)
    empty_lbs = r.quantity(r.once(el, "emptywt", required=True), "LBS")
    locs = [c for c in el.children if c.tag == "location"]
    cg = [c for c in locs if c.attrib.get("name") == "CG"]
    for loc in locs:
        if loc.attrib.get("name") != "CG":
            r.fail(loc, "only the CG location belongs in <mass_balance> (name=\"CG\")")
    if not cg:
        r.fail(el, "<location name=\"CG\"> is missing (required)")
    if len(cg) > 1:
        r.fail(cg[1], f"CG location given twice (first at line {cg[0].line}); JSBSim keeps the last")
    base_cg = r.triplet(cg[0], "IN", extra_attrs=("name",))
    pms = []
    names = {}
    for pm in (c for c in el.children if c.tag == "pointmass"):
        r.attrs(pm, ("name", "negated_crossproduct_inertia"))
        r.children(pm, ("weight", "location", "form", "ixx", "iyy", "izz", "ixy", "ixz", "iyz", "description"))
        r.no_text(pm)
        name = pm.attrib.get("name", "")
        if name and name in names:
            r.fail(pm, f"pointmass {name!r} given twice (first at line {names[name]})")
        names[name] = pm.line
        w = r.quantity(r.once(pm, "weight", required=True), "LBS")
        loc_el = r.once(pm, "location", required=True)
        loc = r.triplet(loc_el, "IN", extra_attrs=("name",))
        form = r.once(pm, "form")
        if form is not None:
            moi = [c for c in pm.children if c.tag in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")]
            if moi:
                r.fail(moi[0], "a pointmass with <form> takes its inertia from the shape; JSBSim ignores this")
            own = _shape_inertia(r, form, w)
        else:
            own = _inertia_matrix(r, pm)
        pms.append((w, loc, own))
    return empty_lbs, base_cg, base_J, tuple(pms)


def mass_properties(empty_lbs, base_cg, base_J, pms):
    """FGMassBalance::Run: weight, mass, CG and the inertia about the CG,
    in JSBSim's order of operations (no tanks, gas cells or child FDMs)."""
    pm_weight = 0.0
    for w, _loc, _own in pms:
        pm_weight += w
    weight = empty_lbs + 0.0 + pm_weight + 0.0 * JSBSIM_LBS_PER_SLUG + 0.0
    mass = JSBSIM_SLUG_PER_LBS * weight
    moment = [0.0, 0.0, 0.0]  # GetPointMassMoment
    for w, loc, _own in pms:
        moment = [m + w * x for m, x in zip(moment, loc)]
    total = [empty_lbs * b + m for b, m in zip(base_cg, moment)]
    total = [t + 0.0 + 0.0 for t in total]  # tanks and gas moments
    if weight == 0.0:
        raise ValueError("zero weight")
    inv = 1.0 / weight  # FGColumnVector3::operator/ multiplies by 1/scalar
    cg = tuple(t * inv for t in total)
    J = _add9(base_J, _pointmass_inertia(JSBSIM_SLUG_PER_LBS * empty_lbs, base_cg, cg))
    pmJ = (0.0,) * 9
    for w, loc, own in pms:
        pmJ = _add9(pmJ, _pointmass_inertia(JSBSIM_SLUG_PER_LBS * w, loc, cg))
        pmJ = _add9(pmJ, own)
    J = _add9(_add9(_add9(J, pmJ), (0.0,) * 9), (0.0,) * 9)
    return weight, mass, cg, J


