"""The statechart engine: python-statemachine running a validated behaviour.

The library supplies Harel semantics (compound states, parallel regions,
inherited transitions, exit/entry order). This wrapper maps behaviour names to
safe identifiers, scopes the outcome events `succeeded`/`aborted` to the leaf
whose goal produced them (so one region's module finishing cannot move another
region), and reports each step as the leaves exited and entered.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from statemachine.io import create_machine_class_from_definition
from statemachine.orderedset import OrderedSet

from cyborg.behaviour.model import OUTCOME_EVENTS, Behaviour, StateSpec
from cyborg.gc_pause import paused_gc

_STATE_PREFIX = "st_"
_EVENT_PREFIX = "ev_"


@dataclass(frozen=True, slots=True)
class Step:
    """One transition: the states exited and entered, in the library's order."""

    event: str
    exited: tuple[str, ...]
    entered: tuple[str, ...]
    exited_leaves: tuple[str, ...]
    entered_leaves: tuple[str, ...]


class _Recorder:
    """A python-statemachine listener that records exits and entries."""

    def __init__(self) -> None:
        self.exited: list[str] = []
        self.entered: list[str] = []

    def on_exit_state(self, state: Any) -> None:
        self.exited.append(state.id[len(_STATE_PREFIX) :])

    def on_enter_state(self, state: Any) -> None:
        self.entered.append(state.id[len(_STATE_PREFIX) :])


def _outcome_guard(allowed: frozenset[str]) -> Callable[..., bool]:
    def guard(origin: str | None = None) -> bool:
        return origin in allowed

    return guard


class StatechartEngine:
    """Holds the active configuration of a behaviour and fires events on it."""

    def __init__(self, behaviour: Behaviour) -> None:
        with paused_gc():
            self._build(behaviour)

    def _build(self, behaviour: Behaviour) -> None:
        self.behaviour = behaviour
        self._leaves_under: dict[str, frozenset[str]] = {}
        definition: dict[str, Any] = {
            _STATE_PREFIX + spec.name: self._state_definition(spec, top=True)
            for spec in behaviour.top_level()
        }
        self._machine_class = create_machine_class_from_definition(
            "Behaviour",
            states=definition,
            validate_disconnected_states=False,  # the behaviour validator reports these
            validate_trap_states=False,
        )
        self._recorder = _Recorder()
        self._machine: Any = None

    def _leaves(self, name: str) -> frozenset[str]:
        cached = self._leaves_under.get(name)
        if cached is None:
            spec = self.behaviour.states[name]
            if spec.kind == "leaf":
                cached = frozenset({name})
            else:
                cached = frozenset().union(*(self._leaves(c) for c in spec.children))
            self._leaves_under[name] = cached
        return cached

    def _state_definition(self, spec: StateSpec, top: bool = False) -> dict[str, Any]:
        definition: dict[str, Any] = {}
        if top and spec.name == self.behaviour.initial:
            definition["initial"] = True
        parent = self.behaviour.states[spec.parent] if spec.parent else None
        if parent is not None and parent.kind == "compound" and parent.initial == spec.name:
            definition["initial"] = True
        if spec.kind == "parallel":
            definition["parallel"] = True
        if spec.children:
            definition["states"] = {
                _STATE_PREFIX + child: self._state_definition(self.behaviour.states[child])
                for child in spec.children
            }
        transitions: dict[str, list[dict[str, Any]]] = {}
        for event, target in spec.transitions.items():
            entry: dict[str, Any] = {"target": _STATE_PREFIX + target}
            if event in OUTCOME_EVENTS:
                entry["cond"] = _outcome_guard(self._leaves(spec.name))
            transitions[_EVENT_PREFIX + event] = [entry]
        if transitions:
            definition["on"] = transitions
        return definition

    # -- running -------------------------------------------------------------
    def start(self) -> tuple[str, ...]:
        """Enter the initial configuration; returns the active leaves."""
        self._recorder = _Recorder()
        with paused_gc():
            self._machine = self._machine_class(listeners=[self._recorder])
        self._recorder.entered.clear()
        return self.active_leaves()

    def start_at(self, states: list[str]) -> tuple[str, ...]:
        """Take `states` as the active configuration without entering them (a live change
        of behaviour keeps the running states); returns the active leaves."""
        self._recorder = _Recorder()
        with paused_gc():
            machine = self._machine_class(listeners=[self._recorder])
        by_id = machine.states_map
        machine.configuration = OrderedSet(by_id[_STATE_PREFIX + name] for name in states)
        self._machine = machine
        self._recorder.entered.clear()
        return self.active_leaves()

    @property
    def started(self) -> bool:
        return self._machine is not None

    def active_states(self) -> tuple[str, ...]:
        """Every active state (compound and parallel ones too), in document order."""
        active = {s.id[len(_STATE_PREFIX) :] for s in self._machine.configuration}
        return tuple(name for name in self.behaviour.states if name in active)

    def active_leaves(self) -> tuple[str, ...]:
        states = self.behaviour.states
        return tuple(n for n in self.active_states() if states[n].kind == "leaf")

    def fire(self, event: str, origin: str | None = None) -> Step | None:
        """Fire `event` (an outcome needs the `origin` leaf); None when it is not valid now."""
        if event not in self.behaviour_events:
            return None
        recorder = self._recorder
        recorder.exited.clear()
        recorder.entered.clear()
        self._machine.send(_EVENT_PREFIX + event, origin=origin)
        if not recorder.exited and not recorder.entered:
            return None
        states = self.behaviour.states
        exited = tuple(recorder.exited)
        entered = tuple(recorder.entered)
        return Step(
            event=event,
            exited=exited,
            entered=entered,
            exited_leaves=tuple(n for n in exited if states[n].kind == "leaf"),
            entered_leaves=tuple(n for n in entered if states[n].kind == "leaf"),
        )

    @property
    def behaviour_events(self) -> set[str]:
        events: set[str] | None = getattr(self, "_events", None)
        if events is None:
            events = self._events = self.behaviour.events()
        return events

    def valid_events(self) -> set[str]:
        """External events with a transition from the current configuration."""
        out: set[str] = set()
        for leaf in self.active_leaves():
            out.update(self.behaviour.transitions_of(leaf))
        return out - set(OUTCOME_EVENTS)
