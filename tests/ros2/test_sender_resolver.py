"""The ROS 2 subscription's sender resolver on its own (no rclpy: the graph is a fake).

A message whose writer the graph cannot name yet must not hold the executor: it waits on a
resolver thread, later messages of the topic queue behind it in order, and every waiting
message of one writer takes the one answer.
"""

from __future__ import annotations

import collections
import threading
import time
from typing import Any

from cyborg.middleware.ros2 import topics
from cyborg.middleware.ros2.topics import Ros2Subscription, SenderNames


class _Graph:
    """rclpy's graph calls as SenderNames uses them: names appear when `reveal` says."""

    def __init__(self) -> None:
        self.known: dict[bytes, str] = {}
        self.lookups = 0

    def get_publishers_info_by_topic(self, topic: str) -> list[Any]:
        self.lookups += 1

        class Info:
            def __init__(self, gid: bytes, name: str) -> None:
                self.endpoint_gid, self.node_namespace, self.node_name = gid, "/", name

        return [Info(gid, name) for gid, name in list(self.known.items())]


class _Queue:
    def __init__(self) -> None:
        self.items: list[tuple[str, str]] = []
        self.closed = False

    def put(self, item: tuple[Any, Any]) -> None:
        msg, info = item
        self.items.append((msg, info.sender))


class _Clock:
    def now(self) -> float:
        return 0.0


def _subscription(graph: _Graph) -> tuple[Ros2Subscription, _Queue]:
    sub = object.__new__(Ros2Subscription)
    queue = _Queue()
    sub.topic = "/t"
    sub._queue = queue  # type: ignore[assignment]
    sub._unnamed = collections.deque()
    sub._unnamed_lock = threading.Lock()

    class Node:
        senders = SenderNames(graph)
        clock = _Clock()

    sub._node = Node()  # type: ignore[assignment]
    sub._msg_type = None  # type: ignore[assignment]
    return sub, queue


def _arrive(sub: Ros2Subscription, data: str, gid: bytes, monkeypatch: Any) -> float:
    monkeypatch.setattr(topics, "from_ros2", lambda msg, cls: msg)
    start = time.monotonic()
    sub._on_ros(data, {"publisher_gid": {"data": gid}, "source_timestamp": 1})
    return time.monotonic() - start


def _wait(queue: _Queue, count: int, timeout: float = 5.0) -> None:
    deadline = time.monotonic() + timeout
    while len(queue.items) < count and time.monotonic() < deadline:
        time.sleep(0.005)


def test_a_known_writer_is_named_at_once(monkeypatch: Any) -> None:
    graph = _Graph()
    graph.known[b"a"] = "alice"
    sub, queue = _subscription(graph)
    _arrive(sub, "hi", b"a", monkeypatch)
    assert queue.items == [("hi", "/alice")]  # delivered on the executor's own thread


def test_an_unnamed_writer_waits_off_the_executor_and_later_messages_keep_their_order(
    monkeypatch: Any,
) -> None:
    graph = _Graph()
    graph.known[b"k"] = "known"
    sub, queue = _subscription(graph)
    took = [_arrive(sub, "u1", b"u", monkeypatch)]  # nobody knows "u" yet
    took.append(_arrive(sub, "k1", b"k", monkeypatch))  # known, but behind u1
    took.append(_arrive(sub, "u2", b"u", monkeypatch))
    assert max(took) < 0.1  # the executor's thread never waited for the graph
    time.sleep(0.1)
    assert queue.items == []  # nothing overtook the unnamed first message
    graph.known[b"u"] = "late"
    _wait(queue, 3)
    assert queue.items == [("u1", "/late"), ("k1", "/known"), ("u2", "/late")]


def test_a_writer_the_graph_never_names_costs_one_wait_for_its_waiting_messages(
    monkeypatch: Any,
) -> None:
    monkeypatch.setattr(topics, "SENDER_LOOKUP_TIMEOUT", 0.3)
    graph = _Graph()
    sub, queue = _subscription(graph)
    senders = sub._node.senders
    waits: list[bytes] = []
    name_of = senders.name_of

    def counted(topic: str, gid: bytes) -> str:
        waits.append(gid)
        return name_of(topic, gid)

    monkeypatch.setattr(senders, "name_of", counted)
    for i in range(5):
        _arrive(sub, f"m{i}", b"x", monkeypatch)
    _wait(queue, 5)
    assert queue.items == [(f"m{i}", "") for i in range(5)]  # no name: "" as before
    assert waits == [b"x"]  # one wait for all five, not one each
