"""One look for every figure of the harness, the report's plots and the
Rerun recording alike: each engine one fixed colour (the registry's,
`ENGINES[name].color_rgb`, matplotlib's tab10 order), each engine pair one
fixed colour of another palette (`PAIR_COLORS`), so a colour means the same
thing in every plot of a report and in the viewer; and one line style per
engine, drawn widest first, so that engines whose lines coincide stay
visible under each other.  No plotting library is imported here.
"""

from __future__ import annotations

import hashlib

import numpy as np

from harness.engines import ENGINES, pairs

ENGINE_COLORS = {name: engine.color_rgb for name, engine in ENGINES.items()}

# Every pair harness.engines.pairs can make of the engines, in its order, a
# colour of a palette apart from the engines' and seen on the report's white
# and the viewer's black alike (magenta first: the identity pair,
# afrc - jsbsim, the one the harness exists for).
PAIR_PALETTE = ((199, 21, 133), (23, 190, 207), (140, 86, 75), (188, 189, 34), (255, 152, 150), (127, 127, 127))
PAIR_COLORS = {f"{a}-{b}": rgb for (a, b), rgb in zip(pairs(ENGINES), PAIR_PALETTE)}

# Any other name (a recorded engine, a pair with one): a colour of these,
# chosen by a hash of the name, so it is stable across runs and processes.
_EXTRA_COLORS = ((214, 39, 40), (140, 86, 75), (227, 119, 194), (127, 127, 127), (188, 189, 34), (23, 190, 207))
MODEL_COLOR = (148, 103, 189)
# Series of models (gravity models, geodesy methods) in the report, a third
# palette (viridis' steps), so no colour there reads as an engine or a pair.
MODEL_PALETTE = ((68, 1, 84), (59, 82, 139), (33, 145, 140), (94, 201, 98), (190, 170, 20))

# (matplotlib line style, width in points) per engine (the registry's), in
# drawing order: the first drawn is the widest and solid, so a later line
# on top of it leaves it showing at both edges.  A recorded engine: dotted.
ENGINE_LINES = {name: engine.line for name, engine in ENGINES.items()}
RECORDED_LINE = (":", 1.2)


# The differences that tell whether two engines agree, (column, title,
# unit): the report's first plot of a case, the recording's summary tab.
HEADLINE_DIFFERENCES = (
    ("position_error_ft", "position difference", "ft"),
    ("altitude_ft", "altitude difference", "ft"),
    ("attitude_error_rad", "attitude difference", "rad"),
)

# A quantity whose spread over a run is below FLAT_RELATIVE of its size (or
# of 1 unit) is round-off, not motion (doubles resolve 1e-16 of a value):
# drawn flat, centred on its value, its range stated, never magnified.
FLAT_RELATIVE = 1e-9
FLAT_HALF_RANGE = 1e-3  # of the size: the half-height of a flat quantity's axis


def flat_range(values) -> tuple[float, float, float] | None:
    """(low, high, spread) of the axis to draw `values` (arrays) flat on,
    or None where they move (or have no finite value)."""
    finite = np.concatenate([np.asarray(v, dtype=float).ravel() for v in values] or [np.empty(0)])
    finite = finite[np.isfinite(finite)]
    if finite.size == 0:
        return None
    lo, hi = float(finite.min()), float(finite.max())
    size = max(abs(lo), abs(hi), 1.0)
    if hi - lo > FLAT_RELATIVE * size:
        return None
    centre = 0.5 * (lo + hi)
    return centre - FLAT_HALF_RANGE * size, centre + FLAT_HALF_RANGE * size, hi - lo


def _hashed(name: str) -> tuple[int, int, int]:
    return _EXTRA_COLORS[hashlib.sha256(name.encode()).digest()[0] % len(_EXTRA_COLORS)]


def engine_color(name: str) -> tuple[int, int, int]:
    return ENGINE_COLORS.get(name) or _hashed(name)


def pair_color(pair: str) -> tuple[int, int, int]:
    return PAIR_COLORS.get(pair) or _hashed(pair)


def hex_color(rgb) -> str:
    return "#" + "".join(f"{c:02x}" for c in rgb)


def engine_line(name: str) -> tuple[str, float]:
    return ENGINE_LINES.get(name, RECORDED_LINE)


def drawing_order(names) -> list[str]:
    """Engines in the registry's order (widest line first), others after."""
    rank = {name: k for k, name in enumerate(ENGINES)}
    return sorted(names, key=lambda n: rank.get(n, len(rank)))


def shades(rgb, n: int) -> list[tuple[int, int, int]]:
    """n shades of one hue: the colour itself first, then lighter and darker."""
    mixes = (0.0, 0.55, -0.55, 0.8, -0.8, 0.3, -0.3)
    out = []
    for i in range(n):
        f = mixes[i % len(mixes)]
        target = 255 if f > 0 else 0
        out.append(tuple(int(round(c + abs(f) * (target - c))) for c in rgb))
    return out
