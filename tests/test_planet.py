"""Planet presets against the documents they come from."""

from __future__ import annotations

import dataclasses

import pytest

from harness.models import planet

pytestmark = pytest.mark.kernel  # the pure models against their oracles: no JSBSim, seconds

FT = 0.3048  # m, exact


def test_wgs84_preset_is_the_tp_nomenclature():
    p = planet.preset("wgs84")
    assert p.semimajor_ft * FT == pytest.approx(6378137.0, rel=1e-15)  # R_earth
    assert p.semiminor_ft * FT == pytest.approx(6356752.3142, rel=1e-15)  # R_p
    assert p.gm_ft3_s2 * FT**3 == pytest.approx(3986005e8, rel=1e-15)  # mu
    assert p.rotation_rad_s == 7292115e-11  # Omega
    assert p.dj2 == 9.3e-9  # Delta J2
    assert len(p.j) == 7


def test_nesc_preset_is_tm_table_73():
    # NESC TM-2015-218675 Table 73: re = 20925646.32546 ft, 1/f = 298.257223563,
    # mu = 1.407644175720511e16 ft^3/s^2, omega = 7.292115e-5, J2 = 0.00108262982.
    p = planet.preset("nesc")
    assert p.semimajor_ft == pytest.approx(20925646.32546, abs=1e-5)
    assert 1.0 / p.flattening == pytest.approx(298.257223563, rel=1e-12)
    assert p.gm_ft3_s2 == pytest.approx(1.407644175720511e16, rel=1e-15)
    assert p.rotation_rad_s == 7.292115e-5
    assert p.j == (0.00108262982,) + (0.0,) * 6 and p.dj2 == 0.0
    assert planet.NESC_ROUND_EARTH_RADIUS_FT == pytest.approx(20902254.5305, abs=1e-4)


def test_jsbsim_preset_is_jsbsim_13_defaults():
    # docs/jsbsim.md, read from FGInertial; checked numerically against the
    # wheel by the gravity and geodesy replica tests, which use this preset.
    p = planet.preset("jsbsim")
    assert (p.semimajor_ft, p.semiminor_ft, p.gm_ft3_s2, p.rotation_rad_s) == (20925646.32546, 20855486.5951, 14.0764417572e15, 7.292115e-5)
    assert p.j[0] == 1.08262982e-03 and p.dj2 == 0.0


def test_planet_is_immutable_and_zonal_adds_dj2():
    p = planet.preset("wgs84")
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.gm_ft3_s2 = 1.0
    assert p.zonal(2) == (p.j[0] + p.dj2,)
    assert p.zonal(8)[1:] == p.j[1:]


def test_unknown_preset():
    with pytest.raises(ValueError, match="unknown planet preset 'mars'"):
        planet.preset("mars")
