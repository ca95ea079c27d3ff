"""The scenarios' 'where is ...?' step, embedded, simulated time: a robot already at the
place asked for is asked for the next one (scenario B over ROS 1 failed in CI when a
wander ended at el6 and the robot rightly said "This is el6, right here.")."""

from __future__ import annotations

from pathlib import Path

from cyborg.launch.config import SystemConfig
from cyborg.launch.embedded import EmbeddedLauncher
from cyborg.scenarios.embedded_handle import EmbeddedHandle
from cyborg.scenarios.steps import RIGHT_HERE, ask_the_way, say_in


def test_a_robot_standing_at_the_place_is_asked_for_the_next_one(tmp_path: Path) -> None:
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0)) as launcher:
        handle = EmbeddedHandle(launcher)
        assert say_in(handle, "take me to el6", ("idle", "navigation_moving"), "navigation_command")
        assert handle.wait_said("this is el6", 300)
        assert handle.wait_state("idle", 30)
        handle.say("hello")
        assert handle.wait_state("conversation", 5)
        handle.run_for(3.0)
        since = len(handle.utterances)
        assert ask_the_way(handle, ("el6", "el5"))
        said = [u.text for u in handle.utterances[since:]]
        assert any(RIGHT_HERE in t and "el6" in t.lower() for t in said), said
        assert any("this is el5" in t.lower() for t in said), said  # led to el5
