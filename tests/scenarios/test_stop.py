"""Stop: "stop", "wait", "halt", "be quiet" in any state stops the robot (issue 14)."""

from __future__ import annotations

from pathlib import Path

import pytest

from cyborg.behaviour.loader import default_behaviour_path, load_behaviour
from cyborg.cli.demo_input import apply_line
from cyborg.launch.config import SystemConfig
from cyborg.launch.embedded import EmbeddedLauncher
from cyborg.modules.self_talk import GREETINGS
from cyborg.modules.stop import is_stop
from cyborg.scenarios.embedded_handle import EmbeddedHandle
from cyborg.scenarios.runner import run_scenario
from cyborg.tools.bridge import Bridge
from cyborg.tools.commands import SendEvent, parse_command


@pytest.mark.parametrize(
    "text",
    ["stop", "Stop!", "STOP.", "wait", "halt", "be quiet", "Be quiet, please.", "okay robot stop",
     "please stop", "can you stop asking questions?", "hold on a second", "no, stop!",
     "stop right there", "shut up", "wait a moment please"],
)  # fmt: skip
def test_stop_is_heard(text: str) -> None:
    assert is_stop(text)


@pytest.mark.parametrize(
    "text",
    ["don't stop", "do not wait", "where is the bus stop", "I can't wait to see the cafeteria",
     "wait for me at the entrance", "hello", "go to the cafeteria", "the music is quiet",
     "what do you think of the weather", "", "   "],
)  # fmt: skip
def test_other_sentences_are_not_a_stop(text: str) -> None:
    assert not is_stop(text)


def test_a_stop_mid_trip_stops_the_base_and_the_robot_listens() -> None:
    result = run_scenario("STOP", seed=0)
    assert [c.name for c in result.checks if not c.passed] == []
    assert result.passed


def _on_a_trip(handle: EmbeddedHandle, launcher: EmbeddedLauncher) -> None:
    assert handle.run_until(lambda: handle.state == "idle", timeout=10)
    handle.say("go to the cafeteria")
    assert handle.run_until(lambda: handle.state == "navigation_moving", timeout=10)
    handle.run_for(3.0)
    assert launcher.modules["base"].v > 0.3  # driving


def _standstill(launcher: EmbeddedLauncher, handle: EmbeddedHandle) -> bool:
    base = launcher.modules["base"]
    handle.run_for(2.0)
    pose = base.pose
    handle.run_for(3.0)
    return base.pose == pose and base.mode == "idle"


def test_be_quiet_cuts_the_robots_words_within_half_a_second(tmp_path: Path) -> None:
    # the greeting: the conversation may speak before and after, so only the stop cuts it
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0)) as launcher:
        handle = EmbeddedHandle(launcher)
        assert handle.run_until(lambda: handle.state == "idle", timeout=10)
        handle.say("hello")
        assert handle.run_until(lambda: any(u.text in GREETINGS for u in handle.utterances), 5)
        greeting = next(u.text for u in handle.utterances if u.text in GREETINGS)
        tts = launcher.modules["text_to_speech"]
        assert tts.current is not None and tts.cut_count == 0  # mid-sentence
        said = handle.now()
        handle.say("be quiet")
        assert handle.run_until(lambda: tts.cut_count > 0, timeout=0.5)
        assert handle.now() - said <= 0.5
        assert launcher.recorder.cut == [greeting]
        assert handle.wait_said("i have stopped", 2, since=len(handle.utterances) - 1)
        last = launcher.recorder.transitions[-1]
        assert (last.from_state, last.event, last.to_state) == (
            "conversation",
            "stop",
            "conversation",
        )


def test_the_base_stops_by_itself_when_the_controller_cannot_take_the_stop(
    tmp_path: Path,
) -> None:
    # a behaviour whose navigation states have no stop: the controller drops the event
    source = default_behaviour_path().parent
    for name in ("default.yaml", "navigation.yaml"):
        text = (source / name).read_text()
        if name == "navigation.yaml":
            text = text.replace("{<<: *always, aborted: idle}", "{aborted: idle}")
        (tmp_path / name).write_text(text)
    config = SystemConfig(home=tmp_path, seed=0, behaviour_path=tmp_path / "default.yaml")
    assert "stop" not in load_behaviour(config.behaviour_path).transitions_of("navigation_moving")
    with EmbeddedLauncher(config) as launcher:
        handle = EmbeddedHandle(launcher)
        _on_a_trip(handle, launcher)
        handle.say("halt")
        assert _standstill(launcher, handle)
        assert handle.state == "navigation_moving"  # not preempted, and not "stuck" either


def test_the_stop_command_of_the_operator_tools_stops_a_trip(tmp_path: Path) -> None:
    assert parse_command({"cmd": "stop"}) == SendEvent("stop")
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0)) as launcher:
        bridge = Bridge(launcher.system.node("cyborg_dashboard"), behaviour=config_behaviour())
        handle = EmbeddedHandle(launcher)
        _on_a_trip(handle, launcher)
        assert bridge.command({"cmd": "stop"}) == "sent event stop"
        assert handle.run_until(lambda: handle.state == "conversation", timeout=0.5)
        assert _standstill(launcher, handle)


def test_slash_stop_in_the_demo_stops_a_trip(tmp_path: Path) -> None:
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0)) as launcher:
        handle = EmbeddedHandle(launcher)
        _on_a_trip(handle, launcher)
        assert apply_line("/stop", launcher, ()).message == "sent event stop"
        assert handle.run_until(lambda: handle.state == "conversation", timeout=0.5)
        assert apply_line("/stop now", launcher, ()).message == "usage: /stop (no arguments)"


def config_behaviour() -> object:
    return load_behaviour(default_behaviour_path())
