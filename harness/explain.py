"""`harness explain`: how much of a pair's disagreement each cause makes.

Two parts, each built from variants of one case flown through the pipeline
(harness.pipeline.fly):

1. Convergence.  Every fixed-step engine of the case (afrc with each of its
   methods, jsbsim with the case's integrators and with its best set,
   flightpath) flies a ladder dt, dt/2, dt/4, dt/8.  From the successive
   differences d_k = max_t |X(dt_k) - X(dt_k+1)| of a quantity the
   observed order is p = log2(d_k / d_k+1); it is in the asymptotic range
   when the two estimates agree within 0.3.  The Richardson limit
   X(0) = X(dt/8) + (X(dt/8) - X(dt/4)) / (2^p - 1) (every column,
   elementwise; p the observed order where asymptotic, else the method's
   theoretical order) gives the integration error at the case's dt,
   |X(dt) - X(0)|, and the model difference, |X(0) - truth|: what no step
   size removes.  The truth (the reference, DOP853) flies at its rtol and
   at 100 times it, to show its own error.

2. Attribution.  From engine `a` of the pair as the case flies it, one
   modelling choice at a time is switched to engine `b`'s, each a real
   option of the case (harness.case.Models, [integrator.reference]
   method), and the variant is flown: how much each switch moves the gap
   |a - b| (its max and final value of position, altitude and attitude),
   in the order applied and in the reverse order.  What is left after the
   last switch is the residual: what the harness cannot explain.  The
   choices both engines make alike are listed, not flown.

Each flight is cached by a content hash of its resolved case, its engine,
its aircraft file and the harness source, so a rerun after changing one
option flies only what changed.  Flights run in parallel processes.
"""

from __future__ import annotations

import dataclasses
import hashlib
import math
import os
from concurrent.futures import as_completed
from pathlib import Path

import numpy as np
import pandas as pd

from harness import compare
from harness.afrc import multistep
from harness.afrc.multistep import ORDERS as MULTISTEP_ORDERS
from harness.case import Case, render_case
from harness.pipeline import BadInput, fly, load, worker_pool

QUANTITIES = ("position_error_ft", "altitude_ft", "attitude_error_rad")
LADDER = (1, 2, 4, 8)  # dt / k
AFRC_ORDERS = {"tp_rk2": 2, "rk2": 2, "rk4": 4}
# JSBSim's best set here: fourth-order Adams-Bashforth in every group (each
# group's own method; the attitude's too, renormalised by JSBSim)
JSBSIM_BEST = {"rate_rotational": "ab4", "rate_translational": "ab4", "position_rotational": "ab4", "position_translational": "ab4"}
ASYMPTOTIC_TOLERANCE = 0.3  # two order estimates that agree within this are in the asymptotic range
# Round-off: one ulp a step, a random walk over the finest rung's steps, at
# the Earth's radius (3.7e-9 ft, the spacing of doubles at 2.1e7 ft) and on
# a unit quaternion (1.1e-16 rad); successive differences below it are not
# truncation.
ULP_AT_EARTH_RADIUS_FT = 3.7e-9
ULP_UNIT = 1.1e-16


class ExplainError(ValueError):
    pass


# --------------------------------------------------------------------------
# Flights: (label, case variant, engine) -> trajectory, cached


@dataclasses.dataclass(frozen=True)
class Flight:
    label: str
    case: Case
    engine: str

    def key(self) -> str:
        """The content hash of what reaches the engine: the resolved case
        without its path, title, claims, tolerances, recorded engines and wall-time limit, the engine, the
        aircraft file, the harness source and the versions of the packages
        that fly it."""
        flown = dataclasses.replace(self.case, path=Path("case.toml"), title="", verifies=(), tolerances=(), identity={}, recorded=(), band=None, wall_time_limit_s=600.0)
        h = hashlib.sha256()
        h.update("\n".join(render_case(flown).splitlines()[1:]).encode())  # the first line names the file
        h.update(self.engine.encode())
        h.update(Path(self.case.vehicle_xml).read_bytes())
        h.update(_source_hash().encode())
        return h.hexdigest()[:32]


_SOURCE_HASH: str | None = None


