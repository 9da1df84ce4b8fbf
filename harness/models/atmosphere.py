"""The US 1976 Standard Atmosphere as JSBSim 1.3.3 computes it.

A replica of JSBSim 1.3 FGStandardAtmosphere (src/models/atmosphere/
FGStandardAtmosphere.cpp) on a standard day (no temperature bias or
gradient, dry air), operation for operation, so that for the same height the
harness and the `jsbsim` wheel give the same temperature, pressure, density
and speed of sound.  Against the wheel (tests/test_atmosphere.py) the four
agree bit for bit from -100,000 ft to 10^7 ft.

Input: JSBSim drives its atmosphere with `position/h-sl-ft`
(FGAtmosphere::Run: Calculate(in.altitudeASL)), the height along the radius
above the ellipsoid at the geocentric latitude (harness.models.geodesy.
geocentric_altitude, TP eq. (8)), not the geodetic height along the normal.

The model, in JSBSim's order:

1. Geopotential height (FGStandardAtmosphere::GeopotentialAltitude; US 1976
   eq. (18)):  H = z r0 / (r0 + z), with r0 = 6356766 m.
2. Temperature: linear interpolation in a table of (H, T) breakpoints
   (FGTable::GetValue: Factor = (H - H_b)/(H_b+1 - H_b),
   T = Factor (T_b+1 - T_b) + T_b).  The table holds the standard's
   molecular-scale temperature T_M (US 1976 Table 4) at its geopotential
   breakpoints, with one more row, isothermal, up to 91 km'.
3. Pressure: the standard's hydrostatic solutions on each layer b
   (US 1976 eqs. (33a), (33b)), from the breakpoint pressure P_b:
       L_b != 0:  P = P_b (T_b / (T_b + L_b (H - H_b)))^(g0 / (R L_b))
       L_b == 0:  P = P_b exp(-g0 (H - H_b) / (R T_b)).
   The breakpoint pressures P_b are integrated the same way from the
   sea-level pressure (FGStandardAtmosphere::CalculatePressureBreakpoints).
4. Density rho = P / (R T), speed of sound a = sqrt(gamma R T)
   (FGAtmosphere::Calculate, FGStandardAtmosphere::Calculate).

Where JSBSim differs from the 1976 standard (NOAA-S/T 76-1562):

* Sea-level pressure 2116.228 psf, not 101325 Pa = 2116.2166 psf (+5.4e-6).
* Mean molecular weight of air 28.9645 kg/kmol, not the standard's M0 =
  28.9644: the gas constant R is 3.45e-6 smaller, so pressure drifts from
  the standard's by 3.45e-6 ln(P/P0) (-3.5e-5 at 71 km') and density by a
  further +3.45e-6.
* The breakpoint heights are the standard's km' converted to ft and rounded
  to 1e-4 ft (36089.2388 for 11 km' = 36089.23884 ft), so the lapse rates are
  not exactly the standard's -6.5, +1, +2.8, -2.8, -2 K/km'.
* The temperature is the molecular-scale temperature T_M throughout.  The
  standard's kinetic temperature T = T_M M/M0 departs from it above 80 km
  (by -0.04 % at 86 km); density and speed of sound are still the
  standard's there, since both use T_M.
* Above 86 km (84.852 km', 278,385.8 ft') the standard abandons the
  geopotential layers; JSBSim continues isothermal at 186.946 K = 336.5028 R
  to 91 km' and beyond: the temperature table is clamped at its last row,
  and the pressure search stops at the last but one row, so its exponential
  extends without end (the 91 km' breakpoint pressure is computed but never
  used).
* Below 0 ft (the standard starts at -5 km geometric) the first layer is
  extrapolated: T = 518.67 + H L_0 (the table itself would clamp at 518.67,
  FGStandardAtmosphere::GetTemperature bypasses it) and the same power law.
* Pressure is floored at 1e-15 Pa (FGAtmosphere::ValidatePressure,
  MinPressure), reached at 919,617 ft; density then follows the floor.
  (The temperature floor, ValidateTemperature, is never reached: T >=
  336.5028 R everywhere.)

One peculiarity of JSBSim's pressure is replicated: FGStandardAtmosphere::
GetPressure takes the layer's base temperature not from the table but as
GetTemperature(GeometricAltitude(H_b)), a round trip geopotential ->
geometric -> geopotential followed by a table interpolation.  It returns
T_b exactly except on layers 5 and 6 (51 and 71 km'), where it is one ulp
off (487.16999999999996, 386.37000000000006); the breakpoint pressures, in
contrast, use the table's T_b.  The round-trip value is precomputed here
(`TMB_LAYER_R`), and the difference is visible: without it pressure and
density differ from the wheel by up to 4e-15 (tests/test_atmosphere.py).

Both functions are pure float arithmetic on module-level tuples; `us1976`
is compiled with numba (harness.jit) and serves Python callers and the
compiled AFRC loop alike.
"""

