"""Fault: a module flooding the controller with events at 10 kHz.

Injected: a node publishes 10 events every millisecond of simulated time for
5 s (50,000 events): names valid in no state, malformed names, and every
thousandth one a valid `music_play`. Expected recovery: the controller's queue
stays bounded (at most its `queue_limit`), invalid events are dropped and
counted, only the valid ones make transitions (each checked against the
invariants), the rest of the system keeps working meanwhile (the emotion
system keeps updating, the user is still heard), and once the flood stops the
system behaves normally.
"""

from __future__ import annotations

from cyborg import names
from cyborg.msgs.std_msgs import String
from tests.faults.world import World

RATE_HZ = 10_000
BURST = 10  # events per 1 ms tick
SECONDS = 5.0


def test_a_10_khz_event_flood_is_bounded_and_survived(world: World) -> None:
    flooder = world.system.node("cyborg_flooder")
    pub = flooder.publisher(names.REGISTER_EVENT, String)
    sent = 0
    # (joke_tell is valid in idle since issue 14: a request starts its state directly)
    events = [
        "no_such_event",
        "navigation_feedback_completed",
        "BAD NAME",
        "navigation_wandering_completed",
    ]

    def burst() -> None:
        nonlocal sent
        for _ in range(BURST):
            sent += 1
            pub.publish(String("music_play" if sent % 1000 == 0 else events[sent % len(events)]))

    emotion_updates_before = len(world.module("emotion").history)
    stats = world.controller.stats
    handled_before = stats.transitions + stats.dropped_invalid + stats.dropped_malformed
    count_before = len(world.watch.transitions)
    timer = flooder.every(BURST / RATE_HZ, burst)
    world.run(1.0)
    world.launcher.say("hello")  # a user talks during the flood
    world.run(SECONDS - 1.0)
    timer.cancel()
    world.run(1.0)

    assert sent >= RATE_HZ * SECONDS * 0.99
    assert stats.max_queue <= 10_000
    handled = stats.transitions + stats.dropped_invalid + stats.dropped_malformed - handled_before
    made = world.watch.transitions[count_before:]
    outcomes = sum(1 for t in made if t.sender == "/cyborg_controller")
    # every event judged once (plus the user's conversation_detected and the modules' outcomes)
    assert sent + 1 <= handled <= sent + 1 + outcomes
    assert any(t.event == "conversation_detected" for t in world.watch.transitions)
    assert any(t.event == "music_play" for t in world.watch.transitions)
    assert len(world.module("emotion").history) > emotion_updates_before
    # after the flood: normal behaviour
    world.launcher.send_event("conversation_detected")
    world.run(0.5)
    assert world.state == "conversation"
    assert world.wait_state("idle", 60)
    world.assert_healthy()