def _source_hash() -> str:
    global _SOURCE_HASH
    if _SOURCE_HASH is None:
        from importlib import metadata

        h = hashlib.sha256()
        for path in sorted(Path(__file__).resolve().parent.rglob("*.py")):
            h.update(path.read_bytes())
        for package in ("jsbsim", "numpy", "scipy", "numba"):
            h.update(f"{package} {metadata.version(package)}".encode())
        _SOURCE_HASH = h.hexdigest()
    return _SOURCE_HASH


def _fly_one(flight: Flight, cache: Path | None) -> pd.DataFrame:
    path = cache / f"{flight.key()}.parquet" if cache is not None else None
    if path is not None and path.is_file():
        try:
            return pd.read_parquet(path)
        except Exception:  # a damaged cache file (an interrupted copy, a full disk): fly it again
            path.unlink(missing_ok=True)
    # one engine's trajectory is all a flight gives: the case's recorded engines are not read
    case, vehicle, names = load(dataclasses.replace(flight.case, recorded=(), band=None, tolerances=()), [flight.engine])
    result = fly(case, vehicle, names)
    if result.failures:
        raise ExplainError(f"{flight.label}: {result.failures[flight.engine]}")
    frame = result.frames[flight.engine]
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        frame.to_parquet(tmp, index=False)
        os.replace(tmp, path)
    return frame


def fly_all(flights: list[Flight], cache: Path | None, workers: int | None = None, progress=None) -> dict[str, pd.DataFrame]:
    """Every flight (its label -> trajectory), in parallel processes."""
    by_key: dict[str, list[Flight]] = {}
    for f in flights:  # the same flight under two labels flies once
        by_key.setdefault(f.key(), []).append(f)
    out = {}
    workers = min(workers or os.cpu_count() or 1, len(by_key)) or 1  # never more processes than flights
    with worker_pool(workers) as pool:
        futures = {pool.submit(_fly_one, same[0], cache): same for same in by_key.values()}
        for done, future in enumerate(as_completed(futures), 1):
            frame = future.result()
            for f in futures[future]:
                out[f.label] = frame
            if progress:
                progress(done, len(futures), futures[future][0].label)
    return out


def variant(case: Case, *, dt_s=None, afrc_method=None, jsbsim=None, reference_method=None, rtol=None, **models) -> Case:
    ints = case.integrators
    ints = dataclasses.replace(
        ints,
        afrc_method=afrc_method or ints.afrc_method,
        jsbsim=jsbsim or ints.jsbsim,
        reference_method=reference_method or ints.reference_method,
        reference_rtol=rtol or ints.reference_rtol,
    )
    changed = dataclasses.replace(case, integrators=ints, models=dataclasses.replace(case.models, **models))
    return dataclasses.replace(changed, dt_s=dt_s) if dt_s is not None else changed


# --------------------------------------------------------------------------
# 1. Convergence


def _ladder_engines(case: Case) -> list[tuple[str, str, Case, int]]:
    """(name, engine, case, theoretical order) of every fixed-step engine."""
    out = []
    if "afrc" in case.engines:
        out += [(f"afrc {m}", "afrc", variant(case, afrc_method=m), AFRC_ORDERS[m]) for m in AFRC_ORDERS]
    if "jsbsim" in case.engines:
        theory = min(MULTISTEP_ORDERS.get(m, 0) for m in case.integrators.jsbsim.values())  # "none": no order
        out.append(("jsbsim (case's integrators)", "jsbsim", case, theory))
        if case.integrators.jsbsim != JSBSIM_BEST:
            out.append(("jsbsim (all AB4)", "jsbsim", variant(case, jsbsim=JSBSIM_BEST), min(MULTISTEP_ORDERS[m] for m in JSBSIM_BEST.values())))
    if "flightpath" in case.engines:
        out.append(("flightpath rk4", "flightpath", case, 4))
    return out


def _extrapolate(fine: pd.DataFrame, coarse: pd.DataFrame, order: float) -> pd.DataFrame:
    """Richardson: fine + (fine - coarse) / (2^p - 1), every float column."""
    out = fine.copy()
    factor = 1.0 / (2.0**order - 1.0)
    for name in fine.columns:
        if name != "time" and fine[name].dtype.kind == "f":
            out[name] = fine[name].to_numpy() + (fine[name].to_numpy() - coarse[name].to_numpy()) * factor
    return out


