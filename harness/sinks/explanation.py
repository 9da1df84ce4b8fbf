"""What `harness explain` writes (harness.explain): explain.json (every
ladder rung and switch with its figures), explain.md (the tables and the
plots), waterfall.png (the gap, what each cause moves, the residual),
convergence.png (each engine's successive differences against dt, log-log,
with its fitted order) and explain.rrd (the gap after each switch as a
time series, /explain/<order>/<k cause>/<quantity>)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from harness.sinks.files import atomic_write, write_json

UNITS = {"position_error_ft": "ft", "altitude_ft": "ft", "attitude_error_rad": "rad"}


def _g(x) -> str:
    return "n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.3g}"


def table(explanation: dict) -> str:
    """The attribution as plain text, forward order (what `harness explain`
    prints)."""
    a = explanation["attribution"]
    lines = [f"{explanation['case']}: {a['pair']} gap and its causes (max over the run; forward order)"]
    lines.append(f"  {'':<34}" + "".join(f" {q:>22}" for q in UNITS))
    lines.append(f"  {'gap as flown':<34}" + "".join(f" {_g(a['gap'][q]['max']):>22}" for q in UNITS))
    for rung in a["forward"]:
        lines.append(f"  {'- ' + rung['cause']:<34}" + "".join(f" {_g(rung['moves'][q]['max']):>22}" for q in UNITS))
    lines.append(f"  {'= residual':<34}" + "".join(f" {_g(a['residual'][q]['max']):>22}" for q in UNITS))
    lines.append(f"  {'residual / gap':<34}" + "".join(f" {_g(a['residual_fraction'][q]):>22}" for q in UNITS))
    return "\n".join(lines)


def markdown(explanation: dict, plots: dict[str, str]) -> str:
    a = explanation["attribution"]
    out = [f"# Why {a['pair']} differ: {explanation['case']}", "",
           f"dt = {explanation['dt_s']:g} s.  Every figure is the max over the run of the quantity's difference.", ""]
    out += ["## Attribution", "", "Each switch changes one modelling choice of the first engine to the second's and flies the result; "
            "`moves` is how much it shrinks the gap.", ""]
    for order in ("forward", "reverse"):
        out += [f"### {order} order", "", "| cause | " + " | ".join(f"{q} moves" for q in UNITS) + " | " + " | ".join(f"{q} after" for q in UNITS) + " | what changes |",
                "|---|" + "---|" * (2 * len(UNITS) + 1)]
        out.append("| gap as flown | " + " | ".join("" for _ in UNITS) + " | " + " | ".join(_g(a["gap"][q]["max"]) for q in UNITS) + " | |")
        for r in a[order]:
            out.append(f"| {r['cause']} | " + " | ".join(_g(r["moves"][q]["max"]) for q in UNITS) + " | "
                       + " | ".join(_g(r["gap_after"][q]["max"]) for q in UNITS) + f" | {r['why']} |")
        out.append("")
    out += ["Residual, as a fraction of the gap: " + ", ".join(f"{q} {_g(v)}" for q, v in a["residual_fraction"].items()) + ".", ""]
    out += ["Choices both engines make alike (not flown):", ""] + [f"- {s}" for s in a["same"]] + [""]
    out += ["## Convergence", "", "The truth (reference, DOP853) against itself at 100 times its rtol: "
            + ", ".join(f"{q} {_g(v)}" for q, v in explanation["truth_error"].items()) + ".", ""]
    out += ["| engine | theory | observed orders (position) | asymptotic | integration error at dt, ft | model difference (limit - truth), ft | successive differences, ft |",
            "|---|---|---|---|---|---|---|"]
    for e in explanation["convergence"]:
        p = e["quantities"]["position_error_ft"]
        note = "yes" if p["asymptotic"] else ("no: round-off" if p["round_off"] else "no")
        out.append(f"| {e['engine']} | {e['theoretical_order']} | {', '.join(_g(o) for o in p['observed_orders'])} | {note} | "
                   f"{_g(p['integration_error_at_dt'])} | {_g(p['model_difference'])} | "
                   f"{', '.join(_g(d) for d in p['successive_differences'])} |")
    out += ["", "n/a: the ladder is not in its asymptotic range (or is round-off): no limit is extrapolated from it.", "",
            "| engine | observed orders (attitude) | integration error at dt, rad | model difference, rad |", "|---|---|---|---|"]
    for e in explanation["convergence"]:
        q = e["quantities"]["attitude_error_rad"]
        out.append(f"| {e['engine']} | {', '.join(_g(o) for o in q['observed_orders'])} | {_g(q['integration_error_at_dt'])} | "
                   f"{_g(q['model_difference'])} |")
    out.append("")
    for key, title in (("waterfall", "The gap and its causes"), ("convergence", "Convergence")):
        if key in plots:
            out += [f"![{title}]({plots[key]})", ""]
    return "\n".join(out)


def waterfall_png(explanation: dict, quantity: str = "position_error_ft") -> bytes:
    """Gap -> each cause (forward order) -> residual, as bars."""
    import io

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a = explanation["attribution"]
    labels = ["gap"] + [r["cause"] for r in a["forward"]] + ["residual"]
    level = a["gap"][quantity]["max"]
    bottoms, heights, colors = [0.0], [level], ["#555555"]
    for r in a["forward"]:
        move = r["moves"][quantity]["max"]
        bottoms.append(level - move if move >= 0 else level)
        heights.append(abs(move))
        colors.append("#2ca02c" if move >= 0 else "#d62728")
        level -= move
    bottoms.append(0.0)
    heights.append(a["residual"][quantity]["max"])
    colors.append("#1f77b4")
    fig, ax = plt.subplots(figsize=(8.0, 3.6))
    ax.bar(range(len(labels)), heights, bottom=bottoms, color=colors)
    for k, (b, h) in enumerate(zip(bottoms, heights)):
        ax.text(k, b + h, f"{h:.3g}", ha="center", va="bottom", fontsize=8)
    ax.set_xticks(range(len(labels)), labels, rotation=15, fontsize=8)
    ax.set_ylabel(f"{quantity}, max, {UNITS[quantity]}")
    ax.set_title(f"{explanation['case']}: {a['pair']} {quantity} and what each cause moves", fontsize=9)
    ax.grid(True, axis="y", alpha=0.3)
    buf = io.BytesIO()
    fig.tight_layout()
    fig.savefig(buf, format="png", dpi=100)
    plt.close(fig)
    return buf.getvalue()


def convergence_png(explanation: dict) -> bytes:
    """Successive differences against dt, log-log, each engine with its
    observed order: position and attitude side by side, with the
    round-off floor below which no order is read."""
    import io

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11.0, 4.0))
    for ax, quantity in zip(axes, ("position_error_ft", "attitude_error_rad")):
        floor = None
        for e in explanation["convergence"]:
            q = e["quantities"][quantity]
            d = np.asarray(q["successive_differences"], dtype=float)
            dt = np.asarray(e["dt_s"][: len(d)], dtype=float)
            keep = d > 0
            floor = q["round_off_floor"]
            if keep.any():
                orders = ", ".join(_g(o) for o in q["observed_orders"])
                ax.loglog(dt[keep], d[keep], "o-", lw=1, label=f"{e['engine']} (order {orders}; theory {e['theoretical_order']})")
        if floor:
            ax.axhline(floor, color="grey", ls=":", lw=1, label="round-off floor")
        ax.set(xlabel="dt, s", ylabel=f"max |X(dt) - X(dt/2)|, {UNITS[quantity]}", title=f"{explanation['case']}: {quantity}")
        ax.title.set_fontsize(9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=6)
    buf = io.BytesIO()
    fig.tight_layout()
    fig.savefig(buf, format="png", dpi=100)
    plt.close(fig)
    return buf.getvalue()


DOCUMENT = "/explain/summary"  # the explanation as a markdown TextDocument, in explain.rrd and beside a run of its case in run.rrd


def log_document(rec, document: str) -> None:
    """An explanation's document (`markdown(explanation, {})`: explain.md
    without its images) at DOCUMENT."""
    import rerun as rr

    rec.log(DOCUMENT, rr.TextDocument(document, media_type=rr.MediaType.MARKDOWN), static=True)


def document_tab():
    """The "explain" tab of a blueprint: the explanation's document."""
    import rerun.blueprint as rrb

    return rrb.TextDocumentView(name="explain", origin=DOCUMENT)


