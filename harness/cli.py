"""Command line: `harness check CASE...` (more commands come with the engines).

Exit codes: 0 all good, 2 unusable input (one line on stderr naming the
file, the field and what is wrong; never a traceback).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from harness.case import CaseError, load_case, render_case
from harness.vehicle_check import VehicleError, check_loads

EXIT_OK = 0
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


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="harness", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    check = sub.add_parser("check", help="validate case files and print them fully resolved")
    check.add_argument("cases", nargs="+", metavar="CASE", help="case file (cases/*.toml)")
    check.set_defaults(run=_check)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return args.run(args)


if __name__ == "__main__":
    sys.exit(main())
