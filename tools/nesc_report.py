"""Every shipped engine against the NESC band on the ten NESC atmospheric
cases: per case and quantity, the band's spread and floor, and each
engine's band_ratio (its worst distance from the median of SIMs 04, 05, 06
over the band's spread; <= 1 inside).  The table quoted in notes; the
assertions live in tests/test_against_nesc.py.

    .venv/bin/python tools/nesc_report.py [CASE.toml ...]   (default: cases/nesc_atmos_*.toml)
    .venv/bin/python tools/nesc_report.py --sims [CASE.toml ...]

Flies through harness.pipeline.fly_cases (in parallel), so what it prints
is what `harness run` and the gate see.  `--sims` flies nothing: each SIM
(band member or not) against the band, its three worst quantities (ratio
and distance from the median): where a SIM is known bad, and on what (the
data README quotes it).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from harness.compare import band as bands
from harness.pipeline import fly_cases, load, play_recorded

ROOT = Path(__file__).resolve().parent.parent


def main(paths) -> int:
    results = fly_cases([str(p) for p in paths], keep_frames=False)
    status = 0
    for result in results:
        if result.failure or result.case.band is None:
            print(f"{result.name}: {result.failure or 'no [band]'}")
            status = 1
            continue
        band = result.case.band.name
        engines = [e for e in result.case.engines if f"{e}-{band}" in result.metrics]
        print(f"\n{result.name}: band {result.case.band.label}")
        print(f"  {'quantity':<26} {'spread':>10} {'floor':>10}" + "".join(f" {e:>10}" for e in engines))
        first = result.metrics[f"{engines[0]}-{band}"]
        for q, m in first.items():
            ratios = [result.metrics[f"{e}-{band}"][q]["band_ratio"] for e in engines]
            flag = "  <- outside" if any(r > 1.0 for r in ratios) else ""
            print(f"  {q:<26} {m['band_width']:>10.3g} {m['floor']:>10.3g}" + "".join(f" {r:>10.3g}" for r in ratios) + flag)
    return status


def sims(paths) -> int:
    for path in paths:
        case, _, _ = load(path)
        played = play_recorded(case)
        frames = {name: frame for name, (_, frame) in played.items()}
        members = case.band.members
        band = bands.band_frame(frames, members)
        floors = bands.floors(frames, {m: played[m][0].resolution for m in members}, members, case.planet)
        print(f"\n{case.name}: each SIM against the band {case.band.label}")
        for sim, frame in frames.items():
            worst = []
            for q, column in bands.BAND_QUANTITIES.items():
                if q not in floors or column not in frame.columns:
                    continue
                d = bands.from_median(frame[column], band, column)
                width = float(np.max(band[f"{column}/max"] - band[f"{column}/min"]))
                worst.append((float(np.max(np.abs(d))) / max(width, floors[q]), q, float(np.max(np.abs(d)))))
            worst.sort(reverse=True)
            print(f"  {sim}: " + ", ".join(f"{q} {r:.3g} x ({v:.2g})" for r, q, v in worst[:3]))
    return 0


if __name__ == "__main__":
    args = sys.argv[1:]
    only_sims = "--sims" in args
    given = [a for a in args if a != "--sims"] or sorted((ROOT / "cases").glob("nesc_atmos_*.toml"))
    sys.exit(sims(given) if only_sims else main(given))
