"""The human-readable report of a set of cases: `harness report CASE|FOLDER...
--out DIR` writes DIR/report.html (self-contained: every plot embedded as a
base64 PNG, no external file or URL) and DIR/report.md (the same content,
the plots as PNG files in DIR/plots/).

Per case (a harness.pipeline.Result; `section` draws it, in the worker
process that flew it): what it verifies, the engines and their settings,
the t = 0 identity table (harness.compare.identity), the metrics of every
engine pair (harness.compare) with the case's tolerances judged
(harness.compare.tolerances), each engine against the case's [band] of
recorded engines (harness.compare.band: the NESC SIMs of the NESC cases),
and plots: the engines overlaid (altitude, ground track, Euler angles), the
differences (position and attitude per pair, same-point gravity models,
same-point geodesy methods) and, with a band, each quantity and its
difference from the band's median with the band shaded.  A summary table
heads the report, one row per case.

A bad case file is one line on stderr naming the file (exit 2); the other
cases are still reported.
"""

from __future__ import annotations

import base64
import html
import io
import math
import time
from pathlib import Path

import numpy as np

from harness.compare import identity
from harness.engines import ENGINES
from harness.sinks.files import atomic_write

_FIG = (6.0, 3.0)  # inches; small, to keep the report light
_DPI = 80


# --------------------------------------------------------------------------
# Evaluation (one case, in a worker process): plain data and PNG bytes


def _settings(case) -> dict:
    p = case.planet
    return {
        "vehicle": case.vehicle,
        "planet": p.name,
        "a_ft": p.semimajor_ft,
        "b_ft": p.semiminor_ft,
        "gm_ft3_s2": p.gm_ft3_s2,
        "omega_rad_s": p.rotation_rad_s,
        "gravity": case.gravity,
        "dt_s": case.dt_s,
        "output_dt_s": case.output_dt_s,
        "duration_s": case.duration_s,
        "steps": case.n_steps,
        "integrators": {e: ENGINES[e].settings(case) for e in case.engines},
    }


def _band_section(result) -> dict | None:
    """Each flown engine against the case's [band] (harness.compare.band):
    per quantity its distance from the median, the band's width and floor,
    the ratio, and its worst difference from each member."""
    case = result.case
    if case.band is None or result.band is None or not result.frames:
        return None
    name, members = case.band.name, case.band.members
    engines = {e: result.metrics.get(f"{e}-{name}", {}) for e in result.frames}
    vs_member = {e: {q: {m: result.metrics[f"{e}-{m}"][q]["max"] for m in members if q in result.metrics.get(f"{e}-{m}", {})} for q in engines[e]}
                 for e in result.frames}
    notes = {m: result.recordings[m].time_note for m in members if m in result.recordings}
    return {"name": name, "label": case.band.label, "members": list(members), "engines": engines, "vs_member": vs_member, "notes": notes,
            "span_s": float(result.band["time"].iloc[-1]),
            "labels": {n: rec.label for n, rec in result.recordings.items()}}


# The band's plots: per figure the quantities, drawn when the band has them.
BAND_FIGURES = (
    ("altitude", ("altitude_ft",)),
    ("velocity", ("velocity_ned_fps_N", "velocity_ned_fps_E", "velocity_ned_fps_D")),
    ("attitude", ("euler_deg_Roll", "euler_deg_Pitch", "euler_deg_Yaw")),
    ("rates", ("rates_deg_s_Roll", "rates_deg_s_Pitch", "rates_deg_s_Yaw")),
    ("air data", ("mach", "dynamic_pressure_psf")),
)


