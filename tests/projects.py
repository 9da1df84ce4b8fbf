"""Scratch projects for the tests that fly shipped cases through the
command line."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def short_project(folder: Path, names, duration_s: float) -> Path:
    """A scratch project in `folder`: the shipped aircraft (linked) and the
    shipped cases `names`, each shortened from 30 s to `duration_s`."""
    (folder / "aircraft").symlink_to(ROOT / "aircraft")
    (folder / "cases").mkdir()
    for name in names:
        text = (ROOT / "cases" / f"{name}.toml").read_text()
        assert "duration_s = 30.0" in text, name
        (folder / "cases" / f"{name}.toml").write_text(text.replace("duration_s = 30.0", f"duration_s = {duration_s!r}"))
    return folder
