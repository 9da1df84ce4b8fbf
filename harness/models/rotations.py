"""Direction cosine matrices, quaternions, Euler angles and frame transforms.

Conventions (NASA/TP-2016-218956 section 6, Stevens & Lewis, JSBSim):
* `T_a2b` maps components in frame a to components in frame b: v_b = T_a2b @ v_a.
* Quaternions are scalar first, [e0, e1, e2, e3], and `q_a2b` is the
  attitude of frame b relative to frame a, so that dcm_from_quat(q_a2b) = T_a2b
  (TP eq. (60)).
* Euler angles are the 3-2-1 (psi, theta, phi) sequence from the reference
  frame to the body frame (TP eq. (58)).
Every function takes scalars or arrays and broadcasts over leading axes,
but the `shared` scalar forms, which take and give tuples of floats.
"""

from __future__ import annotations

import math

import numpy as np

from harness.jit import shared

# TP eq. (67)-(72): below this value of (D11^2 + D12^2) = cos^2(theta) the
# pitch is taken as exactly +-90 deg.
GIMBAL_LOCK_COS2 = 1.0e-14


def _matrix(rows):
    """Stack nested lists of broadcastable arrays into (..., 3, 3).  Nine
    scalars are one matrix, built at once: the reference engine's
    right-hand side makes three a call, and the broadcasting path cost it
    40 % of its time (the values are placed, not computed: the same bits)."""
    try:
        one = np.array(rows, dtype=float)
    except ValueError:  # arrays of several shapes: broadcast below
        one = None
    if one is not None and one.shape == (3, 3):
        return one
    rows = [[np.asarray(e, dtype=float) for e in row] for row in rows]
    shape = np.broadcast_shapes(*(e.shape for row in rows for e in row))
    return np.stack([np.stack([np.broadcast_to(e, shape) for e in row], axis=-1) for row in rows], axis=-2)


def wrap_deg(angle_deg):
    """Into (-180, 180] deg (the NESC / S-119 range of yaw and roll)."""
    return 180.0 - (180.0 - np.asarray(angle_deg, dtype=float)) % 360.0


def rot_x(angle_rad):
    """Frame rotation about x by angle (the phi factor of TP eq. (58))."""
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    return _matrix([[1, 0, 0], [0, c, s], [0, -s, c]])


def rot_y(angle_rad):
    """Frame rotation about y by angle (the theta factor of TP eq. (58), and
    the factors of eq. (102))."""
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    return _matrix([[c, 0, -s], [0, 1, 0], [s, 0, c]])


def rot_z(angle_rad):
    """Frame rotation about z by angle (the psi factor of TP eq. (58); also
    eq. (30) and JSBSim's ECI->ECEF Rz(epa))."""
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    return _matrix([[c, s, 0], [-s, c, 0], [0, 0, 1]])


def dcm_from_euler(phi_rad, theta_rad, psi_rad):
    """[D] from 3-2-1 Euler angles, reference -> body.  TP eq. (59)."""
    cf, sf = np.cos(phi_rad), np.sin(phi_rad)
    ct, st = np.cos(theta_rad), np.sin(theta_rad)
    cp, sp = np.cos(psi_rad), np.sin(psi_rad)
    return _matrix(
        [
            [cp * ct, sp * ct, -st],
            [cp * st * sf - sp * cf, sp * st * sf + cp * cf, ct * sf],
            [cp * st * cf + sp * sf, sp * st * cf - cp * sf, ct * cf],
        ]
    )


def dcm_from_quat(q):
    """[D] from the scalar-first quaternion e.  TP eq. (60)."""
    q = np.asarray(q, dtype=float)
    e0, e1, e2, e3 = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return _matrix(
        [
            [e0**2 + e1**2 - e2**2 - e3**2, 2 * (e1 * e2 + e0 * e3), 2 * (e1 * e3 - e0 * e2)],
            [2 * (e1 * e2 - e0 * e3), e0**2 - e1**2 + e2**2 - e3**2, 2 * (e2 * e3 + e0 * e1)],
            [2 * (e1 * e3 + e0 * e2), 2 * (e2 * e3 - e0 * e1), e0**2 - e1**2 - e2**2 + e3**2],
        ]
    )


