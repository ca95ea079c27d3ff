"""The motivator node's rules at their edges (quiet, answer time, leaving a user alone
after a goodbye), the lines it logs for a user to read, and what it records."""

from __future__ import annotations

import logging
from pathlib import Path

import pytest

from cyborg.behaviour.model import Behaviour, StateSpec
from cyborg.middleware.embedded.system import EmbeddedSystem
from cyborg.motivator.node import Motivator
from cyborg.motivator.store import MotivatorStore
from cyborg.msgs.cyborg_controller import EmotionalState, SystemState
from cyborg.msgs.std_msgs import String
from tests.faults.locker import DatabaseLocker
from tests.motivator.test_motivator_node import QUESTIONS, FakeController, start


def messages(caplog: pytest.LogCaptureFixture, start: str) -> list[str]:
    return [r.getMessage() for r in caplog.records if r.getMessage().startswith(start)]


def no_errors(caplog: pytest.LogCaptureFixture) -> bool:
    return not [r for r in caplog.records if r.levelno >= logging.ERROR]


# -- what it logs ------------------------------------------------------------------


def test_each_decision_is_logged_with_its_state_choice_and_reason(
    system: EmbeddedSystem, store: MotivatorStore, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.INFO)
    controller, _, _ = start(system, store)
    controller.enter("idle")
    system.run_for(2.1)
    controller.enter("navigation_moving")
    system.run_for(2.0)
    chose, nothing = controller.decisions[-2:]
    assert messages(caplog, "motivator in") == [
        f"motivator in idle chose navigation_emotional: {chose['reason']}",
        f"motivator in navigation_moving chose nothing: {nothing['reason']}",
    ]
    assert no_errors(caplog)


def test_an_event_the_behaviour_cannot_take_is_logged_with_the_problem(
    system: EmbeddedSystem, store: MotivatorStore, caplog: pytest.LogCaptureFixture
) -> None:
    behaviour = Behaviour(
        initial="idle",
        states={
            "idle": StateSpec("idle", "leaf", "cyborg_idle/idle", {"navigation_emotional": "idle"})
        },
    )
    _, _, motivator = start(system, store, behaviour=behaviour)
    logged = messages(caplog, "motivational event left out: ")
    assert logged == [f"motivational event left out: {p}" for p in motivator.check_behaviour()]
    problem = "idle/music_play: 'music_play' is not a transition of 'idle'"
    assert f"motivational event left out: {problem}" in logged


