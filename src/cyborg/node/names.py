"""ROS graph-name rules: resolution of relative and private names, and validity."""

from __future__ import annotations

import re

_NAME_RE = re.compile(r"^(/|~)?([A-Za-z][A-Za-z0-9_]*)(/[A-Za-z][A-Za-z0-9_]*)*$")


def is_valid_name(name: str) -> bool:
    """A ROS graph name: segments of letters, digits and '_', each starting with a letter."""
    return name == "/" or bool(_NAME_RE.match(name))


def resolve(name: str, node_name: str, namespace: str = "/") -> str:
    """Resolve `name` as ROS does: '/abs', '~private' (under the node), 'relative' (namespace)."""
    if not name:
        raise ValueError("empty graph name")
    if name.startswith("/"):
        return name
    if name.startswith("~"):
        return f"{node_name.rstrip('/')}/{name[1:].lstrip('/')}"
    return f"{namespace.rstrip('/')}/{name}"


def base_name(node_name: str) -> str:
    """'/cyborg_navigation' -> 'cyborg_navigation': how behaviour files name nodes."""
    return node_name.strip("/")
