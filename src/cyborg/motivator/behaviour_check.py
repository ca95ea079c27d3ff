"""Can a behaviour act on a motivational event? Shared by the motivator node and the CLI."""

from __future__ import annotations

from cyborg.behaviour.model import OUTCOME_EVENTS, Behaviour


def transition_problem(state: str, event: str, behaviour: Behaviour) -> str | None:
    """Why `behaviour` cannot act on `event` in `state`, or None when it can.

    Outcomes never work: the controller drops them from anyone but itself."""
    where = f"{state}/{event}"
    if event in OUTCOME_EVENTS:
        return f"{where}: {event!r} is an outcome, raised only by the controller"
    if state not in behaviour.states:
        return f"{where}: state {state!r} is not in the behaviour"
    if event not in behaviour.transitions_of(state):
        return f"{where}: {event!r} is not a transition of {state!r}"
    return None
