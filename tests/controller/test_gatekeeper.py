"""Gatekeepers pass only the messages of the nodes the active state allows."""

from __future__ import annotations

import json
import logging

import pytest

from cyborg import names
from cyborg.controller.node import ControllerNode
from cyborg.gatekeeper import HOLD_LIMIT, HOLD_SECONDS, LIST_WAIT, Gatekeeper
from cyborg.middleware.embedded import EmbeddedSystem
from cyborg.msgs.std_msgs import String
from cyborg.node.api import MessageInfo
from tests.controller.scripted import Script, ScriptedModule, build

SPEC = {
    "idle": {
        "action": "cyborg_idle/idle",
        "transitions": {"music_play": "music", "aborted": "idle"},
    },
    "music": {
        "action": "cyborg_music/music",
        "transitions": {"stop": "idle", "aborted": "idle"},
        "resources": {"speaker": "cyborg_music"},
    },
}


def test_gatekeeper_follows_the_active_state(system: EmbeddedSystem) -> None:
    behaviour = build(SPEC, "idle")
    ScriptedModule(system.node("cyborg_idle"), "/cyborg_idle/idle", Script("run"))
    music = system.node("cyborg_music")
    ScriptedModule(music, "/cyborg_music/music", Script("run"))
    controller = ControllerNode(system.node("cyborg_controller"), behaviour)
    gate = Gatekeeper(
        system.node("cyborg_gatekeeper_speaker"), "speaker", "/speaker/in", "/speaker/out", String
    )
    heard: list[tuple[str, str]] = []
    system.node("speaker_driver").subscribe(
        "/speaker/out", String, lambda m, i: heard.append((m.data, i.sender))
    )
    music_out = music.publisher("/speaker/in", String)
    idle_out = system.nodes["/cyborg_idle"].publisher("/speaker/in", String)
    events = system.node("user").publisher("/cyborg_controller/register_event", String)
    controller.start()
    system.run_for(0.1)

    music_out.publish(String("la la"))  # idle allows nobody on the speaker
    system.run_for(0.1)
    assert heard == []
    assert gate.blocked["cyborg_music"] == 1

    events.publish(String("music_play"))
    system.run_for(0.1)
    music_out.publish(String("do re mi"))
    idle_out.publish(String("I am bored"))
    system.run_for(0.1)
    assert [text for text, _ in heard] == ["do re mi"]
    assert heard[0][1] == "/cyborg_gatekeeper_speaker"
    assert gate.blocked["cyborg_idle"] == 1
    assert gate.allowed == frozenset({"cyborg_music"})

    events.publish(String("stop"))
    system.run_for(0.1)
    music_out.publish(String("one more"))
    system.run_for(0.1)
    assert len(heard) == 1
    assert gate.blocked["cyborg_music"] == 2
    assert gate.forwarded == 1


def test_gatekeeper_survives_a_malformed_resource_list(system: EmbeddedSystem) -> None:
    node = system.node("cyborg_gatekeeper_speaker")
    node.set_param("/state_resources", ["not", "a", "mapping"])
    gate = Gatekeeper(node, "speaker", "/speaker/in", "/speaker/out", String)
    assert gate.allowed == frozenset()
    node.set_param("/state_resources", {"speaker": "cyborg_music"})
    gate._reload()
    assert gate.allowed == frozenset({"cyborg_music"})


def test_blocked_messages_are_logged_by_sender_and_rate_limited(
    system: EmbeddedSystem, caplog: pytest.LogCaptureFixture
) -> None:
    node = system.node("cyborg_gatekeeper_speaker")
    node.set_param("/state_resources", {"speaker": ["cyborg_music"]})
    gate = Gatekeeper(node, "speaker", "/speaker/in", "/speaker/out", String)
    idle = system.node("cyborg_idle").publisher("/speaker/in", String)
    joke = system.node("cyborg_joke").publisher("/speaker/in", String)
    music = system.node("cyborg_music").publisher("/speaker/in", String)
    with caplog.at_level(logging.INFO):
        for _ in range(600):
            idle.publish(String("bored"))
        joke.publish(String("a joke"))
        music.publish(String("la"))
        music.publish(String("la la"))
        system.run_for(0.5)
    blocked = [r.getMessage() for r in caplog.records if "blocked" in r.getMessage()]
    idle_line = "speaker: blocked a message from cyborg_idle (allowed now: cyborg_music)"
    assert blocked == [idle_line] * 3 + [
        idle_line + " (500 so far)",
        "speaker: blocked a message from cyborg_joke (allowed now: cyborg_music)",
    ]
    assert all(r.levelno == logging.INFO for r in caplog.records if "blocked" in r.getMessage())
    assert gate.blocked == {"cyborg_idle": 600, "cyborg_joke": 1}
    assert gate.forwarded == 2


