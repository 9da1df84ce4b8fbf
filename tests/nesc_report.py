"""Print each Python engine's worst difference from the NESC SIMs per
quantity, next to the SIMs' own spread (SIMs 4/5/6 and all SIMs): the table
quoted in notes.  The assertions live in test_nesc_engines.py.

    .venv/bin/python tests/nesc_report.py [afrc,reference]
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import test_nesc_engines as t  # noqa: E402
from harness import nesc  # noqa: E402


def main(engine_names):
    print(f"{'case':>4} {'quantity':<34} {'spread 4/5/6':>12} {'spread all':>11}" + "".join(f" {e + ' - median':>17}" for e in engine_names))
    for number in t.CASES:
        all_sims = {r["quantity"]: r["spread"] for r in nesc.compare(t.flown(number, engine_names[0]), number, sims=nesc.sims(number))}
        per_engine = {e: {r["quantity"]: r for r in nesc.compare(t.flown(number, e), number)} for e in engine_names}
        for q, row in per_engine[engine_names[0]].items():
            line = f"{number:>4} {q:<34} {row['spread']:>12.3g} {all_sims.get(q, float('nan')):>11.3g}"
            line += "".join(f" {per_engine[e][q]['vs_median']:>17.3g}" for e in engine_names)
            print(line)


if __name__ == "__main__":
    main(sys.argv[1].split(",") if len(sys.argv) > 1 else ["afrc", "reference"])
