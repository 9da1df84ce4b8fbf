"""The package's shape: its layers import only downward, the AFRC kernel
is pure, and the engines are listed once.  Read from the source itself
(every import statement, those inside functions included)."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.kernel

PACKAGE = Path(__file__).resolve().parent.parent / "harness"

# Bottom to top, as the README's layout section lists them.  A module may
# import its own package and any layer below its own, never one above.
LAYERS = (
    ("harness.jit", "harness.childio", "harness.interrupts", "harness.engines.registry"),  # leaves: import nothing of the harness
    ("harness.models",),
    ("harness.afrc",),
    ("harness.case", "harness.dispersion"),
    ("harness.vehicle",),
    ("harness.daveml",),
    ("harness.compare",),
    ("harness.engines",),
    ("harness.trim",),
    ("harness.pipeline",),
    ("harness.explain",),
    ("harness.sweep",),
    ("harness.sinks",),
    ("harness.cli", "harness.__main__"),
)


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _layer(module: str) -> int:
    """The layer of a module: its longest matching prefix."""
    if module == "harness":
        return 0  # the package's own __init__, empty
    best, layer = -1, None
    for k, prefixes in enumerate(LAYERS):
        for prefix in prefixes:
            if (module == prefix or module.startswith(prefix + ".")) and len(prefix) > best:
                best, layer = len(prefix), k
    assert layer is not None, f"{module} is in no layer: add it to LAYERS and the README"
    return layer


def _imports(path: Path) -> set[str]:
    """The harness modules a file imports, anywhere in it."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.startswith("harness")}
        elif isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("harness"):
            out.add(node.module)
            for a in node.names:  # "from harness.models import gravity" imports harness.models.gravity
                candidate = f"{node.module}.{a.name}"
                if (PACKAGE.parent / Path(*candidate.split("."))).with_suffix(".py").is_file():
                    out.add(candidate)
    return out


MODULES = {_module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def test_every_module_has_a_layer():
    for module in MODULES:
        _layer(module)


@pytest.mark.parametrize("module", sorted(MODULES))
def test_imports_point_down(module):
    own = _layer(module)
    package = module if MODULES[module].name == "__init__.py" else module.rpartition(".")[0]
    for imported in sorted(_imports(MODULES[module])):
        if imported == "harness" or imported.startswith(package + ".") or imported == package:
            continue
        if own == 0:
            pytest.fail(f"{module} is a leaf layer and imports {imported}")
        assert _layer(imported) < own or (_layer(imported) == own and imported.split(".")[:2] == module.split(".")[:2]), (
            f"{module} (layer {own}) imports {imported} (layer {_layer(imported)}): imports must point down"
        )


def test_the_afrc_kernel_imports_only_numbers():
    """Every module of harness/afrc imported together pulls in no files,
    tables, plots, engines or vehicle code: the force function is its
    argument (harness.afrc.compiled.kernel)."""
    modules = sorted(m for m in MODULES if m.startswith("harness.afrc."))
    assert len(modules) >= 5  # state, derivc, integrator, conversions, compiled
    # (not scipy: numba itself imports it)
    forbidden = ("pandas", "tomllib", "xml", "xml.etree", "rerun", "jsbsim", "matplotlib",
                 "harness.case", "harness.vehicle", "harness.engines", "harness.compare", "harness.sinks", "harness.pipeline")
    code = (
        f"import sys\nfor m in {modules!r}: __import__(m)\n"
        f"print(','.join(m for m in {forbidden!r} if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == "", f"the AFRC kernel imports {out}"


def test_engine_names_live_in_the_registry_alone():
    """Adding an engine touches the registry and its own module: no module
    outside harness/engines/ spells an engine's name in its code, except
    the case schema's per-engine integrator tables (harness.case), the
    bench's headline afrc / jsbsim ratio (harness.cli) and the attribution,
    which knows the modelling choices of afrc and jsbsim (harness.explain)."""
    from harness.engines import ENGINES

    allowed = {"harness.case", "harness.cli", "harness.explain"}
    for module, path in MODULES.items():
        if module.startswith("harness.engines") or module in allowed:
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Constant) and isinstance(node.value, str) and node.value in ENGINES:
                # "jsbsim" is also a gravity model and a planet preset: those modules name models, not engines
                if node.value == "jsbsim" and module in ("harness.models.gravity", "harness.models.planet", "harness.compare.differences", "harness.compare.identity"):
                    continue
                if node.value == "jsbsim" and module == "harness.pipeline":
                    continue  # the jsbsim package's version in the provenance
                pytest.fail(f"{module}:{node.lineno} names the engine {node.value!r}: read it from harness.engines.registry")
