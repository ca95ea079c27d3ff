"""Actions over the actionlib wire protocol (goal, cancel, status, feedback, result topics).

Server and client interoperate with stock actionlib (C++ and Python) but avoid
its faults: the server starts a goal the moment it arrives (no execute thread
polling a 0.1 s condition timer), every subscriber uses `tcp_nodelay`, and the
client follows goals with `cyborg.node.actions.ClientGoal`, which only moves
forward and tolerates a lost ACTIVE update (ros/actionlib#206). Status is
published on every transition and as a heartbeat; a client whose server is
silent for `status_timeout` seconds, or forgets a goal it had acknowledged,
marks the goal LOST.
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from cyborg.middleware.goal_client import GoalClient
from cyborg.middleware.ros1.convert import from_ros, ros_action_classes, to_ros
from cyborg.middleware.ros1.topics import sender_of
from cyborg.msgs.actionlib_msgs import GoalStatus
from cyborg.msgs.base import ActionSpec, Message, MessageError
from cyborg.node.actions import (
    ActionServerCore,
    ClientGoal,
    ExecuteCallback,
    ServerGoal,
    new_goal_id,
)
from cyborg.node.api import ActionServer

if TYPE_CHECKING:
    from cyborg.middleware.ros1.node import RosNode

STATUS_PERIOD = 0.2
"""Heartbeat of a server's status topic (actionlib's default 5 Hz)."""
FINISHED_KEPT = 5.0
"""How long a finished goal stays in the status list (actionlib's status_list_timeout)."""
STATUS_TIMEOUT = 2.0
"""A client's goal is LOST after this long without status from its server. Heartbeats
and this timeout run on wall time (`WallTicker`), also under simulated time."""


def direct_publisher(topic: str, data_class: Any, on_subscribe: Any = None) -> Any:
    """A rospy publisher that writes in the caller's thread (no queue thread to wake):
    one thread hand-off less per hop. Used for the small, rare action messages; a
    subscriber that stops reading can block the writer only once its socket buffer
    (hundreds of such messages) is full."""
    import warnings

    import rospy

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # rospy warns about synchronous publishing
        if on_subscribe is None:
            return rospy.Publisher(topic, data_class, queue_size=None)
        return rospy.Publisher(
            topic,
            data_class,
            queue_size=None,
            subscriber_listener=_subscriber_listener(on_subscribe),
        )


def _subscriber_listener(on_subscribe: Callable[[], None]) -> Any:
    """A rospy SubscribeListener calling `on_subscribe()` (from rospy's thread) when a
    subscriber connects."""
    import rospy

    class NewSubscriber(rospy.SubscribeListener):
        def peer_subscribe(self, topic_name: str, topic_publish: Any, peer_publish: Any) -> None:
            on_subscribe()

    return NewSubscriber()


def _stamp_sec(stamp: Any) -> float:
    return float(stamp.to_sec())


class RosActionServer(ActionServer):
    """A simple action server on the actionlib wire protocol."""

    def __init__(
        self,
        node: RosNode,
        name: str,
        action_type: type[ActionSpec],
        execute: ExecuteCallback,
        cancel_by_task: bool,
    ) -> None:
        import rospy
        from actionlib_msgs.msg import GoalID, GoalStatusArray

        self.name = name
        self.action_type = action_type
        self._node = node
        goal_cls, result_cls, feedback_cls = ros_action_classes(action_type)
        self._result_cls = result_cls
        self._feedback_cls = feedback_cls
        self._ros_ids: dict[str, Any] = {}
        self._finished: deque[tuple[float, Any]] = deque()
        self._last_cancel = 0.0
        self._closed = False
        self._unregistered = False
        self.core = ActionServerCore(
            name,
            action_type,
            execute,
            self,
            lambda coro, task_name: node.spawn(coro, task_name),
            node.log,
            cancel_by_task=cancel_by_task,
        )
        # a new client hears the status at once, not at the next heartbeat
        self._status_pub = direct_publisher(
            f"{name}/status",
            GoalStatusArray,
            on_subscribe=lambda: node.call_threadsafe(self._publish_status),
        )
        self._result_pub = direct_publisher(f"{name}/result", result_cls)
        self._feedback_pub = rospy.Publisher(f"{name}/feedback", feedback_cls, queue_size=100)
        self._goal_sub = rospy.Subscriber(
            f"{name}/goal", goal_cls, self._on_goal, queue_size=100, tcp_nodelay=True
        )
        self._cancel_sub = rospy.Subscriber(
            f"{name}/cancel", GoalID, self._on_cancel, queue_size=100, tcp_nodelay=True
        )
        self._stop_heartbeat = node.ticker.every(STATUS_PERIOD, self._publish_status)
        node.call_threadsafe(self._publish_status)

    @property
    def active_goal(self) -> ServerGoal[Any, Any, Any] | None:
        return self.core.active

    # -- from rospy threads ----------------------------------------------------
    def _on_goal(self, ros_goal: Any) -> None:
        self._node.call_threadsafe(self._receive_goal, ros_goal, sender_of(ros_goal))

    def _on_cancel(self, ros_id: Any) -> None:
        self._node.call_threadsafe(self._receive_cancel, ros_id)

    # -- on the loop -------------------------------------------------------------
    def _receive_goal(self, ros_goal: Any, sender: str) -> None:
        import rospy

        if self._closed:
            return
        goal_id = ros_goal.goal_id
        if not goal_id.id:
            goal_id.id = new_goal_id(self._node.name, self._node.now())
        if (
            goal_id.id in self._ros_ids
            or goal_id.id in self.core.goals
            or self._finished_id(goal_id.id)
        ):
            return  # a resend of a goal we know, or finished lately (as actionlib ignores it)
        if goal_id.stamp.is_zero():
            goal_id.stamp = rospy.get_rostime()
        self._ros_ids[goal_id.id] = goal_id
        try:
            goal = from_ros(ros_goal.goal, self.action_type.Goal)
        except (MessageError, TypeError, ValueError) as exc:
            self._node.log.warning("%s: malformed goal from %s: %s", self.name, sender, exc)
            goal = ros_goal.goal  # the core rejects what is not a Goal
        self.core.receive_goal(goal_id.id, goal, sender, goal_id)
        if 0.0 < _stamp_sec(goal_id.stamp) <= self._last_cancel:
            self.core.receive_cancel(goal_id.id)  # canceled before it arrived

    def _finished_id(self, goal_id: str) -> bool:
        return any(status.goal_id.id == goal_id for _, status in self._finished)

    def _receive_cancel(self, ros_id: Any) -> None:
        stamp = _stamp_sec(ros_id.stamp)
        cancel_all = not ros_id.id and stamp == 0.0
        if stamp > self._last_cancel:
            self._last_cancel = stamp
        for goal_id, ros_goal_id in list(self._ros_ids.items()):
            if (
                cancel_all
                or goal_id == ros_id.id
                or (stamp > 0.0 and _stamp_sec(ros_goal_id.stamp) <= stamp)
            ):
                self.core.receive_cancel(goal_id)

    # -- ServerTransport ------------------------------------------------------------
    def _ros_status(self, goal: ServerGoal[Any, Any, Any]) -> Any:
        from actionlib_msgs.msg import GoalStatus as RosGoalStatus

        return RosGoalStatus(goal_id=goal.reply_to, status=int(goal.status), text=goal.status_text)

    def _header(self) -> Any:
        import rospy
        from std_msgs.msg import Header

        return Header(stamp=rospy.get_rostime())

    def send_status(self, goal: ServerGoal[Any, Any, Any]) -> None:
        self._publish_status()

    def send_feedback(self, goal: ServerGoal[Any, Any, Any], feedback: Message) -> None:
        if self._unregistered:
            return
        try:
            payload = to_ros(feedback)
        except MessageError as exc:
            self._node.log.warning("%s: feedback not sent: %s", self.name, exc)
            return
        self._feedback_pub.publish(
            self._feedback_cls(
                header=self._header(), status=self._ros_status(goal), feedback=payload
            )
        )

    def send_result(self, goal: ServerGoal[Any, Any, Any], result: Message) -> None:
        status = self._ros_status(goal)
        self._ros_ids.pop(goal.goal_id, None)
        self._finished.append((time.monotonic() + FINISHED_KEPT, status))
        if self._unregistered:
            return
        self._result_pub.publish(
            self._result_cls(header=self._header(), status=status, result=to_ros(result))
        )
        self._publish_status()

    def _publish_status(self) -> None:
        from actionlib_msgs.msg import GoalStatusArray

        now = time.monotonic()
        while self._finished and self._finished[0][0] < now:
            self._finished.popleft()
        status_list = [self._ros_status(g) for g in self.core.goals.values() if not g.done]
        status_list += [status for _, status in self._finished]
        if self._unregistered:
            return
        try:
            self._status_pub.publish(
                GoalStatusArray(header=self._header(), status_list=status_list)
            )
        except Exception as exc:  # rospy shutting down
            self._node.log.debug("%s: status not published: %r", self.name, exc)

    def close(self) -> None:
        """Stop taking goals; the active one is aborted (its client hears it) before the
        topics go away."""
        if self._closed:
            return
        self._closed = True
        self._stop_heartbeat()
        self._goal_sub.unregister()
        self._cancel_sub.unregister()
        active = self.core.active
        self.core.close()
        if active is not None and active.task is not None and not active.task.done():
            active.task.add_done_callback(lambda _task: self._unregister())
        else:
            self._unregister()

    def _unregister(self) -> None:
        if not self._unregistered:
            self._unregistered = True
            for pub in (self._status_pub, self._result_pub, self._feedback_pub):
                pub.unregister()


class RosActionClient(GoalClient):
    """An action client on the actionlib wire protocol."""

    _node: RosNode

    def __init__(
        self,
        node: RosNode,
        name: str,
        action_type: type[ActionSpec],
        status_timeout: float = STATUS_TIMEOUT,
    ) -> None:
        import rospy
        from actionlib_msgs.msg import GoalID, GoalStatusArray

        self.name = name
        self.action_type = action_type
        self.status_timeout = status_timeout
        self._node = node
        goal_cls, result_cls, feedback_cls = ros_action_classes(action_type)
        self._goal_cls = goal_cls
        self.goals: dict[str, ClientGoal[Any, Any, Any]] = {}
        self._acknowledged: dict[str, float] = {}
        """Goals the server listed in its status, with when it last did."""
        self._last_status: float | None = None
        self._closed = False
        self._goal_pub = direct_publisher(f"{name}/goal", goal_cls)
        self._cancel_pub = direct_publisher(f"{name}/cancel", GoalID)
        self._subs = [
            rospy.Subscriber(
                f"{name}/status", GoalStatusArray, self._on_status, queue_size=10, tcp_nodelay=True
            ),
            rospy.Subscriber(
                f"{name}/result", result_cls, self._on_result, queue_size=100, tcp_nodelay=True
            ),
            rospy.Subscriber(
                f"{name}/feedback", feedback_cls, self._on_feedback, queue_size=100,
                tcp_nodelay=True,
            ),
        ]  # fmt: skip
        self._stop_watchdog = node.ticker.every(min(0.1, status_timeout / 4), self._check_alive)
        self._sent: dict[str, float] = {}
        """When each open goal was sent (wall, monotonic)."""
        self._pending_cancel_all: Any = None
        """The stamp of a cancel-all not yet delivered (no server connected then)."""
        self._cancel_floor: Any = None
        """The stamp of the last cancel-all: goals sent after it are stamped later."""

    # -- availability ---------------------------------------------------------------
    @property
    def server_available(self) -> bool:
        if self._closed or self._last_status is None:
            return False
        if time.monotonic() - self._last_status > self.status_timeout:
            return False
        return bool(self._goal_pub.get_num_connections() and self._cancel_pub.get_num_connections())

    # -- goals ------------------------------------------------------------------------
    def send_goal(
        self,
        goal: Message,
        on_feedback: Callable[[ClientGoal[Any, Any, Any], Message], None] | None = None,
        on_status: Callable[[ClientGoal[Any, Any, Any]], None] | None = None,
    ) -> ClientGoal[Any, Any, Any]:
        import rospy
        from actionlib_msgs.msg import GoalID
        from std_msgs.msg import Header

        handle, reachable = self._open(
            goal, on_feedback, on_status, lambda: not self._closed and self.server_available
        )
        if not reachable:
            return handle
        self._flush_cancel_all()
        self._sent = {k: v for k, v in self._sent.items() if k in self.goals}
        self._sent[handle.goal_id] = time.monotonic()
        stamp = rospy.get_rostime()
        if self._cancel_floor is not None and stamp <= self._cancel_floor:
            # the cancel-all covers goals stamped at or before its stamp; on a held simulated
            # clock every goal had that very stamp, was canceled on arrival and resent, a
            # hundred times over, until the clock moved (1 µs: servers compare float seconds,
            # which at today's epoch resolve about 0.24 µs)
            stamp = self._cancel_floor + rospy.Duration(0, 1000)
        self._goal_pub.publish(
            self._goal_cls(
                header=Header(stamp=stamp),
                goal_id=GoalID(stamp=stamp, id=handle.goal_id),
                goal=to_ros(goal),
            )
        )
        return handle

    def _send_cancel(self, handle: ClientGoal[Any, Any, Any]) -> None:
        import rospy
        from actionlib_msgs.msg import GoalID

        if not self._closed:
            self._cancel_pub.publish(GoalID(stamp=rospy.Time(0), id=handle.goal_id))

    def cancel_all(self) -> None:
        """actionlib's 'cancel everything sent before now' (an empty id with a stamp):
        goals sent after this call are not affected.

        A restarted controller calls this before the module's cancel subscriber has
        connected, when ROS would drop the message; so it is kept, with its stamp, and
        sent as soon as the server is connected (before any new goal of ours)."""
        import rospy

        if not self._closed:
            self._pending_cancel_all = self._cancel_floor = rospy.Time.now()
            self._flush_cancel_all()

    def _flush_cancel_all(self) -> None:
        from actionlib_msgs.msg import GoalID

        stamp = self._pending_cancel_all
        if stamp is None or self._closed or not self._cancel_pub.get_num_connections():
            return
        self._pending_cancel_all = None
        self._cancel_pub.publish(GoalID(stamp=stamp, id=""))

    # -- from rospy threads -------------------------------------------------------------
    def _on_status(self, msg: Any) -> None:
        self._node.call_threadsafe(self._receive_status, msg)

    def _on_result(self, msg: Any) -> None:
        self._node.call_threadsafe(self._receive_result, msg)

    def _on_feedback(self, msg: Any) -> None:
        self._node.call_threadsafe(self._receive_feedback, msg)

    # -- on the loop -----------------------------------------------------------------------
    def _receive_status(self, msg: Any) -> None:
        now = time.monotonic()
        self._last_status = now
        self._flush_cancel_all()
        for status in msg.status_list:
            handle = self.goals.get(status.goal_id.id)
            if handle is None:
                continue
            self._acknowledged[handle.goal_id] = now
            try:
                handle.update_status(GoalStatus(status.status), status.text)
            except ValueError:
                self._node.log.warning("%s: unknown goal status %r", self.name, status.status)

    def _receive_result(self, msg: Any) -> None:
        handle = self.goals.pop(msg.status.goal_id.id, None)
        self._acknowledged.pop(msg.status.goal_id.id, None)
        if handle is None:
            return
        try:
            status = GoalStatus(msg.status.status)
            result = from_ros(msg.result, self.action_type.Result)
        except (ValueError, MessageError, TypeError) as exc:
            self._node.log.warning("%s: malformed result: %s", self.name, exc)
            handle.update_result(GoalStatus.ABORTED, None, f"malformed result: {exc}")
            return
        if not status.is_terminal:
            status = GoalStatus.ABORTED  # a result always ends the goal
        handle.update_result(status, result, msg.status.text)

    def _receive_feedback(self, msg: Any) -> None:
        handle = self.goals.get(msg.status.goal_id.id)
        if handle is None:
            return
        try:
            handle.update_feedback(from_ros(msg.feedback, self.action_type.Feedback))
        except (MessageError, TypeError, ValueError) as exc:
            self._node.log.warning("%s: malformed feedback: %s", self.name, exc)

    def _check_alive(self) -> None:
        self._flush_cancel_all()
        now = time.monotonic()
        open_goals = [h for h in self.goals.values() if not h.done]
        if not open_goals:
            return
        silent = self._last_status is None or now - self._last_status > self.status_timeout
        for handle in open_goals:
            seen = self._acknowledged.get(handle.goal_id)
            # a goal the server has never listed, or stopped listing, while it is alive
            forgotten = not silent and (
                (seen is None and now - self._sent.get(handle.goal_id, now) > self.status_timeout)
                or (seen is not None and now - seen > self.status_timeout)
            )
            if silent or forgotten:
                why = "server silent" if silent else "server forgot the goal"
                self.goals.pop(handle.goal_id, None)
                self._acknowledged.pop(handle.goal_id, None)
                handle.lost(f"action server {self.name}: {why}")

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        self._stop_watchdog()
        for sub in self._subs:
            sub.unregister()
        self._goal_pub.unregister()
        self._cancel_pub.unregister()
