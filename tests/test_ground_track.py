"""Downrange and crossrange (seed 001) against vector geometry on the sphere."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from harness.models.ground_track import downrange_crossrange

pytestmark = pytest.mark.kernel  # the pure models against their oracles: no JSBSim, seconds


def _unit(lat, lon):
    return np.array([math.cos(lat) * math.cos(lon), math.cos(lat) * math.sin(lon), math.sin(lat)])


def _vector_ranges(lat1, lon1, az1, lat2, lon2):
    """Independent: the start point p1, the flight direction d there, the
    great circle's pole k = p1 x d; point 2 projected on (p1, d) gives the
    downrange angle, its height above the plane the crossrange."""
    p1, p2 = _unit(lat1, lon1), _unit(lat2, lon2)
    north = np.array([-math.sin(lat1) * math.cos(lon1), -math.sin(lat1) * math.sin(lon1), math.cos(lat1)])
    east = np.array([-math.sin(lon1), math.cos(lon1), 0.0])
    d = math.cos(az1) * north + math.sin(az1) * east
    k = np.cross(p1, d)  # to the left of the flight direction
    return math.atan2(p2 @ d, p2 @ p1), math.asin(p2 @ k)


@settings(max_examples=300, deadline=None)
@given(
    lat1=st.floats(-1.4, 1.4), lon1=st.floats(-3.1, 3.1), az1=st.floats(-3.1, 3.1),
    dlat=st.floats(-0.5, 0.5), dlon=st.floats(-0.5, 0.5),
)
def test_matches_vector_geometry(lat1, lon1, az1, dlat, dlon):
    lat2 = max(-1.5, min(1.5, lat1 + dlat))
    down, cross = downrange_crossrange(lat1, lon1, az1, lat2, lon1 + dlon, 1.0)
    mu, nu = _vector_ranges(lat1, lon1, az1, lat2, lon1 + dlon)
    assert down == pytest.approx(mu, abs=1e-12) and cross == pytest.approx(nu, abs=1e-12)


def test_seed_as_printed_has_phi1_and_phi2_exchanged():
    # A point 10 deg due north of a northbound start on the equator: 10 deg
    # downrange, 0 crossrange.  The seed's sin mu as printed,
    # -cos psi1 sin phi2 cos phi1 cos dl + sin psi1 cos phi1 sin dl + cos psi1 cos phi2 sin phi1,
    # gives -sin 10 deg: the typo the module corrects.
    phi1, psi1, phi2, dl = 0.0, 0.0, math.radians(10.0), 0.0
    printed = -math.cos(psi1) * math.sin(phi2) * math.cos(phi1) * math.cos(dl) + math.sin(psi1) * math.cos(phi1) * math.sin(dl) + math.cos(psi1) * math.cos(phi2) * math.sin(phi1)
    assert printed == pytest.approx(-math.sin(math.radians(10.0)))
    down, cross = downrange_crossrange(phi1, 0.0, psi1, phi2, 0.0, 1.0)
    assert down == pytest.approx(math.radians(10.0)) and cross == pytest.approx(0.0, abs=1e-15)
    # crossrange sign (the seed's): positive to the left; east of a northbound track is right
    _, cross_east = downrange_crossrange(0.0, 0.0, 0.0, 0.0, 0.01, 1.0)
    assert cross_east == pytest.approx(-0.01)
