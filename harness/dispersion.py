"""The dispersed runs of a case ([[dispersions]], [sweep]): run k's draws
and the complete case it flies.

Run k draws from its own generator, seeded by (seed, k) alone
(numpy's SeedSequence spawns independent streams from that entropy), so a
run's values do not depend on how many runs the sweep has, how many
workers fly it, or in which order runs finish; the fields are drawn in the
order the case lists them.  A dispersed run is the nominal case with its
draws put into the case file's own tables and validated as any case file
(harness.case.parse_tables): a draw outside a field's range is that run's
CaseError.  It has no recorded engines or band (those are trajectories of
the nominal case), nor the tolerances that name them.
"""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np

from harness.case import Case, Dispersion, field_path, parse_tables, read_toml


def draws(dispersions: tuple[Dispersion, ...], seed: int, run: int) -> dict[str, float]:
    """Run `run`'s value of every dispersed field, clipped."""
    rng = np.random.default_rng(np.random.SeedSequence([seed, run]))
    out = {}
    for d in dispersions:
        if d.distribution == "normal":
            value = rng.normal(d.mean, d.sigma)
        elif d.distribution == "uniform":
            value = rng.uniform(d.low, d.high)
        else:
            value = d.values[int(rng.integers(len(d.values)))]
        if d.clip_low is not None:
            value = max(value, d.clip_low)
        if d.clip_high is not None:
            value = min(value, d.clip_high)
        out[d.field] = float(value)
    return out


def _put(tables: dict, field: str, value: float) -> None:
    *parents, leaf = field_path(field)
    node = tables
    for step in parents:
        node = node.setdefault(step, {}) if isinstance(step, str) else node[step]
    node[leaf] = value


def run_name(case_name: str, run: int) -> str:
    return f"{case_name}_run{run:05d}"


class DispersedCase:
    """A case with [[dispersions]], read once; `run(k)` is run k's Case."""

    def __init__(self, path, root: Path | None = None, text: str | None = None):
        """The case at `path`, or given as its `text` (a sweep's workers fly
        the text the sweep read, not the file as it may be by then)."""
        from harness.case import load_case, parse_case

        self.path = Path(path)
        root = Path(root) if root is not None else None
        self.case: Case = load_case(self.path, root) if text is None else parse_case(text, self.path, root)
        if not self.case.dispersions:
            raise ValueError(f"{self.path}: no [[dispersions]]: nothing to sweep")
        self.text = self.path.read_text(encoding="utf-8-sig") if text is None else text
        self.tables = read_toml(self.text, self.path)
        judges = {r.name for r in self.case.recorded} | ({self.case.band.name} if self.case.band else set())
        nominal = {k: v for k, v in self.tables.items() if k not in ("dispersions", "sweep", "recorded", "band")}
        nominal["tolerances"] = {n: t for n, t in self.tables.get("tolerances", {}).items()
                                 if isinstance(t, dict) and str(t.get("pair", "")).split("-")[-1] not in judges}
        self._nominal = nominal

    def draws(self, run: int, seed: int | None = None) -> dict[str, float]:
        return draws(self.case.dispersions, self.case.sweep.seed if seed is None else seed, run)

    def run(self, run: int, seed: int | None = None, folder: Path | None = None) -> Case:
        """Run `run` as a complete case (its file, written with
        harness.case.render_case, would be `folder/<name>.toml`); CaseError
        if a draw makes it invalid."""
        tables = copy.deepcopy(self._nominal)
        for field, value in self.draws(run, seed).items():
            _put(tables, field, value)
        name = run_name(self.case.name, run)
        tables["case"]["name"] = name
        folder = Path(folder) if folder is not None else self.path.parent
        return parse_tables(tables, folder / f"{name}.toml", self.case.root)
