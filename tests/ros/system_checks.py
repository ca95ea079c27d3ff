"""The whole system on ROS 1, as a user beside it: `system_checks.py greeter|waver`.

Runs beside `cyborg ros up --add FRAGMENT` (every module, motivator included) and the
example module, as its documentation says: the plain rospy greeter (greeted with its
README's `rostopic pub` line in idle) or the node-API waver (`--plugin`). Asks the robot
in idle, then in a conversation and while it wanders
(`tests.greeter_walk.take_over_everywhere`). One "KEY value" line per observation.
"""

from __future__ import annotations

import subprocess
import sys

from tests.greeter_walk import GREETER, WAVER, AddedModule, take_over_everywhere

README_GREETING = [
    "rostopic", "pub", "-1", "/text_from_speech", "std_msgs/String", "data: 'good morning'",
]  # fmt: skip
"""The example README's line, as a user types it."""


def walk(module: AddedModule) -> None:
    import rosgraph

    from cyborg import names
    from cyborg.middleware.ros1.node import RosProcess
    from cyborg.msgs.cyborg_controller import SystemState
    from cyborg.msgs.std_msgs import String
    from cyborg.names import SET_EMOTIONAL_STATE, SPEAK, TEXT_TO_SPEECH

    process = RosProcess("cyborg_user", sim_time=False)
    node = process.node
    master = rosgraph.Master("/cyborg_user")
    states: list[SystemState] = []
    said: list[tuple[str, str]] = []
    spoken: list[str] = []
    node.subscribe(names.STATE_CHANGE, SystemState, lambda m, i: states.append(m))
    node.subscribe(TEXT_TO_SPEECH, String, lambda m, i: said.append((m.data, i.sender)))
    node.subscribe(SPEAK, String, lambda m, i: spoken.append(m.data))
    text = node.publisher(names.TEXT_FROM_SPEECH, String)
    event = node.publisher(names.REGISTER_EVENT, String)
    emotion = node.publisher(SET_EMOTIONAL_STATE, String)

    def listening(topic: str) -> set[str]:
        subscribers = master.getSystemState()[1]
        return {n for name, nodes in subscribers if name == topic for n in nodes}

    wanted = {f"/{module.node}", "/cyborg_motivator", "/cyborg_conversation",
              "/cyborg_navigation", "/cyborg_gatekeeper_speaker", "/cyborg_emotion"}  # fmt: skip

    def up() -> set[str]:
        heard = listening(names.TEXT_FROM_SPEECH) | listening(names.STATE_CHANGE)
        return heard | listening(TEXT_TO_SPEECH) | listening(SET_EMOTIONAL_STATE)

    def ready() -> bool:
        return wanted <= up()

    if not process.run_until(ready, 120, poll=0.2):
        raise SystemExit(f"the system did not come up: no {sorted(wanted - up())}")
    process.run_until(lambda: f"/{module.node}" in listening(names.TEXT_FROM_SPEECH), 30)
    process.run_until(lambda: "/cyborg_controller" in listening(names.REGISTER_EVENT), 30)
    process.run_for(1.0)

    def ask_first() -> None:
        if module == GREETER:
            subprocess.run(README_GREETING, check=True, timeout=60, capture_output=True)
        else:
            text.publish(String(module.request))

    def wandering() -> bool:
        return bool(node.get_param("/cyborg_navigation/wandering", False))

    take_over_everywhere(
        process, states, said, spoken, ask_first, text, event, emotion, wandering, module
    )
    process.shutdown()


if __name__ == "__main__":
    walk({"greeter": GREETER, "waver": WAVER}[sys.argv[1]])
