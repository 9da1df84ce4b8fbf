"""Digest of every output a run writes, for proving that a refactor
changed nothing: each shipped case is flown with its engines through the
command line (`harness run CASE --no-recording`), and every column of every
trajectory, difference and model-difference file, and metrics.json, is
hashed bit for bit (sha256 of the column's raw bytes; metrics.json with
the checkout's path and git revision taken out, so a worktree of the
commit before a change can be digested beside it).

    python tools/trajectory_digest.py --write before.json
    python tools/trajectory_digest.py --compare before.json

`--compare` exits 1 and names each column whose bits differ.  Runs through
the command line only, so the same script digests the tree before and
after a change.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parent.parent


def _column_digest(series: pd.Series) -> str:
    values = series.to_numpy()
    if values.dtype == object:
        data = "\x00".join(map(repr, values)).encode()
    else:
        data = np.ascontiguousarray(values).tobytes()
    return hashlib.sha256(str(values.dtype).encode() + b"\x00" + data).hexdigest()


def digest_folder(folder: Path) -> dict:
    out = {}
    for path in sorted(folder.glob("*.parquet")):
        frame = pd.read_parquet(path)
        out[path.name] = {name: _column_digest(frame[name]) for name in frame.columns}
    metrics = folder / "metrics.json"
    if metrics.is_file():  # its file paths and git revision name the checkout: the same results elsewhere digest the same
        text = re.sub(r'"git_revision": "[^"]*"', '"git_revision": "<revision>"', metrics.read_text().replace(str(ROOT), "<checkout>"))
        out["metrics.json"] = hashlib.sha256(text.encode()).hexdigest()
    return out


def digest_cases(cases: list[Path]) -> dict:
    result = {}
    for case in cases:
        with tempfile.TemporaryDirectory() as tmp:
            run = subprocess.run(
                [sys.executable, "-m", "harness", "run", str(case), "--no-recording", "--out", tmp],
                capture_output=True, text=True, cwd=ROOT,
            )
            print(f"{case.name}: exit {run.returncode}", file=sys.stderr)
            result[case.name] = {"exit": run.returncode, "files": digest_folder(Path(tmp))}
    return result


def differences(before: dict, after: dict) -> list[str]:
    lines = []
    for case in sorted(set(before) | set(after)):
        b, a = before.get(case), after.get(case)
        if b is None or a is None:
            lines.append(f"{case}: only {'after' if b is None else 'before'}")
            continue
        if b["exit"] != a["exit"]:
            lines.append(f"{case}: exit {b['exit']} -> {a['exit']}")
        for name in sorted(set(b["files"]) | set(a["files"])):
            fb, fa = b["files"].get(name), a["files"].get(name)
            if fb is None or fa is None:
                lines.append(f"{case}/{name}: only {'after' if fb is None else 'before'}")
            elif isinstance(fb, str) or isinstance(fa, str):
                if fb != fa:
                    lines.append(f"{case}/{name}: differs")
            else:
                for col in sorted(set(fb) | set(fa)):
                    if fb.get(col) != fa.get(col):
                        lines.append(f"{case}/{name}:{col}: {'differs' if col in fb and col in fa else 'added' if col in fa else 'removed'}")
    return lines


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cases", nargs="*", help="case files (default: every cases/*.toml)")
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--write", metavar="JSON", help="write the digest here")
    group.add_argument("--compare", metavar="JSON", help="compare with a digest written earlier")
    args = parser.parse_args()
    cases = [Path(c).resolve() for c in args.cases] or sorted((ROOT / "cases").glob("*.toml"))
    digest = digest_cases(cases)
    if args.write:
        Path(args.write).write_text(json.dumps(digest, indent=1, sort_keys=True))
        return 0
    lines = differences(json.loads(Path(args.compare).read_text()), digest)
    for line in lines:
        print(line)
    n = sum(len(cols) if isinstance(cols, dict) else 1 for c in digest.values() for cols in c["files"].values())
    print(f"{len(digest)} cases, {n} columns and files: {'identical, bit for bit' if not lines else f'{len(lines)} differ'}")
    return 1 if lines else 0


if __name__ == "__main__":
    sys.exit(main())