def _band_plots(result) -> list[tuple[str, str, bytes]]:
    """Per figure of BAND_FIGURES: the quantity of every engine and member
    (top) and its difference from the band's median (bottom), the band
    shaded."""
    import matplotlib.pyplot as plt

    from harness.compare import band as bands

    case = result.case
    if case.band is None or result.band is None or not result.frames:
        return []
    name, members = case.band.name, case.band.members
    lower, upper = bands.about_median(result.band)
    t = result.band["time"].to_numpy()
    plots = []
    for key, quantities in BAND_FIGURES:
        present = [q for q in quantities if q in lower.columns]
        if not present:
            continue
        fig, axes = plt.subplots(2, len(present), figsize=(3.2 * len(present) + 1.0, 5.0), squeeze=False)
        for j, q in enumerate(present):
            column = bands.BAND_QUANTITIES[q]
            top, bottom = axes[0][j], axes[1][j]
            top.fill_between(t, result.band[f"{column}/min"], result.band[f"{column}/max"], color="0.8", label=f"band {name}")
            bottom.fill_between(t, lower[q], upper[q], color="0.8", label=f"band {name}")
            for m in members:
                frame = result.recorded[m]
                if column in frame.columns:
                    top.plot(t, frame[column], lw=0.8, ls=":", label=m)
                    bottom.plot(t, bands.from_median(frame[column], result.band, column), lw=0.8, ls=":", label=m)
            for e, frame in result.frames.items():
                top.plot(frame["time"], frame[column], lw=1, label=e)
                if q in result.differences.get(f"{e}-{name}", {}):
                    d = result.differences[f"{e}-{name}"]
                    bottom.plot(d["time"], d[q], lw=1, label=e)
            top.set(title=column, xlabel="")
            bottom.set(title=f"{q}: minus the {name} median", xlabel="time, s")
            for ax in (top, bottom):
                ax.title.set_fontsize(8)
                ax.tick_params(labelsize=7)
                ax.grid(True, alpha=0.3)
        axes[0][0].legend(fontsize=6)
        plots.append((f"band_{key.replace(' ', '_')}", f"Against the band {name}: {key}", png(fig)))
    return plots


HEAT_RATE = "heatRateChapman_BTU_ft2_s"


def _entry_rows(frames) -> list[dict]:
    """Per engine of an entry case (one with a heat-rate column): the peaks
    of heat rate and load factor, the heat load and the final ranges."""
    from scipy.integrate import trapezoid

    rows = []
    for name, f in frames.items():
        if HEAT_RATE not in f.columns:
            continue
        t = f["time"].to_numpy()
        q = f[HEAT_RATE].to_numpy()
        k, j = int(np.argmax(q)), int(np.argmax(f["loadFactor_total"].to_numpy()))
        rows.append({
            "engine": name, "peak_heat_rate": float(q[k]), "t_peak_heat_rate": float(t[k]),
            "heat_load": float(trapezoid(q, t)), "peak_load_factor": float(f["loadFactor_total"].iloc[j]), "t_peak_load_factor": float(t[j]),
            "downrange_ft": float(f["downrange_ft"].iloc[-1]), "crossrange_ft": float(f["crossrange_ft"].iloc[-1]),
        })
    return rows


def png(fig) -> bytes:
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.tight_layout()
    fig.savefig(buf, format="png", dpi=_DPI)
    plt.close(fig)
    return buf.getvalue()


def _positive(v):
    v = np.abs(np.asarray(v, dtype=float))
    return np.where(v > 0.0, v, np.nan)  # zeros cannot be drawn on a log scale


def _log_lines(title, ylabel, series):
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=_FIG)
    drawn = False
    for label, t, v in series:
        v = _positive(v)
        if np.isfinite(v).any():
            ax.plot(t, v, label=label, lw=1)
            drawn = True
    if drawn:
        ax.set_yscale("log")
        ax.legend(fontsize=7)
    else:
        ax.text(0.5, 0.5, "identically zero", ha="center", va="center", transform=ax.transAxes)
    ax.set(title=title, xlabel="time, s", ylabel=ylabel)
    ax.title.set_fontsize(9)
    ax.grid(True, alpha=0.3)
    return png(fig)