def test_without_a_behaviour_there_are_no_problems(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    _, _, motivator = start(system, store)
    assert motivator.check_behaviour() == []


def test_a_change_on_disk_is_logged_once_and_its_own_writes_never(
    system: EmbeddedSystem, store: MotivatorStore, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.INFO)
    controller, _, _ = start(system, store, period=1.0)
    controller.enter("idle")
    system.run_for(5.05)  # five decisions, each writing saturations
    assert messages(caplog, "motivational events changed") == []
    with MotivatorStore(store.path) as other:
        other.add_event("idle", "dance", 0.3, 0.3, 0.3)
    system.run_for(3.0)
    assert messages(caplog, "motivational events changed") == [
        "motivational events changed on disk: reloading"
    ]
    assert controller.events[-1] == "dance"


def test_a_locked_database_is_reported_rate_limited(
    system: EmbeddedSystem, tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.WARNING)
    with MotivatorStore(tmp_path / "m.db", timeout=0.001) as store:
        controller, _, _ = start(system, store, period=1.0)
        controller.enter("idle")
        with DatabaseLocker(store.path):
            system.run_for(200.5)
    checks = messages(caplog, "cannot check the motivator database: ")
    assert len(checks) == 5  # the first three, then every hundredth
    assert all("locked" in m for m in checks)
    assert [m.endswith("so far)") for m in checks] == [False, False, False, True, True]
    assert checks[3].endswith(" (100 so far)") and checks[4].endswith(" (200 so far)")
    kept = messages(caplog, "saturations and decision kept in memory only for now: ")
    assert kept and all("locked" in m for m in kept)
    assert len(controller.decisions) == 200  # it went on deciding


def test_writes_that_cannot_be_saved_at_the_end_are_reported(
    system: EmbeddedSystem, tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.WARNING)
    with MotivatorStore(tmp_path / "m.db", timeout=0.001) as store:
        controller, _, motivator = start(system, store, period=1.0)
        controller.enter("idle")
        system.run_for(60.5)  # a fast simulation: writes are held for the next commit
        assert motivator._writes.held > 0
        with DatabaseLocker(store.path):
            motivator.flush()
    [line] = messages(caplog, "motivator: last decisions not recorded: ")
    assert "locked" in line


def test_a_rogue_emotional_state_is_logged_with_its_sender_and_values(
    system: EmbeddedSystem, store: MotivatorStore, caplog: pytest.LogCaptureFixture
) -> None:
    start(system, store)
    rogue = system.node("rogue").publisher("/cyborg_controller/emotional_state", EmotionalState)
    rogue.publish(EmotionalState("a", "b", float("nan"), 0.0, 1.0))
    system.run_for(0.1)
    assert messages(caplog, "emotional state from") == [
        "emotional state from /rogue ignored: PAD (nan, 0.0, 1.0)"
    ]


def test_a_lapsed_reward_is_logged_and_the_next_one_is_given(
    system: EmbeddedSystem, store: MotivatorStore, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.INFO)
    controller, _, _ = start(system, store, period=30.0, takes_events=False)
    controller.enter("idle")
    system.run_for(30.5)
    [chosen] = controller.events
    system.run_for(11.0)  # past the ten seconds the controller had
    controller.enter("idle")  # a state change that is not the event
    system.run_for(0.1)
    assert messages(caplog, f"{chosen} was not") == [
        f"{chosen} was not taken by the controller: no reward"
    ]
    controller.takes_events = True
    system.run_for(30.0)
    assert len(controller.events) == 2 and len(controller.feedback) == 1
    assert no_errors(caplog)


def test_state_changes_before_and_after_rewards_never_fail(
    system: EmbeddedSystem, store: MotivatorStore, caplog: pytest.LogCaptureFixture
) -> None:
    controller, _, motivator = start(system, store, period=1.0)
    controller.enter("idle")  # before any decision
    system.run_for(0.5)
    assert motivator.state == "idle"
    system.run_for(5.0)  # rewards given, then more state changes
    controller.enter("conversation")
    system.run_for(1.0)
    assert len(controller.feedback) >= 5 and motivator.state == "conversation"
    assert no_errors(caplog)


# -- before it hears anything ------------------------------------------------------


def test_before_any_emotional_state_it_decides_from_a_neutral_mood(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller = FakeController(system)
    Motivator(system.node("cyborg_motivator"), store)  # no emotion system running
    controller.enter("idle")
    system.run_for(2.1)
    decision = controller.decisions[-1]
    assert (decision["emotion"], decision["pad"]) == ("neutral", [0.0, 0.0, 0.0])


def test_it_keeps_fifty_decisions_in_memory_by_default(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller, _, motivator = start(system, store, period=1.0)
    controller.enter("idle")  # the controller takes every event: a choice each second
    system.run_for(60.5)
    assert len(controller.decisions) == 60 and len(motivator.decisions) == 50
    assert list(motivator.decisions) == controller.decisions[-50:]


def test_decisions_in_a_state_without_events_are_recorded_too(
    system: EmbeddedSystem, store: MotivatorStore, caplog: pytest.LogCaptureFixture
) -> None:
    controller, _, motivator = start(system, store, period=1.0)
    controller.enter("navigation_moving")
    system.run_for(3.05)
    motivator.flush()
    assert store.decisions(3) == controller.decisions[-3:]
    assert no_errors(caplog)


def test_equal_events_that_never_saturate_take_turns(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    for event in store.events("idle"):
        store.remove_event("idle", event.event)
    store.add_event("idle", "hum", 0.0, 0.05, 0.0, saturation_step=0.0)
    store.add_event("idle", "whistle", 0.0, 0.05, 0.0, saturation_step=0.0)
    controller, _, motivator = start(system, store, period=1.0)
    controller.enter("idle")
    system.run_for(6.05)
    first = controller.events[0]
    other = "whistle" if first == "hum" else "hum"
    assert controller.events == [first, other] * 3  # the one chosen least recently wins
    assert "chosen least recently" in controller.decisions[-1]["tie_break"]
    stamps = dict(zip(motivator.table.names, motivator.table.last_chosen, strict=True))
    assert stamps[controller.events[-1]] == controller.decisions[-1]["stamp"]


# -- holding back ------------------------------------------------------------------


def held_verdicts(decision: dict) -> list[str]:
    return [c["verdict"] for c in decision["candidates"]]


def test_a_talking_user_is_named_in_the_reason_and_the_winners_verdict(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller, _, motivator = start(system, store, period=1.0, user_quiet=10.0)
    user = system.node("user").publisher("/text_from_speech", String)
    controller.enter("conversation")
    user.publish(String("hello there"))
    system.run_for(9.05)
    [held] = controller.decisions  # at 1 s; until the quiet lapses it would only repeat
    winner = held["held_back"]
    assert winner in QUESTIONS
    assert held["reason"] == (
        "held back: a user spoke 1 s ago and the motivator waits for 10 s of quiet; "
        f"{winner} would have been chosen"
    )
    verdicts = held_verdicts(held)
    assert verdicts.count("would win, held back while the user talks") == 1
    assert "chosen" not in verdicts and len(set(verdicts)) > 1  # the others keep theirs
    assert motivator.decisions[-1] == held


def test_the_user_is_quiet_long_enough_at_exactly_user_quiet_seconds(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller, _, _ = start(system, store, period=1.0, user_quiet=10.0)
    user = system.node("user").publisher("/text_from_speech", String)
    controller.enter("conversation")
    user.publish(String("hello there"))  # at 0 s
    system.run_for(10.05)
    assert len(controller.events) == 1
    first, last = controller.decisions[0], controller.decisions[-1]
    assert last["stamp"] - first["stamp"] == 9.0  # at 10 s (the first decision is at 1 s)
    assert controller.decisions[-1]["chosen"] == controller.events[0]


def test_speech_during_a_wait_is_decided_on_at_the_next_period_and_extends_it(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller, _, _ = start(system, store, period=1.0, user_quiet=10.0)
    user = system.node("user").publisher("/text_from_speech", String)
    controller.enter("conversation")
    user.publish(String("hello there"))  # at 0 s
    system.run_for(5.5)
    assert len(controller.decisions) == 1  # at 1 s, held back until 10 s
    user.publish(String("and another thing"))  # at 5.5 s
    system.run_for(10.0)  # to 15.5 s
    held = controller.decisions[-1]
    assert len(controller.decisions) == 2 and held["stamp"] - controller.decisions[0]["stamp"] == 5
    assert held["reason"].startswith("held back: a user spoke") and controller.events == []
    system.run_for(0.5)  # 16 s: the first period 10 s after the second line
    assert len(controller.events) == 1


def test_blank_speech_is_not_a_user_talking(system: EmbeddedSystem, store: MotivatorStore) -> None:
    controller, _, _ = start(system, store, period=1.0, user_quiet=10.0)
    user = system.node("user").publisher("/text_from_speech", String)
    controller.enter("conversation")
    user.publish(String("   "))
    system.run_for(1.05)
    assert len(controller.events) == 1


def answered_question_rig(
    system: EmbeddedSystem, store: MotivatorStore
) -> tuple[FakeController, str, str]:
    """A question chosen at 1 s, entered, and ended (`succeeded`) at 4 s."""
    controller, _, _ = start(system, store, period=1.0, answer_wait=6.0)
    controller.takes_events = False
    controller.enter("conversation")
    system.run_for(1.05)
    [question] = controller.events
    entered = {"joke_tell": "joke", "weather_tell": "weather"}.get(question, "selfie")
    controller.state_pub.publish(SystemState(question, "conversation", entered))
    system.run_for(2.95)  # 4 s
    controller.state_pub.publish(SystemState("succeeded", entered, "conversation"))
    return controller, question, entered


def test_the_answer_time_is_named_in_the_reason_and_ends_at_exactly_answer_wait(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller, _, entered = answered_question_rig(system, store)
    decided = len(controller.decisions)
    system.run_for(5.05)  # a decision at 5 s, 1 s after it ended; 6..9 s would repeat it
    assert len(controller.decisions) == decided + 1
    held = controller.decisions[-1]
    winner = held["held_back"]
    assert held["reason"] == (
        f"held back: {entered} ended 1 s ago and the motivator gives the user 6 s to answer; "
        f"{winner} would have been chosen"
    )
    assert held_verdicts(held).count("would win, held back while the user may answer") == 1
    system.run_for(1.0)  # 10 s: exactly six seconds after it ended
    assert controller.decisions[-1]["chosen"] is not None
    assert len(controller.events) == 2


def goodbye_rig(
    system: EmbeddedSystem, store: MotivatorStore, state: str, behaviour: Behaviour | None = None
) -> FakeController:
    """A user says goodbye at 0 s; the motivator leaves them alone for 5 s."""
    controller, _, _ = start(
        system, store, period=1.0, user_quiet=0.0, leave_alone=5.0, behaviour=behaviour
    )
    controller.enter(state)
    system.node("user").publisher("/text_from_speech", String).publish(String("bye bye"))
    return controller


def test_after_a_goodbye_no_question_is_asked_for_exactly_leave_alone_seconds(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller = goodbye_rig(system, store, "conversation")
    system.run_for(4.05)
    assert controller.events == []
    held = controller.decisions[-1]
    assert held["reason"] == (
        "held back: the user said goodbye 4 s ago and the motivator leaves them alone for "
        f"5 s; {held['held_back']} would have been chosen"
    )
    assert held_verdicts(held).count("would win, held back while the user is left alone") == 1
    system.run_for(1.0)  # 5 s
    assert len(controller.events) == 1


def test_a_goodbye_does_not_stop_what_leads_away_from_the_user(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller = goodbye_rig(system, store, "idle")  # no behaviour: idle is not conversation
    system.run_for(1.05)
    assert controller.events == ["navigation_emotional"]


def idle_behaviour(leads_to: str) -> Behaviour:
    transitions = {"navigation_emotional": leads_to, "music_play": "idle"}
    return Behaviour(
        initial="idle",
        states={
            "idle": StateSpec("idle", "leaf", "cyborg_idle/idle", transitions),
            "conversation": StateSpec("conversation", "leaf", "c/c", {"succeeded": "idle"}),
        },
    )


def test_after_a_goodbye_an_event_that_starts_a_conversation_is_held_back(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller = goodbye_rig(system, store, "idle", idle_behaviour("conversation"))
    system.run_for(1.05)
    assert controller.events == []
    assert controller.decisions[-1]["held_back"] == "navigation_emotional"


def test_after_a_goodbye_an_event_that_stays_away_is_not_held_back(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller = goodbye_rig(system, store, "idle", idle_behaviour("idle"))
    system.run_for(1.05)
    assert controller.events == ["navigation_emotional"]


def test_only_a_goodbye_starts_the_time_alone(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller, _, _ = start(system, store, period=1.0, user_quiet=0.0, leave_alone=5.0)
    controller.enter("conversation")
    system.node("user").publisher("/text_from_speech", String).publish(String("hello"))
    system.run_for(1.05)
    assert len(controller.events) == 1


class RacedStore(MotivatorStore):
    """Another program adds an event just before the motivator's next write commits."""

    race: tuple[str, str] | None = None

    def write(self, *args, **kwargs) -> None:  # type: ignore[no-untyped-def]
        if self.race is not None:
            with MotivatorStore(self.path) as other:
                other.add_event(*self.race, 0.3, 0.3, 0.3)
            self.race = None
        super().write(*args, **kwargs)


def test_a_change_made_while_the_motivator_writes_is_picked_up(
    system: EmbeddedSystem, tmp_path: Path
) -> None:
    with RacedStore(tmp_path / "m.db") as store:
        controller, _, _ = start(system, store, period=1.0)
        controller.enter("idle")
        system.run_for(1.05)
        store.race = ("idle", "dance")
        system.run_for(2.0)
        assert store.race is None  # it happened, between the check and the write
        assert controller.events[-1] == "dance"


def test_a_reward_waits_until_exactly_its_deadline(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller, _, _ = start(system, store, period=30.0, takes_events=False)
    controller.enter("idle")
    system.run_for(30.0)  # the decision, at 30 s: the controller has until 40 s
    [chosen] = controller.events
    system.run_for(10.0)  # exactly 40 s
    controller.state_pub.publish(SystemState("something_else", "idle", "idle"))
    controller.state_pub.publish(SystemState(chosen, "idle", "idle"))
    system.run_for(0.0)
    assert len(controller.feedback) == 1


def test_after_a_lapsed_reward_state_changes_go_on_being_followed(
    system: EmbeddedSystem, store: MotivatorStore, caplog: pytest.LogCaptureFixture
) -> None:
    controller, _, motivator = start(system, store, period=30.0, takes_events=False)
    controller.enter("idle")
    system.run_for(41.0)
    controller.enter("idle")  # the reward lapses here
    controller.enter("conversation")
    system.run_for(0.1)
    assert motivator.state == "conversation"
    assert no_errors(caplog)


def test_it_lists_as_many_candidates_as_asked(
    system: EmbeddedSystem, store: MotivatorStore
) -> None:
    controller, _, _ = start(system, store, listed=2)
    controller.enter("conversation")
    system.run_for(2.1)
    decision = controller.decisions[-1]
    assert decision["candidates_total"] == 5 and len(decision["candidates"]) == 2


def test_a_held_back_decision_has_no_reward(system: EmbeddedSystem, store: MotivatorStore) -> None:
    controller, _, _ = start(system, store, period=1.0, user_quiet=10.0)
    controller.enter("conversation")
    system.node("user").publisher("/text_from_speech", String).publish(String("hi"))
    system.run_for(1.05)
    held = controller.decisions[-1]
    assert held["held_back"] in QUESTIONS
    assert (held["chosen"], held["reward"]) == (None, None)
