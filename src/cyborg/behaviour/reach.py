"""From which states a fragment's new states can be reached: what `cyborg check --add` says.

A fragment whose event is valid only in the initial state passes every check and
still does nothing in the running system, where the robot is seldom idle for long
(a greeting starts a conversation, the motivator keeps it busy). Saying where each
new state is entered from, and warning about idle-only entries, makes that visible
before the robot runs.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from cyborg.behaviour.model import Behaviour, SourceRef
from cyborg.behaviour.problems import Problem


@dataclass(frozen=True, slots=True)
class Entry:
    """A new top-level state and the other states (leaves) whose transitions lead into it."""

    state: str
    source: SourceRef | None
    sources: tuple[str, ...]
    events: tuple[str, ...]

    def __str__(self) -> str:
        where = f"{self.source}: " if self.source else ""
        if not self.sources:
            return f"{where}state '{self.state}' is reached only through the fragment's states"
        events = f" (on {', '.join(self.events)})" if self.events else ""
        return f"{where}state '{self.state}' is reached from {', '.join(self.sources)}{events}"


def _subtree(behaviour: Behaviour, name: str) -> set[str]:
    found = {name}
    for child in behaviour.states[name].children:
        found |= _subtree(behaviour, child)
    return found


def added_files(behaviour: Behaviour, fragments: Sequence[Path]) -> set[Path]:
    """The files read for `fragments` (they come after the behaviour's own in `files`)."""
    wanted = {f.resolve() for f in fragments}
    resolved = [f.resolve() for f in behaviour.files]
    starts = [i for i, f in enumerate(resolved) if f in wanted]
    return set(resolved[min(starts) :]) if starts else set()


def added_entries(behaviour: Behaviour, fragments: Sequence[Path]) -> list[Entry]:
    """For each top-level state of the added fragments, where it can be entered from."""
    files = added_files(behaviour, fragments)
    new = [
        s.name
        for s in behaviour.top_level()
        if s.source is not None and s.source.file.resolve() in files
    ]
    inside = set().union(*(_subtree(behaviour, name) for name in new)) if new else set()
    entries = []
    for name in new:
        targets = _subtree(behaviour, name)
        sources: dict[str, None] = {}
        events: dict[str, None] = {}
        for leaf in behaviour.leaves():
            if leaf.name in inside:
                continue
            for event, target in behaviour.transitions_of(leaf.name).items():
                if target in targets:
                    sources.setdefault(leaf.name, None)
                    events.setdefault(event, None)
        spec = behaviour.states[name]
        entries.append(Entry(name, spec.source, tuple(sources), tuple(events)))
    return entries


def entry_warnings(entries: Iterable[Entry], behaviour: Behaviour) -> list[Problem]:
    """A warning for each new state that only the initial state leads into."""
    warnings = []
    for entry in entries:
        if not entry.sources or entry.source is None:
            continue
        if set(entry.sources) <= set(behaviour.initial_leaves(behaviour.initial)):
            groups = ", ".join(f"'{g}'" for g in behaviour.groups) or "of states"
            warnings.append(
                Problem(
                    entry.source.file,
                    entry.source.line,
                    f"state '{entry.state}' can be reached from {behaviour.initial} only; in "
                    "the running system the robot is seldom there for long (a greeting starts "
                    "a conversation, the motivator keeps it busy), so its event is mostly "
                    "dropped",
                    f"extend a group ({groups}) instead of '{behaviour.initial}' alone",
                )
            )
    return warnings