def _plots(frames, differences, model) -> list[tuple[str, str, bytes]]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plots = []
    if frames:
        fig, ax = plt.subplots(figsize=_FIG)
        for name, f in frames.items():
            ax.plot(f["time"], f["altitudeMsl_ft"], label=name, lw=1)
        ax.set(title="Altitude above the ellipsoid", xlabel="time, s", ylabel="ft")
        ax.legend(fontsize=7), ax.grid(True, alpha=0.3)
        plots.append(("altitude", "Engines overlaid: altitude vs time", png(fig)))
        fig, ax = plt.subplots(figsize=_FIG)
        for name, f in frames.items():
            ax.plot(f["longitude_deg"], f["latitude_deg"], label=name, lw=1)
        ax.set(title="Ground track", xlabel="longitude, deg", ylabel="geodetic latitude, deg")
        ax.ticklabel_format(useOffset=False)
        ax.legend(fontsize=7), ax.grid(True, alpha=0.3)
        plots.append(("ground_track", "Engines overlaid: ground track", png(fig)))
        fig, axes = plt.subplots(1, 3, figsize=(9.0, 3.0))
        for ax, axis in zip(axes, ("Roll", "Pitch", "Yaw")):
            for name, f in frames.items():
                ax.plot(f["time"], f[f"eulerAngle_deg_{axis}"], label=name, lw=1)
            ax.set(title=f"{axis} (NED), deg", xlabel="time, s")
            ax.title.set_fontsize(9)
            ax.grid(True, alpha=0.3)
        axes[0].legend(fontsize=7)
        plots.append(("euler", "Engines overlaid: Euler angles vs time", png(fig)))
    entry_frames = {name: f for name, f in frames.items() if HEAT_RATE in f.columns}
    if entry_frames:
        fig, axes = plt.subplots(1, 2, figsize=(9.0, 3.0))
        for name, f in entry_frames.items():
            axes[0].plot(f["time"], f[HEAT_RATE], label=name, lw=1)
            for kind, style in (("total", "-"), ("axial", "--"), ("normal", ":")):
                axes[1].plot(f["time"], f[f"loadFactor_{kind}"], style, label=f"{name} {kind}", lw=1)
        axes[0].set(title="Chapman stagnation-point heat rate", xlabel="time, s", ylabel="BTU/(ft^2 s)")
        axes[1].set(title="load factors (W = m g0)", xlabel="time, s", ylabel="g")
        for ax in axes:
            ax.title.set_fontsize(9)
            ax.legend(fontsize=7), ax.grid(True, alpha=0.3)
        plots.append(("entry", "Entry: heat rate and load factors", png(fig)))
    if differences:
        for key, column, title, label, unit in (("position_error", "position_error_ft", "Position error per pair", "|position difference|", "ft"),
                                                ("attitude_error", "attitude_error_rad", "Attitude error per pair", "attitude difference (rotation angle)", "rad")):
            series = [(p, d["time"], d[column]) for p, d in differences.items() if column in d.columns]  # a recorded file may not have it
            if series:
                plots.append((key, title, _log_lines(label, unit, series)))
    if model is not None:
        cols = [c for c in model.columns if c.startswith("gravity/") and c.endswith("_ftps2") and "_ecef_" not in c]
        plots.append(("gravity_models", "Same-point gravity model differences", _log_lines("same-point gravitation differences", "ft/s^2", [(c[len("gravity/"):-len("_ftps2")], model["time"], model[c]) for c in cols])))
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(1, 2, figsize=(9.0, 3.0))
        for ax, suffix, unit in ((axes[0], "_lat_error_rad", "latitude error, rad"), (axes[1], "_alt_error_ft", "altitude error, ft")):
            drawn = False
            for c in model.columns:
                if c.startswith("geodesy/") and c.endswith(suffix):
                    v = _positive(model[c])
                    if np.isfinite(v).any():
                        ax.plot(model["time"], v, label=c[len("geodesy/"):-len(suffix)], lw=1)
                        drawn = True
            if drawn:
                ax.set_yscale("log")
                ax.legend(fontsize=7)
            ax.set(title=f"geodesy vs the oracle: {unit}", xlabel="time, s")
            ax.title.set_fontsize(9)
            ax.grid(True, alpha=0.3)
        plots.append(("geodesy", "Same-point geodesy errors (vs the bisection oracle)", png(fig)))
    return plots


def section(result) -> dict:
    """Everything a case's report section shows, from its flown result
    (plain data and PNG bytes: it crosses process boundaries)."""
    t0 = time.perf_counter()
    r = {"path": result.path, "name": result.name, "error": result.error, "bad_input": result.error is not None}
    case = result.case
    if case is None:
        r["error"] = result.failure  # unusable input, or its worker died
        return r
    frames = result.frames
    r.update(title=case.title, verifies=list(case.verifies), engines=list(case.engines), settings=_settings(case))
    r["failures"] = dict(result.failures)
    r["error"] = result.failure
    r["metrics"] = result.metrics
    if frames:
        r["model_engine"] = result.model_engine
    r["identity"] = result.identity
    r["checks"], r["checks_error"] = result.checks, result.checks_error
    r["recorded"] = [{"name": n, "label": rec.label, "path": rec.path, "time": rec.time_note, "columns": [c for c in rec.frame.columns if c != "time"],
                      "ignored": list(rec.ignored), "resolution": rec.resolution} for n, rec in result.recordings.items()]
    r["band"] = _band_section(result)
    r["entry"] = _entry_rows(frames)
    band = (*case.band.members, case.band.name) if case.band is not None else ()
    r["plots"] = _plots(frames, {p: d for p, d in result.differences.items() if p.partition("-")[2] not in band}, result.model)
    r["plots"] += _band_plots(result)
    r["seconds"] = result.seconds + time.perf_counter() - t0
    return r


