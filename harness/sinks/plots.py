"""The report's figures, drawn with matplotlib to PNG bytes (and, for the
differences, as a plotly.js figure for the HTML report's zoom).

One look throughout (harness.sinks.palette): engines in their fixed colours
and line styles, drawn widest first so coinciding lines stay visible; pairs
in theirs; legends outside the axes.  Two rules keep a plot from showing
round-off as if it were physics:
- a quantity whose spread over the run is below palette.FLAT_RELATIVE of its
  size is drawn flat, centred on its value, with its range stated on the
  plot (`_linear`): a latitude of 0 deg with 1e-18 deg of noise is a flat line
  at 0 labelled "flat: range 1e-18 deg", not a comb of diverging lines;
- a difference drawn on a log scale shows LOG_DECADES decades below its
  largest value and no further (`_log`): what lies below is round-off of
  the differenced doubles, and each series' own maximum is in its legend
  entry, so a series entirely below the floor is still accounted for.
"""

from __future__ import annotations

import io

import numpy as np

from harness.sinks.palette import HEADLINE_DIFFERENCES, MODEL_PALETTE, drawing_order, engine_color, engine_line, flat_range, hex_color, pair_color

DPI = 100
PANEL = (4.4, 3.0)  # inches per panel: 440 x 300 px
LOG_DECADES = 10.0
MAX_INTERACTIVE_POINTS = 4000  # per trace of the HTML's plotly figures: every k-th row beyond this


def png(fig) -> bytes:
    """The figure as PNG, in 256 colours (Pillow's fast octree; matplotlib
    needs Pillow anyway): a line plot has few colours, and its file is a
    third of the full-colour one (the 12 shipped cases' plots: 11 MB ->
    about 3.5 MB), which the HTML report embeds."""
    import matplotlib.pyplot as plt
    from PIL import Image

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI)
    plt.close(fig)
    buf.seek(0)
    out = io.BytesIO()
    Image.open(buf).convert("RGB").quantize(colors=256, method=Image.Quantize.FASTOCTREE).save(out, format="PNG")
    return out.getvalue()


def _figure(n: int, rows: int = 1, legend_in: float = 0.0):
    """n panels in rows; legend_in: inches of room to the right for legends."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cols = -(-n // rows)
    width = PANEL[0] * cols + legend_in
    fig, axes = plt.subplots(rows, cols, figsize=(width, PANEL[1] * rows), squeeze=False, layout="constrained")
    axes = list(axes.ravel())
    for ax in axes[n:]:
        ax.set_visible(False)
    return fig, axes[:n]


def _style(ax, title, xlabel="time, s", ylabel=""):
    ax.set_title(title, fontsize=10)
    ax.set_xlabel(xlabel, fontsize=9)
    ax.set_ylabel(ylabel, fontsize=9)
    ax.tick_params(labelsize=8)
    ax.grid(True, alpha=0.3)


def _legend(ax):
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5), borderaxespad=0.0, frameon=False)


def _linear(ax, values, unit: str) -> None:
    """A linear axis without matplotlib's offset label; flat (see the module)
    where the values' spread is round-off."""
    ax.ticklabel_format(axis="y", useOffset=False)
    flat = flat_range(values)
    if flat is not None:
        ax.set_ylim(flat[0], flat[1])
        ax.text(0.02, 0.06, f"flat: range {flat[2]:.2g} {unit}", transform=ax.transAxes, fontsize=8, color="0.3")


def _positive(v):
    v = np.abs(np.asarray(v, dtype=float))
    return np.where(v > 0.0, v, np.nan)  # zeros cannot be drawn on a log scale


def _log(ax, series) -> None:
    """series: (label, t, v, rgb, width); |v| on a log scale, LOG_DECADES
    below the largest value (see the module); each label with its max."""
    peak = 0.0
    for label, t, v, rgb, width in series:
        v = _positive(v)
        m = float(np.nanmax(v)) if np.isfinite(v).any() else 0.0
        peak = max(peak, m)
        ax.plot(t, v, color=hex_color(rgb), lw=width, label=f"{label}: max {m:.2g}" if m else f"{label}: 0")
    if peak > 0.0:
        ax.set_yscale("log")
        ax.set_ylim(bottom=peak * 10.0**-LOG_DECADES, top=peak * 3.0)
    else:
        ax.text(0.5, 0.5, "identically zero", ha="center", va="center", transform=ax.transAxes)
    _legend(ax)


def overlay(ax, frames, column: str, unit: str, x: str = "time") -> None:
    """Each engine's column in its colour and line (widest first)."""
    drawn = [(name, frames[name]) for name in drawing_order(frames) if column in frames[name].columns and x in frames[name].columns]
    for name, f in drawn:
        style, width = engine_line(name)
        ax.plot(f[x], f[column], ls=style, lw=width, color=hex_color(engine_color(name)), label=name)
    _linear(ax, [f[column].to_numpy(dtype=float) for _, f in drawn], unit)


