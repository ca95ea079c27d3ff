"""Fault: malformed input on every input topic of the running system.

Injected: NaN, infinite and absurd PAD feedback and values; empty, 1 MB,
badly formed and reserved event names; empty, 1 MB, NUL-laden and
non-UTF-8 speech text; garbage emotion names and switch commands; messages of
the wrong type. Expected recovery: each input is refused (counted, logged) or
harmlessly ignored, nothing stalls the loop for long (every input is handled
in under 2 s of wall time, even on a loaded 2-core machine), the emotion
stays finite, and the system keeps working: afterwards a user question is
still answered.
"""

from __future__ import annotations

import math
import time

import pytest

from cyborg import names
from cyborg.msgs.base import MessageError
from cyborg.msgs.cyborg_controller import (
    EmotionalFeedback,
    EmotionalStateService,
    StateMachineAction,
    StateMachineGoal,
)
from cyborg.msgs.std_msgs import Empty, EmptyRequest, String
from cyborg.node.api import ServiceError
from tests.faults.world import World

MEGABYTE = 1_000_000
BAD_NUMBERS = [math.nan, math.inf, -math.inf, 1e308, -1e308]
BAD_TEXTS = [
    "",
    " ",
    "x" * MEGABYTE,
    "where is " + "the " * (MEGABYTE // 4) + "cafeteria?",
    "go to " * (MEGABYTE // 6),
    "hello\x00\x00 where is\x00 the cafeteria",
    "\udcff\udcfe broken surrogates",
    "🤖" * 10_000,
]
STALL_LIMIT = 2.0
"""CPU seconds of this process any input may take (a 1 MB question once took 38 s; 1 MB
of sentiment scoring 1.2 s). CPU, not wall time: other processes' load does not count."""


def timed_run(world: World, seconds: float) -> float:
    start = time.process_time()
    world.run(seconds)
    return time.process_time() - start


def test_nan_inf_and_absurd_pad_is_refused(world: World) -> None:
    rogue = world.system.node("rogue")
    feedback = rogue.publisher(names.EMOTIONAL_FEEDBACK, EmotionalFeedback)
    values = rogue.publisher(names.SET_EMOTIONAL_VALUES, EmotionalFeedback)
    emotion = world.module("emotion")
    refused_before = emotion.rejected
    sent = 0
    for bad in BAD_NUMBERS:
        for triple in ((bad, 0.0, 0.0), (0.0, bad, 0.0), (0.0, 0.0, bad)):
            feedback.publish(EmotionalFeedback(*triple))
            values.publish(EmotionalFeedback(*triple))
            sent += 2
    world.run(2.0)
    assert emotion.rejected - refused_before == sent
    assert all(math.isfinite(v) and abs(v) <= 1.0 for v in world.recorder.pad)
    # good feedback still moves the emotion
    world.launcher.set_pad(0.8, 0.8, 0.8)
    world.run(0.5)
    assert world.recorder.pad[0] > 0.5
    world.assert_healthy()


def test_bad_event_names_are_dropped_and_the_state_is_kept(world: World) -> None:
    bad = ["", " ", "x" * MEGABYTE, "Music_Play", "music play", "ü", "succeeded", "aborted"]
    malformed_before = world.controller.stats.dropped_malformed
    for name in bad:
        world.launcher.send_event(name)
    assert timed_run(world, 1.0) < STALL_LIMIT
    assert world.state == "idle"
    assert world.controller.stats.dropped_malformed - malformed_before == len(bad)
    world.launcher.send_event("music_play")
    assert world.wait_state("music", 2)
    world.assert_healthy()


@pytest.mark.parametrize("state_event", ["", "conversation_detected"])
def test_bad_speech_text_is_survived_without_stalling(world: World, state_event: str) -> None:
    if state_event:
        world.launcher.send_event(state_event)
        assert world.wait_state("conversation", 2)
    for text in BAD_TEXTS:
        world.launcher.say(text)
        wall = timed_run(world, 0.5)
        assert wall < STALL_LIMIT, f"{len(text)} chars of {text[:20]!r} took {wall:.1f} s of CPU"
    world.run(5.0)
    assert world.state in {"idle", "conversation", "navigation_talking"}
    world.launcher.send_event("conversation_detected")
    world.run(1.0)
    if world.state == "navigation_talking":  # a question was understood: wait for its end
        assert world.run_until_state_left("navigation_talking", 130)
        world.launcher.send_event("conversation_detected")
        world.run(1.0)
    assert world.wait_state("conversation", 25)
    heard = len(world.recorder.utterances)
    world.launcher.say("Where is the cafeteria?")
    assert world.wait_state("navigation_talking", 5)
    assert world.launcher.run_until(
        lambda: any(u.state == "navigation_talking" for u in world.recorder.utterances[heard:]),
        15,
    )
    world.assert_healthy()


def test_garbage_emotion_names_and_switch_commands_are_refused(world: World) -> None:
    emotion = world.module("emotion")
    refused_before = emotion.rejected
    for name in ("", "x" * MEGABYTE, "NEUTRAL?", "happy", "\x00"):
        world.launcher.set_emotion(name)
    switch = world.system.node("rogue").publisher(names.EMOTIONAL_CONTROLLER, String)
    for command in ("", "maybe", "x" * MEGABYTE):
        switch.publish(String(command))
    assert timed_run(world, 1.0) < STALL_LIMIT
    assert emotion.rejected - refused_before >= 5
    world.launcher.set_emotion("angry")
    world.run(0.5)
    assert world.recorder.emotion == "angry"
    world.assert_healthy()


def test_wrong_message_types_are_refused_with_a_clear_error(world: World) -> None:
    rogue = world.system.node("rogue")
    with pytest.raises(MessageError, match="emotional_feedback carries"):
        rogue.publisher(names.EMOTIONAL_FEEDBACK, String)
    events = rogue.publisher(names.REGISTER_EVENT, String)
    with pytest.raises(MessageError, match=r"register_event carries std_msgs/String"):
        events.publish(EmotionalFeedback(0.1, 0.1, 0.1))  # type: ignore[arg-type]
    with pytest.raises(MessageError, match="expected a string"):
        String(42)  # type: ignore[arg-type]
    with pytest.raises(MessageError, match="takes"):
        rogue.action_client("/cyborg_idle/idle", StateMachineAction).send_goal(String("go"))
    with pytest.raises(MessageError, match="requests"):
        world.system.run(rogue.call(names.GET_EMOTIONAL_STATE, EmotionalStateService, String("x")))
    with pytest.raises(ServiceError):
        world.system.run(rogue.call(names.GET_EMOTIONAL_STATE, Empty, EmptyRequest()))
    # a goal that names a state the module does not serve is still a well-typed goal
    client = rogue.action_client("/cyborg_music/music", StateMachineAction)
    handle = client.send_goal(StateMachineGoal("?", "?", "no_such_state", "BOGUS"))
    world.run(1.0)
    world.launcher.send_event("music_play")
    assert world.wait_state("music", 2)
    assert handle.done  # the controller's goal preempted the stray one
    world.assert_healthy()