def sections(results) -> list[dict]:
    """The sections of results flown by harness.pipeline.fly_cases, those
    drawn in its workers (`then=section`) as they are."""
    return [r.extra if isinstance(r.extra, dict) else section(r) for r in results]


# --------------------------------------------------------------------------
# Verdicts


def gate_verdict(r) -> tuple[bool | None, str]:
    if r.get("checks_error"):
        return False, r["checks_error"]
    checks = r.get("checks")
    if checks is None:
        return None, "not judged"
    if not checks:
        return None, "no tolerances"
    failed = [c.name for c in checks if not c.passed]
    if failed:
        return False, f"{len(failed)} of {len(checks)} fail: {', '.join(failed)}"
    return True, f"all {len(checks)} tolerances pass"


def identity_verdict(r) -> tuple[bool | None, str]:

    rows = r.get("identity")
    if rows is None:
        return None, "n/a (needs afrc and jsbsim)"
    bad = identity.failures(rows)
    if bad:
        return False, "fails: " + ", ".join(x["quantity"] for x in bad)
    expected = [x["quantity"] for x in rows if not x["passed"]]
    return True, "pass" + (f" (expected: {', '.join(expected)})" if expected else "")


def band_verdict(r) -> tuple[bool | None, str]:
    b = r.get("band")
    if not b:
        return None, "no band"
    parts, ok = [], True
    for engine, metrics in b["engines"].items():
        judged = [m for m in metrics.values() if not math.isnan(m["band_ratio"])]
        inside = sum(m["band_ratio"] <= 1.0 for m in judged)
        ok &= inside == len(judged)
        parts.append(f"{engine} {inside}/{len(judged)}")
    return ok, f"inside the band {b['name']}: " + ", ".join(parts)


def _worst(r, quantity):
    m = (r.get("metrics") or {}).get("afrc-jsbsim", {}).get(quantity)
    return None if m is None else m["max"]


def _g(x, digits=3):
    if x is None:
        return ""
    return "n/a" if math.isnan(x) else f"{x:.{digits}g}"  # NaN: a quantity one engine has not got


# --------------------------------------------------------------------------
# Content as (kind, payload) blocks, rendered to HTML and to markdown


def _summary(results):
    header = ["case", "title", "engines", "gate", "t=0 identity", "afrc-jsbsim max position, ft", "afrc-jsbsim max attitude, rad", "band"]
    rows = []
    for r in results:
        if r.get("bad_input"):
            rows.append([(r["name"], None), (f"unusable input: {r['error']}", False), ("", None), ("", None), ("", None), ("", None), ("", None), ("", None)])
            continue
        g, i, n = gate_verdict(r), identity_verdict(r), band_verdict(r)
        if r.get("error"):
            g = (False, f"{g[1]}; engine failed: {r['error']}")
        rows.append([(r["name"], None), (r.get("title", ""), None), (", ".join(r.get("engines", [])), None), (g[1], g[0]), (i[1], i[0]), (_g(_worst(r, "position_error_ft")), None), (_g(_worst(r, "attitude_error_rad")), None), (n[1], n[0])])
    return header, rows


