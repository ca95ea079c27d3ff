"""Topics over rclpy: publishers, and subscriptions delivered on the node's asyncio loop.

rclpy calls a subscription callback that takes two parameters with a
`MessageInfo` dict whose `publisher_gid` identifies the writer; the graph
(`get_publishers_info_by_topic`) maps endpoint gids to node names, which is the
sender the gatekeepers check. Messages are handed to the loop through a bounded
queue (oldest dropped, counted; DDS keeps `READER_HEADROOM` more, so that the queue is
where a burst is dropped) and one `call_soon_threadsafe` per batch, as on ROS 1.
"""

from __future__ import annotations

import collections
import threading
import time
from typing import TYPE_CHECKING, Any, TypeVar

from cyborg.middleware.loop_queue import LoopQueue
from cyborg.middleware.publish_check import check_publish
from cyborg.middleware.ros2.convert import from_ros2, ros2_class, to_ros2
from cyborg.middleware.ros2.qos import topic_qos
from cyborg.middleware.ros2.writer_info import want_writer
from cyborg.msgs.base import Message, MessageError
from cyborg.node.api import MessageCallback, MessageInfo, Publisher, Subscription

if TYPE_CHECKING:
    from cyborg.middleware.ros2.node import Ros2Node

M = TypeVar("M", bound=Message)

SENDER_LOOKUP_TIMEOUT = 1.0
"""Longest a message from a writer the graph does not know yet waits for its node's name."""
UNKNOWN_NODE = "_NODE_NAME_UNKNOWN_"
FIRST_MESSAGE_WAIT = 1.0
"""Longest a publisher's first message waits for readers the graph knows to match it."""
READER_HEADROOM = 100
"""How many messages a reader's DDS history holds beyond the subscription's queue size.
The queue (oldest dropped, counted in `dropped`) is where a slow subscriber loses
messages; a DDS history of only the queue's size would replace them first, silently,
whenever a burst came in faster than the executor takes it. Past the headroom (a burst
of more than queue size + 100 within one turn of the executor) DDS still replaces
uncounted."""


class SenderNames:
    """Publisher gid -> fully qualified node name, from the graph, cached per topic."""

    def __init__(self, rcl_node: Any) -> None:
        self._node = rcl_node
        self._names: dict[bytes, str] = {}
        self._lock = threading.Lock()

    def known(self, topic: str, gid: bytes) -> str | None:
        """The node of writer `gid` if the graph knows it now ("" for no gid), else None."""
        if not gid:
            return ""
        with self._lock:
            name = self._names.get(gid)
        if name is not None:
            return name
        found: dict[bytes, str] = {}
        for info in self._node.get_publishers_info_by_topic(topic):
            if info.node_name == UNKNOWN_NODE:
                continue  # not cached: the graph names it later
            namespace = info.node_namespace.rstrip("/")
            found[bytes(info.endpoint_gid)] = f"{namespace}/{info.node_name}"
        with self._lock:
            self._names.update(found)
            return self._names.get(gid)

    def name_of(self, topic: str, gid: bytes) -> str:
        """The node of writer `gid`; "" if the graph does not learn it within
        SENDER_LOOKUP_TIMEOUT (a message can arrive before its writer's node is in the
        graph: rmw's node information lags DDS matching at start-up). Blocks meanwhile."""
        deadline = time.monotonic() + SENDER_LOOKUP_TIMEOUT
        while True:
            name = self.known(topic, gid)
            if name is not None or time.monotonic() > deadline:
                return name or ""
            time.sleep(0.005)


def gid_of(info: Any) -> bytes:
    gid = info.get("publisher_gid") if isinstance(info, dict) else None
    if not gid:
        return b""
    data = gid.get("data", b"") if isinstance(gid, dict) else gid
    return bytes(data)


def sent_time_of(info: Any) -> float | None:
    """The writer's source timestamp (wall clock, ns) in seconds, when rmw gives one."""
    stamp = info.get("source_timestamp") if isinstance(info, dict) else None
    return stamp / 1e9 if isinstance(stamp, int) and stamp > 0 else None


