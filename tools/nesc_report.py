"""Print each Python engine's worst difference from the NESC SIMs per
quantity, next to the SIMs' own spread (SIMs 4/5/6 and all SIMs): the table
quoted in notes.  The assertions live in test_against_nesc.py.

    .venv/bin/python tools/nesc_report.py [afrc,reference,jsbsim]

and then AFRC - JSBSim at the end of each of the ten NESC cases.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))  # the oracles and flights it prints

import test_against_nesc as t  # noqa: E402
from harness.compare import nesc  # noqa: E402


def main(engine_names):
    print(f"{'case':>4} {'quantity':<34} {'spread 4/5/6':>12} {'spread all':>11}" + "".join(f" {e + ' - median':>17}" for e in engine_names))
    for number in t.CASES:
        all_sims = {r["quantity"]: r["spread"] for r in nesc.compare(t.flown(number, engine_names[0]), number, sims=nesc.sims(number))}
        per_engine = {e: {r["quantity"]: r for r in nesc.compare(t.flown(number, e), number)} for e in engine_names}
        for q, row in per_engine[engine_names[0]].items():
            line = f"{number:>4} {q:<34} {row['spread']:>12.3g} {all_sims.get(q, float('nan')):>11.3g}"
            line += "".join(f" {per_engine[e][q]['vs_median']:>17.3g}" for e in engine_names)
            print(line)




def pair_table(first="afrc", second="jsbsim"):
    """first - second at the end of every NESC case, ten of them."""
    import math

    import numpy as np

    from harness import engines
    from harness.models import rotations
    from harness.case import load_case
    from harness.vehicle import load_vehicle

    print(f"\n{first} - {second} at t = 30 s")
    print(f"{'case':>4} {'altitude ft':>12} {'latitude ft':>12} {'longitude ft':>13} {'attitude deg':>13} {'max attitude deg':>17}")
    for path in sorted((Path(__file__).resolve().parent.parent / "cases").glob("nesc_atmos_*.toml")):
        case = load_case(path)
        vehicle = load_vehicle(case.root, case.vehicle)
        a, b = engines.ENGINES[first](case, vehicle), engines.ENGINES[second](case, vehicle)
        ground = math.radians(1.0) * case.planet.semimajor_ft
        qa = a[[f"quatEcefToBody_{k}" for k in range(4)]].to_numpy()
        qb = b[[f"quatEcefToBody_{k}" for k in range(4)]].to_numpy()
        att = np.degrees(rotations.attitude_error_rad(qa, qb))
        end = -1
        print(
            f"{case.name[-2:]:>4} {a['altitudeMsl_ft'].iloc[end] - b['altitudeMsl_ft'].iloc[end]:>12.3g}"
            f" {(a['latitude_deg'].iloc[end] - b['latitude_deg'].iloc[end]) * ground:>12.3g}"
            f" {(a['longitude_deg'].iloc[end] - b['longitude_deg'].iloc[end]) * ground:>13.3g}"
            f" {att[end]:>13.3g} {att.max():>17.3g}"
        )


if __name__ == "__main__":
    main(sys.argv[1].split(",") if len(sys.argv) > 1 else ["afrc", "reference"])
    pair_table()
