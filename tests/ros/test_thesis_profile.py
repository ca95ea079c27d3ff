"""`cyborg ros up --profile thesis`: cyborg's controller runs the original robot's graph
(thesis.yaml) with cyborg's modules serving the original's names, next to a module written
for the original controller (plain rospy, stock SimpleActionServer)."""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Any

import pytest

from cyborg.modules.questions import QUESTIONS
from cyborg.msgs.cyborg_controller import SystemState
from cyborg.msgs.std_msgs import String
from cyborg.node.api import MessageInfo

pytestmark = pytest.mark.ros

MODULES = (  # all but the motivator (its events would race the test's) and weather
    "emotion,base,navigation,idle,music,conversation,joke,selfie,simon_says,follower,"
    "text_to_speech,gatekeeper_speaker,controller"
)
WEATHER = "What do you think of the weather today?"


def cyborg(*args: str) -> list[str]:
    return [sys.executable, "-m", "cyborg.cli.main", *args]


@pytest.mark.timeout(240)
def test_the_thesis_profile_runs_the_original_graph_with_the_original_names(
    ros: Any, peers: Any, master: str
) -> None:
    import rosgraph

    from cyborg.behaviour.loader import load_behaviour
    from cyborg.launch.profiles import get_profile

    node = ros.node
    states: list[SystemState] = []
    spoken: list[str] = []
    requests: list[tuple[str, str]] = []

    def on_request(msg: String, info: MessageInfo) -> None:
        requests.append((msg.data, info.sender))

    subs = [
        node.subscribe(
            "/cyborg_controller/state_change", SystemState, lambda m, i: states.append(m)
        ),
        node.subscribe("/cyborg_text_to_speech/speak", String, lambda m, i: spoken.append(m.data)),
        node.subscribe("/cyborg_text_to_speech/text_to_speech", String, on_request),
    ]
    events = node.publisher("/cyborg_controller/register_event", String)
    hear = node.publisher("/text_from_speech", String)
    try:
        weather = peers.start(
            "thesis_module", "cyborg_weather", "/cyborg_conversation/weather", WEATHER
        )
        up = peers.command(cyborg("ros", "up", "--profile", "thesis", "--modules", MODULES))

        def now() -> str:
            return states[-1].to_system_state if states else ""

        assert ros.run_until(lambda: now() == "idle", 90.0), up.output()[-3000:]

        # every action server the original graph names is served
        behaviour = load_behaviour(get_profile("thesis").behaviour_path())
        actions = {f"/{spec.action}" for spec in behaviour.states.values() if spec.action}
        assert len(actions) == 11 and "/cyborg_navigation/planing" in actions
        probe = rosgraph.Master("/cyborg_test_probe", master_uri=master)

        def served() -> set[str]:
            topics = {t for t, _ in probe.getSystemState()[0]}
            return {a for a in actions if f"{a}/status" in topics}

        assert ros.run_until(lambda: served() == actions, 30.0), actions - served()

        def walk(event: str, state: str, back: str) -> SystemState:
            seen = len(states)
            events.publish(String(event))
            assert ros.run_until(
                lambda: any(s.to_system_state == state for s in states[seen:]), 15.0
            ), [(s.event, s.to_system_state) for s in states[seen:]]
            assert ros.run_until(lambda: now() == back, 30.0), weather.output()
            return states[-1]

        # speech starts a conversation with the original's event
        assert ros.run_until(lambda: hear.subscriber_count() > 0, 10.0)
        ros.run_for(0.5)
        hear.publish(String("Hello robot"))
        assert ros.run_until(lambda: now() == "conversation", 15.0)
        assert states[-1].event == "conversation_interest"

        # cyborg's joke module on the original's /cyborg_conversation/joke
        back = walk("joke_tell", "joke", "conversation")
        assert (back.from_system_state, back.event) == ("joke", "succeeded")
        assert ros.run_until(lambda: QUESTIONS["joke"] in spoken, 10.0), requests

        # a module written for the original, at the original's name, speaking as trollface
        back = walk("weather_tell", "weather", "conversation")
        assert (back.from_system_state, back.event) == ("weather", "succeeded")
        assert ros.run_until(lambda: WEATHER in spoken, 10.0), requests
        assert (WEATHER, "/cyborg_weather") in requests
    finally:
        for sub in subs:
            sub.close()
        events.close()
        hear.close()


def test_an_unknown_profile_is_one_line_naming_the_known_ones(tmp_path: Path) -> None:
    import subprocess

    run = subprocess.run(
        cyborg("ros", "up", "--profile", "thesys", "--master", "http://localhost:1"),
        capture_output=True, text=True, timeout=60, check=False,
        env={**os.environ, "CYBORG_HOME": str(tmp_path)},
    )  # fmt: skip
    assert run.returncode != 0
    assert run.stderr.strip() == (
        "cyborg: error: unknown profile 'thesys' (known: default, thesis)"
    ), run.stderr
