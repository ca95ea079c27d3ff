"""What each state of the behaviour has been through: for the graph's colours and its details.

Kept from the controller's transitions alone (live from the `transition` topic,
in replay from the log's `state` records), so it works the same on every
middleware. A leaf that is left on `succeeded` or `aborted` (the outcome of
its own module) ends with that outcome; a leaf left on any other event was
preempted.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from cyborg.behaviour.model import Behaviour
from cyborg.tools import graph_view

OUTCOMES = ("succeeded", "aborted")


def describe(behaviour: Behaviour) -> dict[str, dict[str, Any]]:
    """The fixed part of each state's details: what the behaviour file says of it."""
    out: dict[str, dict[str, Any]] = {}
    for name, spec in behaviour.states.items():
        out[name] = {
            "kind": spec.kind,
            "description": spec.description,
            "action": spec.action or "",
            "resources": {k: list(v) for k, v in spec.resources.items()},
            "limits": {
                "server_timeout": spec.limits.server_timeout,
                "preempt_timeout": spec.limits.preempt_timeout,
                "max_duration": spec.limits.max_duration,
            },
            "parent": spec.parent or "",
            "transitions": dict(behaviour.transitions_of(name)) if spec.kind == "leaf" else {},
        }
    return out


class StateStats:
    """Per leaf: times entered, when it was entered (while active), time spent, last outcome,
    and the last goal the controller sent its action server."""

    def __init__(self, behaviour: Behaviour | None) -> None:
        self.behaviour = behaviour
        self.stats: dict[str, dict[str, Any]] = {}

    def _entry(self, leaf: str) -> dict[str, Any]:
        entry = self.stats.get(leaf)
        if entry is None:
            entry = self.stats[leaf] = {
                "entered": 0,
                "since": None,
                "total": 0.0,
                "outcome": "",
                "goal": None,
            }
        return entry

    def on_transition(
        self, stamp: float, event: str, from_states: Iterable[str], to_states: Iterable[str]
    ) -> dict[str, dict[str, Any]]:
        """Apply one transition; returns the entries that changed (leaf -> its stats)."""
        before, after = list(from_states), list(to_states)
        again = bool(event) and set(before) == set(after)  # a self-transition re-enters
        exited = before if again else [s for s in before if s not in after]
        entered = after if again else [s for s in after if s not in before]
        producer = self._producer(exited, event)
        changed: dict[str, dict[str, Any]] = {}
        for leaf in exited:
            entry = self._entry(leaf)
            if entry["since"] is not None:
                entry["total"] = round(entry["total"] + max(0.0, stamp - entry["since"]), 3)
            entry["since"] = None
            entry["outcome"] = event if leaf == producer else "preempted"
            changed[leaf] = entry
        previous = "+".join(before)
        for leaf in entered:
            entry = self._entry(leaf)
            entry["entered"] += 1
            entry["since"] = stamp
            entry["goal"] = {"previous_state": previous, "event": event, "current_state": leaf}
            changed[leaf] = entry
        return changed

    def _producer(self, exited: list[str], event: str) -> str | None:
        """The leaf whose module's outcome `event` is (None for an ordinary event)."""
        if event not in OUTCOMES or not exited:
            return None
        if len(exited) == 1 or self.behaviour is None:
            return exited[0]
        for leaf in exited:
            if graph_view.defining_state(self.behaviour, leaf, event) == leaf:
                return leaf
        return exited[0]

    def snapshot(self) -> dict[str, dict[str, Any]]:
        return {k: dict(v) for k, v in self.stats.items()}
