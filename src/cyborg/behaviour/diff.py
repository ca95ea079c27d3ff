"""What changed between two behaviours: states and transitions added and removed.

A live change is recorded with this (the controller's change log, `--log`, replay) and
`cyborg behaviour diff A B` prints it, so an operator sees the same account before and
after applying.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from cyborg.behaviour.model import Behaviour, StateSpec

Edge = tuple[str, str, str]
"""(state, event, target) of one transition a state declares."""


@dataclass(frozen=True, slots=True)
class BehaviourDiff:
    """The states and transitions one behaviour has and the other not, and the states both
    have whose definition differs (action server, resources, kind, place, limits)."""

    added_states: tuple[str, ...] = ()
    removed_states: tuple[str, ...] = ()
    changed_states: tuple[str, ...] = ()
    added_transitions: tuple[Edge, ...] = ()
    removed_transitions: tuple[Edge, ...] = ()
    initial: tuple[str, str] | None = None
    """(old, new) initial state when it changed."""

    @property
    def empty(self) -> bool:
        """True when nothing changed (`lines()` is empty)."""
        return not (
            self.added_states
            or self.removed_states
            or self.changed_states
            or self.added_transitions
            or self.removed_transitions
            or self.initial
        )

    def lines(self) -> list[str]:
        """One line per change, `+` added, `-` removed, `~` changed."""
        out = [f"+ state {name}" for name in self.added_states]
        out += [f"- state {name}" for name in self.removed_states]
        out += [f"~ state {name}" for name in self.changed_states]
        out += [f"+ {s} --{e}--> {t}" for s, e, t in self.added_transitions]
        out += [f"- {s} --{e}--> {t}" for s, e, t in self.removed_transitions]
        if self.initial:
            out.append(f"~ initial {self.initial[0]} -> {self.initial[1]}")
        return out

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready, for the change log and the wire."""
        return {
            "added_states": list(self.added_states),
            "removed_states": list(self.removed_states),
            "changed_states": list(self.changed_states),
            "added_transitions": [list(edge) for edge in self.added_transitions],
            "removed_transitions": [list(edge) for edge in self.removed_transitions],
            "initial": list(self.initial) if self.initial else None,
        }


def _edges(behaviour: Behaviour) -> list[Edge]:
    return [
        (spec.name, event, target)
        for spec in behaviour.states.values()
        for event, target in spec.transitions.items()
    ]


def _definition(spec: StateSpec) -> tuple[Any, ...]:
    return (spec.kind, spec.action, spec.parent, spec.initial, spec.children, spec.resources,
            spec.limits)  # fmt: skip


def diff_behaviours(old: Behaviour, new: Behaviour) -> BehaviourDiff:
    """The changes that turn `old` into `new`, in document order."""
    old_edges, new_edges = _edges(old), _edges(new)
    old_set, new_set = set(old_edges), set(new_edges)
    return BehaviourDiff(
        added_states=tuple(n for n in new.states if n not in old.states),
        removed_states=tuple(n for n in old.states if n not in new.states),
        changed_states=tuple(
            n
            for n, spec in new.states.items()
            if n in old.states and _definition(spec) != _definition(old.states[n])
        ),
        added_transitions=tuple(e for e in new_edges if e not in old_set),
        removed_transitions=tuple(e for e in old_edges if e not in new_set),
        initial=(old.initial, new.initial) if old.initial != new.initial else None,
    )
