"""The walks the ROS 1 and ROS 2 end-to-end checks take through an added module, as a user.

`take_over_everywhere` asks an example module (the greeter, the waver) for its state with
the whole system running: from idle, from the conversation and from wandering.

The checks run as their own processes and report `KEY value` lines the tests read:
`enter_greeter` greets the robot until the controller enters greeter (ENTERED),
`leave_greeter` asks greeter_stop and waits for the controller to leave (LEFT).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any


def say(key: str, value: object) -> None:
    print(key, value, flush=True)


def enter_greeter(process: Any, states: list[Any], text: Any) -> None:
    """Publish "Good morning, robot" (String on `text`) until the state is greeter."""
    from cyborg.msgs.std_msgs import String

    in_greeter = lambda: bool(states) and states[-1].to_system_state == "greeter"  # noqa: E731
    deadline = time.monotonic() + 60
    while not in_greeter() and time.monotonic() < deadline:
        text.publish(String("Good morning, robot"))
        process.run_until(in_greeter, 2.0, poll=0.05)
    entered = next((s for s in states if s.to_system_state == "greeter"), None)
    say("ENTERED", f"{entered.event} {entered.from_system_state}" if entered else "no")


def leave_greeter(process: Any, states: list[Any], event: Any) -> None:
    """Register greeter_stop (on `event`, once the controller listens) and wait to leave."""
    from cyborg.msgs.std_msgs import String

    process.run_until(lambda: event.subscriber_count() > 0, 10, poll=0.05)
    event.publish(String("greeter_stop"))
    left = lambda: any(s.from_system_state == "greeter" for s in states)  # noqa: E731
    process.run_until(left, 20, poll=0.05)
    leaving = next((s for s in states if s.from_system_state == "greeter"), None)
    say("LEFT", f"{leaving.event} {leaving.to_system_state}" if leaving else "no")


@dataclass(frozen=True)
class AddedModule:
    """An example module added with `--add`: its state, its node, what a user says to it."""

    state: str
    node: str
    request: str


GREETER = AddedModule("greeter", "cyborg_greeter", "Good morning")
WAVER = AddedModule("waving", "cyborg_waver", "Can you wave?")


def _wait(process: Any, predicate: Any, timeout: float) -> bool:
    return bool(process.run_until(predicate, timeout, poll=0.05))


FREE_TO_TALK = ("idle", "music", "conversation", "navigation_moving")
"""The default behaviour's group the examples' fragments extend (navigation_moving: wandering)."""


def _enter_from(
    process: Any,
    states: list[Any],
    said: list[tuple[str, str]],
    spoken: list[str],
    ask: Any,
    key: str,
    module: AddedModule,
) -> str:
    """Ask once; report from where the module's state was entered (KEY) and whether the
    module's own line passed the speaker gatekeeper (KEY_SPOKEN); wait until it is left.
    Returns the state it was entered from ('' if it was not)."""
    seen, heard = len(states), len(said)
    ask()
    into = lambda s: s.to_system_state == module.state  # noqa: E731
    _wait(process, lambda: any(into(s) for s in states[seen:]), 20)
    first = next((s for s in states[seen:] if into(s)), None)
    say(key, f"{first.event} {first.from_system_state}" if first else "no")
    if first is None:  # what the robot did instead, for the reader of a failure
        moves = [f"{s.event}:{s.from_system_state}->{s.to_system_state}" for s in states[seen:]]
        say(f"{key}_INSTEAD", ",".join(moves) or "nothing")
        say(f"{key}_SPOKEN", False)
        say(f"{key}_LEFT", "no")
        return ""
    own = lambda: [t for t, sender in said[heard:] if sender.strip("/") == module.node]  # noqa: E731
    _wait(process, lambda: any(t in spoken for t in own()), 20)
    say(f"{key}_SPOKEN", any(t in spoken for t in own()))
    out_of = lambda s: s.from_system_state == module.state  # noqa: E731
    _wait(process, lambda: any(out_of(s) for s in states[seen:]), 30)
    leaving = next((s for s in states[seen:] if out_of(s)), None)
    say(f"{key}_LEFT", f"{leaving.event} {leaving.to_system_state}" if leaving else "no")
    return str(first.from_system_state) if first else ""


def take_over_everywhere(
    process: Any,
    states: list[Any],
    said: list[tuple[str, str]],
    spoken: list[str],
    ask_first: Any,
    text: Any,
    event: Any,
    emotion: Any,
    wandering: Any,
    module: AddedModule = GREETER,
) -> None:
    """With the whole system running, ask for the module's state: with `ask_first` (the
    README's command) wherever the robot is free to talk (FROM_README; said again, up to
    three times, when the robot had moved on to a state that drops it, such as a trip the
    motivator starts in the second the command takes to start), then in the
    conversation the module leads to (FROM_CONVERSATION), then in idle (FROM_IDLE: the
    conversation ended by a goodbye; asked at once, since the motivator leaves idle within
    seconds; retried as a person would when the robot moved on first), then while it
    wanders (FROM_WANDERING: an operator makes it bored and sends `navigation_emotional`
    in idle). Each key with _SPOKEN and _LEFT."""
    from cyborg.msgs.std_msgs import String

    state = lambda: states[-1].to_system_state if states else ""  # noqa: E731

    def free() -> bool:
        return state() in FREE_TO_TALK[:3] or (state() == "navigation_moving" and wandering())

    say("FIRST", state() if _wait(process, lambda: bool(states), 60) else "nothing")
    for attempt in range(1, 4):  # as a user does when the robot had just moved on to a trip
        _wait(process, free, 60)
        say("FROM_README_ATTEMPTS", attempt)
        if _enter_from(process, states, said, spoken, ask_first, "FROM_README", module):
            break
    _wait(process, lambda: state() == "conversation", 20)
    process.run_for(1.0)
    ask = lambda: text.publish(String(module.request))  # noqa: E731
    _enter_from(process, states, said, spoken, ask, "FROM_CONVERSATION", module)
    for _ in range(4):
        _wait(process, lambda: state() == "conversation", 20)
        text.publish(String("Goodbye"))  # the conversation ends: idle
        if _wait(process, lambda: state() == "idle", 15):
            if _enter_from(process, states, said, spoken, ask, "FROM_IDLE", module) == "idle":
                break
        elif state() == "navigation_moving":
            event.publish(String("stop"))  # back to the conversation
    deadline = time.monotonic() + 120
    while not (state() == "navigation_moving" and wandering()):
        if time.monotonic() > deadline:
            say("FROM_WANDERING", f"never wandered ({state()})")
            return
        if state() == "conversation":
            text.publish(String("Goodbye"))
        elif state() == "idle":
            emotion.publish(String("bored"))
            process.run_for(0.5)
            event.publish(String("navigation_emotional"))  # a bored robot wanders
        _wait(process, lambda: state() == "navigation_moving" and wandering(), 8)
    process.run_for(1.0)
    _enter_from(process, states, said, spoken, ask, "FROM_WANDERING", module)
