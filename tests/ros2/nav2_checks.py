"""The controller's part against the navigation module driving Nav2 (`nav2_checks.py MODE`,
MODE `trip`, `abort` or `absent`), run as a ROS 2 node beside `cyborg ros2 node navigation
--base nav2` and, but for `absent`, `nav2_standin.py`.

It plays the controller as the default behaviour does for "take me to the cafeteria":
state changes on `/cyborg_controller/state_change`, the planning goal, then the moving
goal; on an abort the talking goal with event `aborted`. Prints "KEY value" lines.
"""

from __future__ import annotations

import sys
import time
from typing import Any

from tests.greeter_walk import say

SPEECH = "/cyborg_text_to_speech/text_to_speech"
EVENTS = "/cyborg_controller/register_event"
STATES = "/cyborg_controller/state_change"
TEXT = "/text_from_speech"


def main(mode: str) -> None:
    from cyborg.middleware.ros2.node import Ros2Process
    from cyborg.msgs.cyborg_controller import StateMachineAction, StateMachineGoal, SystemState
    from cyborg.msgs.std_msgs import String

    process = Ros2Process("nav2_check")
    node = process.node
    spoken: list[str] = []
    events: list[str] = []
    goals: list[str] = []
    node.subscribe(SPEECH, String, lambda m, i: spoken.append(m.data))
    node.subscribe(EVENTS, String, lambda m, i: events.append(m.data))
    node.subscribe("/nav2_standin/goal", String, lambda m, i: goals.append(m.data))
    states = node.publisher(STATES, SystemState, latch=True)
    text = node.publisher(TEXT, String)
    finish = node.publisher("/nav2_standin/finish", String)
    clients = {
        name: node.action_client(f"/cyborg_navigation/{name}", StateMachineAction)
        for name in ("planning", "moving", "talking")
    }
    for name, client in clients.items():
        if not process.run(client.wait_for_server(60)):
            raise SystemExit(f"no /cyborg_navigation/{name} server")
    process.run_until(lambda: text.subscriber_count() > 0, 20, poll=0.05)

    def state(event: str, old: str, new: str) -> None:
        states.publish(SystemState(event, old, new))

    def hear(words: str, wanted: Any, timeout: float = 20.0) -> bool:
        """Say `words` to the robot until `wanted()` (repeated: a first one may be lost)."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            text.publish(String(words))
            if process.run_until(wanted, 2.0, poll=0.05):
                return True
        return False

    def said(fragment: str) -> bool:
        return any(fragment in line for line in spoken)

    def plan(place: str) -> Any:
        """A command heard in idle, then the planning state the controller enters for it."""
        state("", "", "idle")
        events.clear()
        hear(f"take me to the {place}", lambda: "navigation_command" in events)
        return clients["planning"].send_goal(
            StateMachineGoal("idle", "navigation_command", "navigation_planning", "EXECUTE")
        )

    if mode != "absent":
        # the elevator stands in an occupied block of Nav2's map: planning refuses it
        refused = plan("elevator")
        process.run(refused.wait_done(20))
        say("REFUSED", f"{refused.status.name} {getattr(refused.result, 'message', '')}")
        process.run_until(lambda: said("cannot get there"), 10, poll=0.05)
        say("UNREACHABLE", next((s for s in spoken if "cannot get there" in s), ""))
    planning = plan("cafeteria")
    say("COMMAND", "navigation_command" in events)
    process.run_until(lambda: "navigation_start_moving" in events, 20, poll=0.05)
    say("PLANNED", "navigation_start_moving" in events)
    planning.cancel()
    process.run(planning.wait_done(10))
    state("navigation_start_moving", "navigation_planning", "navigation_moving")
    moving = clients["moving"].send_goal(
        StateMachineGoal(
            "navigation_planning", "navigation_start_moving", "navigation_moving", "EXECUTE"
        )
    )
    if mode != "absent":
        process.run_until(lambda: bool(goals), 30, poll=0.05)
        say("NAV2_GOAL", goals[0] if goals else "")
        # "how long" on the way is told from Nav2's feedback (42 m, 125 s left)
        hear("how long will it take", lambda: said("We will be there in"))
        say("HOW_LONG", next((s for s in spoken if "We will be there in" in s), ""))
        finish.publish(String("abort" if mode == "abort" else "succeed"))
    process.run(moving.wait_done(60))
    say("MOVING", f"{moving.status.name} {getattr(moving.result, 'message', '')}")
    if moving.status.name == "ABORTED":
        state("aborted", "navigation_moving", "navigation_talking")
        talking = clients["talking"].send_goal(
            StateMachineGoal("navigation_moving", "aborted", "navigation_talking", "EXECUTE")
        )
        process.run(talking.wait_done(20))
        say("TALKING", getattr(talking.result, "message", ""))
    process.shutdown()


if __name__ == "__main__":
    main(sys.argv[1])
