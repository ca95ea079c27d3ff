"""Watches a running controller: its invariants at every transition, the state limits,
and whether the transition log is complete (shared by the fault tests and the soak)."""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from typing import Any

from cyborg.behaviour.model import Behaviour
from cyborg.controller.invariants import (
    configuration_problems,
    resource_problems,
    transition_problems,
)
from cyborg.controller.node import ControllerNode
from cyborg.msgs.cyborg_controller import Transition

LIMIT_SLACK = 1.0
"""Seconds a state may outlive max_duration + preempt_timeout (outcome queueing)."""


@dataclass
class Seen:
    transition: Transition
    loop_time: float
    """Loop (monotonic) time: clock jumps (`set_time`) do not move it."""


@dataclass
class InvariantWatch:
    """Attach to every controller that runs (a restarted one too); read `problems`."""

    behaviour: Behaviour
    keep: bool = True
    """Keep every transition in `seen`; a soak keeps only counts and a digest."""
    seen: list[Seen] = field(default_factory=list)
    count: int = 0
    last: Transition | None = None
    digest: Any = field(default_factory=hashlib.sha256)
    """Of every transition's `line()`, in order: compared with the recorder's log."""
    problems: list[str] = field(default_factory=list)
    entered: dict[str, float] = field(default_factory=dict)
    jumps: list[tuple[float, float]] = field(default_factory=list)
    """(loop time, seconds) of each forced advance of the loop clock."""
    controllers: list[ControllerNode] = field(default_factory=list)

    def attach(self, controller: ControllerNode) -> None:
        self.controllers.append(controller)
        controller.on_transition(lambda t: self._check(controller, t))
        for transition in controller.history:  # transitions before we attached
            self._check(controller, transition)

    @property
    def transitions(self) -> list[Transition]:
        return [s.transition for s in self.seen]

    def _check(self, controller: ControllerNode, t: Transition) -> None:
        now = controller.node.loop.time()
        label = f"{t.event!r} {t.from_states}->{t.to_states} at {now:.1f}"
        found = [
            *configuration_problems(self.behaviour, controller.engine.active_states()),
            *resource_problems(self.behaviour, t.to_states),
            *transition_problems(self.behaviour, t),
        ]
        if tuple(controller.engine.active_leaves()) != tuple(t.to_states):
            found.append(f"engine in {controller.engine.active_leaves()}, published {t.to_states}")
        if t.from_states:
            previous = self.last
            if previous is None or tuple(previous.to_states) != tuple(t.from_states):
                found.append(f"log gap: last entered {previous and previous.to_states}")
            for leaf in t.from_states:
                found.extend(self._overstay(leaf, now))
        else:  # the initial entry of a (re)started controller
            self.entered.clear()
        for leaf in t.to_states:
            # a leaf kept by another region's transition keeps its entry time
            if leaf not in t.from_states or tuple(t.from_states) == tuple(t.to_states):
                self.entered[leaf] = now
        self.problems.extend(f"{label}: {p}" for p in found)
        self.count += 1
        self.last = t
        self.digest.update(line(t.event, "+".join(t.from_states), "+".join(t.to_states)))
        if self.keep:
            self.seen.append(Seen(t, now))

    def _overstay(self, leaf: str, now: float) -> list[str]:
        start = self.entered.get(leaf)
        limits = self.behaviour.states[leaf].limits
        if start is None or limits.max_duration is None:
            return []
        jumped = sum(s for at, s in self.jumps if start <= at <= now)
        allowed = limits.max_duration + limits.preempt_timeout + LIMIT_SLACK + jumped
        if now - start > allowed:
            return [f"{leaf} lasted {now - start:.1f} s, its limit allows {allowed:.1f} s"]
        return []

    def check_now(self, controller: ControllerNode) -> list[str]:
        """Problems of the configuration that is active right now (end-of-run check)."""
        now = controller.node.loop.time()
        found = list(configuration_problems(self.behaviour, controller.engine.active_states()))
        found += resource_problems(self.behaviour, controller.engine.active_leaves())
        for leaf in controller.engine.active_leaves():
            found.extend(self._overstay(leaf, now))
        return found


def line(event: str, from_state: str, to_state: str) -> bytes:
    return f"{event}|{from_state}|{to_state}\n".encode()


def log_problems(watch: InvariantWatch, recorded: list[Any]) -> list[str]:
    """The recorder's log must hold every transition the controllers made, once, in order."""
    if not watch.keep:
        digest = hashlib.sha256()
        for r in recorded:
            digest.update(line(r.event, r.from_state, r.to_state))
        if len(recorded) != watch.count or digest.digest() != watch.digest.digest():
            return [f"log of {len(recorded)} transitions differs from the {watch.count} made"]
        return []
    expected = [
        (t.event, "+".join(t.from_states), "+".join(t.to_states)) for t in watch.transitions
    ]
    got = [(r.event, r.from_state, r.to_state) for r in recorded]
    if got == expected:
        return []
    for i, (a, b) in enumerate(zip(expected, got, strict=False)):
        if a != b:
            return [f"log differs at {i}: controller {a}, log {b}"]
    return [f"log has {len(got)} transitions, the controllers made {len(expected)}"]
