"""States as read from the files, before the cross-state checks: the checks' input."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from cyborg.behaviour.document import ExtensionDoc, LimitsDoc, StateDoc
from cyborg.behaviour.model import StateKind
from cyborg.behaviour.problems import Problem
from cyborg.behaviour.yaml_source import LineTable, Path_


@dataclass(slots=True)
class RawState:
    """One state as read, not yet checked: `doc` may be None and targets may not exist;
    what other files' `extend:` added is kept apart with its file and line."""

    name: str
    file: Path
    lines: LineTable
    path: Path_
    """Where the state's key is in its file, e.g. ('states', 'navigation', 'states', 'x')."""
    parent: str | None
    doc: StateDoc | None
    """None when the state's own keys have the wrong shape (already reported)."""
    children: list[str] = field(default_factory=list)
    added_transitions: dict[str, tuple[str, Path, int]] = field(default_factory=dict)
    """Event -> (target, file, line) added by other files' `extend:`."""
    added_resources: dict[str, tuple[list[str], Path, int]] = field(default_factory=dict)
    """Resource -> (nodes, file, line) added by other files' `extend:`."""
    group_of: dict[str, str] = field(default_factory=dict)
    """Event -> the group through which `extend:` added it (absent: added to the state by name)."""

    @property
    def kind(self) -> StateKind:
        """From `parallel:` and child states; known even when `doc` is None."""
        if self.doc is not None and self.doc.parallel:
            return "parallel"
        if self.children or (self.doc is not None and self.doc.states is not None):
            return "compound"
        return "leaf"

    def line(self, *sub: Any) -> int:
        """The line of `sub` under the state's key (or its nearest written ancestor's)."""
        return self.lines.line_of(self.path + sub)

    @property
    def transitions(self) -> dict[str, str]:
        """Its own transitions and those other files added."""
        own = self.doc.transitions if self.doc is not None else {}
        if not self.added_transitions:
            return own
        return {**own, **{e: target for e, (target, _, _) in self.added_transitions.items()}}

    def transition_at(self, event: str) -> tuple[Path, int]:
        """The file and line where the transition on `event` is written."""
        added = self.added_transitions.get(event)
        if added is not None:
            return added[1], added[2]
        return self.file, self.line("transitions", event)

    @property
    def resources(self) -> dict[str, list[str]]:
        """Its own resources and the nodes other files added."""
        merged = {r: list(nodes) for r, nodes in (self.doc.resources if self.doc else {}).items()}
        for resource, (nodes, _, _) in self.added_resources.items():
            known = merged.setdefault(resource, [])
            known.extend(node for node in nodes if node not in known)
        return merged

    def resource_at(self, resource: str) -> tuple[Path, int]:
        """The file and line where `resource` is given to this state (its own entry first)."""
        if self.doc is not None and resource in self.doc.resources:
            return self.file, self.line("resources", resource)
        added = self.added_resources.get(resource)
        if added is not None:
            return added[1], added[2]
        return self.file, self.line()


@dataclass(slots=True)
class RawExtension:
    """One `extend:` entry: what a file adds to a state defined in another."""

    state: str
    file: Path
    lines: LineTable
    doc: ExtensionDoc

    def line(self, *sub: Any) -> int:
        """The line of `sub` in this `extend:` entry (or its nearest written ancestor's)."""
        return self.lines.line_of(("extend", self.state, *sub))


@dataclass(slots=True)
class RawGroup:
    """One file's list of a named group of states (`groups: {free_to_talk: [...]}`)."""

    name: str
    file: Path
    lines: LineTable
    members: list[str]

    def line(self, *sub: Any) -> int:
        """The line of `sub` in this group's list (or its nearest written ancestor's)."""
        return self.lines.line_of(("groups", self.name, *sub))


@dataclass(slots=True)
class RawBehaviour:
    """Everything read from a root file and its includes."""

    root: Path
    initial: str | None
    initial_line: int
    defaults: LimitsDoc | None
    states: dict[str, RawState] = field(default_factory=dict)
    extensions: list[RawExtension] = field(default_factory=list)
    groups: dict[str, list[RawGroup]] = field(default_factory=dict)
    """Group name -> its lists, one per file that writes it, in reading order."""
    warnings: list[Problem] = field(default_factory=list)
    """What is valid but likely not meant (a group's transition a state overrides)."""
    files: list[Path] = field(default_factory=list)
    shape_ok: bool = True
    """False when some YAML or type problem was found: the state graph may be incomplete."""