def test_a_blocked_message_says_when_nobody_is_allowed(
    system: EmbeddedSystem, caplog: pytest.LogCaptureFixture
) -> None:
    node = system.node("cyborg_gatekeeper_speaker")
    gate = Gatekeeper(node, "speaker", "/speaker/in", "/speaker/out", String)
    with caplog.at_level(logging.INFO):
        system.node("cyborg_idle").publisher("/speaker/in", String).publish(String("x"))
        system.run_for(HOLD_SECONDS - 0.1)
        assert gate.blocked["cyborg_idle"] == 0  # held: no resource list seen yet
        system.run_for(0.2)
    assert gate.blocked["cyborg_idle"] == 1  # none came: blocked
    assert gate.allowed == frozenset()
    assert "speaker: blocked a message from cyborg_idle (allowed now: nobody)" in caplog.messages
    node.set_param("/state_resources", {"speaker": ["cyborg_music", "cyborg_joke"]})
    gate._reload()
    with caplog.at_level(logging.INFO):
        system.node("cyborg_selfie").publisher("/speaker/in", String).publish(String("x"))
        system.run_for(0.1)
    assert (
        "speaker: blocked a message from cyborg_selfie (allowed now: cyborg_joke, cyborg_music)"
        in caplog.messages
    )


def test_messages_before_the_first_resource_list_are_held_then_judged_by_it(
    system: EmbeddedSystem,
) -> None:
    """Over ROS 2 a module's first words can reach a gatekeeper before the controller's
    resource list does (discovery at start-up): they wait for the list, in order."""
    node = system.node("cyborg_gatekeeper_speaker")
    gate = Gatekeeper(node, "speaker", "/speaker/in", "/speaker/out", String)
    heard: list[str] = []
    system.node("speaker_driver").subscribe(
        "/speaker/out", String, lambda m, i: heard.append(m.data)
    )
    music = system.node("cyborg_music").publisher("/speaker/in", String)
    idle = system.node("cyborg_idle").publisher("/speaker/in", String)
    for text in ("one", "two"):
        music.publish(String(text))
    idle.publish(String("bored"))
    system.run_for(0.5)
    assert heard == [] and not gate.blocked
    system.node("cyborg_controller").set_param("/state_resources", {"speaker": "cyborg_music"})
    music.publish(String("three"))  # the next message finds the list and releases the held
    system.run_for(0.1)
    assert heard == ["one", "two", "three"]
    assert gate.blocked == {"cyborg_idle": 1}
    music.publish(String("four"))
    system.run_for(0.1)
    assert heard[-1] == "four"


def test_at_most_hold_limit_messages_are_held(system: EmbeddedSystem) -> None:
    node = system.node("cyborg_gatekeeper_speaker")
    gate = Gatekeeper(node, "speaker", "/speaker/in", "/speaker/out", String)
    music = system.node("cyborg_music").publisher("/speaker/in", String)
    for i in range(HOLD_LIMIT + 3):
        music.publish(String(str(i)))
    system.run_for(0.1)
    assert gate.blocked["cyborg_music"] == 3  # the oldest, beyond the limit
    assert len(gate._held) == HOLD_LIMIT


class _Lists:
    """A gatekeeper fed as over ROS 2: lists and words with send times, by hand."""

    def __init__(self, system: EmbeddedSystem) -> None:
        self.gate = Gatekeeper(
            system.node("cyborg_gatekeeper_speaker"), "speaker", "/speaker/in", "/speaker/out",
            String,
        )  # fmt: skip
        self.heard: list[str] = []
        system.node("speaker_driver").subscribe(
            "/speaker/out", String, lambda m, i: self.heard.append(m.data)
        )
        self.controller = system.node("cyborg_controller")

    def published(self, resources: dict[str, str], sent: float) -> None:
        info = MessageInfo("/cyborg_controller", names.STATE_RESOURCES_TOPIC, 10.0, sent)
        self.gate._on_resources(String(json.dumps(resources)), info)

    def words(self, text: str, sent: float | None, sender: str = "/cyborg_navigation") -> None:
        self.gate._on_message(String(text), MessageInfo(sender, "/speaker/in", 10.0, sent))


