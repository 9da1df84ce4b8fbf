"""The pole family of issue 18: NESC case 15's circle flown closer and
closer to the North Pole, and how far each engine is from the truth.

    .venv/bin/python tools/pole_family.py [--latitudes 89.0,89.5,...] [--duration S] [--out DIR]

Case 15 (cases/nesc_atmos_15.toml) circles the pole 3 nmi out, at 89.95
deg N; the TP holds its equations to +-89.9 deg geocentric latitude
(footnote 16: psi_h and the longitude rate are singular at the pole), and
afrc flies past it with a warning ([integrator.afrc] latitude_limit =
"warn").  Each member of the family is that case with the start moved to
latitude L on the same meridian, same heading (east), speed and height,
and F16_gnc's circle radius (`daveml/F16_gnc/input/circleRadius_ft`) set
to the navigator's distance to the pole, 60 * 6076.12 ft/deg * (90 - L),
so that the F-16 starts on its circle, as in case 15.  The trim is solved
again for each start.

Each member flies `harness explain`'s convergence ladder
(harness.explain.convergence_flights: afrc's tp_rk2, rk2 and rk4 and
JSBSim's integrators at dt, dt/2, dt/4, dt/8; the ECI truth, DOP853, at
its rtol and at 100 times it), so the table shows, for each step size,
each engine's worst position and attitude error against the truth, the
observed order, and the part no step size removes (the model difference,
Richardson's dt -> 0 limit against the truth).  The flights are cached in
DIR/cache (harness explain's content hash): a second run flies only what
changed.

What the F-16 can fly: its autopilot banks at most 30 deg, and at case
15's 563.6 ft/s that turns on no tighter a circle than
V^2 / (g tan 30 deg) = 17,100 ft.  The circles of 89.0-89.95 deg (364,567
to 18,228 ft) it holds; at 89.99 deg (3,646 ft) it flies its tightest turn
from the start point, a circle of about 17,100 ft that encloses the pole
and comes within 3,666 ft of the axis where it starts (3,646 ft by
F16_gnc's arcminute of 6076.12 ft).  The table gives the
distance from the Earth's axis each flight keeps (min and max), measured
on the truth's ECEF position.

Writes DIR/pole_family.json and DIR/pole_family.md (a summary line a
member, then the whole table).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # the harness of this checkout

from harness import interrupts  # noqa: E402
from harness.case import InputSchedule, load_case  # noqa: E402
from harness.explain import QUANTITIES, convergence, convergence_flights, fly_all  # noqa: E402
from harness.sinks.files import atomic_write  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
CASE = ROOT / "cases" / "nesc_atmos_15.toml"
LATITUDES_DEG = (89.0, 89.5, 89.9, 89.95, 89.99)
RADIUS = "daveml/F16_gnc/input/circleRadius_ft"
FT_PER_DEG = 60.0 * 6076.12  # F16_gnc's deg_to_ft: its navigator's distance to the pole is deg_to_ft * (90 - latitude)


# The truth's absolute tolerance: case 15's atol_ft = 1e-3 moves its truth
# 1.6e-6 ft from this one, which is a third of the family's smallest
# errors (4e-6 ft); at 1e-4 its own error (rtol x100) is 1-6e-7 ft.
TRUTH_ATOL_FT = 1e-4


def member(case, lat_gd_deg: float, duration_s: float):
    """Case 15 started at `lat_gd_deg` on its own circle."""
    radius = InputSchedule(RADIUS, (0.0,), (FT_PER_DEG * (90.0 - lat_gd_deg),), "linear")
    inputs = tuple(s for s in case.inputs if s.property != RADIUS) + (radius,)
    return dataclasses.replace(case, name=f"{case.name}_lat{lat_gd_deg:g}", duration_s=duration_s, inputs=inputs,
                               engines=("afrc", "reference", "jsbsim"), initial=dataclasses.replace(case.initial, lat_gd_deg=lat_gd_deg),
                               integrators=dataclasses.replace(case.integrators, reference_atol_ft=TRUTH_ATOL_FT))


def axis_distance_ft(frame) -> tuple[float, float]:
    """min and max distance from the Earth's axis (ECEF x, y), ft."""
    rho = np.hypot(frame["gePosition_ft_X"].to_numpy(), frame["gePosition_ft_Y"].to_numpy())
    return float(rho.min()), float(rho.max())


def study(latitudes, duration_s: float, out: Path, workers=None) -> list[dict]:
    base = load_case(CASE)
    rows = []
    for lat in latitudes:
        case = member(base, lat, duration_s)
        flights = convergence_flights(case)
        print(f"{lat:g} deg: {len(flights)} flights", file=sys.stderr, flush=True)
        frames = fly_all(flights, out / "cache", workers,
                         lambda done, n, label: print(f"  {done}/{n} {label}", file=sys.stderr, flush=True))
        ladders, truth_error = convergence(case, frames)
        near, far = axis_distance_ft(frames["truth"])
        rows.append({"lat_gd_deg": lat, "circle_radius_ft": FT_PER_DEG * (90.0 - lat), "axis_distance_ft": [near, far],
                     "duration_s": duration_s, "dt_s": case.dt_s, "truth_error": truth_error, "convergence": ladders})
    return rows


