"""tools/mutation.toml, the mutation check's configuration, stays true to
the tree: every module and test it names exists, and every mutant it lists
as equivalent still names a line of its module (the check itself runs in
CI after the suite: tools/mutation.py)."""

from __future__ import annotations

import functools
import importlib.util
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CONFIG = tomllib.loads((ROOT / "tools" / "mutation.toml").read_text())


@functools.cache
def _tool():
    spec = importlib.util.spec_from_file_location("mutation_tool", ROOT / "tools" / "mutation.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("name", list(CONFIG["modules"]))
def test_every_module_and_its_tests_exist(name):
    spec = CONFIG["modules"][name]
    assert (ROOT / spec["path"]).is_file()
    files = [t.split("::")[0] for t in spec["tests"] if t.startswith("tests/")]
    assert files and all((ROOT / f).is_file() for f in files)


def test_every_listed_equivalent_names_a_line_of_its_module_and_says_why():
    for entry in CONFIG.get("equivalent", []):
        source = (ROOT / CONFIG["modules"][entry["module"]]["path"]).read_text().splitlines()
        assert entry["line"].strip() in {line.strip() for line in source}, entry
        assert entry["mutated"].strip() != entry["line"].strip() and len(entry["reason"]) > 20, entry


def test_the_draw_is_the_same_for_the_same_seed_and_differs_for_another():
    tool = _tool()
    items = list(range(500))
    first = tool._sample(items, 5, 19, "gravity")
    assert first == tool._sample(items, 5, 19, "gravity") and len(set(first)) == 5
    assert first != tool._sample(items, 5, 20, "gravity") and first != tool._sample(items, 5, 19, "geodesy")
    assert tool._sample(items, 0, 19, "gravity") == items


def test_a_listing_matches_its_mutant_alone():
    tool = _tool()
    entry = {"operator": "core/ReplaceBinaryOperator_Add_Sub", "line": "a = b + c", "mutated": "a = b - c", "reason": "an example"}
    mutant = tool.Mutant("m", entry["operator"], 1, 6, "a = b + c", diff="--- a/x.py\n+++ b/x.py\n-a = b + c\n+a = b - c\n")
    assert tool._listing([entry], mutant) is entry
    other = tool.Mutant("m", entry["operator"], 1, 6, "a = b + c", diff="--- a/x.py\n+++ b/x.py\n-a = b + c\n+a = b * c\n")
    assert tool._listing([entry], other) is None


def test_mutants_inside_an_annotation_are_left_out_and_no_others():
    tool = _tool()
    source = "from __future__ import annotations\n\ndef f(x: dict | None = None) -> int | None:\n    return {1} | {2}\n"
    spans = tool.annotation_spans(source)
    inside = lambda pos: any(start <= pos < end for start, end in spans)
    assert inside((3, 14)) and inside((3, 36))  # the two annotations' `|`
    assert not inside((4, 15))  # a set union runs
    assert tool.annotation_spans(source.replace("from __future__ import annotations\n", "")) == []  # evaluated there