def test_a_message_is_judged_by_the_list_in_force_when_it_was_sent(
    system: EmbeddedSystem,
) -> None:
    """Over ROS 2 (which tells when a message was sent) a state's last words can arrive
    after the next state's list: they were sent while their state held the speaker."""
    lists = _Lists(system)
    lists.published({"speaker": "cyborg_navigation"}, 990.0)  # navigation_talking entered
    lists.published({}, 1000.0)  # then idle: nobody speaks
    lists.published({"speaker": "cyborg_navigation"}, 995.0)  # a stale copy changes nothing
    lists.controller.set_param("/state_resources", {})
    system.run_for(0.1)
    lists.words("Here we are, this is el6.", 999.99)  # sent before idle's list, arrived after
    lists.words("no time given", None)  # judged by the parameter now
    lists.words("before every list", 900.0)
    system.run_for(0.1)
    assert lists.heard == ["Here we are, this is el6."]
    assert lists.gate.blocked["cyborg_navigation"] == 2
    assert lists.gate.allowed_when(995.0) == frozenset({"cyborg_navigation"})
    assert lists.gate.allowed_when(1001.0) == frozenset()


def test_first_words_that_overtake_their_state_list_wait_for_it(system: EmbeddedSystem) -> None:
    """The controller publishes a state's list before it sends the goal, but DDS may
    deliver the module's first words first (and a parameter fetch may time out on a
    loaded machine): words sent after the newest list, not allowed by it, wait for the
    next one, and are judged by it."""
    lists = _Lists(system)
    lists.controller.set_param("/state_resources", {})
    lists.published({}, 1000.0)  # idle
    lists.words("Hello, nice to meet you.", 1000.5)  # the greeter's state's list is late
    lists.words("I am bored", 1000.6, sender="/cyborg_idle")
    system.run_for(0.1)
    assert lists.heard == [] and not lists.gate.blocked  # they wait
    lists.published({"speaker": "cyborg_navigation"}, 1000.4)
    system.run_for(0.01)
    assert lists.heard == ["Hello, nice to meet you."]  # at once, when the list came
    assert not lists.gate.blocked  # idle's words were sent after it too: still waiting
    lists.words("and more", 1000.7)  # now allowed by the newest list
    system.run_for(0.01)
    assert lists.heard[-1] == "and more"
    lists.published({}, 1000.8)  # the next list, sent after idle's words: it said no
    assert lists.gate.blocked == {"cyborg_idle": 1}
    assert lists.heard == ["Hello, nice to meet you.", "and more"]


def test_words_wait_for_a_newer_list_only_list_wait(system: EmbeddedSystem) -> None:
    lists = _Lists(system)
    lists.controller.set_param("/state_resources", {})
    lists.published({}, 1000.0)
    lists.words("rogue", 1000.5, sender="/cyborg_rogue")
    system.run_for(LIST_WAIT - 0.1)
    assert not lists.gate.blocked
    system.run_for(0.2)
    assert lists.gate.blocked == {"cyborg_rogue": 1} and lists.heard == []
    # a list lost on its way: the parameter, read when the wait ends, is a second source
    lists.words("late but allowed", 1001.0)
    lists.words("and its next words", 1001.1)  # arrived at the same moment
    lists.controller.set_param("/state_resources", {"speaker": "cyborg_navigation"})
    system.run_for(LIST_WAIT + 0.1)
    assert lists.heard == ["late but allowed", "and its next words"]


def test_messages_held_for_the_first_list_are_released_by_the_published_one(
    system: EmbeddedSystem,
) -> None:
    lists = _Lists(system)  # no parameter yet, no list: messages are held
    lists.words("one", 1000.5)
    lists.words("two", 1000.6, sender="/cyborg_idle")
    system.run_for(0.1)
    assert lists.heard == [] and not lists.gate.blocked
    lists.published({"speaker": "cyborg_navigation"}, 1000.0)
    system.run_for(0.01)
    assert lists.heard == ["one"]
    assert not lists.gate.blocked  # idle's words wait for a newer list, then are blocked
    system.run_for(LIST_WAIT + 0.1)
    assert lists.gate.blocked == {"cyborg_idle": 1}