def _case_blocks(r):
    """[(kind, payload)]: ("h3", text), ("p", text), ("table", (caption, header, rows)), ("plot", (key, title, png))."""
    out = []
    if r.get("bad_input"):
        return [("p", f"Unusable input: {r['error']}")]
    if "settings" not in r:  # it never came back: past its wall-time limit, or its worker died
        return [("p", f"Not flown: {r['error']}")]
    s = r["settings"]
    out.append(("p", f"{r.get('title', '')}.  Verifies: {', '.join(r['verifies'])}."))
    if r.get("error"):
        out.append(("p", f"Engine failure: {r['error']} (the other engines are reported)."))
    out.append(("h3", "Engines and settings"))
    rows = [[(k, None), (v, None)] for k, v in s["integrators"].items()]
    out.append(("table", ("Integrators", ["engine", "integrators"], rows)))
    rows = [
        ["vehicle", s["vehicle"]], ["planet preset", s["planet"]], ["semi-major axis a, ft", f"{s['a_ft']:.10g}"], ["semi-minor axis b, ft", f"{s['b_ft']:.10g}"],
        ["GM, ft^3/s^2", f"{s['gm_ft3_s2']:.12g}"], ["omega, rad/s", f"{s['omega_rad_s']:.10g}"], ["gravity model", s["gravity"]],
        ["dt, s", f"{s['dt_s']:g} ({s['steps']} steps)"], ["output dt, s", f"{s['output_dt_s']:g}"], ["duration, s", f"{s['duration_s']:g}"],
    ]  # fmt: skip
    out.append(("table", ("Planet and timing", ["setting", "value"], [[(a, None), (b, None)] for a, b in rows])))
    out.append(("h3", "t = 0 identity (afrc - jsbsim)"))
    if r.get("identity") is None:
        out.append(("p", "Not checked: the case does not fly both afrc and jsbsim."))
    else:
        rows = []
        for x in r["identity"]:
            verdict = ("ok", True) if x["passed"] else ((f"expected: {x['expected']}", True) if x["expected"] else ("FAILS", False))
            rows.append([(x["quantity"], None), (f"{x['difference']:.3g}", None), (f"{x['limit']:.0e}", None), (x["unit"], None), verdict])
        out.append(("table", ("t=0 identity", ["quantity", "afrc - jsbsim", "limit", "unit", "verdict"], rows)))
    out.append(("h3", "Metrics per pair"))
    checks = {(c.pair, c.quantity, c.metric): c for c in r.get("checks", [])}
    if r.get("checks_error"):
        out.append(("p", f"Tolerances not judged: {r['checks_error']}"))
    against_band = (*r["band"]["members"], r["band"]["name"]) if r.get("band") else ()
    for pair, m in (r.get("metrics") or {}).items():
        if pair.partition("-")[2] in against_band:
            continue  # in the band's tables below
        rows = []
        for q, v in m.items():
            tol = [c for (p, qq, _), c in checks.items() if p == pair and qq == q]
            row = [(q, None), (_g(v["max"]), None), (_g(v["t_max"]), None), (_g(v["final"]), None), (_g(v["rms"]), None)]
            if tol:
                c = tol[0]
                row += [(f"{c.metric} <= {c.limit:.3g}", None), ("pass" if c.passed else f"FAIL: {c.why}", c.passed)]
            else:
                row += [("", None), ("", None)]
            rows.append(row)
        out.append(("table", (f"metrics {pair}", [f"{pair}: quantity", "max |value|", "t of max, s", "final", "RMS", "tolerance", "verdict"], rows)))
        for c in r.get("checks", []):
            if c.pair == pair:
                out.append(("p", f"Tolerance {c.name} ({c.quantity} {c.metric} <= {c.limit:.3g}): {c.reason}"))
    if r.get("recorded"):
        out.append(("h3", "Recorded engines"))
        out.append(("p", "Trajectory files played back at the output times (harness.engines.recorded): a not-a-knot cubic spline for the kinematic "
                         "states, linear for the rest; only the columns each file has are compared (n/a for the others).  Resolution: half a unit "
                         "in the last printed digit (or of the stored float) at the column's largest value."))  # fmt: skip
        rows = [[(x["name"], None), (x["label"], None), (Path(x["path"]).name, None), (x["time"], None), (str(len(x["columns"])), None),
                 (_g(x["resolution"].get("altitudeMsl_ft")), None), (_g(x["resolution"].get("gePosition_ft_X")), None),
                 (", ".join(x["ignored"]) or "none", None)] for x in r["recorded"]]  # fmt: skip
        out.append(("table", ("recorded", ["recorded engine", "label", "file", "time stamps", "columns", "altitude resolution, ft",
                                           "position resolution, ft", "ignored columns"], rows)))  # fmt: skip
    b = r.get("band")
    if b:
        out.append(("h3", f"Against the band {b['name']} ({b['label']})"))
        out.append(("p", f"Each engine's worst distance over the case's output times, 0 to {b['span_s']:g} s, from the median of {', '.join(b['members'])} (harness.compare.band), the band's worst "
                         "spread (max - min of the members) and its floor (what the files resolve: their printed digits, the double spacing at the "
                         "Earth's radius); ratio = distance / max(spread, floor), inside the band at <= 1.  Then the worst |difference| from each member."))  # fmt: skip
        for m, note in b["notes"].items():
            if note != "as logged":
                out.append(("p", f"{m} ({b['labels'].get(m, m)}): time {note}."))
        for engine, metrics in b["engines"].items():
            pair = f"{engine}-{b['name']}"
            header = ["quantity", "band spread", "floor", "distance from median", "ratio", *[f"vs {m}" for m in b["members"]], "verdict", "tolerance", "gate"]
            rows = []
            for q, x in metrics.items():
                ratio = x["band_ratio"]
                verdict = ("n/a", None) if math.isnan(ratio) else (("inside", True) if ratio <= 1.0 else (f"outside, {ratio:.3g} x", False))
                per = b["vs_member"][engine].get(q, {})
                tol = [c for (p, qq, _), c in checks.items() if p == pair and qq == q]
                gate = [(f"{tol[0].metric} <= {tol[0].limit:.3g}", None), ("pass" if tol[0].passed else f"FAIL: {tol[0].why}", tol[0].passed)] if tol else [("", None), ("", None)]
                rows.append([(q, None), (_g(x["band_width"]), None), (_g(x["floor"]), None), (_g(x["max"]), None), (_g(ratio), None),
                             *[(_g(per[m]) if m in per else "n/a", None) for m in b["members"]], verdict, *gate])  # fmt: skip
            out.append(("table", (f"band {engine}", [f"{engine}: {header[0]}", *header[1:]], rows)))
            for c in r.get("checks", []):
                if c.pair == pair:
                    out.append(("p", f"Tolerance {c.name} ({c.quantity} {c.metric} <= {c.limit:.3g}): {c.reason}"))
    if r.get("entry"):
        out.append(("h3", "Entry: heating and loads"))
        out.append(("p", "Chapman's stagnation-point heat rate and the load factors of seed 001 (harness.models.entry); heat load: the heat rate integrated over the run "
                         "(trapezoids on the output times); ranges from the engine's own start point and azimuth, crossrange positive left."))  # fmt: skip
        header = ["engine", "peak heat rate, BTU/(ft^2 s)", "at, s", "heat load, BTU/ft^2", "peak load factor, g", "at, s", "downrange, ft", "crossrange, ft"]
        rows = [[(x["engine"], None), (_g(x["peak_heat_rate"], 4), None), (_g(x["t_peak_heat_rate"]), None), (_g(x["heat_load"], 4), None),
                 (_g(x["peak_load_factor"], 4), None), (_g(x["t_peak_load_factor"]), None), (_g(x["downrange_ft"], 7), None), (_g(x["crossrange_ft"], 5), None)]
                for x in r["entry"]]  # fmt: skip
        out.append(("table", ("entry", header, rows)))
    if r.get("plots"):
        out.append(("h3", "Plots"))
        for key, title, png in r["plots"]:
            out.append(("plot", (key, title, png)))
    if r.get("explain"):
        out += explain_blocks(r["explain"])
    return out


