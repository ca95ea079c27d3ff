"""Every wire name is written once, in `cyborg.names`: no other source spells one.

A module that writes `"/cyborg_controller/register_event"` again keeps working until the
name changes in one place and not the other; and a topic latched in `names.LATCHED` but
spelled elsewhere would not get its durability on ROS 2.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

from cyborg import names

SRC = Path(names.__file__).resolve().parent
WIRE_NAMES = {
    value: key for key, value in vars(names).items() if key.isupper() and isinstance(value, str)
}
SHARED_NAMESPACES = tuple(
    sorted({"/" + v.split("/")[1] + "/" for v in WIRE_NAMES if v.count("/") >= 2})
)
NAME_LIKE = re.compile(r"^/[a-z_]+(/[a-z_]+)*$")


def _docstrings(tree: ast.AST) -> set[int]:
    """The ids of the string constants that are docstrings (they may mention a name)."""
    ids: set[int] = set()
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if not isinstance(body, list):
            continue
        for statement in body:
            if isinstance(statement, ast.Expr) and isinstance(statement.value, ast.Constant):
                ids.add(id(statement.value))
    return ids


def spelled_again(source: str, path: str) -> list[str]:
    """`path:line name` for each string literal in `source` that is a wire name or lies in
    one of the shared namespaces (a new name written outside `cyborg.names`)."""
    tree = ast.parse(source)
    docs = _docstrings(tree)
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Constant) or not isinstance(node.value, str):
            continue
        text = node.value
        if id(node) in docs or not NAME_LIKE.match(text):
            continue
        if text in WIRE_NAMES or text.startswith(SHARED_NAMESPACES):
            found.append(f"{path}:{node.lineno} {text}")
    return found


def test_no_source_but_names_spells_a_wire_name() -> None:
    found = []
    for path in sorted(SRC.rglob("*.py")):
        if path == SRC / "names.py":
            continue
        found += spelled_again(path.read_text(), str(path.relative_to(SRC)))
    assert not found, "use cyborg.names:\n" + "\n".join(found)


def test_the_scan_finds_a_name_spelled_again_and_a_new_one_in_a_shared_namespace() -> None:
    source = (
        '"""A docstring may say /cyborg_controller/register_event."""\n'
        'A = "/cyborg_controller/register_event"\n'
        'B = "/cyborg_text_to_speech/new_topic"\n'
        'C = "a sentence about /map"\n'
    )
    assert spelled_again(source, "m.py") == [
        "m.py:2 /cyborg_controller/register_event",
        "m.py:3 /cyborg_text_to_speech/new_topic",
    ]


def test_every_latched_topic_is_a_name() -> None:
    assert set(WIRE_NAMES) >= names.LATCHED
    assert "/cyborg_controller/" in SHARED_NAMESPACES  # the scan covers the controller's
