"""The human-readable report of a set of cases: `harness report CASE|FOLDER...
--out DIR` writes DIR/report.html (self-contained: every plot embedded, the
interactive ones with plotly.js inlined; no external file or URL) and
DIR/report.md (the same content, the plots as PNG files in DIR/plots/),
both from the Jinja2 templates in harness/sinks/templates/.

What a reader sees, in order: the verdict banner (how many cases pass, and
each failure with its reason, linked); the summary table, one row per case
linking to its section; per case its story (what it verifies, its verdict,
the differences of every pair on log scales, zoomable in the HTML, and the
engines overlaid: the flight, the Euler angles), then the evidence behind
it in collapsed sections: the engines and their settings, the t = 0 identity
table (harness.compare.identity), the metrics of every engine pair
(harness.compare) with the case's tolerances judged
(harness.compare.tolerances), the recorded engines, each engine against the
case's [band] of recorded engines (harness.compare.band: the NESC SIMs of
the NESC cases) with its plots, and the same-point model plots; last the
provenance of every case (file hashes, versions, git revision).  Plots:
harness.sinks.plots; colours: harness.sinks.palette.

Content is plain data: a case's section (`section`, drawn in the worker
process that flew it) and (kind, payload) blocks: ("h2"|"h3"|"p", text),
("table", (caption, header, rows)) with rows of (text, verdict) cells
(verdict True, False, "warn" or None) or (text, verdict, link),
("plot", (key, title, png)), ("links", [(text, [(label, href)])]).  The
sweep report (harness.sinks.sweep) renders its blocks with the same
templates.

A bad case file is one line on stderr naming the file (exit 2); the other
cases are still reported.
"""

from __future__ import annotations

import base64
import math
import re
import time
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from harness.compare import identity
from harness.engines import ENGINES
from harness.sinks import plots as figures
from harness.sinks.files import atomic_write

# The plots of a case's story (in this order), and those of its details.
STORY_PLOTS = ("differences", "flight", "euler", "entry")
MODEL_PLOTS = ("gravity_models", "geodesy")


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


def _plots(result, differences) -> list[tuple[str, str, bytes]]:
    """The figures of a case; `differences`: its pairs' (Result.pair_differences)."""
    frames = result.frames
    drawn = [
        ("differences", "How far apart each pair is: position, altitude and attitude differences", figures.differences_png(differences) if differences else None),
        ("flight", "The engines overlaid: altitude, airspeed, Mach, angle of attack, dynamic pressure, ground track", figures.flight_png(frames)),
        ("euler", "The engines overlaid: Euler angles", figures.euler_png(frames)),
        ("entry", "Entry: heat rate and load factors", figures.entry_png(frames, HEAT_RATE)),
    ]
    if result.model is not None:
        drawn += [("gravity_models", "Same-point gravitation differences", figures.gravity_png(result.model)),
                  ("geodesy", "Same-point geodesy errors (against the bisection oracle)", figures.geodesy_png(result.model))]
    return [p for p in drawn if p[2] is not None] + figures.band_pngs(result)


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
    differences = result.pair_differences()
    r["plots"] = _plots(result, differences)
    r["interactive"] = figures.differences_plotly(differences)
    r["provenance"] = dict(result.provenance)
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
    skipped = sum(bool(c.skipped) for c in checks)
    if failed:
        return False, f"{len(failed)} of {len(checks)} fail: {', '.join(failed)}"
    if skipped == len(checks):
        return None, f"all {skipped} tolerances skipped (their engines not flown)"
    return True, f"all {len(checks) - skipped} tolerances pass" + (f" ({skipped} skipped: their engines not flown)" if skipped else "")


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
    # shown, not judged: the case's tolerances on its band pairs are the gate's (gate_verdict)
    return (True if ok else "warn"), f"inside the band {b['name']}: " + ", ".join(parts) + ("" if ok else " (shown, not a tolerance)")


def _worst(r, quantity):
    m = (r.get("metrics") or {}).get("afrc-jsbsim", {}).get(quantity)
    return None if m is None else m["max"]


def _g(x, digits=3):
    if x is None:
        return ""
    return "n/a" if math.isnan(x) else f"{x:.{digits}g}"  # NaN: a quantity one engine has not got


