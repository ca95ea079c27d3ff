"""What the controller says about an event it drops: the log line and the drop report on
`/cyborg_controller/dropped_event` (the dashboard and the console show both)."""

from __future__ import annotations

import logging

import pytest

from cyborg import names
from cyborg.middleware.embedded import EmbeddedSystem
from cyborg.msgs.cyborg_controller import Transition
from tests.controller.scripted import Script
from tests.controller.test_controller import Rig
from tests.controller.test_controller_limits import controller_with


def _warnings(caplog: pytest.LogCaptureFixture) -> list[str]:
    return [r.getMessage() for r in caplog.records if r.levelno == logging.WARNING]


def _reports(system: EmbeddedSystem) -> list[Transition]:
    seen: list[Transition] = []
    system.node("listener").subscribe(names.DROPPED_EVENT, Transition, lambda m, i: seen.append(m))
    return seen


def _send_to_idle(
    system: EmbeddedSystem, caplog: pytest.LogCaptureFixture, level: int, *events: str
) -> tuple[Rig, list[Transition]]:
    """A controller in idle after a simulated second; `events` sent, half a second run."""
    caplog.set_level(level)
    reports = _reports(system)
    rig = Rig(system)
    rig.run(1.0)
    rig.send(*events)
    rig.run(0.5)
    return rig, reports


def test_a_malformed_event_is_logged_and_reported_cut_to_sixty_characters(
    system: EmbeddedSystem, caplog: pytest.LogCaptureFixture
) -> None:
    rig, reports = _send_to_idle(system, caplog, logging.WARNING, "Bad Name!", "y" * 1000)
    sent_at = rig.user.now() - 0.5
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
    rig, reports = _send_to_idle(system, caplog, logging.WARNING, "succeeded")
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


def test_an_event_the_state_has_no_transition_for_is_counted_by_name_and_reported(
    system: EmbeddedSystem, caplog: pytest.LogCaptureFixture
) -> None:
    # joke is conversation's, not idle's
    rig, reports = _send_to_idle(system, caplog, logging.INFO, "joke", "joke", "no_such_event")
    assert rig.state == ("idle",)
    assert rig.controller.stats.dropped_invalid == 3
    assert rig.controller.stats.dropped_by_reason == {"invalid:joke": 2, "invalid:no_such_event": 1}
    assert [(r.event, r.sender, r.note) for r in reports] == [
        ("joke", "/user", "joke is not valid in idle"),
        ("joke", "/user", "joke is not valid in idle"),
        ("no_such_event", "/user",
         "no_such_event is not valid in idle: no state of the behaviour has it"),
    ]  # fmt: skip
    infos = [r.getMessage() for r in caplog.records if r.levelno == logging.INFO]
    assert "dropped event 'joke' from /user: not valid in idle" in infos
    assert "dropped event 'no_such_event' from /user: not valid in idle" in infos


def test_a_module_outcome_with_no_transition_is_counted_but_not_reported(
    system: EmbeddedSystem, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.INFO)
    reports = _reports(system)
    rig = Rig(system, conversation=Script("succeed", after=1.0))  # conversation has no
    rig.run(0.5)  # "succeeded" transition: the module is done, the state stays
    rig.send("talk")
    rig.run(2.0)
    assert rig.state == ("conversation",)
    assert rig.controller.stats.dropped_by_reason == {"invalid:succeeded": 1}
    assert reports == []  # nobody sent it: there is no one to tell
    infos = [r.getMessage() for r in caplog.records if r.levelno == logging.INFO]
    assert "dropped event 'succeeded' from /cyborg_controller: not valid in conversation" in infos
    rig.send("bye")  # leaving the state: its finished module is not cancelled again
    rig.run(1.0)
    assert rig.state == ("idle",)
    assert rig.modules["conversation"].cancelled == 0
    assert [r for r in caplog.records if r.levelno >= logging.ERROR] == []


def test_an_event_posted_in_process_is_a_transition_from_its_sender(
    system: EmbeddedSystem,
) -> None:
    rig = Rig(system)
    rig.run(0.5)
    rig.controller.post("music_play", sender="/console")
    rig.controller.post("talk")  # no sender: the controller's own name
    rig.run(0.5)
    assert [(t.event, t.sender) for t in rig.transitions[1:]] == [
        ("music_play", "/console"),
        ("talk", "/cyborg_controller"),
    ]
    assert all(0.0 <= t.queued_for < 0.05 for t in rig.transitions)