def worst_difference(a: pd.DataFrame, b: pd.DataFrame, planet) -> dict[str, float]:
    """max over time of |a - b| for each of QUANTITIES."""
    d = compare.trajectory_differences(a, b, planet)
    return {q: float(np.nanmax(np.abs(d[q].to_numpy()))) if d[q].notna().any() else math.nan for q in QUANTITIES}


def convergence(case: Case, frames: dict[str, pd.DataFrame]) -> list[dict]:
    """Part 1 from the flown ladders (labels of `convergence_flights`)."""
    planet = case.planet
    truth, truth_loose = frames["truth"], frames["truth rtol x100"]
    out = []
    for name, _engine, _c, theory in _ladder_engines(case):
        rungs = [frames[f"{name} dt/{k}"] for k in LADDER]
        dts = [case.dt_s / k for k in LADDER]
        successive = [worst_difference(rungs[i], rungs[i + 1], planet) for i in range(len(rungs) - 1)]
        entry = {"engine": name, "dt_s": dts, "theoretical_order": theory, "quantities": {}}
        for q in QUANTITIES:
            d = [s[q] for s in successive]
            walk = math.sqrt(case.n_steps * LADDER[-1])
            floor = (ULP_UNIT if q == "attitude_error_rad" else ULP_AT_EARTH_RADIUS_FT) * walk
            # an order is read only from two successive differences above the round-off floor
            orders = [math.log2(d[i] / d[i + 1]) if d[i] > floor and d[i + 1] > floor else math.nan for i in range(len(d) - 1)]
            round_off = bool(d) and min(d) <= floor
            finite = [o for o in orders if math.isfinite(o)]
            asymptotic = len(finite) >= 2 and finite[-1] > 0 and abs(finite[-1] - finite[-2]) <= ASYMPTOTIC_TOLERANCE
            info = {
                "successive_differences": d, "observed_orders": orders, "asymptotic": asymptotic,
                "round_off": round_off, "round_off_floor": floor,
                "vs_truth": [worst_difference(r, truth, planet)[q] for r in rungs],
                # Richardson with this quantity's own order, where the ladder is in the asymptotic range
                "order_used": finite[-1] if asymptotic else math.nan,
                "integration_error_at_dt": math.nan,
                "model_difference": math.nan,
            }
            if asymptotic:
                limit = _extrapolate(rungs[-1], rungs[-2], info["order_used"])
                info["integration_error_at_dt"] = worst_difference(rungs[0], limit, planet)[q]
                info["model_difference"] = worst_difference(limit, truth, planet)[q]
            entry["quantities"][q] = info
        out.append(entry)
    truth_error = worst_difference(truth, truth_loose, planet)
    return out, truth_error


def convergence_flights(case: Case) -> list[Flight]:
    truth = variant(case, reference_method="dop853")  # the truth whatever the case flies its reference with
    flights = [Flight("truth", truth, "reference"),
               Flight("truth rtol x100", variant(truth, rtol=min(1e-3, case.integrators.reference_rtol * 100)), "reference")]
    for name, engine, c, _theory in _ladder_engines(case):
        flights += [Flight(f"{name} dt/{k}", variant(c, dt_s=case.dt_s / k), engine) for k in LADDER]
    return flights


# --------------------------------------------------------------------------
# 2. Attribution


def _switches(case: Case, pair: tuple[str, str]) -> tuple[list[tuple[str, dict, str]], list[str]]:
    """The switches that take engine a to engine b's choices, each (name,
    what changes, why), and the choices they make alike."""
    a, b = pair
    if (a, b) != ("afrc", "jsbsim"):
        raise ExplainError(f"--pair {a}-{b}: the attribution knows the choices of afrc and jsbsim (afrc-jsbsim)")
    windy = any(case.wind.shear_fps_per_ft) or any(case.wind.steady_fps)
    switches = [
        ("integration", {"engine": "reference", "reference_method": "jsbsim"},
         "TP RK2 on the TP's states -> JSBSim's integrators (the case's [integrator.jsbsim]) at dt on ECI states, JSBSim's own"),
        ("gravity formula", {"gravity_formula": "jsbsim"}, "TP eqs. (104)-(110) -> FGInertial::GetGravityJ2 (J2 alone)"),
        ("geodesy", {"geodesy": "fukushima"}, "the reported latitude and altitude: TP quartic -> JSBSim's Fukushima step"),
    ]
    same = [
        "constants: the JSBSim engine loads the case's planet (test_jsbsim_flies_the_case_planet)",
        "atmosphere height: both drive US 1976 with the radial height (TP eq. (8), JSBSim h-sl-ft)",
        "local frame of the Euler angles and winds: both geodetic NED",
        "input sampling: JSBSim's derivatives, at step points only, see the inputs of their own time (the engine sets each input for the time its step computes)",
    ]
    if windy:
        switches.append(("wind sampling", {"wind_sampling": "held"},
                         "the wind one step late, as the JSBSim engine sets it before each step: none in JSBSim's t = 0 derivative (run_ic), then the wind of the height of the step point before"))
    else:
        same.append("wind sampling: no wind in this case")
    return switches, same


