"""The resolved behaviour: what a valid behaviour file means, ready to run.

Produced by the loader only after validation passed, so the controller may
rely on every invariant here: names are unique, targets exist, every state
with an action has an `aborted` transition (its own or an ancestor's),
compound states have an initial child, parallel regions share no resource.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

from cyborg.behaviour.problems import Problem

StateKind = Literal["leaf", "compound", "parallel"]

OUTCOME_EVENTS = ("succeeded", "aborted")
"""Events only the controller raises, from a module's goal outcome."""

OUTCOME_SPELLINGS = {"succeded": "succeeded"}
"""Other spellings of an outcome a behaviour file may use: the robot's original controller
named its success event `succeded` (the thesis profile's behaviour keeps its names)."""


@dataclass(frozen=True, slots=True)
class SourceRef:
    """Where something was written: file and 1-based line."""

    file: Path
    line: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}"


@dataclass(frozen=True, slots=True)
class Limits:
    """Per-state bounds on waiting, in seconds (None: no bound)."""

    server_timeout: float = 5.0
    """How long to wait for the state's action server before the outcome is `aborted`."""
    preempt_timeout: float = 2.0
    """How long a module may take to confirm a cancel before it is abandoned."""
    max_duration: float | None = None
    """Longest time in the state; past it the goal is cancelled and the outcome is `aborted`."""


@dataclass(slots=True)
class StateSpec:
    """One state of a validated behaviour; `transitions` are its own (see `transitions_of`)."""

    name: str
    kind: StateKind
    action: str | None = None
    """Action server name (e.g. 'cyborg_navigation/moving'); only leaf states have one."""
    transitions: dict[str, str] = field(default_factory=dict)
    """This state's own transitions, event -> target state name."""
    resources: dict[str, tuple[str, ...]] = field(default_factory=dict)
    """Resource -> node names (without leading '/') allowed to use it in this state."""
    description: str = ""
    limits: Limits = field(default_factory=Limits)
    parent: str | None = None
    children: tuple[str, ...] = ()
    initial: str | None = None
    """The initial child of a compound state."""
    source: SourceRef | None = None


@dataclass(slots=True)
class Behaviour:
    """A validated behaviour: states in document order, the initial top-level state."""

    initial: str
    states: dict[str, StateSpec]
    source: Path | None = None
    files: tuple[Path, ...] = ()
    """Every file read, the root first, then includes in order."""
    groups: dict[str, tuple[str, ...]] = field(default_factory=dict)
    """Named sets of states (`groups:`), for `extend:`; their transitions are in the states."""
    warnings: tuple[Problem, ...] = ()
    """Valid but likely not meant; `cyborg check` prints them (the controller runs anyway)."""
    _ancestors: dict[str, tuple[str, ...]] = field(
        default_factory=dict, init=False, repr=False, compare=False
    )

    def ancestors(self, name: str) -> tuple[str, ...]:
        """Parents of `name`, innermost first."""
        cached = self._ancestors.get(name)
        if cached is None:
            chain: list[str] = []
            parent = self.states[name].parent
            while parent is not None:
                chain.append(parent)
                parent = self.states[parent].parent
            cached = self._ancestors[name] = tuple(chain)
        return cached

    def transitions_of(self, name: str) -> dict[str, str]:
        """Transitions that apply in `name`: its own and its ancestors' (innermost wins)."""
        merged: dict[str, str] = {}
        for state in (name, *self.ancestors(name)):
            for event, target in self.states[state].transitions.items():
                merged.setdefault(event, target)
        return merged

    def leaves(self) -> Iterator[StateSpec]:
        """The leaf states (the only ones with actions), in document order."""
        return (s for s in self.states.values() if s.kind == "leaf")

    def top_level(self) -> Iterator[StateSpec]:
        """The states without a parent, in document order; `initial` is one of them."""
        return (s for s in self.states.values() if s.parent is None)

    def events(self) -> set[str]:
        """Every event name some transition uses."""
        return {event for s in self.states.values() for event in s.transitions}

    def initial_leaves(self, name: str) -> list[str]:
        """The leaf states entered when `name` is entered by default."""
        spec = self.states[name]
        if spec.kind == "leaf":
            return [name]
        if spec.kind == "compound":
            assert spec.initial is not None
            return self.initial_leaves(spec.initial)
        out: list[str] = []
        for child in spec.children:
            out.extend(self.initial_leaves(child))
        return out

    def action_servers(self) -> dict[str, str]:
        """Leaf state -> its action server name, for states that have one."""
        return {s.name: s.action for s in self.leaves() if s.action}
