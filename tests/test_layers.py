"""The layers docs/architecture.md draws, checked over the import graph of the sources.

Modules speak only the node API and the shared names: a module that imports the
controller, the simulated base or an adapter runs only where that piece runs (a
navigation that plans with the simulator's code plans with it on a real robot too).
Every import counts, also one inside a function.
"""

from __future__ import annotations

import ast
from pathlib import Path

import cyborg

SRC = Path(cyborg.__file__).resolve().parent

MODULES = ("emotion", "motivator", "navigation", "modules", "voice", "base", "gatekeeper")
"""The packages whose code runs as nodes of the robot."""
NOT_FOR_MODULES = (
    "cyborg.controller",
    "cyborg.middleware",
    "cyborg.launch",
    "cyborg.tools",
    "cyborg.cli",
    "cyborg.scenarios",
    "cyborg.bench",
)
SIMULATOR = "cyborg.base.simulator"
SHARED = ("node", "names", "msgs", "behaviour", "maps")
"""What everything may import; it imports no node, adapter or tool."""
NOT_FOR_SHARED = (*NOT_FOR_MODULES, *(f"cyborg.{m}" for m in MODULES))


def imports_of(path: Path) -> list[tuple[int, str]]:
    """(line, module) for every absolute import of a cyborg module in the file."""
    found = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found += [(node.lineno, node.module)]
            found += [(node.lineno, f"{node.module}.{a.name}") for a in node.names]
        elif isinstance(node, ast.Import):
            found += [(node.lineno, a.name) for a in node.names]
    return [(n, m) for n, m in found if m.startswith("cyborg.")]


def _package_files(package: str) -> list[Path]:
    single = SRC / f"{package}.py"
    return [single] if single.exists() else sorted((SRC / package).rglob("*.py"))


def crossings(packages: tuple[str, ...], forbidden: tuple[str, ...]) -> list[str]:
    """`file:line module` for each import from `packages` into `forbidden`."""
    bad = []
    for package in packages:
        own = f"cyborg.{package}"
        for path in _package_files(package):
            for line, module in imports_of(path):
                if module.startswith(own):
                    continue
                if any(module == f or module.startswith(f + ".") for f in forbidden):
                    bad.append(f"{path.relative_to(SRC)}:{line} {module}")
    return sorted(set(bad))


def test_no_module_imports_the_controller_a_tool_or_an_adapter() -> None:
    assert crossings(MODULES, NOT_FOR_MODULES) == []


def test_no_module_but_the_base_imports_the_simulated_base() -> None:
    others = tuple(m for m in MODULES if m != "base")
    assert crossings(others, (SIMULATOR,)) == []


def test_the_shared_layers_import_no_module_tool_or_adapter() -> None:
    assert crossings(SHARED, NOT_FOR_SHARED) == []


def test_the_scan_sees_an_import_inside_a_function(tmp_path: Path) -> None:
    source = tmp_path / "m.py"
    source.write_text("def f():\n    from cyborg.controller.node import ControllerNode\n")
    assert (2, "cyborg.controller.node") in imports_of(source)