@shared
def dcm_from_quat_scalar(e0, e1, e2, e3):
    """`dcm_from_quat` of one quaternion's four floats, TP eq. (60), as a
    tuple of rows: the form the compiled kernels inline."""
    return (
        (e0 * e0 + e1 * e1 - e2 * e2 - e3 * e3, 2 * (e1 * e2 + e0 * e3), 2 * (e1 * e3 - e0 * e2)),
        (2 * (e1 * e2 - e0 * e3), e0 * e0 - e1 * e1 + e2 * e2 - e3 * e3, 2 * (e2 * e3 + e0 * e1)),
        (2 * (e1 * e3 + e0 * e2), 2 * (e2 * e3 - e0 * e1), e0 * e0 - e1 * e1 - e2 * e2 + e3 * e3),
    )


@shared
def mat_vec(T, v):
    """T v, T a tuple of rows (each row summed left to right)."""
    return (T[0][0] * v[0] + T[0][1] * v[1] + T[0][2] * v[2], T[1][0] * v[0] + T[1][1] * v[1] + T[1][2] * v[2],
            T[2][0] * v[0] + T[2][1] * v[1] + T[2][2] * v[2])


@shared
def rot_z_scalar(angle_rad):
    """`rot_z` as a tuple of rows, from math's cos and sin: ECI -> ECEF by
    the Earth's rotation angle, JSBSim's Rz(epa)."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return ((c, s, 0.0), (-s, c, 0.0), (0.0, 0.0, 1.0))


@shared
def local_level_scalar(lat_rad, lon_rad):
    """ECEF -> north-east-down at a latitude and longitude, TP eq. (103), as
    a tuple of rows: geocentric, the lv-frame; geodetic, NED (`T_ecef2lv`,
    `T_ecef2ned`)."""
    sl, cl = math.sin(lat_rad), math.cos(lat_rad)
    so, co = math.sin(lon_rad), math.cos(lon_rad)
    return ((-sl * co, -sl * so, cl), (-so, co, 0.0), (-cl * co, -cl * so, -sl))


@shared
def mat_t_vec(T, v):
    """T^T v, T a tuple of rows: for a rotation, the inverse transform."""
    return (T[0][0] * v[0] + T[1][0] * v[1] + T[2][0] * v[2], T[0][1] * v[0] + T[1][1] * v[1] + T[2][1] * v[2],
            T[0][2] * v[0] + T[1][2] * v[1] + T[2][2] * v[2])


def quat_from_euler(phi_rad, theta_rad, psi_rad):
    """Quaternion of 3-2-1 Euler angles.  TP eq. (63)."""
    cf, sf = np.cos(0.5 * np.asarray(phi_rad)), np.sin(0.5 * np.asarray(phi_rad))
    ct, st = np.cos(0.5 * np.asarray(theta_rad)), np.sin(0.5 * np.asarray(theta_rad))
    cp, sp = np.cos(0.5 * np.asarray(psi_rad)), np.sin(0.5 * np.asarray(psi_rad))
    return np.stack(
        np.broadcast_arrays(
            cp * ct * cf + sp * st * sf,
            cp * ct * sf - sp * st * cf,
            cp * st * cf + sp * ct * sf,
            -cp * st * sf + sp * ct * cf,
        ),
        axis=-1,
    )


def quat_rates(q, w_rad_s):
    """Quaternion derivative from the body angular rate relative to the
    reference frame, in body axes (p, q, r).  TP eq. (64)."""
    q = np.asarray(q, dtype=float)
    w = np.asarray(w_rad_s, dtype=float)
    e0, e1, e2, e3 = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    p, qq, r = w[..., 0], w[..., 1], w[..., 2]
    return 0.5 * np.stack(
        [
            -e1 * p - e2 * qq - e3 * r,
            e0 * p - e3 * qq + e2 * r,
            e3 * p + e0 * qq - e1 * r,
            -e2 * p + e1 * qq + e0 * r,
        ],
        axis=-1,
    )


def euler_from_quat(q):
    """(phi, theta, psi) rad from a quaternion, TP eqs. (65)-(72): the
    atan2 forms (67)-(69), and at theta = +-90 deg (cos^2 theta below
    1e-14) psi = 0 and phi from eq. (72).  psi is returned in (-pi, pi].

    TP typo: eqs. (70)-(71) hold for theta = +90 deg only.  At theta = -90 deg
    eq. (59) gives D21 = -sin(phi + psi), D22 = +cos(phi + psi), so with
    psi = 0, phi = atan2(-D21, D22): only the first argument of eq. (72)
    changes sign, not both as the TP's note says (its rule returns phi + pi;
    tests/test_rotations.py pins this)."""
    q = np.asarray(q, dtype=float)
    e0, e1, e2, e3 = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    d11 = e0**2 + e1**2 - e2**2 - e3**2
    d12 = 2 * (e1 * e2 + e0 * e3)
    d13 = 2 * (e1 * e3 - e0 * e2)
    cos2 = d11**2 + d12**2
    theta = np.arctan2(-d13, np.sqrt(cos2))  # eq. (67)
    phi = np.arctan2(2 * (e0 * e1 + e2 * e3), e0**2 - e1**2 - e2**2 + e3**2)  # eq. (68)
    psi = np.arctan2(d12, d11)  # eq. (69)
    locked = cos2 <= GIMBAL_LOCK_COS2
    if np.any(locked):
        sign = np.where(-d13 > 0, 1.0, -1.0)  # sign of sin(theta)
        phi_locked = np.arctan2(sign * 2 * (e1 * e2 - e0 * e3), e0**2 - e1**2 + e2**2 - e3**2)  # eq. (72), corrected
        theta = np.where(locked, sign * (np.pi / 2), theta)
        phi = np.where(locked, phi_locked, phi)
        psi = np.where(locked, 0.0, psi)
    return phi, theta, psi


@shared
def euler_from_quat_scalar(e0, e1, e2, e3):
    """`euler_from_quat` of one quaternion's four floats, the same
    operations in the same order: the form the compiled kernels inline."""
    d11 = e0 * e0 + e1 * e1 - e2 * e2 - e3 * e3
    d12 = 2 * (e1 * e2 + e0 * e3)
    d13 = 2 * (e1 * e3 - e0 * e2)
    cos2 = d11 * d11 + d12 * d12
    if cos2 <= GIMBAL_LOCK_COS2:  # eqs. (70)-(72), corrected as above
        sign = 1.0 if -d13 > 0 else -1.0
        return math.atan2(sign * 2 * (e1 * e2 - e0 * e3), e0 * e0 - e1 * e1 + e2 * e2 - e3 * e3), sign * (math.pi / 2), 0.0
    # eqs. (68), (67), (69)
    return math.atan2(2 * (e0 * e1 + e2 * e3), e0 * e0 - e1 * e1 - e2 * e2 + e3 * e3), math.atan2(-d13, math.sqrt(cos2)), math.atan2(d12, d11)


def quat_from_dcm(T):
    """Scalar-first quaternion with dcm_from_quat(q) == T, e0 >= 0.

    Shepperd's method (J. Guidance Control 1(3), 1978): take the square root
    of the largest of 4 e_i^2 (from the trace and the diagonal of eq. (60)),
    so no division by a small number."""
    T = np.asarray(T, dtype=float)
    t11, t22, t33 = T[..., 0, 0], T[..., 1, 1], T[..., 2, 2]
    # 4 e_i^2 from the diagonal of eq. (60) with e0^2 + ... + e3^2 = 1.
    four_sq = np.stack([1 + t11 + t22 + t33, 1 + t11 - t22 - t33, 1 - t11 + t22 - t33, 1 - t11 - t22 + t33], axis=-1)
    best = np.argmax(four_sq, axis=-1)
    # Off-diagonal sums and differences of eq. (60): 4 e_i e_j.
    d23 = T[..., 1, 2] - T[..., 2, 1]  # 4 e0 e1
    d31 = T[..., 2, 0] - T[..., 0, 2]  # 4 e0 e2
    d12 = T[..., 0, 1] - T[..., 1, 0]  # 4 e0 e3
    s12 = T[..., 0, 1] + T[..., 1, 0]  # 4 e1 e2
    s13 = T[..., 0, 2] + T[..., 2, 0]  # 4 e1 e3
    s23 = T[..., 1, 2] + T[..., 2, 1]  # 4 e2 e3
    candidates = np.stack(
        [
            np.stack([four_sq[..., 0], d23, d31, d12], axis=-1),
            np.stack([d23, four_sq[..., 1], s12, s13], axis=-1),
            np.stack([d31, s12, four_sq[..., 2], s23], axis=-1),
            np.stack([d12, s13, s23, four_sq[..., 3]], axis=-1),
        ],
        axis=-2,
    )  # row i = 4 e_i * (e0, e1, e2, e3)
    row = np.take_along_axis(candidates, best[..., None, None], axis=-2)[..., 0, :]
    q = row / np.sqrt(np.take_along_axis(four_sq, best[..., None], axis=-1) * 4.0)
    return np.where(q[..., :1] < 0, -q, q)


def quat_multiply(q1, q2):
    """Hamilton product q1 (x) q2 (TP eq. (61) algebra).  With this package's
    convention q_a2c = q_a2b (x) q_b2c."""
    a = np.asarray(q1, dtype=float)
    b = np.asarray(q2, dtype=float)
    a0, a1, a2, a3 = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    b0, b1, b2, b3 = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return np.stack(
        [
            a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3,
            a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
            a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1,
            a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0,
        ],
        axis=-1,
    )


def quat_conjugate(q):
    """q_b2a from q_a2b."""
    q = np.asarray(q, dtype=float)
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def attitude_error_rad(q_a, q_b):
    """Angle of the rotation between two attitudes of one frame, rad, in
    [0, pi].  Sign-invariant (q and -q are one attitude) and accurate for
    tiny angles: 2 atan2(|vector part|, |scalar part|) of q_a* (x) q_b."""
    d = quat_multiply(quat_conjugate(q_a), q_b)
    return 2.0 * np.arctan2(np.linalg.norm(d[..., 1:], axis=-1), np.abs(d[..., 0]))


def T_eci2ecef(earth_angle_rad):
    """ECI -> ECEF for the Earth rotation angle (JSBSim position/epa-rad;
    Omega t in the TP's i-frame, which coincides with the e-frame at t = 0)."""
    return rot_z(earth_angle_rad)


def _local_level(lat_rad, lon_rad):
    """ECEF -> north-east-down for a latitude and longitude: TP eq. (103)."""
    sl, cl = np.sin(lat_rad), np.cos(lat_rad)
    so, co = np.sin(lon_rad), np.cos(lon_rad)
    return _matrix([[-sl * co, -sl * so, cl], [-so, co, 0], [-cl * co, -cl * so, -sl]])


def T_ecef2lv(lat_gc_rad, lon_rad):
    """ECEF -> the TP's geocentric lv-frame (down along -R).  TP eqs. (102)-(103)."""
    return _local_level(lat_gc_rad, lon_rad)


def T_ecef2ned(lat_gd_rad, lon_rad):
    """ECEF -> geodetic NED (down along the ellipsoid normal; JSBSim's local
    frame).  The same matrix as eq. (103) with the geodetic latitude."""
    return _local_level(lat_gd_rad, lon_rad)


def T_lv2h(psi_h_rad):
    """lv -> h-frame, a rotation by the velocity heading psi_h about down.  TP eq. (30)."""
    return rot_z(psi_h_rad)


def T_ned2lv(lat_gd_rad, lat_gc_rad):
    """Geodetic NED -> geocentric lv at one point: a frame rotation about the
    common east axis by (lat_gd - lat_gc): from eq. (102),
    R_y(-90 deg - lat_gc) R_y(-90 deg - lat_gd)^T = R_y(lat_gd - lat_gc)."""
    return rot_y(np.asarray(lat_gd_rad) - np.asarray(lat_gc_rad))
