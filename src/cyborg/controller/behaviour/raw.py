"""States as read from the files, before the cross-state checks: the checks' input."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from cyborg.controller.behaviour.document import LimitsDoc, StateDoc
from cyborg.controller.behaviour.model import StateKind
from cyborg.controller.behaviour.yaml_source import LineTable, Path_


@dataclass(slots=True)
class RawState:
    name: str
    file: Path
    lines: LineTable
    path: Path_
    """Where the state's key is in its file, e.g. ('states', 'navigation', 'states', 'x')."""
    parent: str | None
    doc: StateDoc | None
    """None when the state's own keys have the wrong shape (already reported)."""
    children: list[str] = field(default_factory=list)

    @property
    def kind(self) -> StateKind:
        if self.doc is not None and self.doc.parallel:
            return "parallel"
        if self.children or (self.doc is not None and self.doc.states is not None):
            return "compound"
        return "leaf"

    def line(self, *sub: Any) -> int:
        return self.lines.line_of(self.path + sub)

    @property
    def transitions(self) -> dict[str, str]:
        return self.doc.transitions if self.doc is not None else {}


@dataclass(slots=True)
class RawBehaviour:
    """Everything read from a root file and its includes."""

    root: Path
    initial: str | None
    initial_line: int
    defaults: LimitsDoc | None
    states: dict[str, RawState] = field(default_factory=dict)
    files: list[Path] = field(default_factory=list)
    shape_ok: bool = True
    """False when some YAML or type problem was found: the state graph may be incomplete."""