def explain_blocks(e) -> list:
    """`harness report --explain`: the attribution table (forward order),
    the waterfall chart and the convergence plots (harness.explain)."""
    from harness.sinks import explanation

    a = e["attribution"]
    units = explanation.UNITS
    out = [("h3", f"Why {a['pair']} differ (harness explain)"),
           ("p", "From the first engine as flown, one modelling choice at a time switched to the second's and flown; "
                 f"the residual is what is left.  Residual / gap: {', '.join(f'{q} {_g(v)}' for q, v in a['residual_fraction'].items())}.")]
    rows = [[("gap as flown", None), *((_g(a["gap"][q]["max"]), None) for q in units), ("", None)]]
    rows += [[(f"- {r['cause']}", None), *((_g(r["moves"][q]["max"]), None) for q in units), (r["why"], None)] for r in a["forward"]]
    rows.append([("= residual", None), *((_g(a["residual"][q]["max"]), None) for q in units), ("", None)])
    out.append(("table", ("explain", ["cause", *units, "what changes"], rows)))
    out.append(("plot", ("waterfall", "The gap and what each cause moves", explanation.waterfall_png(e))))
    out.append(("plot", ("convergence", "Convergence of each fixed-step engine in dt", explanation.convergence_png(e))))
    return out


CSS = """
body { font-family: sans-serif; font-size: 13px; margin: 1.5em; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1em 0; }
th, td { border: 1px solid #bbb; padding: 2px 6px; text-align: left; vertical-align: top; }
th { background: #eee; }
td.pass { background: #dff3df; } td.fail { background: #f8d7d7; }
h2 { border-top: 2px solid #888; padding-top: 0.5em; margin-top: 2em; }
img { display: inline-block; margin: 2px; border: 1px solid #ddd; }
.plot { display: inline-block; vertical-align: top; }
"""


