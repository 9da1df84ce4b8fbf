"""Command line: `harness check | run | bench`.

Exit codes: 0 all good, 1 a run failed, 2 unusable input (one line on
stderr naming the file, the field and what is wrong; never a traceback).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from harness.case import CaseError, load_case, render_case
from harness.vehicle_check import VehicleError, check_loads

EXIT_OK = 0
EXIT_RUN_FAILED = 1
EXIT_BAD_INPUT = 2


def _check(args) -> int:
    status = EXIT_OK
    for path in args.cases:
        try:
            case = load_case(Path(path))
            vehicle = check_loads(case.root, case.vehicle)
        except CaseError as exc:
            print(f"harness check: {exc}", file=sys.stderr)
            status = EXIT_BAD_INPUT
            continue
        except VehicleError as exc:
            print(f"harness check: {path}: case.vehicle: {exc}", file=sys.stderr)
            status = EXIT_BAD_INPUT
            continue
        inertia = ", ".join(f"{vehicle.inertia_slug_ft2[i][i]:.9g}" for i in range(3))
        print(render_case(case), end="")
        print(
            f"# vehicle check: JSBSim {vehicle.jsbsim_version} loads {case.vehicle_xml.relative_to(case.root)}"
            f" ({vehicle.model_name}): mass {vehicle.mass_slug:.12g} slug, Ixx Iyy Izz {inertia} slug ft^2\n"
        )
    return status


class _BadInput(Exception):
    pass


def _load_for_run(path: str, engines_arg: str | None):
    """The case, its vehicle and the engines to fly; _BadInput on any problem."""
    from harness.engines import ENGINES
    from harness.vehicle import VehicleError as XmlError, load_vehicle

    try:
        case = load_case(Path(path))
        vehicle = load_vehicle(case.root, case.vehicle, [s.property for s in case.inputs])
    except (CaseError, XmlError) as exc:
        raise _BadInput(str(exc)) from None
    if engines_arg:
        names = [e.strip() for e in engines_arg.split(",") if e.strip()]
        unknown = [e for e in names if e not in ENGINES]
        if unknown:
            raise _BadInput(f"--engines: {', '.join(unknown)} not available (available: {', '.join(ENGINES)})")
    else:
        names = [e for e in case.engines if e in ENGINES]
        skipped = [e for e in case.engines if e not in ENGINES]
        if skipped:
            print(f"harness: {case.name}: engines {', '.join(skipped)} are not available yet; flying {', '.join(names)}", file=sys.stderr)
        if not names:
            raise _BadInput(f"{path}: case.engines: none of {', '.join(case.engines)} is available (available: {', '.join(ENGINES)})")
    return case, vehicle, names


def _run(args) -> int:
    from harness.engines import ENGINES, Timing
    from harness.trajectory import write_parquet

    try:
        case, vehicle, names = _load_for_run(args.case, args.engines)
    except _BadInput as exc:
        print(f"harness run: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    out = Path(args.out) if args.out else Path("out") / case.name
    status = EXIT_OK
    frames = {}
    for name in names:
        timing = Timing()
        print(f"{case.name}: {name} ... ", end="", flush=True)
        try:
            frame = ENGINES[name](case, vehicle, timing)
        except Exception as exc:  # one engine failing must not stop the others
            print(f"FAILED: {type(exc).__name__}: {exc}")
            status = EXIT_RUN_FAILED
            continue
        write_parquet(frame, out / f"{name}.parquet")
        frames[name] = frame
        last = frame.iloc[-1]
        print(
            f"{timing.seconds:.2f} s, {timing.us_per_step:.1f} us/step -> {out / (name + '.parquet')}; "
            f"t = {last['time']:g} s: alt {last['altitudeMsl_ft']:.6f} ft, lat {last['latitude_deg']:.9f} deg, lon {last['longitude_deg']:.9f} deg"
        )
    if len(frames) >= 1:
        status = max(status, _compare(case, frames, out))
    if "afrc" in frames and "jsbsim" in frames:
        from harness import identity

        rows = identity.check(case, vehicle, frames["afrc"], frames["jsbsim"])
        print(identity.table(rows))
        bad = identity.failures(rows)
        if bad:
            worst = ", ".join(f"{r['quantity']} {r['difference']:.3g} {r['unit']} > {r['limit']:.0e}" for r in bad)
            print(f"harness run: {case.name}: the t=0 identity check fails ({worst}): AFRC and JSBSim do not start from the same state and vehicle", file=sys.stderr)
            status = EXIT_RUN_FAILED
    return status


# The quantities the run prints (all of them go to metrics.json).
_SUMMARY = ("position_error_ft", "altitude_ft", "latitude_ft", "longitude_ft", "attitude_error_rad", "gravity_magnitude_ftps2")


def _compare(case, frames: dict, out: Path) -> int:
    from harness import compare
    from harness.trajectory import write_json, write_parquet

    pairs = compare.pairs_for(list(frames))
    first = "afrc" if "afrc" in frames else next(iter(frames))
    model = compare.model_differences(frames[first], case.planet)
    write_parquet(model, out / "model_diff.parquet")
    result = {"case": case.name, "model_engine": first, "model": compare.metrics(model), "pairs": {}}
    if pairs:
        differences = {f"{a}-{b}": compare.trajectory_differences(frames[a], frames[b], case.planet) for a, b in pairs}
        write_parquet(compare.wide(differences), out / "diff.parquet")
        result["pairs"] = {pair: compare.metrics(frame) for pair, frame in differences.items()}
        print(f"  {'difference':<26}" + "".join(f" {pair + ' max':>22}" for pair in differences))
        for q in _SUMMARY:
            print(f"  {q:<26}" + "".join(f" {result['pairs'][pair][q]['max']:>22.3g}" for pair in differences))
    write_json(result, out / "metrics.json")
    return EXIT_OK


def _bench(args) -> int:
    from harness.engines import ENGINES, Timing

    try:
        case, vehicle, names = _load_for_run(args.case, args.engines)
    except _BadInput as exc:
        print(f"harness bench: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    result = {"case": case.name, "dt_s": case.dt_s, "steps": case.n_steps, "engines": {}}
    for name in names:
        best = None
        for _ in range(args.repeat):
            timing = Timing()
            ENGINES[name](case, vehicle, timing)
            if best is None or timing.seconds < best.seconds:
                best = timing
        result["engines"][name] = {"us_per_step": best.us_per_step, "evaluations": best.evaluations, "seconds": best.seconds}
    if args.json:
        print(json.dumps(result))
    else:
        print(f"{case.name}: {case.n_steps} steps of {case.dt_s:g} s, best of {args.repeat}")
        for name, r in result["engines"].items():
            print(f"  {name:<10} {r['us_per_step']:9.1f} us/step  {r['evaluations']:7d} derivative evaluations  {r['seconds']:.3f} s")
    return EXIT_OK


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="harness", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    check = sub.add_parser("check", help="validate case files and print them fully resolved")
    check.add_argument("cases", nargs="+", metavar="CASE", help="case file (cases/*.toml)")
    check.set_defaults(run=_check)
    run = sub.add_parser("run", help="fly a case with its engines and write DIR/<engine>.parquet")
    run.add_argument("case", metavar="CASE")
    run.add_argument("--engines", help="comma-separated engines (default: the case's)")
    run.add_argument("--out", metavar="DIR", help="output folder (default: out/<case name>)")
    run.set_defaults(run=_run)
    bench = sub.add_parser("bench", help="microseconds per integration step of each engine on a case")
    bench.add_argument("case", metavar="CASE")
    bench.add_argument("--engines", help="comma-separated engines (default: the case's)")
    bench.add_argument("--repeat", type=int, default=3, help="runs per engine; the best counts (default 3)")
    bench.add_argument("--json", action="store_true", help="print one JSON object")
    bench.set_defaults(run=_bench)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return args.run(args)


if __name__ == "__main__":
    sys.exit(main())
