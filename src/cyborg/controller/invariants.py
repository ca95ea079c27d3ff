"""The controller's invariants, checkable at any instant (tests, soak, fault runs)."""

from __future__ import annotations

from collections.abc import Iterable

from cyborg.behaviour.model import Behaviour
from cyborg.msgs.cyborg_controller import Transition


def configuration_problems(behaviour: Behaviour, active: Iterable[str]) -> list[str]:
    """Exactly one active child per active compound state, every region of an active
    parallel state active, the parent of every active state active."""
    active_set = set(active)
    problems: list[str] = []
    tops = [s.name for s in behaviour.top_level() if s.name in active_set]
    if len(tops) != 1:
        problems.append(f"{len(tops)} active top-level states: {tops}")
    for name in active_set:
        spec = behaviour.states[name]
        if spec.parent is not None and spec.parent not in active_set:
            problems.append(f"{name} is active but its parent {spec.parent} is not")
        children = [c for c in spec.children if c in active_set]
        if spec.kind == "compound" and len(children) != 1:
            problems.append(f"compound {name} has {len(children)} active children: {children}")
        if spec.kind == "parallel" and len(children) != len(spec.children):
            problems.append(f"parallel {name} has inactive regions")
    return problems


def resource_problems(behaviour: Behaviour, active_leaves: Iterable[str]) -> list[str]:
    """No resource is declared by two active leaf states."""
    holders: dict[str, str] = {}
    problems: list[str] = []
    for leaf in active_leaves:
        for state in (leaf, *behaviour.ancestors(leaf)):
            for resource in behaviour.states[state].resources:
                owner = holders.setdefault(resource, leaf)
                if owner != leaf and state == leaf:
                    problems.append(f"resource {resource} held by {owner} and {leaf}")
    return problems


def transition_problems(behaviour: Behaviour, transition: Transition) -> list[str]:
    """A published transition must be one the behaviour allows."""
    if not transition.from_states:  # the initial entry
        expected = behaviour.initial_leaves(behaviour.initial)
        if list(transition.to_states) != expected:
            return [f"initial configuration {transition.to_states} != {expected}"]
        return []
    targets = {
        behaviour.transitions_of(leaf).get(transition.event) for leaf in transition.from_states
    } - {None}
    if not targets:
        return [f"event {transition.event!r} is not a transition of {transition.from_states}"]
    entered = set(transition.to_states)
    for target in targets:
        assert target is not None
        inside = {
            leaf.name
            for leaf in behaviour.leaves()
            if leaf.name == target or target in behaviour.ancestors(leaf.name)
        }
        if entered & inside:
            return []
    return [f"{transition.event!r} from {transition.from_states} entered {transition.to_states}"]
