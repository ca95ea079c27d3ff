"""Where a running controller stands in a new behaviour, or why it cannot change to it.

A live change keeps the active states and their running goals when the new behaviour
has them as they are (same leaf, same action server, the same regions around them);
otherwise it is refused with the reason, or, when the operator names a state to go to,
the controller leaves the active states and enters that one.
"""

from __future__ import annotations

from cyborg.behaviour.model import Behaviour
from cyborg.errors import CyborgError


class SwapRefused(CyborgError):
    """The running controller cannot keep its place in the new behaviour (the reason)."""


def kept_configuration(old: Behaviour, new: Behaviour, leaves: tuple[str, ...]) -> list[str]:
    """Every state (leaves and the compound and parallel states around them) active in `new`
    when the active `leaves` stay active; raises SwapRefused naming the first obstacle."""
    for leaf in leaves:
        spec = new.states.get(leaf)
        if spec is None:
            raise SwapRefused(f"the active state {leaf} is not in the new behaviour")
        if spec.kind != "leaf":
            raise SwapRefused(f"the active state {leaf} is a {spec.kind} state in the new one")
        if spec.action != old.states[leaf].action:
            raise SwapRefused(
                f"the active state {leaf} runs {old.states[leaf].action or 'no action server'} "
                f"now and {spec.action or 'none'} in the new behaviour"
            )
    active = set(leaves)
    for leaf in leaves:
        active.update(new.ancestors(leaf))
    tops = [s.name for s in new.top_level() if s.name in active]
    if len(tops) != 1:
        raise SwapRefused(f"the active states {', '.join(leaves)} are not under one top state")
    for name in active:
        spec = new.states[name]
        on = [c for c in spec.children if c in active]
        if spec.kind == "compound" and len(on) != 1:
            raise SwapRefused(f"{name} would have {len(on)} active children in the new behaviour")
        if spec.kind == "parallel" and len(on) != len(spec.children):
            idle = ", ".join(c for c in spec.children if c not in active)
            raise SwapRefused(
                f"the parallel state {name} gains regions with no active state: {idle}"
            )
    return [name for name in new.states if name in active]


def entry_configuration(new: Behaviour, state: str) -> list[str]:
    """Every state active after entering `state` in `new` by default (its initial leaves,
    their ancestors, and the initial leaves of every region of a parallel ancestor)."""
    if state not in new.states:
        raise SwapRefused(f"no state {state} in the new behaviour")
    active: set[str] = set()
    pending = [state]
    while pending:
        name = pending.pop()
        for leaf in new.initial_leaves(name):
            for member in (leaf, *new.ancestors(leaf)):
                if member in active:
                    continue
                active.add(member)
                if new.states[member].kind == "parallel":
                    pending.extend(c for c in new.states[member].children if c not in active)
    return [name for name in new.states if name in active]