def html_table(header, rows, cls=""):
    e = html.escape
    lines = [f'<table class="{cls}">', "<tr>" + "".join(f"<th>{e(str(h))}</th>" for h in header) + "</tr>"]
    for row in rows:
        cells = []
        for text, ok in row:
            klass = "" if ok is None else (' class="pass"' if ok else ' class="fail"')
            cells.append(f"<td{klass}>{e(str(text))}</td>")
        lines.append("<tr>" + "".join(cells) + "</tr>")
    lines.append("</table>")
    return "\n".join(lines)


def _anchor(name):
    return "case-" + "".join(c if c.isalnum() or c in "-_" else "-" for c in name)


def render_html(results, title="harness report") -> str:
    e = html.escape
    parts = [f"<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{e(title)}</title><style>{CSS}</style></head><body>"]
    parts.append(f"<h1>{e(title)}</h1>")
    parts.append('<h2 id="summary">Summary</h2>')
    header, rows = _summary(results)
    parts.append(html_table(header, rows, "summary"))
    for r in results:
        parts.append(f'<h2 id="{_anchor(r["name"])}">{e(r["name"])}</h2>')
        for kind, payload in _case_blocks(r):
            if kind == "h3":
                parts.append(f"<h3>{e(payload)}</h3>")
            elif kind == "p":
                parts.append(f"<p>{e(payload)}</p>")
            elif kind == "table":
                caption, header, rows = payload
                parts.append(html_table(header, rows, caption.split()[0].replace("=", "")))
            elif kind == "plot":
                key, ptitle, png = payload
                b64 = base64.b64encode(png).decode("ascii")
                parts.append(f'<div class="plot"><img alt="{e(ptitle)}" title="{e(ptitle)}" src="data:image/png;base64,{b64}"></div>')
    parts.append("</body></html>\n")
    return "\n".join(parts)


def _md_cell(text, ok):
    text = str(text).replace("|", "\\|").replace("\n", " ")
    if ok is False and text:
        return f"**{text}**"
    return text


def md_table(header, rows):
    lines = ["| " + " | ".join(str(h).replace("|", "\\|") for h in header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(_md_cell(t, ok) for t, ok in row) + " |" for row in rows]
    return "\n".join(lines)


def render_markdown(results, plots_dir: Path, title="harness report") -> str:
    """The markdown report; writes the plots into plots_dir (relative links)."""
    plots_dir.mkdir(parents=True, exist_ok=True)
    parts = [f"# {title}", "", "## Summary", ""]
    header, rows = _summary(results)
    parts += [md_table(header, rows), ""]
    for r in results:
        parts += [f"## {r['name']}", ""]
        for kind, payload in _case_blocks(r):
            if kind == "h3":
                parts += [f"### {payload}", ""]
            elif kind == "p":
                parts += [payload, ""]
            elif kind == "table":
                _, header, rows = payload
                parts += [md_table(header, rows), ""]
            elif kind == "plot":
                key, ptitle, png = payload
                name = f"{r['name']}_{key}.png"
                (plots_dir / name).write_bytes(png)
                parts += [f"![{ptitle}]({plots_dir.name}/{name})", ""]
    return "\n".join(parts)


def write_report(results, out: Path) -> tuple[Path, Path]:

    out.mkdir(parents=True, exist_ok=True)
    html_text = render_html(results)
    md_text = render_markdown(results, out / "plots")
    atomic_write(out / "report.html", lambda tmp: Path(tmp).write_text(html_text, encoding="utf-8"))
    atomic_write(out / "report.md", lambda tmp: Path(tmp).write_text(md_text, encoding="utf-8"))
    return out / "report.html", out / "report.md"
