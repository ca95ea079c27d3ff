"""What a user does in a scenario, robust to the motivator acting in between.

A real user repeats themselves when the robot was busy; these helpers do the
same (a bounded number of times), so a script states *what* happens, not the
exact second the motivator leaves a gap.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import partial

from cyborg.scenarios.handle import ScenarioHandle


def say_in(
    handle: ScenarioHandle,
    text: str,
    states: tuple[str, ...],
    then_event: str,
    *,
    tries: int = 5,
    wait: float = 300.0,
    react: float = 3.0,
) -> bool:
    """Wait for one of `states`, say `text`, expect a transition on `then_event`; retry."""
    for _ in range(tries):
        if not handle.run_until(lambda: handle.state in states, wait):
            return False
        if handle.state not in states:
            continue
        seen = len(handle.transitions)
        handle.say(text)
        if handle.run_until(transition_after(handle, seen, event=then_event), react):
            return True
    return False


def transition_after(
    handle: ScenarioHandle, seen: int, *, event: str | None = None, from_state: str | None = None
) -> Callable[[], bool]:
    """A predicate: a transition (on `event`, out of `from_state`) after the first `seen`."""

    def happened() -> bool:
        return any(
            (event is None or t.event == event)
            and (from_state is None or t.from_state == from_state)
            for t in handle.transitions[seen:]
        )

    return happened


def wait_for(
    handle: ScenarioHandle,
    event: str,
    to_state: str | None,
    timeout: float,
    since: int | None = None,
    from_state: str | None = None,
) -> bool:
    return handle.wait_transition(event, to_state, timeout, since, from_state)


def follow_the_way(handle: ScenarioHandle, timeout: float = 400.0) -> bool:
    """After the way and 'shall I show you the way?': say yes, wait for the arrival, idle."""
    since = len(handle.utterances)
    if not handle.wait_said("show you", 15, since=max(0, since - 3)):
        return False
    handle.run_for(4.0)  # let the robot finish its question
    handle.say("yes")
    if not handle.wait_said("at once", 10, since=since):
        return False
    if not handle.wait_said("this is", timeout, since=since):
        return False
    return handle.wait_state("idle", 30)


RIGHT_HERE = "right here"
"""What the robot's answer says when it stands at the place asked for ('This is el6,
right here.'): it offers no way there."""


def ask_the_way(handle: ScenarioHandle, places: Sequence[str], timeout: float = 400.0) -> bool:
    """'Where is PLACE?' in a conversation, then the way shown (`follow_the_way`). A robot
    standing at the place (a wander of its own can end there) says it is right here and
    offers no way: the visitor then asks for the next of `places`, as one would."""
    for place in places:
        since = len(handle.utterances)
        if not say_in(handle, f"Where is {place}?", ("conversation",), "navigation_information"):
            return False
        handle.run_until(partial(_told, handle, since, ("show you", RIGHT_HERE)), 15)
        if not _told(handle, since, (RIGHT_HERE,)):
            return follow_the_way(handle, timeout)
    return False


def _told(handle: ScenarioHandle, since: int, fragments: Sequence[str]) -> bool:
    return any(f in u.text.lower() for u in handle.utterances[since:] for f in fragments)
