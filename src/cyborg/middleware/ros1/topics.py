"""Topics over rospy: publishers, and subscriptions delivered on the node's asyncio loop.

rospy calls subscribers on its own threads; each subscription hands messages
to the loop through a bounded queue (oldest dropped, counted) and one
`call_soon_threadsafe` per batch, so module callbacks run on the loop exactly
as on the embedded middleware. The sender is the connection header's
`callerid`. Subscribers ask for `tcp_nodelay` (no delayed-ACK tails).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, TypeVar

from cyborg.middleware.loop_queue import LoopQueue
from cyborg.middleware.publish_check import check_publish
from cyborg.middleware.ros1.convert import from_ros, ros_class, to_ros
from cyborg.msgs.base import Message, MessageError
from cyborg.node.api import MessageCallback, MessageInfo, Publisher, Subscription

if TYPE_CHECKING:
    from cyborg.middleware.ros1.node import RosNode

M = TypeVar("M", bound=Message)


def sender_of(ros_msg: Any) -> str:
    """The publishing node of a received genpy message (rospy sets the header)."""
    header = getattr(ros_msg, "_connection_header", None) or {}
    return str(header.get("callerid", ""))


class RosPublisher(Publisher[M]):
    def __init__(self, node: RosNode, topic: str, msg_type: type[M], latch: bool) -> None:
        import rospy

        self.topic = topic
        self.msg_type = msg_type
        self._node = node
        self._pub = rospy.Publisher(topic, ros_class(msg_type._type), latch=latch, queue_size=100)
        self._closed = False

    def publish(self, msg: M) -> None:
        check_publish(self.topic, self.msg_type, msg, self._closed or self._node.closed)
        self._pub.publish(to_ros(msg))

    def subscriber_count(self) -> int:
        return int(self._pub.get_num_connections())

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            self._pub.unregister()


class RosSubscription(Subscription):
    def __init__(
        self,
        node: RosNode,
        topic: str,
        msg_type: type[Message],
        callback: MessageCallback[Any],
        queue_size: int,
        latched: bool = False,
    ) -> None:
        """`latched` is not needed here: a latching rospy publisher hands its last message
        to every subscriber that connects."""
        import rospy

        self.topic = topic
        self._node = node
        self._msg_type = msg_type
        self._callback = callback
        self._queue: LoopQueue[tuple[Message, MessageInfo]] = LoopQueue(
            topic, queue_size, node.log, node.call_threadsafe, self._deliver
        )
        self._sub = rospy.Subscriber(
            topic,
            ros_class(msg_type._type),
            self._on_ros,
            queue_size=self._queue.size,
            tcp_nodelay=True,
        )

    @property
    def dropped(self) -> int:
        return self._queue.dropped

    def _on_ros(self, ros_msg: Any) -> None:  # a rospy thread
        if self._queue.closed:
            return
        try:
            msg = from_ros(ros_msg, self._msg_type)
        except (MessageError, TypeError, ValueError) as exc:
            self._node.log.warning("%s: dropped a malformed message: %s", self.topic, exc)
            return
        info = MessageInfo(sender_of(ros_msg), self.topic, self._node.clock.now())
        self._queue.put((msg, info))

    def _deliver(self, item: tuple[Message, MessageInfo]) -> None:  # the loop
        self._node.run_callback(self._callback, *item)

    def close(self) -> None:
        if not self._queue.closed:
            self._queue.close()
            self._sub.unregister()
