"""Every public definition of the node API and the behaviour package says what it promises.

Modules are written against `cyborg.node` and behaviour tools against `cyborg.behaviour`;
a public class, function, method or property there without a docstring leaves its caller
guessing the contract (what it raises, what it returns in the edge cases).
"""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "cyborg"
DOCUMENTED = ("node", "behaviour")
Definition = ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef


def undocumented(node: ast.AST, where: str, prefix: str = "") -> list[str]:
    """`file:line name` of each public definition directly in `node` (and in its public
    classes, at any depth) that has no docstring."""
    missing: list[str] = []
    for child in ast.iter_child_nodes(node):
        if not isinstance(child, Definition) or child.name.startswith("_"):
            continue
        name = prefix + child.name
        if ast.get_docstring(child) is None:
            missing.append(f"{where}:{child.lineno} {name}")
        if isinstance(child, ast.ClassDef):
            missing.extend(undocumented(child, where, name + "."))
    return missing


def test_public_definitions_have_docstrings() -> None:
    missing: list[str] = []
    files = [path for package in DOCUMENTED for path in sorted((PACKAGE / package).rglob("*.py"))]
    assert files, f"no sources under {PACKAGE}"
    for path in files:
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        missing.extend(undocumented(tree, str(path.relative_to(PACKAGE.parent))))
    assert not missing, "public definitions without a docstring:\n" + "\n".join(missing)
