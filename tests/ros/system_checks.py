"""The whole system on ROS 1, as a user beside it: `system_checks.py greeter`.

Runs beside `cyborg ros up --add examples/plain_rospy_module/greeter.yaml` (every module,
motivator included) and the plain rospy greeter, as the example's README says; greets the
robot with the README's `rostopic pub` line in idle, then in a conversation and while it
wanders (`tests.greeter_walk.take_over_everywhere`). One "KEY value" line per observation.
"""

from __future__ import annotations

import subprocess
import sys

from tests.greeter_walk import take_over_everywhere

README_GREETING = [
    "rostopic", "pub", "-1", "/text_from_speech", "std_msgs/String", "data: 'good morning'",
]  # fmt: skip
"""The example README's line, as a user types it."""


def greeter() -> None:
    import rosgraph

    from cyborg.controller import topics
    from cyborg.emotion.node import SET_STATE_TOPIC
    from cyborg.middleware.ros.node import RosProcess
    from cyborg.modules.speech import SAY_TOPIC, SPEAK_TOPIC
    from cyborg.msgs.cyborg_controller import SystemState
    from cyborg.msgs.std_msgs import String

    process = RosProcess("cyborg_user", sim_time=False)
    node = process.node
    master = rosgraph.Master("/cyborg_user")
    states: list[SystemState] = []
    said: list[tuple[str, str]] = []
    spoken: list[str] = []
    node.subscribe(topics.STATE_CHANGE, SystemState, lambda m, i: states.append(m))
    node.subscribe(SAY_TOPIC, String, lambda m, i: said.append((m.data, i.sender)))
    node.subscribe(SPEAK_TOPIC, String, lambda m, i: spoken.append(m.data))
    text = node.publisher(topics.TEXT_FROM_SPEECH, String)
    event = node.publisher(topics.REGISTER_EVENT, String)
    emotion = node.publisher(SET_STATE_TOPIC, String)

    def listening(topic: str) -> set[str]:
        subscribers = master.getSystemState()[1]
        return {n for name, nodes in subscribers if name == topic for n in nodes}

    wanted = {"/cyborg_greeter", "/cyborg_motivator", "/cyborg_conversation",
              "/cyborg_navigation", "/cyborg_gatekeeper_speaker", "/cyborg_emotion"}  # fmt: skip
    def up() -> set[str]:
        heard = listening(topics.TEXT_FROM_SPEECH) | listening(topics.STATE_CHANGE)
        return heard | listening(SAY_TOPIC) | listening(SET_STATE_TOPIC)

    def ready() -> bool:
        return wanted <= up()

    if not process.run_until(ready, 120, poll=0.2):
        raise SystemExit(f"the system did not come up: no {sorted(wanted - up())}")
    process.run_until(lambda: "/cyborg_greeter" in listening(topics.TEXT_FROM_SPEECH), 30)
    process.run_until(lambda: "/cyborg_controller" in listening(topics.REGISTER_EVENT), 30)
    process.run_for(1.0)

    def readme_greeting() -> None:
        subprocess.run(README_GREETING, check=True, timeout=60, capture_output=True)

    def wandering() -> bool:
        return bool(node.get_param("/cyborg_navigation/wandering", False))

    take_over_everywhere(
        process, states, said, spoken, readme_greeting, text, event, emotion, wandering
    )
    process.shutdown()


if __name__ == "__main__":
    {"greeter": greeter}[sys.argv[1]]()
