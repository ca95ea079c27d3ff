"""A user may interrupt the robot while it wanders, but not while it shows the way."""

from __future__ import annotations

from pathlib import Path

from cyborg.launch.config import SystemConfig
from cyborg.launch.embedded import EmbeddedLauncher
from cyborg.scenarios.embedded_handle import EmbeddedHandle


def _wandering(handle: EmbeddedHandle, launcher: EmbeddedLauncher) -> bool:
    return handle.state == "navigation_moving" and launcher.system.params.get(
        "/cyborg_navigation/wandering", False
    )


def test_hello_while_wandering_starts_a_conversation(tmp_path: Path) -> None:
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0)) as launcher:
        handle = EmbeddedHandle(launcher)
        assert handle.run_until(lambda: _wandering(handle, launcher), timeout=60)
        handle.say("Hello")
        assert handle.run_until(lambda: handle.state == "conversation", timeout=5)
        last = launcher.recorder.transitions[-1]
        assert (last.from_state, last.event) == ("navigation_moving", "conversation_detected")
        assert launcher.modules["base"].mode != "wander"  # the base was stopped


def test_where_is_while_wandering_leads_to_the_question(tmp_path: Path) -> None:
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0)) as launcher:
        handle = EmbeddedHandle(launcher)
        assert handle.run_until(lambda: _wandering(handle, launcher), timeout=60)
        handle.say("where is the cafeteria?")
        assert handle.run_until(lambda: handle.state == "navigation_talking", timeout=10)
        path = [(t.from_state, t.event, t.to_state) for t in launcher.recorder.transitions[-2:]]
        assert path == [
            ("navigation_moving", "conversation_detected", "conversation"),
            ("conversation", "navigation_information", "navigation_talking"),
        ]


def test_go_to_while_wandering_goes_there(tmp_path: Path) -> None:
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0)) as launcher:
        handle = EmbeddedHandle(launcher)
        assert handle.run_until(lambda: _wandering(handle, launcher), timeout=60)
        seen = len(launcher.recorder.transitions)
        handle.say("go to el5")
        assert handle.run_until(
            lambda: any(
                t.event == "navigation_command" for t in launcher.recorder.transitions[seen:]
            ),
            timeout=5,
        )
        first = launcher.recorder.transitions[seen]
        assert (first.from_state, first.event) == ("navigation_moving", "navigation_command")
        assert handle.run_until(
            lambda: (
                handle.state == "navigation_moving"
                and not launcher.system.params.get("/cyborg_navigation/wandering", False)
            ),
            timeout=10,
        )
        handle.say("hello")  # on the way somewhere the robot is not interrupted
        handle.run_for(2)
        assert handle.state == "navigation_moving"
