"""What the controller says about an event it drops: the log line and the drop report on
`/cyborg_controller/dropped_event` (the dashboard and the console show both)."""

from __future__ import annotations

import logging

import pytest

from cyborg.controller import topics
from cyborg.middleware.embedded import EmbeddedSystem
from cyborg.msgs.cyborg_controller import Transition
from tests.controller.test_controller import Rig
from tests.controller.test_controller_limits import controller_with


def _warnings(caplog: pytest.LogCaptureFixture) -> list[str]:
    return [r.getMessage() for r in caplog.records if r.levelno == logging.WARNING]


def _reports(system: EmbeddedSystem) -> list[Transition]:
    seen: list[Transition] = []
    system.node("listener").subscribe(topics.DROPPED_EVENT, Transition, lambda m, i: seen.append(m))
    return seen


def test_a_malformed_event_is_logged_and_reported_cut_to_sixty_characters(
    system: EmbeddedSystem, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.WARNING)
    reports = _reports(system)
    rig = Rig(system)
    rig.run(1.0)
    sent_at = rig.user.now()
    rig.send("Bad Name!", "y" * 1000)
    rig.run(0.5)
    assert _warnings(caplog) == [
        "dropped malformed event 'Bad Name!' (9 chars) from /user",
        f"dropped malformed event {repr('y' * 1000)[:60]} (1000 chars) from /user",
    ]
    assert [(r.event, r.sender, r.from_states, r.to_states, r.note) for r in reports] == [
        ("Bad Name!", "/user", ("idle",), (), "'Bad Name!' is not an event name"),
        ("y" * 60, "/user", ("idle",), (), f"{'y' * 60!r} is not an event name"),
    ]
    assert all(r.stamp == pytest.approx(sent_at, abs=0.05) for r in reports)
    assert rig.controller.stats.dropped_malformed == 2


def test_an_outcome_sent_as_an_event_is_logged_and_reported(
    system: EmbeddedSystem, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.WARNING)
    reports = _reports(system)
    rig = Rig(system)
    rig.run(0.5)
    rig.send("succeeded")
    rig.run(0.5)
    assert _warnings(caplog) == [
        "dropped event 'succeeded' from /user: outcomes are raised by the controller only"
    ]
    assert [(r.event, r.sender, r.from_states, r.note) for r in reports] == [
        ("succeeded", "/user", ("idle",), "succeeded is raised by the controller only")
    ]
    assert rig.controller.stats.dropped_malformed == 1
    assert rig.state == ("idle",)


def test_an_event_that_finds_the_queue_full_is_logged_and_reported(
    system: EmbeddedSystem, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.WARNING)
    reports = _reports(system)
    controller = controller_with(system, 1)
    controller.post("music_play", sender="/first")
    controller.post("talk", sender="/second")
    system.run_for(0.1)  # the report is a message: delivered once the loop turns
    assert _warnings(caplog) == ["event queue full: dropped 'talk'"]
    assert [(r.event, r.sender, r.to_states, r.note) for r in reports] == [
        ("talk", "/second", (), "the controller's event queue is full")
    ]
    assert controller.stats.max_queue == 1