class Ros2Publisher(Publisher[M]):
    def __init__(self, node: Ros2Node, topic: str, msg_type: type[M], latch: bool) -> None:
        self.topic = topic
        self.msg_type = msg_type
        self._node = node
        qos = topic_qos(topic, latch=latch, publisher=True)
        self._pub = node.rcl.create_publisher(ros2_class(msg_type._type), topic, qos)
        self._closed = False
        self._settled = False

    def publish(self, msg: M) -> None:
        check_publish(self.topic, self.msg_type, msg, self._closed or self._node.closed)
        if not self._settled:
            self._settle()
        self._pub.publish(to_ros2(msg))

    def _settle(self) -> None:
        """Before the first message: wait (at most FIRST_MESSAGE_WAIT) until every reader
        the graph already shows has matched this writer. A ROS 2 topic is not latched: a
        module entered right after start-up would lose its first words to a reader that
        discovery has not matched yet. Done once: later readers join as on any topic."""
        self._settled = True
        deadline = time.monotonic() + FIRST_MESSAGE_WAIT
        rcl = self._node.rcl
        while time.monotonic() < deadline:
            try:
                if self._pub.get_subscription_count() >= rcl.count_subscribers(self.topic):
                    return
            except Exception:  # shutting down: publish fails or not, as it would anyway
                return
            time.sleep(0.002)

    def subscriber_count(self) -> int:
        return int(self._pub.get_subscription_count())

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            self._node.rcl.destroy_publisher(self._pub)


class Ros2Subscription(Subscription):
    def __init__(
        self,
        node: Ros2Node,
        topic: str,
        msg_type: type[Message],
        callback: MessageCallback[Any],
        queue_size: int,
        latched: bool = False,
    ) -> None:
        self.topic = topic
        self._node = node
        self._msg_type = msg_type
        self._callback = callback
        self._queue: LoopQueue[tuple[Message, MessageInfo]] = LoopQueue(
            topic, queue_size, node.log, node.call_threadsafe, self._deliver
        )
        self._unnamed: collections.deque[tuple[Message, bytes, tuple[float, float | None]]] = (
            collections.deque()
        )
        """Messages whose writer the graph did not know yet, oldest first (the resolver's)."""
        self._unnamed_lock = threading.Lock()
        depth = self._queue.size + READER_HEADROOM
        qos = topic_qos(topic, latch=latched, depth=depth, publisher=False)
        self._sub = node.rcl.create_subscription(
            ros2_class(msg_type._type),
            topic,
            self._on_ros,
            qos,
            callback_group=node.spin.in_order,
        )
        want_writer(self._sub)  # the sender is the writer's node (Jazzy: writer_info)

    @property
    def dropped(self) -> int:
        return self._queue.dropped

    def _on_ros(self, ros_msg: Any, ros_info: Any) -> None:  # the executor's thread
        if self._queue.closed:
            return
        try:
            msg = from_ros2(ros_msg, self._msg_type)
        except (MessageError, TypeError, ValueError) as exc:
            self._node.log.warning("%s: dropped a malformed message: %s", self.topic, exc)
            return
        gid = gid_of(ros_info)
        arrival = (self._node.clock.now(), sent_time_of(ros_info))
        with self._unnamed_lock:
            sender = None if self._unnamed else self._node.senders.known(self.topic, gid)
            if sender is not None:
                self._queue.put((msg, MessageInfo(sender, self.topic, *arrival)))
                return
            # the executor must not wait for the graph: a resolver thread names the
            # writer and delivers this and every later message in order meanwhile
            self._unnamed.append((msg, gid, arrival))
            if len(self._unnamed) == 1:
                threading.Thread(target=self._resolve, name="sender names", daemon=True).start()

    def _resolve(self) -> None:  # the resolver thread, while messages wait for names
        while True:
            with self._unnamed_lock:
                if not self._unnamed:
                    return
                gid = self._unnamed[0][1]
            sender = self._node.senders.name_of(self.topic, gid)
            with self._unnamed_lock:
                # every waiting message of that writer at the head takes the one answer
                # (a writer the graph never names costs one wait, not one per message)
                while self._unnamed and self._unnamed[0][1] == gid:
                    msg, _, arrival = self._unnamed.popleft()
                    self._queue.put((msg, MessageInfo(sender, self.topic, *arrival)))

    def _deliver(self, item: tuple[Message, MessageInfo]) -> None:  # the loop
        self._node.run_callback(self._callback, *item)

    def close(self) -> None:
        if not self._queue.closed:
            self._queue.close()
            self._node.rcl.destroy_subscription(self._sub)
