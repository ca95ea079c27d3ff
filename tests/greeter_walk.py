"""The greeter round trip the ROS 1 and ROS 2 end-to-end checks walk through, as a user.

The checks run as their own processes and report `KEY value` lines the tests read:
`enter_greeter` greets the robot until the controller enters greeter (ENTERED),
`leave_greeter` asks greeter_stop and waits for the controller to leave (LEFT).
"""

from __future__ import annotations

import time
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