def recording_blueprint(explanation: dict):
    """explain.rrd's layout: the explanation, then per order the gap after
    each switch, one view a quantity."""
    import rerun.blueprint as rrb

    from harness.sinks.recording import entity_path, view_title

    rungs = list(explanation["attribution"]["gap_series"])
    tabs = [document_tab()]
    for order in ("forward", "reverse"):
        views = [rrb.TimeSeriesView(name=f"{view_title(q)} after each switch",
                                    contents=[entity_path("explain", *name.split("/", 1), q) for name in rungs if name.startswith(order + "/")])
                 for q in UNITS]
        tabs.append(rrb.Vertical(*views, name=f"{order} order"))
    return rrb.Blueprint(rrb.Tabs(*tabs), rrb.TimePanel(state="collapsed"))


def recording(path: Path, explanation: dict) -> None:
    """explain.rrd: the gap after each switch over time."""
    import os
    import uuid

    import rerun as rr

    from harness.sinks.recording import APPLICATION_ID, entity_path, time_column

    rec = rr.RecordingStream(APPLICATION_ID, recording_id=uuid.uuid4())
    if not rr.is_enabled(rec):
        raise RuntimeError("Rerun logging is disabled (RERUN=off in the environment): no recording written")
    tmp = path.with_name(f".{path.name}.{uuid.uuid4().hex}.tmp")
    try:
        with rec:
            rec.save(tmp, default_blueprint=recording_blueprint(explanation))
            log_document(rec, markdown(explanation, {}))
            for name, frame in explanation["attribution"]["gap_series"].items():
                order, rung = name.split("/", 1)
                for q in UNITS:
                    rec.send_columns(entity_path("explain", order, rung, q), indexes=[time_column(frame)],
                                     columns=rr.Scalars.columns(scalars=frame[q].to_numpy(dtype=float)))
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