def _variant(case: Case, applied: list[dict]) -> tuple[Case, str]:
    engine, changes = "afrc", {}
    for s in applied:
        s = dict(s)
        engine = s.pop("engine", engine)
        changes.update(s)
    return variant(case, **changes), engine


def attribution_flights(case: Case, pair) -> list[Flight]:
    switches, _ = _switches(case, pair)
    flights = [Flight(f"{pair[1]} as flown", case, pair[1]), Flight(f"{pair[0]} as flown", case, pair[0])]
    for order in ("forward", "reverse"):
        seq = switches if order == "forward" else switches[::-1]
        for k in range(1, len(seq) + 1):
            c, engine = _variant(case, [s[1] for s in seq[:k]])
            flights.append(Flight(f"{order} {k}", c, engine))
    return flights


def _gap(frame: pd.DataFrame, target: pd.DataFrame, planet) -> dict:
    d = compare.trajectory_differences(frame, target, planet)
    return {q: {"max": float(d[q].abs().max()), "final": float(abs(d[q].iloc[-1]))} for q in QUANTITIES}


def attribution(case: Case, pair, frames: dict[str, pd.DataFrame]) -> dict:
    switches, same = _switches(case, pair)
    target = frames[f"{pair[1]} as flown"]
    start = _gap(frames[f"{pair[0]} as flown"], target, case.planet)
    out = {"pair": "-".join(pair), "gap": start, "same": same, "gap_series": {}}
    for order in ("forward", "reverse"):
        seq = switches if order == "forward" else switches[::-1]
        rungs, before = [], start
        for k, (name, _changes, why) in enumerate(seq, 1):
            frame = frames[f"{order} {k}"]
            after = _gap(frame, target, case.planet)
            rungs.append({"cause": name, "why": why, "gap_after": after,
                          "moves": {q: {m: before[q][m] - after[q][m] for m in ("max", "final")} for q in QUANTITIES}})
            out["gap_series"][f"{order}/{k} {name}"] = compare.trajectory_differences(frame, target, case.planet)[["time", *QUANTITIES]]
            before = after
        out[order] = rungs
    residual = out["forward"][-1]["gap_after"]
    out["residual"] = residual
    out["residual_fraction"] = {q: residual[q]["max"] / start[q]["max"] if start[q]["max"] > 0 else 0.0 for q in QUANTITIES}
    return out


# --------------------------------------------------------------------------


def explain(path, pair=("afrc", "jsbsim"), cache: Path | None = None, workers: int | None = None, progress=None) -> dict:
    """Both parts for the case at `path` (BadInput on unusable input)."""
    case, _vehicle, _names = load(path)
    if not all(e in case.engines for e in pair):
        raise BadInput(f"--pair {'-'.join(pair)}: {case.path} flies {', '.join(case.engines)}")
    try:
        _switches(case, pair)  # an unknown pair fails before anything flies
        multistep.check_methods(case.integrators.jsbsim)  # the integration switch emulates them
    except (ExplainError, multistep.EmulationError) as exc:
        raise BadInput(f"{case.path}: {exc}") from None
    flights = convergence_flights(case) + attribution_flights(case, pair)
    frames = fly_all(flights, cache, workers, progress)
    ladders, truth_error = convergence(case, frames)
    return {
        "case": case.name,
        # which case file it explains: a run's recording shows it only beside that file's run (harness.sinks.files)
        "case_sha256": hashlib.sha256(Path(case.path).read_bytes()).hexdigest(),
        "dt_s": case.dt_s,
        "truth_error": truth_error,
        "convergence": ladders,
        "attribution": attribution(case, pair, frames),
    }