def summary(rows) -> str:
    """One line a member: the worst position error against the truth of
    afrc's TP RK2 and RK4 and of JSBSim's AB4, and the attitude error of
    the TP RK2 and the AB4, at the case's dt and at dt/8: the growth toward
    the pole reads down a column, and the TP's equations at fourth order
    sit beside JSBSim's, which have no singularity at the pole."""
    def worst(r, engine, q, rung):
        e = next(x for x in r["convergence"] if x["engine"] == engine)
        return e["quantities"][q]["vs_truth"][rung]

    columns = (("position_error_ft", "afrc tp_rk2", "afrc tp_rk2 pos (ft)"), ("position_error_ft", "afrc rk4", "afrc rk4 pos (ft)"),
               ("position_error_ft", "jsbsim (all AB4)", "JSBSim AB4 pos (ft)"), ("attitude_error_rad", "afrc tp_rk2", "afrc tp_rk2 att (rad)"),
               ("attitude_error_rad", "jsbsim (all AB4)", "JSBSim AB4 att (rad)"))
    lines = ["| start lat (deg) | circle radius (ft) | axis distance (ft) | " + " | ".join(f"{title} dt, dt/8" for _q, _e, title in columns)
             + " | truth's own (ft) |", "|---" * (4 + len(columns)) + "|"]
    for r in rows:
        near, far = r["axis_distance_ft"]
        cells = [f"{worst(r, engine, q, 0):.2e}, {worst(r, engine, q, -1):.2e}" for q, engine, _title in columns]
        lines.append(f"| {r['lat_gd_deg']:g} | {r['circle_radius_ft']:,.0f} | {near:,.0f}-{far:,.0f} | " + " | ".join(cells)
                     + f" | {r['truth_error']['position_error_ft']:.1e} |")
    return "\n".join(lines) + "\n"


def table(rows) -> str:
    """The markdown table: per member and engine, the error against the
    truth at each rung, the observed order and the model difference."""
    lines = ["| start lat (deg) | axis distance (ft) | engine | quantity | vs truth at dt, dt/2, dt/4, dt/8 | observed orders | model difference |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        near, far = r["axis_distance_ft"]
        for e in r["convergence"]:
            for q in QUANTITIES:
                if q == "altitude_ft":
                    continue
                info = e["quantities"][q]
                vs = ", ".join(f"{x:.2e}" for x in info["vs_truth"])
                orders = ", ".join("-" if not math.isfinite(o) else f"{o:.2f}" for o in info["observed_orders"])
                model = f"{info['model_difference']:.1e}" if math.isfinite(info["model_difference"]) else "-"
                lines.append(f"| {r['lat_gd_deg']:g} | {near:,.0f}-{far:,.0f} | {e['engine']} | {q} | {vs} | {orders} | {model} |")
    return "\n".join(lines) + "\n"


def _finite(x):
    """NaN and infinities (an order or a limit the ladder could not
    estimate) as null: strict JSON."""
    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_finite(v) for v in x]
    return None if isinstance(x, float) and not math.isfinite(x) else x


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--latitudes", default=",".join(f"{x:g}" for x in LATITUDES_DEG), help="geodetic start latitudes, deg")
    ap.add_argument("--duration", type=float, default=180.0, help="s (case 15's 180 s by default)")
    ap.add_argument("--out", type=Path, default=Path("pole_family"))
    ap.add_argument("--workers", type=int, default=None)
    args = ap.parse_args(argv)
    try:
        latitudes = [float(x) for x in args.latitudes.split(",")]
    except ValueError:
        ap.error(f"--latitudes: comma-separated numbers of degrees, not {args.latitudes!r}")
    if not all(0.0 < x < 90.0 for x in latitudes):
        ap.error("--latitudes: each strictly between 0 and 90 deg")
    if not args.duration > 0.0:
        ap.error("--duration: a positive number of seconds")
    args.out.mkdir(parents=True, exist_ok=True)
    try:
        with interrupts.handled():
            rows = study(latitudes, args.duration, args.out, args.workers)
    except KeyboardInterrupt:  # the flights done are in OUT/cache: a second run flies only the rest
        kept = len(list((args.out / "cache").glob("*.parquet")))
        print(f"pole_family: interrupted; {kept} flights finished are kept in {args.out / 'cache'}", file=sys.stderr)
        return interrupts.EXIT_INTERRUPTED
    strict = json.dumps(_finite(rows), indent=1, allow_nan=False) + "\n"
    atomic_write(args.out / "pole_family.json", lambda tmp: Path(tmp).write_text(strict))
    text = summary(rows) + "\n" + table(rows)
    atomic_write(args.out / "pole_family.md", lambda tmp: Path(tmp).write_text(text))
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