def case_verdict(r) -> tuple[bool | None, str]:
    """The one verdict of a case: it fails on unusable input, an engine's
    failure, a failed tolerance or a failed identity check; it passes when
    its tolerances were judged and every one holds; otherwise (no
    tolerances) it is not judged."""
    if r.get("bad_input"):
        return False, f"unusable input: {r['error']}"
    if "settings" not in r:  # it never came back: past its wall-time limit, or its worker died
        return False, f"not flown: {r['error']}"
    g, i = gate_verdict(r), identity_verdict(r)
    why = [text for ok, text in (g, i) if ok is False]
    if r.get("error"):
        why.insert(0, f"engine failed: {r['error']}")
    if why:
        return False, "; ".join(why)
    if g[0] is None:
        return None, g[1]
    return True, g[1] + ("" if i[0] is None else "; t = 0 identity holds")



# --------------------------------------------------------------------------
# The view: the banner, the summary, each case's story and details


def _anchor(name):
    """A case's element id: its name, every character but ASCII letters,
    digits, '-' and '_' written as ~<hex>~, so two names never share one
    ("h.a" -> case-h~2e~a, "h-a" -> case-h-a)."""
    return "case-" + "".join(c if (c.isascii() and c.isalnum()) or c in "-_" else f"~{ord(c):x}~" for c in name)


def _anchors(results) -> list[str]:
    """Each section's anchor, unique in the report: a name twice (two
    unreadable files of one stem) gets ~2, ~3 ... (never an _anchor)."""
    out, seen = [], {}
    for r in results:
        a = _anchor(r["name"])
        seen[a] = seen.get(a, 0) + 1
        out.append(a if seen[a] == 1 else f"{a}~{seen[a]}")
    return out


def _banner(results, anchors) -> dict:
    verdicts = [(r, a, case_verdict(r)) for r, a in zip(results, anchors)]
    failed = [{"name": r["name"], "anchor": a, "why": why} for r, a, (ok, why) in verdicts if ok is False]
    unjudged = [{"name": r["name"], "anchor": a, "why": why} for r, a, (ok, why) in verdicts if ok is None]
    passed = sum(ok is True for _, _, (ok, _) in verdicts)
    n = len(results)
    headline = (f"{passed} of {n} cases pass" + (f", {len(failed)} fail" if failed else "")
                + (f", {len(unjudged)} not judged (no tolerances)" if unjudged else ""))
    return {"ok": False if failed else (True if passed == n else None), "headline": headline, "failed": failed, "unjudged": unjudged}


def _summary(results, anchors):
    header = ["case", "verdict", "title", "engines", "gate", "t=0 identity", "afrc-jsbsim max position, ft", "afrc-jsbsim max attitude, rad", "band"]
    rows = []
    for r, anchor in zip(results, anchors):
        link = "#" + anchor
        v = case_verdict(r)
        verdict = ("pass" if v[0] else "FAIL" if v[0] is False else "not judged", v[0])
        if r.get("bad_input") or "settings" not in r:
            rows.append([(r["name"], None, link), ("FAIL", False), (v[1], None), *[("", None)] * 6])
            continue
        g, i, n = gate_verdict(r), identity_verdict(r), band_verdict(r)
        rows.append([(r["name"], None, link), verdict, (r.get("title", ""), None), (", ".join(r.get("engines", [])), None), (g[1], g[0]), (i[1], i[0]),
                     (_g(_worst(r, "position_error_ft")), None), (_g(_worst(r, "attitude_error_rad")), None), (n[1], n[0])])  # fmt: skip
    return header, rows


def _groups(blocks) -> list[tuple[str, list]]:
    """Blocks split at each ("h3", title): [(title, blocks)]."""
    out = []
    for kind, payload in blocks:
        if kind == "h3":
            out.append((payload, []))
        elif out:
            out[-1][1].append((kind, payload))
    return out


def _case_view(r, anchor: str) -> dict:
    ok, why = case_verdict(r)
    intro, story = [], []
    if "settings" in r:
        intro.append(("p", f"{r.get('title', '')}.  Verifies: {', '.join(r['verifies'])}."))
        if r.get("error"):
            intro.append(("p", f"Engine failure: {r['error']} (the other engines are reported)."))
        story += [("plot", p) for key in STORY_PLOTS for p in r.get("plots", ()) if p[0] == key]
    details = _groups(_detail_blocks(r))
    if r.get("explain"):
        story += explain_blocks(r["explain"])
    return {"name": r["name"], "anchor": anchor, "verdict": (ok, why), "intro": intro, "story": story, "details": details,
            "interactive": r.get("interactive")}


