"""Fault: a slow subscriber.

Injected: a node subscribes to the event and transition topics with tiny
queues and a callback that burns real time, while bursts of events arrive
faster than it handles them. Expected recovery: its queues drop their oldest
messages (counted; the newest are kept, in order); every other subscriber (the
controller, the recorder) gets every message, and the system is unaffected.
"""

from __future__ import annotations

import time

from cyborg import names
from cyborg.msgs.cyborg_controller import Transition
from cyborg.msgs.std_msgs import String
from cyborg.node.api import MessageInfo
from tests.faults.world import World

QUEUE = 5


def test_a_slow_subscriber_drops_its_oldest_messages_only(world: World) -> None:
    slow = world.system.node("slow_logger")
    got_events: list[str] = []
    got_transitions: list[Transition] = []

    def on_event(msg: String, info: MessageInfo) -> None:
        time.sleep(0.001)  # a slow disk
        got_events.append(msg.data)

    events_sub = slow.subscribe(names.REGISTER_EVENT, String, on_event, queue_size=QUEUE)
    slow.subscribe(
        names.TRANSITION, Transition, lambda m, i: got_transitions.append(m), queue_size=1
    )
    pub = world.system.node("cyborg_burster").publisher(names.REGISTER_EVENT, String)
    stats = world.controller.stats
    invalid_before = stats.dropped_invalid
    bursts, size = 20, 50
    for burst in range(bursts):
        for i in range(size):
            pub.publish(String(f"noise_{burst}_{i}"))
        world.run(0.1)
    # slow subscriber: only the newest QUEUE of each burst, in order
    assert events_sub.dropped == bursts * (size - QUEUE)
    expected = [f"noise_{b}_{i}" for b in range(bursts) for i in range(size - QUEUE, size)]
    assert got_events == expected
    # the controller saw every event
    assert stats.dropped_invalid - invalid_before == bursts * size
    # transitions: the slow one may miss some; the recorder misses none
    for event in ("music_play", "conversation_detected"):
        pub.publish(String(event))
        world.run(0.5)
    last_two = [t.event for t in world.watch.transitions[-2:]]
    assert last_two == ["music_play", "conversation_detected"]
    assert world.state == "conversation"
    assert got_transitions and got_transitions[-1] == world.watch.transitions[-1]
    world.assert_healthy()