# --------------------------------------------------------------------------
# The figures of a case

DIFFERENCES = tuple((column, f"|{title}|", unit) for column, title, unit in HEADLINE_DIFFERENCES)

# The flight, engines overlaid: (column, title, unit).
FLIGHT = (
    ("altitudeMsl_ft", "altitude above the ellipsoid", "ft"),
    ("trueAirspeed_ft_s", "true airspeed", "ft/s"),
    ("mach", "Mach number", "-"),
    ("alpha_deg", "angle of attack", "deg"),
    ("dynamicPressure_lbf_ft2", "dynamic pressure", "lbf/ft^2"),
)


def _pair_width(i: int) -> float:
    return max(2.6 - 0.6 * i, 1.0)


def _present(differences) -> list[tuple[str, str, str]]:
    """The DIFFERENCES some pair has."""
    return [q for q in DIFFERENCES if any(q[0] in d.columns for d in differences.values())]


def differences_png(differences) -> bytes | None:
    present = _present(differences)
    if not present:
        return None
    fig, axes = _figure(len(present), rows=len(present), legend_in=4.6)
    for ax, (column, title, unit) in zip(axes, present):
        _log(ax, [(p, d["time"], d[column], pair_color(p), _pair_width(i)) for i, (p, d) in enumerate(differences.items()) if column in d.columns])
        _style(ax, title, ylabel=unit)
    return png(fig)