def test_each_waiting_message_waits_list_wait_from_its_own_arrival(
    system: EmbeddedSystem,
) -> None:
    lists = _Lists(system)
    lists.controller.set_param("/state_resources", {})
    lists.published({}, 1000.0)
    lists.words("first", 1000.1, sender="/cyborg_rogue")
    system.run_for(0.5)
    lists.words("second", 1000.6, sender="/cyborg_other")
    system.run_for(LIST_WAIT - 0.5 + 0.05)
    assert lists.gate.blocked == {"cyborg_rogue": 1}  # the first one's wait is over
    system.run_for(0.4)
    assert lists.gate.blocked == {"cyborg_rogue": 1}  # the second still waits
    system.run_for(0.1)
    assert lists.gate.blocked == {"cyborg_rogue": 1, "cyborg_other": 1}
    assert lists.gate._wait_timer is None  # nothing waits: no timer runs


def test_a_list_that_releases_the_oldest_waiting_message_restarts_the_wait_of_the_next(
    system: EmbeddedSystem,
) -> None:
    lists = _Lists(system)
    lists.controller.set_param("/state_resources", {})
    lists.published({}, 1000.0)
    lists.words("hello", 1000.1)  # navigation's, waiting for its list
    system.run_for(0.5)
    lists.words("psst", 1000.6, sender="/cyborg_rogue")
    lists.published({"speaker": "cyborg_navigation"}, 1000.05)
    system.run_for(LIST_WAIT - 0.5 + 0.05)  # when "hello" would have given up
    assert lists.heard == ["hello"] and not lists.gate.blocked  # "psst" waits on
    system.run_for(0.5)
    assert lists.gate.blocked == {"cyborg_rogue": 1}


def test_at_most_hold_limit_messages_wait_for_a_newer_list(system: EmbeddedSystem) -> None:
    lists = _Lists(system)
    lists.controller.set_param("/state_resources", {})
    lists.published({}, 1000.0)
    lists.words("oldest", 1000.1, sender="/cyborg_old")
    for i in range(HOLD_LIMIT):
        lists.words(str(i), 1000.2, sender="/cyborg_rogue")
    assert lists.gate.blocked == {"cyborg_old": 1}  # beyond the limit: the oldest, at once
    assert len(lists.gate._waiting) == HOLD_LIMIT
    system.run_for(LIST_WAIT + 0.1)
    assert lists.gate.blocked == {"cyborg_old": 1, "cyborg_rogue": HOLD_LIMIT}


def test_a_message_sent_at_a_list_s_very_time_is_judged_by_that_list(
    system: EmbeddedSystem,
) -> None:
    lists = _Lists(system)
    lists.controller.set_param("/state_resources", {})
    lists.published({}, 990.0)
    lists.published({"speaker": "cyborg_navigation"}, 1000.0)
    lists.words("now", 1000.0)
    system.run_for(0.01)
    assert lists.heard == ["now"]
    lists.words("not mine", 1000.0, sender="/cyborg_idle")
    assert not lists.gate.blocked  # not sent before the newest list: it may be overtaken
    assert len(lists.gate._waiting) == 1


def test_held_messages_with_send_times_are_judged_by_the_parameter_without_lists(
    system: EmbeddedSystem,
) -> None:
    """A controller that only writes the parameter (no published lists): what was held
    for it is judged at once, with nothing left waiting for a list that never comes."""
    lists = _Lists(system)
    lists.words("one", 1000.5)
    lists.words("two", 1000.6, sender="/cyborg_idle")
    system.run_for(0.1)
    lists.controller.set_param("/state_resources", {"speaker": "cyborg_navigation"})
    lists.gate._reload()
    system.run_for(0.01)
    assert lists.heard == ["one"]
    assert lists.gate.blocked == {"cyborg_idle": 1}
    assert not lists.gate._waiting


