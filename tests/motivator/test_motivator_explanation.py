"""Every decision's explanation carries the emotion and the local time it was made at."""

from __future__ import annotations

import json
from pathlib import Path

from cyborg.emotion.node import EmotionSystem
from cyborg.middleware.embedded.system import EmbeddedSystem
from cyborg.motivator.node import Motivator
from cyborg.motivator.store import MotivatorStore
from cyborg.msgs.std_msgs import String
from cyborg.names import DECISION
from cyborg.node.api import MessageInfo
from tests.motivator.test_motivator_node import FakeController


def test_a_decision_names_the_emotion_and_the_time(system: EmbeddedSystem, tmp_path: Path) -> None:
    with MotivatorStore(tmp_path / "m.db") as store:
        controller = FakeController(system)
        EmotionSystem(system.node("cyborg_emotion"))
        motivator = Motivator(system.node("cyborg_motivator"), store)
        watcher = system.node("watcher")
        seen: list[tuple[dict, str, str]] = []

        def on_decision(msg: String, info: MessageInfo) -> None:
            clock = watcher.datetime().isoformat(timespec="seconds")
            seen.append((json.loads(msg.data), clock, motivator.emotion))

        watcher.subscribe(DECISION, String, on_decision)
        controller.enter("idle")
        system.run_for(4.1)
    assert len(seen) == 2
    for decision, clock, emotion in seen:
        assert decision["time"] == clock
        assert decision["emotion"] == emotion and emotion
