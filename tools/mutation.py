"""The standing mutation check of the physics modules (issue 19, item 8).

cosmic-ray (a maintained mutation tester) changes one operator or number of
a module at a time -- `+` to `-`, `<` to `<=`, 2 to 3 -- and runs the
tests that defend that module against each such mutant.  Every mutant must
be killed (a test fails) or be listed in tools/mutation.toml with the
reason it cannot change what the code computes.  A survivor is a change to
the physics that no test notices: the run prints its diff and exits 1.
Listed mutants are run too: one that a test kills is not equivalent, and
its listing is an error.

    python tools/mutation.py                      # 5 mutants a module, as CI
    python tools/mutation.py --per-module 40      # a larger sample
    python tools/mutation.py --per-module 0       # every mutant (hours)
    python tools/mutation.py --modules gravity,geodesy --json out.json
    python tools/mutation.py --survivors out.json  # those that survived, again

The mutants are a sample drawn from `--seed`, the same for the same source,
so CI runs a bounded, repeatable set.  Each module is mutated in its own
copy of the tree (the checkout is never touched), `--jobs` at a time.  The
tests run with numba's JIT off: the compiled kernels are the same source
(harness.jit's `shared` functions), the compiled-against-source pin tests
hold the compiled code to it, and a compile per mutant would cost ~11 s.
Exit status: 0 all killed or listed, 1 a survivor, an error, a stale
listing or a time limit reached, 2 bad arguments, 130 interrupted (Ctrl-C
or SIGTERM: the running tests are killed, the copies removed).
"""

from __future__ import annotations

import argparse
import ast
import json
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import tomllib
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass, field
from pathlib import Path

from cosmic_ray.work_db import WorkDB, use_db
from cosmic_ray.work_item import TestOutcome, WorkerOutcome, WorkResult

ROOT = Path(__file__).resolve().parent.parent
CONFIG = ROOT / "tools" / "mutation.toml"
BASELINE_FACTOR = 5.0  # a mutant's tests may take this many times the unmutated run ...
BASELINE_SLACK_S = 30.0  # ... plus this, before it counts as a hang (killed, as cosmic-ray counts it)


@dataclass
class Mutant:
    module: str
    operator: str
    line_no: int
    column: int
    line: str
    outcome: str = "not run"  # killed | survived | equivalent | error | not run
    reason: str = ""
    diff: str = ""


@dataclass
class ModuleRun:
    name: str
    path: str
    total: int = 0  # mutants cosmic-ray finds, less the excluded operators
    mutants: list[Mutant] = field(default_factory=list)
    stale: list[dict] = field(default_factory=list)
    error: str = ""
    seconds: float = 0.0

    def count(self, outcome: str) -> int:
        return sum(m.outcome == outcome for m in self.mutants)


def copy_tree(dest: Path) -> None:
    """The files git would give a clone (tracked, and new ones not ignored)."""
    names = subprocess.run(
        ["git", "ls-files", "-z", "-co", "--exclude-standard"], cwd=ROOT, check=True, capture_output=True
    ).stdout.split(b"\0")
    for name in filter(None, names):
        source = ROOT / os.fsdecode(name)
        if source.is_file():
            target = dest / os.fsdecode(name)
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, target)


def _environment(tree: Path) -> dict:
    env = dict(os.environ, PYTHONPATH=str(tree), NUMBA_DISABLE_JIT="1", PYTHONDONTWRITEBYTECODE="1")
    env.pop("HARNESS_NESC_SOURCE", None)
    return env


# Ctrl-C or SIGTERM: every running child's process group is killed, and each
# module stops where it is (its copy of the tree is still removed)
_RUNNING: set = set()
_INTERRUPTED = threading.Event()


def _interrupt(signum, frame) -> None:
    _INTERRUPTED.set()
    for process in list(_RUNNING):
        try:
            os.killpg(process.pid, signal.SIGKILL)
        except OSError:
            pass


