"""Print the measured accuracy of every geodesy method and gravity form
against the independent references (the figures quoted in docs and notes).

    .venv/bin/python tools/accuracy_report.py

The assertions live in test_geodesy.py and test_gravity.py; this script only
measures, over the same grids.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))  # the oracles and flights it prints

import oracles  # noqa: E402
import test_geodesy as tg  # noqa: E402
import test_gravity as tgr  # noqa: E402
from harness.models import geodesy, gravity
from harness.models import rotations  # noqa: E402


def geodesy_table():
    print("geodesy vs the 50-digit nearest-point oracle (WGS-84)")
    print(f"{'method':<10} {'region':<36} {'lat rad':>10} {'height ft':>10}")
    regions = [
        ("|h| <= 1e5 ft", tg.OUTSIDE, tg.OUTSIDE_LAT, tg.OUTSIDE_ALT, np.abs(tg.OUTSIDE_ALT) <= 1.0001e5),
        ("|h| <= 1e6 ft", tg.OUTSIDE, tg.OUTSIDE_LAT, tg.OUTSIDE_ALT, np.abs(tg.OUTSIDE_ALT) <= 1.0001e6),
        ("-1e4 .. 1e7 ft, poles, equator", tg.OUTSIDE, tg.OUTSIDE_LAT, tg.OUTSIDE_ALT, np.ones(len(tg.OUTSIDE), bool)),
        ("within 1e7 ft of the centre", tg.CENTRE, tg.CENTRE_LAT, tg.CENTRE_ALT, np.ones(len(tg.CENTRE), bool)),
    ]
    for method in geodesy.METHODS:
        for name, pts, lat_o, h_o, sel in regions:
            lat, _, h = geodesy.ecef_to_geodetic(pts[sel], tgr.WGS84, method)
            print(f"{method:<10} {name:<36} {np.max(np.abs(lat - lat_o[sel])):>10.2g} {np.max(np.abs(h - h_o[sel])):>10.2g}")


def gravity_table():
    pts = tgr.POINTS
    print("\ngravity vs the TP form, eqs. (96)-(98), worst |difference| ft/s^2 (|g| ~ 1.3 .. 32.3)")
    r_ft, lat_gc, lon = geodesy.geocentric(pts)
    T_lv2ecef = np.swapaxes(rotations.T_ecef2lv(lat_gc, lon), -1, -2)
    for model in ("J2", "J4"):
        tp = gravity.gravity_ecef(pts, tgr.WGS84, model)
        g_r, g_phi = gravity.gravity_seed001(r_ft, lat_gc, tgr.WGS84, model)
        g_m, f_m = gravity.gravity_miele(r_ft, lat_gc, tgr.WGS84, model)
        s = np.einsum("nij,nj->ni", T_lv2ecef, np.stack([g_phi, 0 * g_r, g_r], -1))
        m = np.einsum("nij,nj->ni", T_lv2ecef, np.stack([-f_m, 0 * g_m, g_m], -1))
        print(f"  seed 001 (g_r, g_phi), {model}: {np.max(np.abs(s - tp)):.2g}")
        print(f"  Miele (g, f),          {model}: {np.max(np.abs(m - tp)):.2g}")
    for model, degree in (("J2", 2), ("J8", 8)):
        tp = gravity.gravity_ecef(pts, tgr.WGS84, model)
        worst = 0.0
        for p, g in zip(pts, tp):
            ref = oracles.potential_gradient(*p, tgr.WGS84.gm_ft3_s2, tgr.WGS84.semimajor_ft, tgr._j_by_degree(tgr.WGS84, degree))
            worst = max(worst, np.max(np.abs(g - np.array([float(v) for v in ref]))))
        print(f"  50-digit gradient of the potential, {model}: {worst:.2g}")
    js = gravity.gravity_ecef(pts, tgr.JSB, "jsbsim")
    print(f"  JSBSim J2 replica vs TP J2 (JSBSim constants): {np.max(np.abs(js - gravity.gravity_ecef(pts, tgr.JSB, 'J2'))):.2g}")
    j8 = gravity.gravity_ecef(pts, tgr.WGS84, "J8")
    j2 = gravity.gravity_ecef(pts, tgr.WGS84, "J2")
    print(f"  (model difference, not error: J8 - J2 up to {np.max(np.linalg.norm(j8 - j2, axis=-1)):.2g})")


if __name__ == "__main__":
    geodesy_table()
    gravity_table()