from __future__ import annotations

import math

import numpy as np

from harness.jit import njit
from harness.models.units import M_PER_FT

# ---------------------------------------------------------------- constants
# JSBSim FGJSBBase::kgtoslug.  An approximation of 1/14.5939029 (the exact
# factor is 0.068521766); JSBSim's gas constant is computed through it and its
# rounding reaches the last bit of R (R_AIR_FT2_S2_R below).
JSBSIM_SLUG_PER_KG = 0.06852168

# FGAtmosphere::StdDaySLtemperature, R.  US 1976 T0 = 288.15 K, x 1.8 exactly.
T_SL_R = 518.67
# FGAtmosphere::StdDaySLpressure, psf (the standard's 101325 Pa is 2116.2166).
P_SL_PSF = 2116.228
# FGAtmosphere::SHRatio, ratio of specific heats of air (US 1976 gamma = 1.4).
GAMMA_AIR = 1.4
# FGAtmosphere::Rstar, universal gas constant: 8.31432 J/(mol K) (US 1976 R*),
# converted as JSBSim does: * kgtoslug / KelvinToRankine(fttom * fttom).
_RSTAR_JSBSIM = 8.31432 * JSBSIM_SLUG_PER_KG / ((M_PER_FT * M_PER_FT) * 1.8)
# FGAtmosphere::Mair, mean molecular weight of air, 28.9645 g/mol, in slug/mol.
# (US 1976 M0 = 28.9644 kg/kmol.)
_MAIR_JSBSIM = 28.9645 * JSBSIM_SLUG_PER_KG / 1000.0
# FGAtmosphere::Reng0 = Rstar / Mair, the gas constant of dry air, ft^2/(s^2 R)
# = ft lbf/(slug R): 1716.557158204353.  (8314.32 / (28.9645 * 1.8 * 0.3048^2)
# is one ulp off.)
R_AIR_FT2_S2_R = _RSTAR_JSBSIM / _MAIR_JSBSIM
# FGStandardAtmosphere g0 = 9.80665 / fttom, ft/s^2 (US 1976 g0, eq. (17)).
G0_FT_S2 = 9.80665 / M_PER_FT
# FGStandardAtmosphere EarthRadius = 6356766.0 / fttom, ft: the standard's r0,
# the effective Earth radius of its geopotential height (US 1976 eq. (18)).
R0_GEOPOTENTIAL_FT = 6356766.0 / M_PER_FT
# FGAtmosphere::MinPressure = ConvertToPSF(1e-15, ePascals) = 1e-15 * 0.0208854342.
P_MIN_PSF = 1e-15 * 0.0208854342

# FGStandardAtmosphere StdAtmosTemperatureTable: geopotential height ft' and
# molecular-scale temperature R.  US 1976 Table 4 (km' / 0.3048, rounded to
# 1e-4 ft; K x 1.8), plus an isothermal row at 91 km'.
#                      H (ft')       T (R)          H (km')  z (km)
H_BREAK_FT = (
    0.0,  #                          518.67         0.000    0.000
    36089.2388,  #                   389.97        11.000   11.019
    65616.7979,  #                   389.97        20.000   20.063
    104986.8766,  #                  411.57        32.000   32.162
    154199.4751,  #                  487.17        47.000   47.350
    167322.8346,  #                  487.17        51.000   51.413
    232939.6325,  #                  386.37        71.000   71.802
    278385.8268,  #                  336.5028      84.852   86.000
    298556.4304,  #                  336.5028      91.000   92.322
)
T_BREAK_R = (518.67, 389.97, 389.97, 411.57, 487.17, 487.17, 386.37, 336.5028, 336.5028)
N_LAYER = len(H_BREAK_FT) - 1  # 8 layers; the pressure search stops at the 8th
_LAST = N_LAYER - 1  # index of the last layer the pressure uses (extends up)