def test_only_the_last_past_lists_lists_are_kept_and_copies_do_not_push_them_out(
    system: EmbeddedSystem,
) -> None:
    from cyborg.gatekeeper import PAST_LISTS

    lists = _Lists(system)
    lists.controller.set_param("/state_resources", {"speaker": "cyborg_param"})
    lists.gate._reload()
    lists.published({"speaker": "cyborg_first"}, 1000.0)
    for i in range(1, PAST_LISTS):
        lists.published({"speaker": f"cyborg_{i}"}, 1000.0 + i)
    for _ in range(PAST_LISTS):  # the latched copy of the newest, delivered again
        lists.published({"speaker": f"cyborg_{PAST_LISTS - 1}"}, 1000.0 + PAST_LISTS - 1)
    assert lists.gate.allowed_when(1000.5) == frozenset({"cyborg_first"})
    lists.published({}, 1000.0 + PAST_LISTS)  # one more: the first is forgotten
    assert lists.gate.allowed_when(1000.5) == frozenset({"cyborg_param"})  # the parameter
    assert lists.gate.allowed_when(1001.5) == frozenset({"cyborg_1"})


def test_a_malformed_published_list_is_logged_and_changes_nothing(
    system: EmbeddedSystem, caplog: pytest.LogCaptureFixture
) -> None:
    lists = _Lists(system)
    lists.published({"speaker": "cyborg_navigation"}, 1000.0)
    info = MessageInfo("/cyborg_controller", names.STATE_RESOURCES_TOPIC, 10.0, 1001.0)
    with caplog.at_level(logging.WARNING):
        lists.gate._on_resources(String("{not json"), info)
    assert "speaker: ignored a malformed resource list" in caplog.messages
    assert lists.gate.allowed_when(1002.0) == frozenset({"cyborg_navigation"})


def test_a_wait_after_every_waiting_message_was_released_still_ends(
    system: EmbeddedSystem,
) -> None:
    lists = _Lists(system)
    lists.controller.set_param("/state_resources", {})
    lists.published({}, 1000.0)
    lists.words("hello", 1000.1)
    lists.published({"speaker": "cyborg_navigation"}, 1000.05)  # releases it: no wait left
    lists.words("psst", 1000.2, sender="/cyborg_rogue")
    system.run_for(LIST_WAIT + 0.1)
    assert lists.gate.blocked == {"cyborg_rogue": 1}


def test_messages_are_held_again_when_the_parameter_goes_away(system: EmbeddedSystem) -> None:
    """A controller that restarts deletes `/state_resources` for a moment: what comes then
    is held for the next list, and blocked after HOLD_SECONDS without one."""
    node = system.node("cyborg_gatekeeper_speaker")
    controller = system.node("cyborg_controller")
    gate = Gatekeeper(node, "speaker", "/speaker/in", "/speaker/out", String)
    music = system.node("cyborg_music").publisher("/speaker/in", String)
    music.publish(String("early"))
    system.run_for(0.1)
    controller.set_param("/state_resources", {})
    gate._reload()  # releases "early" (blocked: nobody may speak)
    controller.delete_param("/state_resources")
    music.publish(String("while gone"))
    system.run_for(0.1)
    assert gate.blocked == {"cyborg_music": 1}  # held, not judged
    system.run_for(HOLD_SECONDS)
    assert gate.blocked == {"cyborg_music": 2}


def test_gatekeeper_follows_a_live_change_of_the_active_states_resources(
    system: EmbeddedSystem,
) -> None:
    from cyborg.behaviour.change_request import ChangeRequest
    from cyborg.behaviour.dump import behaviour_to_text

    ScriptedModule(system.node("cyborg_idle"), "/cyborg_idle/idle", Script("run"))
    controller = ControllerNode(system.node("cyborg_controller"), build(SPEC, "idle"))
    gate = Gatekeeper(
        system.node("cyborg_gatekeeper_speaker"), "speaker", "/speaker/in", "/speaker/out", String
    )
    controller.start()
    system.run_for(0.1)
    assert "cyborg_idle" not in gate.allowed
    granted = {**SPEC, "idle": {**SPEC["idle"], "resources": {"speaker": "cyborg_idle"}}}
    text = behaviour_to_text(build(granted, "idle"))
    controller.request_change(ChangeRequest("grant", "apply", text, "granted.yaml"))
    system.run_for(0.1)
    assert controller.changes[-1].applied
    assert controller.active_leaves() == ("idle",)  # no state change: the change alone
    assert gate.allowed == frozenset({"cyborg_idle"})
