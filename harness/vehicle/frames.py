"""Vectors and matrices of the vehicle's axis systems, written out in
JSBSim's operation order (FGMatrix33::operator*(FGColumnVector3),
FGColumnVector3::operator*)."""

from __future__ import annotations



from harness.jit import shared
from harness.models.units import FT_PER_IN
from harness.vehicle.cmath import c_cos, c_sin


# --------------------------------------------------------------------------
# Vectors and matrices, written out in JSBSim's operation order
# (FGMatrix33::operator*(FGColumnVector3), FGColumnVector3::operator*).
# `shared`: the compiled vehicle (harness.vehicle.tape) runs the same code.


@shared
def matvec(m, x, y, z):
    """FGMatrix33 * FGColumnVector3: each row summed left to right."""
    return (x * m[0] + y * m[1] + z * m[2],
            x * m[3] + y * m[4] + z * m[5],
            x * m[6] + y * m[7] + z * m[8])


@shared
def matvec_t(m, x, y, z):
    """The transpose of FGMatrix33 times FGColumnVector3: each column summed
    top to bottom (for a rotation, the inverse transform)."""
    return (x * m[0] + y * m[3] + z * m[6],
            x * m[1] + y * m[4] + z * m[7],
            x * m[2] + y * m[5] + z * m[8])


@shared
def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@shared
def wind_to_body(ca, sa, cb, sb):
    """FGAuxiliary::UpdateWindMatrices, row-major, from cos and sin of alpha
    and beta."""
    return (ca * cb, -ca * sb, -sa,
            sb, cb, 0.0,
            sa * cb, -sa * sb, ca)


@shared
def stability_to_body(ca, sa):
    """FGAerodynamics::BuildStabilityTransformMatrices, row-major, from cos
    and sin of alpha."""
    return (ca, 0.0, -sa,
            0.0, 1.0, 0.0,
            sa, 0.0, ca)


def tw2b(alpha, beta):
    return wind_to_body(c_cos(alpha), c_sin(alpha), c_cos(beta), c_sin(beta))


def ts2b(alpha):
    return stability_to_body(c_cos(alpha), c_sin(alpha))


@shared
def native_to_body(T, f):
    """Wind or stability axes hold drag and lift positive aft and up: both
    are negated before the transform, F = T (-D, Y, -L)."""
    return matvec(T, f[0] * -1, f[1], f[2] * -1)


IDENTITY = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)  # FGForce::mT for BODY


def structural_to_body_ft(r_in, cg_in):
    """FGMassBalance::StructuralToBody: relative to the CG, inches to feet,
    x and z reversed."""
    return (FT_PER_IN * (cg_in[0] - r_in[0]), FT_PER_IN * (r_in[1] - cg_in[1]), FT_PER_IN * (cg_in[2] - r_in[2]))


