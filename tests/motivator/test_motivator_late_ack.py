"""The motivator rewards an event only when the controller takes it within REWARD_WAIT:
a fake controller that acknowledges after a chosen delay, before and after the deadline."""

from __future__ import annotations

import pytest

from cyborg.emotion.node import EmotionSystem
from cyborg.middleware.embedded.system import EmbeddedSystem
from cyborg.motivator.node import REWARD_WAIT, Motivator
from cyborg.motivator.store import MotivatorStore
from cyborg.msgs.cyborg_controller import SystemState
from cyborg.msgs.std_msgs import String
from cyborg.node.api import MessageInfo
from tests.motivator.test_motivator_node import FakeController

PERIOD = 60.0
"""One decision in the window the test looks at (the first comes after one period)."""


class SlowController(FakeController):
    """Acknowledges each event `delay` seconds after it arrived."""

    def __init__(self, system: EmbeddedSystem, delay: float) -> None:
        super().__init__(system, takes_events=False)
        self.delay = delay
        self.acknowledged_at: list[float] = []

    def _on_event(self, msg: String, info: MessageInfo) -> None:
        super()._on_event(msg, info)
        self.node.call_later(self.delay, lambda: self._acknowledge(msg.data))

    def _acknowledge(self, event: str) -> None:
        self.acknowledged_at.append(self.node.now())
        self.state_pub.publish(SystemState(event, self.state, self.state))


def run(system: EmbeddedSystem, store: MotivatorStore, delay: float) -> SlowController:
    controller = SlowController(system, delay)
    EmotionSystem(system.node("cyborg_emotion"))
    Motivator(system.node("cyborg_motivator"), store, period=PERIOD)
    controller.enter("idle")
    system.run_for(PERIOD + REWARD_WAIT + 5.0)  # before the second decision
    assert controller.events == ["navigation_emotional"]
    assert len(controller.acknowledged_at) == 1
    return controller


def test_an_acknowledgement_within_the_wait_earns_the_reward(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller = run(system, store, REWARD_WAIT - 0.5)
    assert [f.delta_arousal for f in controller.feedback] == [pytest.approx(0.05)]


def test_an_acknowledgement_at_the_deadline_still_counts(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller = run(system, store, REWARD_WAIT)
    assert len(controller.feedback) == 1


def test_an_acknowledgement_after_the_deadline_earns_nothing(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller = run(system, store, REWARD_WAIT + 0.5)
    assert controller.feedback == []