FILES = ("explain.json", "waterfall.png", "convergence.png", "explain.md", "explain.rrd")


def write(explanation: dict, out: Path, rrd: bool = True) -> list[str]:
    """Every file into `out`; the names written.  The files an earlier
    explanation left there are removed first, so the folder never mixes
    two; RuntimeError before anything is written when Rerun is off."""
    if rrd:
        import uuid

        import rerun as rr

        if not rr.is_enabled(rr.RecordingStream("harness", recording_id=uuid.uuid4())):
            raise RuntimeError("Rerun logging is disabled (RERUN=off in the environment): use --no-recording")
    out.mkdir(parents=True, exist_ok=True)
    for name in FILES:
        (out / name).unlink(missing_ok=True)
    written = []
    plain = {k: v for k, v in explanation.items() if k != "attribution"}
    plain["attribution"] = {k: v for k, v in explanation["attribution"].items() if k != "gap_series"}
    write_json(plain, out / "explain.json")
    written.append("explain.json")
    plots = {}
    for key, draw in (("waterfall", waterfall_png), ("convergence", convergence_png)):
        png = draw(explanation)
        atomic_write(out / f"{key}.png", lambda tmp, png=png: Path(tmp).write_bytes(png))
        plots[key] = f"{key}.png"
        written.append(f"{key}.png")
    text = markdown(explanation, plots)
    atomic_write(out / "explain.md", lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))
    written.append("explain.md")
    if rrd:
        recording(out / "explain.rrd", explanation)
        written.append("explain.rrd")
    return written
