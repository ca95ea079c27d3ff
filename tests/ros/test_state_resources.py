"""`/state_resources` over real ROS: one node's name as a string where one node holds a
resource (what the robot's original controller wrote), a list where several do; cyborg's
speaker gatekeeper lets speech through in both forms and blocks it in neither."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import pytest

from cyborg.msgs.cyborg_controller import SystemState
from cyborg.msgs.std_msgs import String

pytestmark = pytest.mark.ros

BEHAVIOUR = """\
version: 1
initial: solo
states:
  solo:
    resources: {speaker: cyborg_test}
    transitions: {to_shared: shared, to_other: other}
  shared:
    resources: {speaker: [cyborg_test, cyborg_someone]}
    transitions: {to_solo: solo}
  other:
    resources: {speaker: cyborg_other}
    transitions: {to_solo: solo}
"""


def cyborg(*args: str) -> list[str]:
    return [sys.executable, "-m", "cyborg.cli.main", *args]


def test_one_holder_is_a_string_several_a_list_and_the_gatekeeper_takes_both(
    ros: Any, peers: Any, tmp_path: Path
) -> None:
    import rospy

    behaviour = tmp_path / "resources.yaml"
    behaviour.write_text(BEHAVIOUR)
    node = ros.node
    states: list[str] = []
    spoken: list[str] = []
    subs = [
        node.subscribe(
            "/cyborg_controller/state_change",
            SystemState,
            lambda m, i: states.append(m.to_system_state),
        ),
        node.subscribe("/cyborg_text_to_speech/speak", String, lambda m, i: spoken.append(m.data)),
    ]
    events = node.publisher("/cyborg_controller/register_event", String)
    say = node.publisher("/cyborg_text_to_speech/text_to_speech", String)
    try:
        gate = peers.command(cyborg("ros", "node", "gatekeeper_speaker"))
        peers.command(cyborg("ros", "node", "controller", "--behaviour", str(behaviour)))
        assert ros.run_until(lambda: "solo" in states, 30.0)
        assert ros.run_until(lambda: events.subscriber_count() > 0, 10.0)
        assert ros.run_until(lambda: say.subscriber_count() > 0, 10.0), gate.output()

        def enter(event: str, state: str) -> None:
            seen = len(states)
            events.publish(String(event))
            assert ros.run_until(lambda: state in states[seen:], 10.0), states

        def speech_passes(text: str) -> bool:
            say.publish(String(text))
            return bool(ros.run_until(lambda: text in spoken, 3.0))

        # the string form, as the original controller wrote it
        assert rospy.get_param("/state_resources") == {"speaker": "cyborg_test"}
        ros.run_for(0.5)  # the gatekeeper's subscription to the latched state change
        assert speech_passes("one holder")

        enter("to_shared", "shared")
        assert rospy.get_param("/state_resources") == {"speaker": ["cyborg_test", "cyborg_someone"]}
        ros.run_for(0.3)
        assert speech_passes("two holders")

        enter("to_solo", "solo")
        enter("to_other", "other")
        assert rospy.get_param("/state_resources") == {"speaker": "cyborg_other"}
        ros.run_for(0.3)
        assert not speech_passes("not mine now")
    finally:
        for sub in subs:
            sub.close()
        events.close()
        say.close()