def differences_plotly(differences) -> dict | None:
    """The same differences as a plotly.js figure ({"data", "layout"}):
    one panel per quantity sharing the time axis, log scales, zoomable."""
    present = _present(differences)
    if not present:
        return None
    data, layout = [], {"height": 260 * len(present) + 60, "margin": {"l": 70, "r": 20, "t": 30, "b": 50},
                        "grid": {"rows": len(present), "columns": 1, "pattern": "coupled"}, "legend": {"orientation": "h"},
                        "xaxis": {"title": {"text": "time, s"}}}  # fmt: skip
    shown = set()
    for k, (column, title, unit) in enumerate(present, start=1):
        axis = "" if k == 1 else str(k)
        peak = max((np.nanmax(_positive(d[column])) for d in differences.values() if column in d.columns and (d[column] != 0).any()), default=0.0)
        layout[f"yaxis{axis}"] = {"type": "log", "title": {"text": f"{title}, {unit}"}, "exponentformat": "e"}
        if peak > 0.0:  # the static plot's floor: LOG_DECADES below the largest value
            layout[f"yaxis{axis}"]["range"] = [float(np.log10(peak)) - LOG_DECADES, float(np.log10(peak)) + 0.5]
        for i, (pair, d) in enumerate(differences.items()):
            if column not in d.columns:
                continue
            step = max(1, -(-len(d) // MAX_INTERACTIVE_POINTS))
            v = _positive(d[column].to_numpy()[::step])
            data.append({"type": "scatter", "mode": "lines", "name": pair, "legendgroup": pair, "showlegend": pair not in shown,
                         "x": d["time"].to_numpy()[::step].tolist(), "y": [None if not np.isfinite(x) else float(x) for x in v],
                         "line": {"color": hex_color(pair_color(pair)), "width": _pair_width(i)}, "yaxis": f"y{axis}",
                         "hovertemplate": f"{pair} {column}: %{{y:.4g}} {unit} at %{{x}} s<extra></extra>"})  # fmt: skip
            shown.add(pair)
    return {"data": data, "layout": layout}


def flight_png(frames) -> bytes | None:
    from matplotlib.ticker import MaxNLocator

    present = [q for q in FLIGHT if any(q[0] in f.columns for f in frames.values())]
    if not frames or not present:
        return None
    fig, axes = _figure(len(present) + 1, rows=2, legend_in=0.4)
    for ax, (column, title, unit) in zip(axes, present):
        overlay(ax, frames, column, unit)
        _style(ax, title, ylabel=unit)
    ax = axes[-1]
    overlay(ax, frames, "latitude_deg", "deg", x="longitude_deg")
    ax.ticklabel_format(axis="x", useOffset=False)
    ax.xaxis.set_major_locator(MaxNLocator(4))
    _style(ax, "ground track", xlabel="longitude, deg", ylabel="geodetic latitude, deg")
    _legend(axes[len(present) - 1] if len(present) % 3 == 0 else axes[-1])
    return png(fig)


def euler_png(frames) -> bytes | None:
    if not frames:
        return None
    fig, axes = _figure(3, legend_in=0.4)
    for ax, axis in zip(axes, ("Roll", "Pitch", "Yaw")):
        overlay(ax, frames, f"eulerAngle_deg_{axis}", "deg")
        _style(ax, f"{axis.lower()} (geodetic NED)", ylabel="deg")
    _legend(axes[-1])
    return png(fig)


def entry_png(frames, heat_rate: str) -> bytes | None:
    frames = {name: f for name, f in frames.items() if heat_rate in f.columns}
    if not frames:
        return None
    fig, axes = _figure(2, legend_in=2.0)
    overlay(axes[0], frames, heat_rate, "BTU/(ft^2 s)")
    _style(axes[0], "Chapman stagnation-point heat rate", ylabel="BTU/(ft^2 s)")
    for name, f in frames.items():
        _, width = engine_line(name)
        for kind, style in (("total", "-"), ("axial", "--"), ("normal", ":")):
            axes[1].plot(f["time"], f[f"loadFactor_{kind}"], style, lw=width, color=hex_color(engine_color(name)), label=f"{name} {kind}")
    _style(axes[1], "load factors (W = m g0)", ylabel="g")
    _legend(axes[0]), _legend(axes[1])
    return png(fig)


def gravity_png(model) -> bytes:
    """Same-point gravitation: model against model, and the engine's own
    against each model (which one it flies shows as the one at zero)."""
    fig, axes = _figure(2, rows=2, legend_in=3.0)
    for ax, title, keep in ((axes[0], "model against model", lambda name: not name.startswith("engine-")),
                            (axes[1], "the engine's gravitation against each model", lambda name: name.startswith("engine-"))):
        names = [c[len("gravity/"):-len("_ftps2")] for c in model.columns
                 if c.startswith("gravity/") and c.endswith("_ftps2") and "_ecef_" not in c and keep(c[len("gravity/"):-len("_ftps2")])]
        _log(ax, [(n, model["time"], model[f"gravity/{n}_ftps2"], MODEL_PALETTE[i % len(MODEL_PALETTE)], 1.4) for i, n in enumerate(names)])
        _style(ax, title, ylabel="|difference|, ft/s^2")
    return png(fig)


def geodesy_png(model) -> bytes:
    fig, axes = _figure(2, legend_in=2.4)
    for ax, suffix, title, unit in ((axes[0], "_lat_error_rad", "geodetic latitude error", "rad"), (axes[1], "_alt_error_ft", "altitude error", "ft")):
        methods = [c[len("geodesy/"):-len(suffix)] for c in model.columns if c.startswith("geodesy/") and c.endswith(suffix)]
        _log(ax, [(m, model["time"], model[f"geodesy/{m}{suffix}"], MODEL_PALETTE[i % len(MODEL_PALETTE)], 1.4) for i, m in enumerate(methods)])
        _style(ax, f"{title} against the bisection oracle", ylabel=unit)
    return png(fig)


# The band's plots: per figure the quantities, drawn when the band has them.
BAND_FIGURES = (
    ("altitude", ("altitude_ft",)),
    ("velocity", ("velocity_ned_fps_N", "velocity_ned_fps_E", "velocity_ned_fps_D")),
    ("attitude", ("euler_deg_Roll", "euler_deg_Pitch", "euler_deg_Yaw")),
    ("rates", ("rates_deg_s_Roll", "rates_deg_s_Pitch", "rates_deg_s_Yaw")),
    ("air data", ("mach", "dynamic_pressure_psf")),
)


def band_pngs(result) -> list[tuple[str, str, bytes]]:
    """Per figure of BAND_FIGURES: the quantity of every engine and member
    (top) and its difference from the band's median (bottom), the band
    shaded."""
    from harness.compare import band as bands

    case = result.case
    if case.band is None or result.band is None or not result.frames:
        return []
    name, members = case.band.name, case.band.members
    lower, upper = bands.about_median(result.band)
    t = result.band["time"].to_numpy()
    out = []
    for key, quantities in BAND_FIGURES:
        present = [q for q in quantities if q in lower.columns]
        if not present:
            continue
        fig, axes = _figure(2 * len(present), rows=2, legend_in=0.8)
        for j, q in enumerate(present):
            column = bands.BAND_QUANTITIES[q]
            top, bottom = axes[j], axes[len(present) + j]
            top.fill_between(t, result.band[f"{column}/min"], result.band[f"{column}/max"], color="0.85", label=f"band {name}")
            bottom.fill_between(t, lower[q], upper[q], color="0.85", label=f"band {name}")
            recorded = {m: result.recorded[m] for m in members if column in result.recorded[m].columns}
            for m, frame in recorded.items():
                colour, (style, width) = hex_color(engine_color(m)), engine_line(m)
                top.plot(t, frame[column], ls=style, lw=width, color=colour, label=m)
                bottom.plot(t, bands.from_median(frame[column], result.band, column), ls=style, lw=width, color=colour, label=m)
            overlay(top, result.frames, column, "")
            for e in result.frames:
                d = result.differences.get(f"{e}-{name}", {})
                if q in d:
                    style, width = engine_line(e)
                    bottom.plot(d["time"], d[q], ls=style, lw=width, color=hex_color(engine_color(e)), label=e)
            _style(top, column, xlabel="")
            _style(bottom, f"{q}: minus the {name} median")
        _legend(axes[len(present) - 1])
        out.append((f"band_{key.replace(' ', '_')}", f"Against the band {name}: {key}", png(fig)))
    return out
