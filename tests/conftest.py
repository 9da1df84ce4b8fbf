"""Shared fixtures: the project root and a JSBSim instance flying the NESC
sphere, for the tests that hold the harness's replicas against the jsbsim
wheel itself."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


class JSBSimPoint:
    """One JSBSim instance, placed at geodetic points through its ICs."""

    def __init__(self):
        import jsbsim

        self.fdm = jsbsim.FGFDMExec(str(ROOT), None)
        self.fdm.set_debug_level(0)
        assert self.fdm.load_model("nesc_sphere")

    def place(self, lat_gd_deg, lon_deg, alt_gd_ft, euler_deg=(0.0, 0.0, 0.0)):
        """Set the position (exact geodetic IC: terrain 0, h-agl, then the
        latitude, docs/jsbsim.md) and attitude, and run the ICs."""
        fdm = self.fdm
        fdm["ic/terrain-elevation-ft"] = 0.0
        fdm["ic/h-agl-ft"] = alt_gd_ft
        fdm["ic/lat-geod-deg"] = lat_gd_deg
        fdm["ic/long-gc-deg"] = lon_deg
        fdm["ic/phi-deg"], fdm["ic/theta-deg"], fdm["ic/psi-true-deg"] = euler_deg
        fdm.run_ic()
        return self

    def __getitem__(self, prop):
        return self.fdm[prop]

    @property
    def r_ecef_ft(self):
        return np.array([self.fdm[f"position/ecef-{k}-ft"] for k in "xyz"])

    @property
    def T_ecef2b(self):
        return np.asarray(self.fdm.get_propagate().get_Tec2b())


@pytest.fixture(scope="session")
def jsbsim_point() -> JSBSimPoint:
    return JSBSimPoint()