def _run(command: list[str], cwd: Path, env: dict, timeout: float | None = None) -> tuple[int, str, str]:
    """(exit status, stdout, stderr) of `command` in its own process group,
    which a timeout or an interrupt kills whole (pytest, cosmic-ray and the
    JSBSim children under them).  TimeoutExpired after killing it."""
    process = subprocess.Popen(command, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    _RUNNING.add(process)
    try:
        if _INTERRUPTED.is_set():
            _interrupt(None, None)
        try:
            stdout, stderr = process.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.communicate()
            raise
        return process.returncode, stdout, stderr
    finally:
        _RUNNING.discard(process)


def _test_command(tests: list[str]) -> list[str]:
    return [sys.executable, "-m", "pytest", "-x", "-q", "--no-header", "-p", "no:randomly", "-p", "no:cacheprovider", *tests]


def _listing(listed: list[dict], mutant: Mutant) -> dict | None:
    """The tools/mutation.toml entry naming this mutant: its operator, the
    source line and the line as mutated (from cosmic-ray's diff), stripped."""
    mutated = [line[1:].strip() for line in mutant.diff.splitlines() if line.startswith("+") and not line.startswith("+++")]
    for entry in listed:
        if entry["operator"] == mutant.operator and entry["line"].strip() == mutant.line and [entry["mutated"].strip()] == mutated:
            return entry
    return None


def annotation_spans(source: str) -> list[tuple[tuple[int, int], tuple[int, int]]]:
    """(start, end) (line, column) of every annotation, if the module never
    evaluates them (from __future__ import annotations): a mutant there
    cannot change what runs."""
    tree = ast.parse(source)
    lazy = any(isinstance(n, ast.ImportFrom) and n.module == "__future__" and any(a.name == "annotations" for a in n.names)
               for n in tree.body)
    if not lazy:
        return []
    nodes = []
    for node in ast.walk(tree):
        if isinstance(node, ast.arg) and node.annotation is not None:
            nodes.append(node.annotation)
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and node.returns is not None:
            nodes.append(node.returns)
        elif isinstance(node, ast.AnnAssign):
            nodes.append(node.annotation)
    return [((n.lineno, n.col_offset), (n.end_lineno, n.end_col_offset)) for n in nodes]


def _sample(items: list, n: int, seed: int, module: str) -> list:
    """n items drawn without replacement, the same for the same seed, module
    and source; all of them for n = 0."""
    if n <= 0 or n >= len(items):
        return items
    return random.Random(f"{seed}:{module}").sample(items, n)


def run_module(name: str, spec: dict, config: dict, args, deadline: float) -> ModuleRun:
    run = ModuleRun(name=name, path=spec["path"])
    started = time.monotonic()
    with tempfile.TemporaryDirectory(prefix=f"mutation-{name}-") as tmp:
        tree = Path(tmp) / "tree"
        copy_tree(tree)
        env = _environment(tree)
        where = subprocess.run(
            [sys.executable, "-c", "import harness; print(harness.__file__)"], cwd=tree, env=env, capture_output=True, text=True
        )
        if not where.stdout.strip().startswith(str(tree)):
            run.error = f"the tests would import harness from {where.stdout.strip() or where.stderr.strip()}, not the mutated copy"
            return run

        command = _test_command(spec["tests"])
        baseline_start = time.monotonic()
        status, stdout, _ = _run(command, tree, env)
        baseline_s = time.monotonic() - baseline_start
        if _INTERRUPTED.is_set():
            run.error = "interrupted"
            return run
        if status != 0:
            run.error = "the unmutated tests fail:\n" + stdout[-2000:]
            return run

        cr_config = Path(tmp) / "cosmic-ray.toml"
        cr_config.write_text(
            "[cosmic-ray]\n"
            f"module-path = {json.dumps(spec['path'])}\n"
            f"timeout = {BASELINE_FACTOR * baseline_s + BASELINE_SLACK_S:.1f}\n"
            "excluded-modules = []\n"
            f"test-command = {json.dumps(subprocess.list2cmdline(command))}\n"
            '[cosmic-ray.distributor]\nname = "local"\n'
        )
        session = Path(tmp) / "session.sqlite"
        subprocess.run([sys.executable, "-m", "cosmic_ray.cli", "init", str(cr_config), str(session)], cwd=tree, env=env, check=True, capture_output=True)

        excluded = [re.compile(p) for p in config.get("operators", {}).get("exclude", [])]
        source = (tree / spec["path"]).read_text()
        source_lines = source.splitlines()
        annotations = annotation_spans(source)
        listed = [e for e in config.get("equivalent", []) if e["module"] == name]
        present = {line.strip() for line in source_lines}
        run.stale = [e for e in listed if e["line"].strip() not in present]
        with use_db(str(session), WorkDB.Mode.open) as db:
            candidates = []
            for item in db.work_items:
                mutation = item.mutations[0]
                inside = any(start <= tuple(mutation.start_pos) < end for start, end in annotations)
                if inside or any(p.search(mutation.operator_name) for p in excluded):
                    db.set_result(item.job_id, WorkResult(worker_outcome=WorkerOutcome.SKIPPED))
                    continue
                line_no, column = mutation.start_pos
                mutant = Mutant(name, mutation.operator_name, line_no, column, source_lines[line_no - 1].strip())
                candidates.append(((line_no, column, mutant.operator, mutation.occurrence), item.job_id, mutant))
            candidates.sort(key=lambda c: c[0])  # by place in the file: (operator, occurrence) is unique
            run.total = len(candidates)
            if args.survivors is not None:  # the survivors of an earlier run, wherever their lines are now
                again = {(m["operator"], m["line"], m["column"]) for m in args.survivors if m["module"] == name}
                chosen = {job_id for _, job_id, m in candidates if (m.operator, m.line, m.column) in again}
            else:
                chosen = {job_id for _, job_id, _m in _sample(candidates, args.per_module, args.seed, name)}
            by_id = {}
            for _, job_id, mutant in candidates:
                if job_id in chosen:
                    run.mutants.append(mutant)
                    by_id[job_id] = mutant
                else:
                    db.set_result(job_id, WorkResult(worker_outcome=WorkerOutcome.SKIPPED))

        remaining_s = deadline - time.monotonic()
        if remaining_s > 0 and not _INTERRUPTED.is_set():
            try:
                status, _, stderr = _run([sys.executable, "-m", "cosmic_ray.cli", "exec", str(cr_config), str(session)], tree, env, remaining_s)
                if status != 0:
                    run.error = f"cosmic-ray exec exit {status}: {stderr[-2000:]}"
            except subprocess.TimeoutExpired:
                run.error = "the time limit was reached"
        if _INTERRUPTED.is_set():  # before or during the mutants: what failed after it is its doing
            run.error = "interrupted"
            # a mutant is put back on disk after its tests; a killed exec may leave one behind,
            # but this copy of the tree is thrown away

        with use_db(str(session), WorkDB.Mode.open) as db:
            for item, result in db.completed_work_items:
                mutant = by_id.get(item.job_id)
                if mutant is None or result.worker_outcome == WorkerOutcome.SKIPPED:
                    continue
                mutant.diff = result.diff or ""
                if result.worker_outcome != WorkerOutcome.NORMAL:
                    mutant.outcome, mutant.reason = "error", f"{result.worker_outcome}: {(result.output or '')[-500:]}"
                elif result.test_outcome in (TestOutcome.KILLED, TestOutcome.SURVIVED):
                    entry = _listing(listed, mutant)
                    if result.test_outcome == TestOutcome.SURVIVED:
                        mutant.outcome, mutant.reason = ("equivalent", entry["reason"]) if entry else ("survived", "")
                    elif entry:  # a test tells it from the source: it is not equivalent
                        mutant.outcome, mutant.reason = "error", f"listed as equivalent but killed: {entry['reason']}"
                    else:
                        mutant.outcome = "killed"
                else:
                    mutant.outcome, mutant.reason = "error", f"{result.test_outcome}: {(result.output or '')[-500:]}"
    run.seconds = time.monotonic() - started
    return run


OUTCOMES = ("killed", "survived", "equivalent", "error", "not run")


def table(runs: list[ModuleRun]) -> str:
    lines = [
        "| module | file | mutants (of) | " + " | ".join(OUTCOMES) + " | time (s) |",
        "|---" * (4 + len(OUTCOMES)) + "|",
    ]
    for r in runs:
        counts = " | ".join(str(r.count(o)) for o in OUTCOMES)
        lines.append(f"| {r.name} | {r.path} | {len(r.mutants)} ({r.total}) | {counts} | {r.seconds:.0f} |")
    run_mutants = sum(len(r.mutants) for r in runs)
    killed = sum(r.count("killed") for r in runs)
    decided = killed + sum(r.count("survived") for r in runs)
    rate = f"{100.0 * killed / decided:.1f} %" if decided else "n/a"
    lines.append(f"\n{run_mutants} mutants; kill rate {rate} (killed / (killed + survived)), "
                 f"{sum(r.count('equivalent') for r in runs)} listed as equivalent")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--per-module", type=int, default=5, help="mutants drawn per module; 0 for all (default 5)")
    parser.add_argument("--seed", type=int, default=19, help="seed of the draw (default 19)")
    parser.add_argument("--modules", help="comma-separated names from tools/mutation.toml (default all)")
    parser.add_argument("--jobs", type=int, default=2, help="modules mutated at once, each in its own copy (default 2)")
    parser.add_argument("--time-limit", type=float, default=900.0, help="seconds for the whole run (default 900)")
    parser.add_argument("--json", type=Path, help="write every mutant and its outcome here")
    parser.add_argument("--survivors", type=Path, metavar="JSON",
                        help="run again only the mutants that survived (or erred) in an earlier run's --json")
    args = parser.parse_args(argv)
    if args.survivors is not None:
        try:
            earlier = json.loads(args.survivors.read_text())
            args.survivors = [{k: m[k] for k in ("module", "operator", "line", "column")} for m in earlier if m["outcome"] in ("survived", "error")]
        except (OSError, ValueError, TypeError, KeyError) as exc:
            parser.error(f"--survivors {args.survivors}: not the --json of an earlier run ({type(exc).__name__}: {exc})")
    if args.per_module < 0 or args.jobs < 1 or args.time_limit <= 0:
        parser.error("--per-module must be >= 0, --jobs >= 1, --time-limit > 0")

    config = tomllib.loads(CONFIG.read_text())
    modules = config["modules"]
    names = list(modules) if not args.modules else args.modules.split(",")
    unknown = [n for n in names if n not in modules]
    if unknown:
        parser.error(f"unknown module(s) {', '.join(unknown)}; known: {', '.join(modules)}")

    deadline = time.monotonic() + args.time_limit
    signal.signal(signal.SIGINT, _interrupt)
    signal.signal(signal.SIGTERM, _interrupt)
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = [pool.submit(run_module, n, modules[n], config, args, deadline) for n in names]
        runs = []
        for future in futures:
            run = future.result()
            runs.append(run)
            print(f"{run.name}: {len(run.mutants)} mutants, {run.count('killed')} killed, "
                  f"{run.count('survived')} survived ({run.seconds:.0f} s){'  ' + run.error.splitlines()[0] if run.error else ''}",
                  file=sys.stderr, flush=True)

    if _INTERRUPTED.is_set():
        print("mutation.py: interrupted; the table is of what ran before it", file=sys.stderr)
    print(table(runs))
    failed = False
    for run in runs:
        if run.error:
            failed = True
            print(f"\n{run.name}: {run.error}")
        for entry in run.stale:
            failed = True
            print(f"\n{run.name}: stale equivalent listing (its line is not in the source): {entry}")
        for m in run.mutants:
            if m.outcome in ("survived", "error", "not run"):
                failed = True
                if m.outcome != "not run":
                    print(f"\n{m.outcome.upper()}: {m.module} line {m.line_no} col {m.column} {m.operator}\n{m.diff}{m.reason}")
        not_run = run.count("not run")
        if not_run:
            print(f"\n{run.name}: {not_run} mutants not run")
    if args.json:
        args.json.write_text(json.dumps([asdict(m) for r in runs for m in r.mutants], indent=1))
    return 130 if _INTERRUPTED.is_set() else 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
