"""Downrange and crossrange over a spherical Earth, seed 001 "Crossrange and
Downrange Calculations (Spherical Earth)".

Point 1 (geocentric latitude phi_1, longitude lambda_1) and the flight
azimuth psi_1 there (clockwise from north) define a great circle; point 2 is
measured along it (downrange mu) and off it (crossrange nu):

    sin nu = -sin psi_1 sin phi_1 cos phi_2 cos dl - cos psi_1 cos phi_2 sin dl
             + sin psi_1 cos phi_1 sin phi_2
    sin mu = -cos psi_1 sin phi_1 cos phi_2 cos dl + sin psi_1 cos phi_2 sin dl
             + cos psi_1 cos phi_1 sin phi_2
    cos mu = cos phi_2 cos phi_1 cos dl + sin phi_2 sin phi_1,
    mu = atan2(sin mu, cos mu),  d_c = r_e nu,  d_d = r_e mu,  dl = lambda_2 - lambda_1.

Seed typo (pinned by tests/test_ground_track.py against vector geometry):
the seed's sin nu and sin mu have phi_1 and phi_2 exchanged in their first
and last terms; read literally, a point 10 deg due north of a northbound
start lies 10 deg UP-range (sin mu = -sin 10 deg).  The forms above are the
components of point 2 on the great circle's pole p_1 x d and direction d
(p_1 the unit vector to point 1, d the unit flight direction there).  The
sign of nu is the seed's: positive to the LEFT of the flight direction.
"""

from __future__ import annotations

import numpy as np


def downrange_crossrange(lat1_rad, lon1_rad, azimuth1_rad, lat2_rad, lon2_rad, radius_ft):
    """(downrange_ft, crossrange_ft) of point 2 from point 1 flying at
    azimuth1 (seed 001, corrected as in the module docstring)."""
    s1, c1 = np.sin(lat1_rad), np.cos(lat1_rad)
    s2, c2 = np.sin(lat2_rad), np.cos(lat2_rad)
    sp, cp = np.sin(azimuth1_rad), np.cos(azimuth1_rad)
    dl = np.asarray(lon2_rad) - np.asarray(lon1_rad)
    sdl, cdl = np.sin(dl), np.cos(dl)
    sin_nu = -sp * s1 * c2 * cdl - cp * c2 * sdl + sp * c1 * s2
    sin_mu = -cp * s1 * c2 * cdl + sp * c2 * sdl + cp * c1 * s2
    cos_mu = c2 * c1 * cdl + s2 * s1
    mu = np.arctan2(sin_mu, cos_mu)
    nu = np.arcsin(np.clip(sin_nu, -1.0, 1.0))
    return radius_ft * mu, radius_ft * nu
