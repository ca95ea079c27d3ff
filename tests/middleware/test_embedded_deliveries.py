"""Deliveries of the embedded middleware run in the order they were published, batched
where nothing else came between (issue 32), and a subscription's queue still drops its
oldest messages when full."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from cyborg.middleware.embedded import EmbeddedSystem
from cyborg.msgs.std_msgs import String


def noting(seen: list[str], label: str) -> Callable[[String, Any], None]:
    """A callback that notes `label:data` of each message."""
    return lambda msg, _info: seen.append(f"{label}:{msg.data}")


def test_deliveries_keep_the_order_of_publishes_and_other_callbacks(
    system: EmbeddedSystem,
) -> None:
    sender, listener = system.node("sender"), system.node("listener")
    seen: list[str] = []
    for topic in ("a", "b"):
        listener.subscribe(f"/{topic}", String, noting(seen, topic))
    a = sender.publisher("/a", String)
    b = sender.publisher("/b", String)
    a.publish(String("1"))
    b.publish(String("2"))
    system.loop.call_soon(seen.append, "other")  # e.g. an action's status, a task's step
    a.publish(String("3"))
    b.publish(String("4"))
    system.run_for(0.1)
    assert seen == ["a:1", "b:2", "other", "a:3", "b:4"]
    assert system.deliveries.batches == 2  # 1-2 in one callback, 3-4 in the next


def test_one_publish_to_many_subscribers_is_one_loop_callback(system: EmbeddedSystem) -> None:
    sender = system.node("sender")
    seen: list[str] = []
    for i in range(4):
        system.node(f"listener{i}").subscribe("/pose", String, noting(seen, str(i)))
    sender.publisher("/pose", String).publish(String("p"))
    system.run_for(0.1)
    assert seen == ["0:p", "1:p", "2:p", "3:p"]
    assert system.deliveries.batches == 1


def test_a_message_published_by_a_callback_comes_after_what_was_already_waiting(
    system: EmbeddedSystem,
) -> None:
    relay, listener = system.node("relay"), system.node("listener")
    seen: list[str] = []
    echo = relay.publisher("/echo", String)
    relay.subscribe("/in", String, lambda m, _i: echo.publish(String(f"echo {m.data}")))
    listener.subscribe("/echo", String, lambda m, _i: seen.append(m.data))
    listener.subscribe("/in", String, lambda m, _i: seen.append(m.data))
    source = system.node("source").publisher("/in", String)
    source.publish(String("x"))
    system.run_for(0.1)
    assert seen == ["x", "echo x"]  # never inline, never ahead of the batch it came from


def test_a_full_queue_still_drops_its_oldest(system: EmbeddedSystem) -> None:
    sender, listener = system.node("sender"), system.node("listener")
    seen: list[str] = []
    sub = listener.subscribe("/t", String, lambda m, _i: seen.append(m.data), queue_size=2)
    pub = sender.publisher("/t", String)
    for i in range(5):
        pub.publish(String(str(i)))
    system.run_for(0.1)
    assert seen == ["3", "4"] and sub.dropped == 3
