"""Trim the published NESC check-case files into the copies the package ships.

    .venv/bin/python tools/nesc_trim.py SOURCE_DIR OUT_DIR [CASE ...]
    .venv/bin/python tools/nesc_trim.py --whole SOURCE_DIR harness/nesc_data/f16 11 12

SOURCE_DIR holds the published ``Atmos_NN_<Name>/Atmos_NN_sim_KK.csv``
folders of NASA/TM-2015-218675; CASE defaults to all of 1..10.  With
``--whole`` (the F-16 cases, 180-200 s) every row on the 0.1 s grid is kept,
to the end of each file, and a row is on the grid when its time is within
1e-6 s of k * 0.1 s or is k * 0.1 s in single precision (SIM 05's stamps:
179.89999389648438 for 179.9 s).  For every
published file of those cases this writes ``OUT_DIR/Atmos_NN_sim_KK.csv.gz``
and (re)writes ``OUT_DIR/SOURCE.sha256``: the sha256 of each published file
used, sorted by folder/file, keeping the entries of the cases not named and
the header comment lines of an existing manifest.

Why: ``harness/nesc_data/`` is a trimmed copy of someone else's data, an
independent reference that must never be regenerated from the harness.
This script is the trimming rule of harness/nesc_data/README.md as code, so
that anyone holding the published files can reproduce the shipped bytes
(``cmp``) and see that nothing but the trimming happened:

- rows: the source rows with |time - k * 0.1 s| <= 1e-6 s, k = 0..300, each
  k matched by exactly one row (an error otherwise);
- columns: ``harness.compare.nesc.COLUMNS`` in that order, those the SIM
  logged, the first occurrence of a repeated name (an error if a repeat
  differs from it in a kept row);
- fields copied verbatim as text (``csv.reader`` -> ``csv.writer`` with
  ``\\n`` line ends, no float parsing);
- gzip level 9, mtime 0, no file name in the header (with the same zlib the
  bytes depend on the data only).
"""

from __future__ import annotations

import argparse
import csv
import gzip
import hashlib
import io
import struct
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # the harness of this checkout

from harness.compare.nesc import COLUMNS, DT_S, GRID_TOL_S, N_TIMES  # noqa: E402

ALL_CASES = tuple(range(1, 11))
MANIFEST = "SOURCE.sha256"
HEADER = (
    "# sha256 of the published NASA/TM-2015-218675 check-case files the trimmed copies come from\n"
    "# (folder/file as published; tests/test_nesc_data.py checks them when HARNESS_NESC_SOURCE points at the folder)\n"
)


def _label(case) -> str:
    """A case as the files name it: 1 -> "01", "13p1" as it is."""
    return f"{int(case):02d}" if str(case).isdigit() else str(case)


def published(source: Path, case) -> list[Path]:
    """The published files of `case`, ``Atmos_NN_<Name>/Atmos_NN_sim_KK.csv``."""
    label = _label(case)
    folders = sorted(p for p in source.glob(f"Atmos_{label}_*") if p.is_dir())
    if len(folders) != 1:
        raise SystemExit(f"case {case}: expected one folder Atmos_{label}_* in {source}, found {[f.name for f in folders]}")
    files = sorted(folders[0].glob(f"Atmos_{label}_sim_[0-9][0-9].csv"))
    if not files:
        raise SystemExit(f"case {case}: no Atmos_{label}_sim_KK.csv in {folders[0]}")
    return files


def _on_grid(t: float, k: int) -> bool:
    """The --whole rule: within GRID_TOL_S of k * DT_S, or k * DT_S in single precision."""
    return abs(t - k * DT_S) <= GRID_TOL_S or float(struct.unpack("f", struct.pack("f", k * DT_S))[0]) == t


def trim(path: Path, whole: bool = False) -> bytes:
    """The shipped .csv.gz bytes of one published file (all its grid rows
    with `whole`, else the first N_TIMES)."""
    with open(path, newline="", encoding="ascii") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    first = {}
    for i, name in enumerate(header):
        first.setdefault(name, i)
    kept_names = [c for c in COLUMNS if c in first]
    repeats = {name: [i for i, n in enumerate(header) if n == name] for name in kept_names}

    n_times = round(float(body[-1][0]) / DT_S) + 1 if whole else N_TIMES
    kept_rows: list[list[str] | None] = [None] * n_times
    for row in body:
        t = float(row[0])
        k = round(t / DT_S)
        if not (0 <= k < n_times and (_on_grid(t, k) if whole else abs(t - k * DT_S) <= GRID_TOL_S)):
            continue
        if kept_rows[k] is not None:
            raise SystemExit(f"{path}: two rows at grid time {k * DT_S:.1f} s")
        if len(row) != len(header):
            raise SystemExit(f"{path}: row at {row[0]} s has {len(row)} fields, the header {len(header)}")
        for name, where in repeats.items():
            if any(row[i] != row[where[0]] for i in where[1:]):
                raise SystemExit(f"{path}: the repeated column {name!r} differs at {row[0]} s")
        kept_rows[k] = [row[first[name]] for name in kept_names]
    missing = [k for k, r in enumerate(kept_rows) if r is None]
    if missing:
        raise SystemExit(f"{path}: no row within {GRID_TOL_S} s of grid times {[k * DT_S for k in missing[:5]]} ...")

    text = io.StringIO()
    writer = csv.writer(text, lineterminator="\n")
    writer.writerow(kept_names)
    writer.writerows(kept_rows)
    out = io.BytesIO()
    with gzip.GzipFile(filename="", mode="wb", fileobj=out, mtime=0, compresslevel=9) as gz:
        gz.write(text.getvalue().encode("ascii"))
    return out.getvalue()


def write_manifest(out: Path, digests: dict[str, str], cases) -> None:
    """Replace the entries of `cases` in OUT_DIR/SOURCE.sha256 by `digests`."""
    path = out / MANIFEST
    header, entries = HEADER, {}
    if path.exists():
        lines = path.read_text().splitlines(keepends=True)
        comments = [ln for ln in lines if ln.startswith("#")]
        header = "".join(comments) or HEADER
        for ln in lines:
            if ln.strip() and not ln.startswith("#"):
                digest, name = ln.split()
                entries[name] = digest
    named = tuple(f"Atmos_{_label(c)}_" for c in cases)
    entries = {name: d for name, d in entries.items() if not name.startswith(named)}
    entries.update(digests)
    path.write_text(header + "".join(f"{entries[name]}  {name}\n" for name in sorted(entries)))


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("source", type=Path, help="folder of the published Atmos_NN_<Name> folders")
    parser.add_argument("out", type=Path, help="folder to write the .csv.gz files and SOURCE.sha256 into")
    parser.add_argument("cases", nargs="*", default=list(ALL_CASES), help="NESC cases, as 1 or 13p1 (default: 1..10)")
    parser.add_argument("--whole", action="store_true", help="keep every grid row to the end of each file (the F-16 cases)")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    digests = {}
    cases = sorted(set(map(str, args.cases)), key=lambda c: (len(_label(c)), _label(c)))
    for case in cases:
        for path in published(args.source, case):
            (args.out / (path.name + ".gz")).write_bytes(trim(path, args.whole))
            digests[path.relative_to(args.source).as_posix()] = hashlib.sha256(path.read_bytes()).hexdigest()
    write_manifest(args.out, digests, cases)
    print(f"{len(digests)} files of cases {cases} -> {args.out}")


if __name__ == "__main__":
    main()