# Span and temperature step of each layer, as FGTable::GetValue forms them.
SPAN_LAYER_FT = tuple(H_BREAK_FT[b + 1] - H_BREAK_FT[b] for b in range(N_LAYER))
DT_LAYER_R = tuple(T_BREAK_R[b + 1] - T_BREAK_R[b] for b in range(N_LAYER))
# FGStandardAtmosphere::CalculateLapseRates, R/ft' ("- TemperatureDeltaGradient",
# zero on a standard day, is exact).  Isothermal layers are exactly 0.0.
LAPSE_LAYER_R_FT = tuple(DT_LAYER_R[b] / SPAN_LAYER_FT[b] for b in range(N_LAYER))
# Pressure exponent g0 / (R L_b) of each lapse-rate layer (0.0: isothermal).
_EXP_LAYER = tuple(
    G0_FT_S2 / (R_AIR_FT2_S2_R * lapse) if lapse != 0.0 else 0.0 for lapse in LAPSE_LAYER_R_FT
)


def _geopotential_ft(h_ft: float) -> float:
    """FGStandardAtmosphere::GeopotentialAltitude, ft'.  US 1976 eq. (18)."""
    return (h_ft * R0_GEOPOTENTIAL_FT) / (R0_GEOPOTENTIAL_FT + h_ft)


def _geometric_ft(hgp_ft: float) -> float:
    """FGStandardAtmosphere::GeometricAltitude, ft: the inverse of eq. (18)."""
    return (hgp_ft * R0_GEOPOTENTIAL_FT) / (R0_GEOPOTENTIAL_FT - hgp_ft)


def _table_temperature_r(hgp_ft: float) -> float:
    """FGStandardAtmosphere::GetTemperature of a geopotential height at or
    above 0 ft': FGTable::GetValue, clamped at the top.  Only the layer
    bases come here (TMB_LAYER_R, whose round trips stay >= 0); JSBSim's
    extrapolation below 0 ft' is us1976's own.  (At a breakpoint FGTable
    takes the layer below with Factor 1; for this table that equals the
    layer above with Factor 0, bit for bit.)"""
    if hgp_ft >= H_BREAK_FT[N_LAYER]:
        return T_BREAK_R[N_LAYER]
    b = 0
    while hgp_ft > H_BREAK_FT[b + 1]:
        b += 1
    factor = (hgp_ft - H_BREAK_FT[b]) / SPAN_LAYER_FT[b]
    return factor * DT_LAYER_R[b] + T_BREAK_R[b]


def _breakpoint_pressures_psf() -> tuple[float, ...]:
    """FGStandardAtmosphere::CalculatePressureBreakpoints: P_b at each H_b,
    from P_SL_PSF, with the table's T_b as each layer's base temperature."""
    p = [P_SL_PSF]
    for b in range(N_LAYER):
        t_base = T_BREAK_R[b]
        lapse = LAPSE_LAYER_R_FT[b]
        dh = SPAN_LAYER_FT[b]
        if lapse != 0.0:
            p.append(p[b] * math.pow(t_base / (t_base + lapse * dh), G0_FT_S2 / (R_AIR_FT2_S2_R * lapse)))
        else:
            p.append(p[b] * math.exp(-G0_FT_S2 * dh / (R_AIR_FT2_S2_R * t_base)))
    return tuple(p)


# P_b, psf: 2116.228, 472.680579370611, 114.34488987882239, 18.128746718002446,
# 2.316284279797004, 1.3980196070247553, 0.08262910714930863,
# 0.0077979834732191545 (and 0.0025354 at 91 km', unused).
P_BREAK_PSF = _breakpoint_pressures_psf()
# Base temperature GetPressure uses on each layer: GetTemperature(
# GeometricAltitude(H_b)), the round trip (module docstring).  Equals
# T_BREAK_R[b] except for b = 5, 6 (one ulp).
TMB_LAYER_R = tuple(_table_temperature_r(_geopotential_ft(_geometric_ft(H_BREAK_FT[b]))) for b in range(N_LAYER))
# R T_b of the isothermal layers' exponent, -g0 for its numerator, gamma R.
_R_TMB_LAYER = tuple(R_AIR_FT2_S2_R * t for t in TMB_LAYER_R)
_NEG_G0_FT_S2 = -G0_FT_S2
_GAMMA_R = GAMMA_AIR * R_AIR_FT2_S2_R


