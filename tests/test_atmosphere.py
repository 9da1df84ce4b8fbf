"""The US 1976 atmosphere (harness.models.atmosphere) against the jsbsim wheel and
against the standard's published values (NOAA-S/T 76-1562).

Goal (the issue): T, P, rho and a equal to the wheel's to 1e-9 relative from
0 to 280,000 ft, for the same `position/h-sl-ft`.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from harness.models import atmosphere as atm

pytestmark = pytest.mark.kernel  # the pure models against their oracles: no JSBSim, seconds

PROPS = ("atmosphere/T-R", "atmosphere/P-psf", "atmosphere/rho-slugs_ft3", "atmosphere/a-fps")
NAMES = ("T", "P", "rho", "a")

# Agreement with the wheel, relative, each of T, P, rho, a.  Measured: 0 --
# every one of the 736 samples below, and every height from -100,000 ft to
# 10^7 ft tried while writing the replica, is bit-identical to the wheel.
# The bound leaves room for 4 ulp (2.2e-16 each) should a platform's libm
# round pow/exp differently from the one both were measured with; it is still
# tight enough to fail the replica without JSBSim's round-trip base
# temperature (test_round_trip_base_temperature_is_replicated, 3.5e-15).
WHEEL_REL = 1e-15
# The requirement, which the bound above is far inside.
GOAL_REL = 1e-9

LATS_DEG = (0.0, 35.0, -60.0, 80.0)
# Offsets, ft, about the geometric height of each layer boundary.
BOUNDARY_OFFSETS_FT = (-1000.0, -10.0, -0.1, -1e-3, -1e-6, 0.0, 1e-6, 1e-3, 0.1, 10.0, 1000.0)


def _z_of_geopotential_ft(hgp_ft):
    """Geometric height of a geopotential height, US 1976 eq. (18) inverted."""
    r0 = atm.R0_GEOPOTENTIAL_FT
    return hgp_ft * r0 / (r0 - hgp_ft)


def _rel(a, b):
    return abs(a - b) / abs(b)


def _read(point):
    return tuple(point[p] for p in PROPS)


@pytest.fixture(scope="module")
def wheel(jsbsim_point):
    """(lat_deg, h_sl_ft, (T, P, rho, a) of the wheel) on a grid: 101 heights
    evenly from 0 to 280,000 ft and 11 about each layer boundary up to
    84.852 km' (278,385.8 ft'), at four latitudes.  Off the equator h-sl-ft
    is not the geodetic height: the placement is corrected by the offset
    measured at the boundary so the samples straddle it."""
    samples = []
    for k, lat in enumerate(LATS_DEG):
        lon = -20.0 + 37.0 * k
        heights = [float(h) for h in np.linspace(0.0, 280_000.0, 101)]
        for h_break in atm.H_BREAK_FT[:-1]:
            z = _z_of_geopotential_ft(h_break)
            off = jsbsim_point.place(lat, lon, z)["position/h-sl-ft"] - z
            heights += [z + d - off for d in BOUNDARY_OFFSETS_FT if z + d >= 0.0]
        for h in heights:
            p = jsbsim_point.place(lat, lon, h)
            samples.append((lat, p["position/h-sl-ft"], _read(p)))
    return samples


def test_against_the_wheel(wheel):
    assert len(wheel) >= 200
    worst = [0.0] * 4
    for _, h_sl, ref in wheel:
        got = atm.us1976(h_sl)
        for i in range(4):
            worst[i] = max(worst[i], _rel(got[i], ref[i]))
    assert max(worst) <= WHEEL_REL, dict(zip(NAMES, worst))


def test_wheel_samples_straddle_every_boundary(wheel):
    """The dense samples do fall within 1e-3 ft' on both sides of each
    boundary, at every latitude (so both layers' formulas are compared)."""
    r0 = atm.R0_GEOPOTENTIAL_FT
    for lat in LATS_DEG:
        hgp = np.array([h * r0 / (r0 + h) for la, h, _ in wheel if la == lat])
        for h_break in atm.H_BREAK_FT[1:-1]:
            d = hgp - h_break
            assert np.any((d < 0.0) & (d > -1e-3)) and np.any((d >= 0.0) & (d < 1e-3)), (lat, h_break)


def test_array_version_against_the_wheel(wheel):
    h = np.array([s[1] for s in wheel])
    ref = np.array([s[2] for s in wheel]).T
    got = atm.us1976_array(h)
    for i in range(4):
        # Measured: T, a bit-identical; P 2.4e-16, rho 3.7e-16 (numpy's exp/pow, see
        # test_scalar_and_array_versions_agree).
        assert np.max(np.abs(got[i] / ref[i] - 1.0)) <= WHEEL_REL, NAMES[i]


@pytest.mark.parametrize(
    "alt_ft",
    [-100_000.0, -20_000.0, -5_000.0, -1.0, 280_000.0, 300_000.0, 302_892.474, 302_893.0, 400_000.0, 700_000.0, 1e6, 2e6],
)
def test_outside_the_table_as_jsbsim(jsbsim_point, alt_ft):
    """Below 0 ft JSBSim extrapolates the first layer (T rises 3.566 R per
    1000 ft'); above 91 km' (302,892.5 ft) it stays isothermal at 336.5028 R
    with the 84.852 km' layer's exponential continued; from 919,617 ft
    the pressure is floored at 1e-15 Pa.  Measured: bit-identical."""
    p = jsbsim_point.place(0.0, 0.0, alt_ft)
    h_sl = p["position/h-sl-ft"]
    got, ref = atm.us1976(h_sl), _read(p)
    for i in range(4):
        assert _rel(got[i], ref[i]) <= WHEEL_REL, (NAMES[i], got[i], ref[i])
    if alt_ft < 0.0:
        assert got[0] > atm.T_SL_R
    if alt_ft > 302_892.5:
        assert got[0] == 336.5028
    if alt_ft >= 1e6:
        assert got[1] == atm.P_MIN_PSF == ref[1]


def test_below_sea_level_against_the_wheel(jsbsim_point):
    """Below 0 geopotential ft JSBSim extrapolates its first layer
    (FGStandardAtmosphere: the table's lapse rate continued), which the
    wheel grid above never reaches: 1 to 5,000 ft below the geoid at the
    four latitudes, held to the same bound."""
    worst = [0.0] * 4
    for k, lat in enumerate(LATS_DEG):
        for h in (-5000.0, -1234.5, -1.0):
            p = jsbsim_point.place(lat, 13.0 * k, h)
            assert p["position/h-sl-ft"] < 0.0
            got = atm.us1976(p["position/h-sl-ft"])
            for i, ref in enumerate(_read(p)):
                worst[i] = max(worst[i], _rel(got[i], ref))
    assert max(worst) <= WHEEL_REL, dict(zip(NAMES, worst))


def test_sea_level_properties(jsbsim_point):
    p = jsbsim_point.place(0.0, 0.0, 0.0)
    sl = tuple(p[f"atmosphere/{k}"] for k in ("T-sl-R", "P-sl-psf", "rho-sl-slugs_ft3", "a-sl-fps"))
    assert sl == atm.us1976(0.0)
    assert sl[:2] == (atm.T_SL_R, atm.P_SL_PSF)


def test_temperature_at_exact_breakpoints(jsbsim_point):
    """FGAtmosphere.get_temperature(h-sl-ft) of the wheel, without placing the
    vehicle: 200 ulp either side of each boundary, including the heights whose
    geopotential height is exactly a breakpoint (FGTable takes the layer
    below, the replica the layer above: the same bits for this table)."""
    a = jsbsim_point.fdm.get_atmosphere()
    hits = 0
    for h_break in atm.H_BREAK_FT:
        z = _z_of_geopotential_ft(h_break)
        for k in range(-200, 201):
            zk = z + k * math.ulp(z) if z else k * 1e-300
            hits += atm._geopotential_ft(zk) == h_break
            assert atm.us1976(zk)[0] == a.get_temperature(zk), (h_break, k)
    assert hits >= 6
    for b in range(1, len(atm.T_BREAK_R)):
        assert atm.DT_LAYER_R[b - 1] + atm.T_BREAK_R[b - 1] == atm.T_BREAK_R[b]


def test_round_trip_base_temperature_is_replicated(jsbsim_point):
    """JSBSim's GetPressure takes the base temperature of layers 5 and 6 one
    ulp off T_b (GetTemperature(GeometricAltitude(H_b))).  With the table's
    T_b instead, pressure misses the wheel by up to 3.5e-15 (measured at
    259,356 ft'): more than WHEEL_REL."""
    assert atm.TMB_LAYER_R[5] == 487.16999999999996 and atm.TMB_LAYER_R[6] == 386.37000000000006
    assert all(atm.TMB_LAYER_R[b] == atm.T_BREAK_R[b] for b in (0, 1, 2, 3, 4, 7))
    worst_naive = 0.0
    for hgp in np.linspace(168_000.0, 278_000.0, 60):
        z = _z_of_geopotential_ft(hgp)
        p = jsbsim_point.place(0.0, 0.0, z)
        h_sl = p["position/h-sl-ft"]
        hgp_sl = atm._geopotential_ft(h_sl)
        b = 5 if hgp_sl < atm.H_BREAK_FT[6] else 6
        t_b, lapse = atm.T_BREAK_R[b], atm.LAPSE_LAYER_R_FT[b]
        naive = atm.P_BREAK_PSF[b] * math.pow(
            t_b / (t_b + lapse * (hgp_sl - atm.H_BREAK_FT[b])), atm.G0_FT_S2 / (atm.R_AIR_FT2_S2_R * lapse)
        )
        ref = p["atmosphere/P-psf"]
        assert _rel(atm.us1976(h_sl)[1], ref) <= WHEEL_REL
        worst_naive = max(worst_naive, _rel(naive, ref))
    assert worst_naive > WHEEL_REL


def test_driven_by_h_sl_not_geodetic_height(jsbsim_point):
    """At 35 deg and 30,000 ft geodetic, h-sl-ft is 30,000.149 ft (the radial
    height exceeds the normal one by 0.149 ft); the atmosphere at the
    geodetic height has a density 5.5e-6 off the wheel's (measured), over
    5000 times the issue's 1e-9 and 5e9 times the agreement bound."""
    p = jsbsim_point.place(35.0, 0.0, 30_000.0)
    h_sl, h_gd = p["position/h-sl-ft"], p["position/geod-alt-ft"]
    rho = p["atmosphere/rho-slugs_ft3"]
    assert _rel(atm.us1976(h_sl)[2], rho) <= WHEEL_REL
    assert h_sl - h_gd > 0.1
    assert _rel(atm.us1976(h_gd)[2], rho) > 1000 * GOAL_REL


def test_scalar_and_array_versions_agree():
    """On 2e5 heights from -5,000 ft to 1.2e6 ft and 401 ulp around each
    breakpoint.  Measured: T and a bit-identical; P and rho 4.4e-16
    relative, since numpy's SIMD exp and pow round differently from libm's
    on a few per cent of arguments (1 ulp)."""
    h = np.concatenate(
        [np.linspace(-5_000.0, 1.2e6, 200_001)]
        + [_z_of_geopotential_ft(hb) + np.arange(-200, 201) * math.ulp(_z_of_geopotential_ft(hb) or 1.0) for hb in atm.H_BREAK_FT]
    )
    arr = atm.us1976_array(h)
    sc = np.array([atm.us1976(float(x)) for x in h]).T
    np.testing.assert_array_equal(arr[0], sc[0])
    np.testing.assert_array_equal(arr[3], sc[3])
    for i in (1, 2):
        assert np.max(np.abs(arr[i] / sc[i] - 1.0)) <= 1e-15, NAMES[i]
    # Shapes and 0-d input.
    assert all(x.shape == (2, 3) for x in atm.us1976_array(np.full((2, 3), 1000.0)))
    assert tuple(float(x) for x in atm.us1976_array(1000.0)) == atm.us1976(1000.0)


# ------------------------------------------------- the 1976 standard itself
# Exact conversions: ft = 0.3048 m, lb = 0.45359237 kg, g_n = 9.80665 m/s^2,
# K = R / 1.8.
M_PER_FT = 0.3048
N_PER_LBF = 0.45359237 * 9.80665
PA_PER_PSF = N_PER_LBF / M_PER_FT**2
KG_M3_PER_SLUG_FT3 = (N_PER_LBF / M_PER_FT) / M_PER_FT**3
# The standard's constants (NOAA-S/T 76-1562 Table 2, Table 4).
STD_P0_PA = 101325.0
STD_R_J_KG_K = 8.31432e3 / 28.9644  # R* / M0
STD_R0_M = 6356766.0

# Published values at the layer bases, geopotential km' (T K, P Pa, rho
# kg/m^3, a m/s), as printed (5 significant digits, a to 0.01 m/s); 86 km
# geometric is 84.852 km'.  The base temperatures are defining values.
STD_TABLE = (
    (0.0, 288.15, 101325.0, 1.2250, 340.29),
    (11.0, 216.65, 22632.0, 0.36392, 295.07),
    (20.0, 216.65, 5474.9, 0.088035, 295.07),
    (32.0, 228.65, 868.02, 0.013225, 303.13),
    (47.0, 270.65, 110.91, 0.0014275, 329.80),
    (51.0, 270.65, 66.939, 0.00086160, 329.80),
    (71.0, 214.65, 3.9564, 0.000064211, 293.70),
)


def _half_unit(x):
    """Half a unit of the 5th significant digit of a printed value."""
    return 0.5 * 10.0 ** (math.floor(math.log10(abs(x))) - 4)


def _std_pressure_pa(hgp_m):
    """The standard's pressure, its eqs. (33a), (33b) with its own constants
    (Table 4 layers), to check the transcription of STD_TABLE."""
    g0 = 9.80665
    h_b = (0.0, 11e3, 20e3, 32e3, 47e3, 51e3, 71e3, 84852.0)
    lapse = (-6.5e-3, 0.0, 1e-3, 2.8e-3, 0.0, -2.8e-3, -2e-3)
    t, p = 288.15, STD_P0_PA
    for b in range(7):
        dh = min(hgp_m, h_b[b + 1]) - h_b[b]
        if lapse[b] == 0.0:
            p *= math.exp(-g0 * dh / (STD_R_J_KG_K * t))
        else:
            p *= (t / (t + lapse[b] * dh)) ** (g0 / (STD_R_J_KG_K * lapse[b]))
        t += lapse[b] * dh
        if hgp_m <= h_b[b + 1]:
            return p
    return p


def _constant_offsets():
    """JSBSim's sea-level pressure and gas constant relative to the standard's."""
    d_p0 = atm.P_SL_PSF * PA_PER_PSF / STD_P0_PA - 1.0
    d_r = atm.R_AIR_FT2_S2_R * M_PER_FT**2 * 1.8 / STD_R_J_KG_K - 1.0  # ft^2/(s^2 R) -> J/(kg K)
    return d_p0, d_r


def test_table_transcription_obeys_the_standards_equations():
    for hgp_km, t_k, p_pa, rho, a in STD_TABLE:
        p = _std_pressure_pa(hgp_km * 1e3)
        assert abs(p - p_pa) <= _half_unit(p_pa) + 1e-9 * p_pa
        assert abs(p / (STD_R_J_KG_K * t_k) - rho) <= _half_unit(rho)
        assert abs(math.sqrt(1.4 * STD_R_J_KG_K * t_k) - a) <= 0.005


def test_against_the_standards_tables():
    """JSBSim's constants differ slightly from the standard's: sea-level
    pressure (dP0 = +5.4e-6) and molecular weight 28.9645 for 28.9644
    (dR = -3.45e-6).  To first order P_jsb / P_std = 1 + dP0 - dR ln(P/P0)
    (-3.0e-5 at 71 km'), rho_jsb / rho_std = that - dR, a_jsb / a_std =
    1 + dR / 2.  The JSBSim values, with these predicted offsets removed,
    must meet the table to half its last printed digit; a 1e-7 relative
    slack covers the second-order terms (~1e-9) and the 1e-4 ft rounding of
    the breakpoints (< 3e-9 in P).  Measured: within 0.98 of a half unit
    (rho at 51 km', where the standard's own 8.616049e-4 lies at the rounding
    edge of the printed 8.6160e-4); raw, before the offsets are removed, P
    is off by up to -5.1e-5 (47 km'), rho -2.6e-5 (71 km'), a 1.4e-5."""
    d_p0, d_r = _constant_offsets()
    assert 5.3e-6 < d_p0 < 5.5e-6 and -3.5e-6 < d_r < -3.4e-6
    for hgp_km, t_k, p_pa, rho, a in STD_TABLE:
        z_ft = STD_R0_M * hgp_km * 1e3 / (STD_R0_M - hgp_km * 1e3) / M_PER_FT
        t_r, p_psf, rho_sl, a_fps = atm.us1976(z_ft)
        d_p = d_p0 - d_r * math.log(p_pa / STD_P0_PA)
        assert abs(t_r / 1.8 - t_k) <= 1e-6  # defining values; breakpoints to 1e-4 ft
        assert abs(p_psf * PA_PER_PSF / (1.0 + d_p) - p_pa) <= _half_unit(p_pa) + 1e-7 * p_pa, hgp_km
        assert abs(rho_sl * KG_M3_PER_SLUG_FT3 / (1.0 + d_p - d_r) - rho) <= _half_unit(rho) + 1e-7 * rho, hgp_km
        assert abs(a_fps * M_PER_FT / (1.0 + 0.5 * d_r) - a) <= 0.005 + 1e-7 * a, hgp_km


def test_86_km_temperature_is_the_molecular_scale_temperature():
    """At 86 km geometric (84.852 km') the standard tabulates the kinetic
    temperature 186.87 K, P = 0.37338 Pa, rho = 6.958e-6 kg/m^3; JSBSim's
    temperature is the molecular-scale T_M,7 = 186.946 K (Table 4), 0.04 %
    warmer, while its pressure and density are still the standard's."""
    z_ft = 86_000.0 / M_PER_FT
    t_r, p_psf, rho_sl, _ = atm.us1976(z_ft)
    assert abs(t_r / 1.8 - 186.946) < 1e-3
    assert abs(t_r / 1.8 - 186.87) > 0.07
    d_p0, d_r = _constant_offsets()
    d_p = d_p0 - d_r * math.log(0.37338 / STD_P0_PA)
    assert abs(p_psf * PA_PER_PSF / (1.0 + d_p) - 0.37338) <= _half_unit(0.37338) + 1e-7
    assert abs(rho_sl * KG_M3_PER_SLUG_FT3 / (1.0 + d_p - d_r) - 6.958e-6) <= 0.0005e-6