def _provenance(results) -> dict:
    """What every case shares (versions, revision) once; the files per case."""
    provenances = [r["provenance"] for r in results if r.get("provenance")]
    keys = sorted({k for p in provenances for k in p if k.startswith("version_") or k in ("git_revision", "python")})
    common = [(k, provenances[0][k]) for k in keys if provenances and all(p.get(k) == provenances[0].get(k) for p in provenances)]
    varying = [k for k in keys if k not in dict(common)]
    header = ["case", "case file", "sha256", "aircraft file", "sha256", *varying]
    rows = [[(p.get("case", ""), None), (p.get("case_file", ""), None), (p.get("case_file_sha256", ""), None), (p.get("aircraft_file", ""), None),
             (p.get("aircraft_file_sha256", ""), None), *((p.get(k, ""), None) for k in varying)] for p in provenances]  # fmt: skip
    return {"common": [[(k, None), (v, None)] for k, v in common], "header": header, "rows": rows}

def _detail_blocks(r):
    """The tables behind a case's verdict and its other plots, each group
    headed by an ("h3", title) block: [(kind, payload)] as in the module's
    docstring."""
    out = []
    if "settings" not in r:
        return out
    s = r["settings"]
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
        out += [("plot", p) for p in r.get("plots", ()) if p[0].startswith("band_")]
    if r.get("entry"):
        out.append(("h3", "Entry: heating and loads"))
        out.append(("p", "Chapman's stagnation-point heat rate and the load factors of seed 001 (harness.models.entry); heat load: the heat rate integrated over the run "
                         "(trapezoids on the output times); ranges from the engine's own start point and azimuth, crossrange positive left."))  # fmt: skip
        header = ["engine", "peak heat rate, BTU/(ft^2 s)", "at, s", "heat load, BTU/ft^2", "peak load factor, g", "at, s", "downrange, ft", "crossrange, ft"]
        rows = [[(x["engine"], None), (_g(x["peak_heat_rate"], 4), None), (_g(x["t_peak_heat_rate"]), None), (_g(x["heat_load"], 4), None),
                 (_g(x["peak_load_factor"], 4), None), (_g(x["t_peak_load_factor"]), None), (_g(x["downrange_ft"], 7), None), (_g(x["crossrange_ft"], 5), None)]
                for x in r["entry"]]  # fmt: skip
        out.append(("table", ("entry", header, rows)))
    models = [p for p in r.get("plots", ()) if p[0] in MODEL_PLOTS]
    if models:
        out.append(("h3", f"Same-point models along {r.get('model_engine', 'the first engine')}'s trajectory"))
        out.append(("p", "Gravity models and geodesy methods evaluated at one engine's positions (harness.compare.differences.model_differences): "
                         "what the models disagree by at the same point, apart from where the trajectories have gone."))  # fmt: skip
        out += [("plot", p) for p in models]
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
body { font-family: system-ui, sans-serif; font-size: 14px; margin: 0 auto; max-width: 1500px; padding: 1em 1.5em; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1em 0; }
th, td { border: 1px solid #bbb; padding: 2px 6px; text-align: left; vertical-align: top; }
th { background: #eee; }
td.pass, .verdict.pass { background: #dff3df; } td.fail, .verdict.fail { background: #f8d7d7; } td.warn, .verdict.warn { background: #fff1c9; }
.banner { padding: 0.8em 1em; border-radius: 6px; margin: 1em 0; font-size: 16px; border: 1px solid #999; background: #eee; }
.banner.pass { background: #dff3df; border-color: #5a5; } .banner.fail { background: #f8d7d7; border-color: #c55; }
.verdict { padding: 0.4em 0.8em; display: inline-block; border-radius: 4px; background: #eee; }
h2 { border-top: 2px solid #888; padding-top: 0.5em; margin-top: 2em; }
details { margin: 0.4em 0; border: 1px solid #ddd; border-radius: 4px; padding: 0.3em 0.8em; }
summary { cursor: pointer; font-weight: bold; }
img { max-width: 100%; margin: 4px 0; border: 1px solid #ddd; }
figure { margin: 0.5em 0; } figcaption { font-size: 13px; color: #444; }
.interactive { width: 100%; max-width: 1100px; }
.meta, .back { color: #555; font-size: 12px; }
"""


# --------------------------------------------------------------------------
# Rendering (Jinja2 templates)


def _environment(markdown: bool):
    import jinja2

    env = jinja2.Environment(loader=jinja2.PackageLoader("harness.sinks", "templates"), autoescape=not markdown,
                             trim_blocks=True, lstrip_blocks=True, keep_trailing_newline=True, undefined=jinja2.StrictUndefined)
    env.filters["mdcell"] = env.filters["mdinline"] = _md_inline
    env.filters["md"] = _md_block
    env.filters["css_class"] = lambda caption: "".join(c for c in (caption.split() or [""])[0] if c.isalnum() or c in "-_")
    env.filters["verdict_class"] = lambda ok: {True: "pass", False: "fail", "warn": "warn"}.get(ok, "")
    return env


def _md_inline(text):
    """Text from a case file (names, titles, reasons, errors) as inline
    markdown that shows it and nothing else: on one line, no raw HTML or
    entity (a '<' that could open a tag, any '&'), no link, code, emphasis
    or strike-through syntax (an underscore inside a word, as in
    nesc_atmos_01, is none)."""
    text = " ".join(str(text).splitlines()).strip()
    text = text.replace("&", "&amp;")
    text = re.sub(r"<(?=[A-Za-z/!?])", "&lt;", text)
    text = re.sub(r"([\\`*\[\]|~])", r"\\\1", text)
    return re.sub(r"(?<![A-Za-z0-9])_|_(?![A-Za-z0-9])", r"\\_", text)


def _md_block(text):
    """The same, at the start of a block: a leading '#', '>', '-', '+', '=',
    '1.' would make it a heading, quote or list."""
    text = re.sub(r"^(\d+)([.)])", r"\1\\\2", _md_inline(text))  # "1." -> "1\.": a digit is no escapable character
    return re.sub(r"^([#>+=-])", r"\\\1", text)


def with_sources(blocks, src):
    """Plot payloads (key, title, png) as (key, title, src(key, png))."""
    return [(k, (p[0], p[1], src(p[0], p[2])) if k == "plot" else p) for k, p in blocks]


def data_uri(_key, png: bytes) -> str:
    return "data:image/png;base64," + base64.b64encode(png).decode("ascii")


def render(template: str, markdown: bool, **view) -> str:
    """A report template (harness/sinks/templates/) rendered with `view`;
    HTML reports get CSS and, when `plotly` is set, plotly.js inlined."""
    if not markdown:
        view.setdefault("css", CSS)
        if view.get("plotly"):
            from plotly.offline import get_plotlyjs

            view["plotly_js"] = get_plotlyjs()
    return _environment(markdown).get_template(template).render(**view)


def _view(results, src) -> dict:
    anchors = _anchors(results)
    header, rows = _summary(results, anchors)
    cases = []
    for r, anchor in zip(results, anchors):
        c = _case_view(r, anchor)
        c["story"] = with_sources(c["story"], lambda key, png, n=r["name"]: src(f"{n}_{key}", png))
        c["details"] = [(title, with_sources(b, lambda key, png, n=r["name"]: src(f"{n}_{key}", png))) for title, b in c["details"]]
        cases.append(c)
    return {"title": "harness report", "generated": datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC"), "banner": _banner(results, anchors),
            "summary": {"header": header, "rows": rows}, "cases": cases, "provenance": _provenance(results),
            "plotly": any(c["interactive"] for c in cases)}


def render_html(results) -> str:
    return render("report.html.j2", False, **_view(results, data_uri))


def render_markdown(results, plots_dir: Path) -> str:
    """The markdown report; writes the plots into plots_dir (relative links)."""
    plots_dir.mkdir(parents=True, exist_ok=True)

    def src(name, png):
        (plots_dir / f"{name}.png").write_bytes(png)
        return f"{plots_dir.name}/{name}.png"

    return render("report.md.j2", True, **_view(results, src))


def write_report(results, out: Path) -> tuple[Path, Path]:
    out.mkdir(parents=True, exist_ok=True)
    html_text = render_html(results)
    md_text = render_markdown(results, out / "plots")
    atomic_write(out / "report.html", lambda tmp: Path(tmp).write_text(html_text, encoding="utf-8"))
    atomic_write(out / "report.md", lambda tmp: Path(tmp).write_text(md_text, encoding="utf-8"))
    return out / "report.html", out / "report.md"