@njit
def us1976(h_ft: float) -> tuple[float, float, float, float]:
    """(temperature_R, pressure_psf, density_slug_ft3, speed_of_sound_fps) at
    JSBSim's `position/h-sl-ft` h_ft (the radial height above the ellipsoid).

    JSBSim FGStandardAtmosphere on a standard day (module docstring);
    compiled: floats, math and tuple indexing only."""
    hgp = (h_ft * R0_GEOPOTENTIAL_FT) / (R0_GEOPOTENTIAL_FT + h_ft)  # eq. (18)
    # GetPressure's layer: the last b (<= 7) with H_b <= H.
    b = 0
    while b < _LAST and hgp >= H_BREAK_FT[b + 1]:
        b += 1
    # GetTemperature.  Inside the table H lies in [H_b, H_b+1) (or is above
    # the last row, clamped), the segment FGTable::GetValue interpolates.
    if hgp < 0.0:
        t_r = T_BREAK_R[0] + hgp * LAPSE_LAYER_R_FT[0]
    elif hgp >= H_BREAK_FT[N_LAYER]:
        t_r = T_BREAK_R[N_LAYER]
    else:
        t_r = ((hgp - H_BREAK_FT[b]) / SPAN_LAYER_FT[b]) * DT_LAYER_R[b] + T_BREAK_R[b]
    # GetPressure: US 1976 eqs. (33a), (33b) from the layer's base.
    dh = hgp - H_BREAK_FT[b]
    lapse = LAPSE_LAYER_R_FT[b]
    if lapse != 0.0:
        t_base = TMB_LAYER_R[b]
        p_psf = P_BREAK_PSF[b] * math.pow(t_base / (t_base + lapse * dh), _EXP_LAYER[b])
    else:
        p_psf = P_BREAK_PSF[b] * math.exp(_NEG_G0_FT_S2 * dh / _R_TMB_LAYER[b])
    if p_psf < P_MIN_PSF:  # FGAtmosphere::ValidatePressure
        p_psf = P_MIN_PSF
    rho = p_psf / (R_AIR_FT2_S2_R * t_r)
    a_fps = math.sqrt(_GAMMA_R * t_r)
    return t_r, p_psf, rho, a_fps


# numpy copies of the tables for us1976_array.
_H_NP = np.array(H_BREAK_FT)
_T_NP = np.array(T_BREAK_R)
_SPAN_NP = np.array(SPAN_LAYER_FT)
_DT_NP = np.array(DT_LAYER_R)
_LAPSE_NP = np.array(LAPSE_LAYER_R_FT)
_EXP_NP = np.array(_EXP_LAYER)
_P_NP = np.array(P_BREAK_PSF)
_TMB_NP = np.array(TMB_LAYER_R)
_R_TMB_NP = np.array(_R_TMB_LAYER)


def us1976_array(h_ft):
    """`us1976` vectorised: four arrays of the shape of h_ft.

    The same operations in the same order; numpy's exp and pow (SIMD
    kernels) are not glibc's and differ from `math` by one ulp on a few
    per cent of arguments, so pressure and density may differ from the
    scalar version by ~2e-16 relative (tests/test_atmosphere.py)."""
    h = np.asarray(h_ft, dtype=float)
    shape = h.shape
    h = h.ravel()
    hgp = (h * R0_GEOPOTENTIAL_FT) / (R0_GEOPOTENTIAL_FT + h)
    # Number of H_1..H_7 <= H: the last layer b <= 7 with H_b <= H.
    b = np.searchsorted(_H_NP[1 : _LAST + 1], hgp, side="right")
    t_r = ((hgp - _H_NP[b]) / _SPAN_NP[b]) * _DT_NP[b] + _T_NP[b]
    t_r = np.where(hgp >= H_BREAK_FT[N_LAYER], T_BREAK_R[N_LAYER], t_r)
    t_r = np.where(hgp < 0.0, T_BREAK_R[0] + hgp * LAPSE_LAYER_R_FT[0], t_r)
    dh = hgp - _H_NP[b]
    p_psf = np.empty_like(hgp)
    lapse = _LAPSE_NP[b] != 0.0
    bl, bi = b[lapse], b[~lapse]
    p_psf[lapse] = _P_NP[bl] * np.power(_TMB_NP[bl] / (_TMB_NP[bl] + _LAPSE_NP[bl] * dh[lapse]), _EXP_NP[bl])
    p_psf[~lapse] = _P_NP[bi] * np.exp(_NEG_G0_FT_S2 * dh[~lapse] / _R_TMB_NP[bi])
    p_psf = np.where(p_psf < P_MIN_PSF, P_MIN_PSF, p_psf)
    rho = p_psf / (R_AIR_FT2_S2_R * t_r)
    a_fps = np.sqrt(_GAMMA_R * t_r)
    return tuple(x.reshape(shape) for x in (t_r, p_psf, rho, a_fps))
