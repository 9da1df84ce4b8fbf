"""Planet constants: ellipsoid, gravitational parameter, rotation rate and
zonal harmonics.  One immutable `Planet` per case; three presets.

Units: ft, ft^3/s^2, rad/s; the zonal coefficients are dimensionless.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from harness.models.units import FT_PER_M

N_ZONAL = 7  # J2..J8, the TP's J8 mode (TP section 7, Table 1)

# TP Table 1: WGS-84 normalised zonal coefficients C_n0, n = 2..8 (copied there
# from DMA TR 8350.2 table 5.2).  J_n = -C_n0 * sqrt(2n + 1), TP eq. (75).
_TP_TABLE1_C_N0 = (
    -0.48416685e-3,
    +0.95706390e-6,
    +0.53699587e-6,
    +0.71092048e-7,
    -0.15064821e-6,
    +0.85819217e-7,
    +0.42979835e-7,
)


def j_from_normalised(c_n0: tuple[float, ...]) -> tuple[float, ...]:
    """Unnormalised zonal J_n from normalised C_n0 (n = 2, 3, ...).  TP eq. (75)."""
    return tuple(-c * math.sqrt(2 * n + 1) for n, c in enumerate(c_n0, start=2))


@dataclass(frozen=True)
class Planet:
    """Constants of one planet model.

    `j[k]` is the zonal coefficient J_(k+2): j[0] = J2 ... j[6] = J8.
    `dj2` is the TP's permanent-tide term, added to J2 in TP eqs. (96), (98).
    """

    name: str
    semimajor_ft: float
    semiminor_ft: float
    gm_ft3_s2: float
    rotation_rad_s: float
    j: tuple[float, ...]
    dj2: float

    @property
    def flattening(self) -> float:
        return (self.semimajor_ft - self.semiminor_ft) / self.semimajor_ft

    @property
    def e2(self) -> float:
        """First eccentricity squared, 1 - (b/a)^2 (as JSBSim computes it)."""
        return 1.0 - (self.semiminor_ft / self.semimajor_ft) ** 2

    @property
    def is_round(self) -> bool:
        return self.semiminor_ft == self.semimajor_ft

    def zonal(self, degree: int) -> tuple[float, ...]:
        """J2..J_degree as used by the gravity models, with dJ2 added to J2
        (TP eqs. (96), (98) use J2 + dJ2)."""
        js = list(self.j[: degree - 1])
        js[0] += self.dj2
        return tuple(js)

    def replace(self, **changes) -> "Planet":
        return dataclasses.replace(self, **changes)


def _pad_j(values: tuple[float, ...]) -> tuple[float, ...]:
    return tuple(values) + (0.0,) * (N_ZONAL - len(values))


_NESC_A_FT = 6378137.0 * FT_PER_M  # TM-2015-218675 Table 73: re = 6378137 m
_NESC_INV_F = 298.257223563  # Table 73: 1/f

_PRESETS = {
    # The TP's constants: nomenclature (R_earth = 6378137 m, R_p = 6356752.3142 m,
    # mu = 3986005e8 m^3/s^2, Omega = 7292115e-11 rad/s, dJ2 = 9.3e-9) and the
    # J2..J8 of Table 1 computed by eq. (75).
    "wgs84": Planet(
        name="wgs84",
        semimajor_ft=6378137.0 * FT_PER_M,
        semiminor_ft=6356752.3142 * FT_PER_M,
        gm_ft3_s2=3986005e8 * FT_PER_M**3,
        rotation_rad_s=7292115e-11,
        j=j_from_normalised(_TP_TABLE1_C_N0),
        dj2=9.3e-9,
    ),
    # JSBSim 1.3 defaults (FGInertial constructor), in ft as JSBSim holds them.
    "jsbsim": Planet(
        name="jsbsim",
        semimajor_ft=20925646.32546,
        semiminor_ft=20855486.5951,
        gm_ft3_s2=14.0764417572e15,
        rotation_rad_s=7.292115e-5,
        j=_pad_j((1.08262982e-03,)),
        dj2=0.0,
    ),
    # NASA/TM-2015-218675 Table 73, the constants the NESC check-case data use.
    "nesc": Planet(
        name="nesc",
        semimajor_ft=_NESC_A_FT,
        semiminor_ft=_NESC_A_FT * (1.0 - 1.0 / _NESC_INV_F),
        gm_ft3_s2=3.986004418e14 * FT_PER_M**3,
        rotation_rad_s=7.292115e-5,
        j=_pad_j((0.00108262982,)),
        dj2=0.0,
    ),
}

PRESET_NAMES = tuple(_PRESETS)

# The NESC round-Earth radius of cases 4 and 5 (TM-2015-218675 Table 73:
# 6371007.1809 m).
NESC_ROUND_EARTH_RADIUS_FT = 6371007.1809 * FT_PER_M


def preset(name: str) -> Planet:
    """The planet preset `name`: "wgs84" (the TP's), "jsbsim" (JSBSim 1.3
    defaults) or "nesc" (TM-2015-218675 Table 73)."""
    try:
        return _PRESETS[name]
    except KeyError:
        raise ValueError(f"unknown planet preset {name!r}; expected one of {', '.join(PRESET_NAMES)}") from None
