"""Actions on `rclpy.action`, with `cyborg.node.actions` semantics.

The server is rclpy's `ActionServer` driven by `ActionServerCore` (one active
goal, a newer goal preempts it, a cancel of a pending goal recalls it): rclpy
accepts every well-formed goal and hands it to the core on the loop; the core's
decisions are mapped onto ROS 2's goal states:

| core                 | ROS 2 goal state                                  |
|----------------------|---------------------------------------------------|
| PENDING              | ACCEPTED                                          |
| ACTIVE               | EXECUTING (`goal_handle.execute()`; at accept when no other goal is held) |
| PREEMPTING/RECALLING | CANCELING                                         |
| SUCCEEDED / ABORTED  | SUCCEEDED / ABORTED                               |
| PREEMPTED / RECALLED | CANCELED (the client tells them apart: was it ever EXECUTING?) |
| REJECTED             | the goal request is rejected                      |

ROS 2 has no PREEMPTED: a goal preempted by a newer one (not by a cancel
request) is moved to CANCELING by the server itself, with the goal handle's
`_update_state(CANCEL_GOAL)` (rclpy has no public call for a server-initiated
cancel), then CANCELED. The execute callback is a coroutine awaiting the core's
outcome (an rclpy future the loop completes), so it holds no executor thread.

The client is rclpy's `ActionClient`, with its status updates forwarded to the
`ClientGoal` (so ACTIVE is seen as soon as the server executes), results and
feedback bridged to the loop, and a goal LOST when the server has been gone for
`status_timeout` wall seconds. `cancel_all` sends ROS 2's "cancel every goal
accepted before this stamp" request (an empty goal id with a stamp).
"""

from __future__ import annotations

import threading
import time
import uuid
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from cyborg.middleware.goal_client import GoalClient
from cyborg.middleware.ros2.convert import action_class, from_ros2, to_ros2
from cyborg.msgs.actionlib_msgs import GoalStatus
from cyborg.msgs.base import ActionSpec, Message, MessageError
from cyborg.node.actions import ActionServerCore, ClientGoal, ExecuteCallback, ServerGoal
from cyborg.node.api import ActionServer

if TYPE_CHECKING:
    from cyborg.middleware.ros2.node import Ros2Node

STATUS_TIMEOUT = 2.0
"""A client's open goal is LOST after its server has been unreachable this long (wall time)."""

RESULT_KEPT_SECONDS = 2
"""How long a server keeps a finished goal (its result, and its entry in the status list),
on wall time. rclpy keeps 10 s; every status message lists every goal kept, and every
client converts them all in Python, so at a goal a second or more that list became most
of a transition's cost (docs/ros2.md, "Measured"). Our clients ask for the result when
the goal is accepted, so they need no more; ROS 1's actionlib keeps 5 s."""
RESULT_KEPT_SIMULATED = 10
"""The same under simulated time, in simulated seconds: a clock running ten times faster
than wall time leaves a result request in flight one wall second."""

# action_msgs/GoalStatus values
_UNKNOWN, _ACCEPTED, _EXECUTING, _CANCELING, _SUCCEEDED, _CANCELED, _ABORTED = range(7)


class _Goal:
    """A goal as both sides of the server see it."""

    def __init__(self, handle: Any, outcome: Any) -> None:
        self.handle = handle
        self.executed = False
        self.outcome = outcome
        """rclpy future of (GoalStatus, ROS 2 result): the execute coroutine awaits it."""


class Ros2ActionServer(ActionServer):
    def __init__(
        self,
        node: Ros2Node,
        name: str,
        action_type: type[ActionSpec],
        execute: ExecuteCallback,
        cancel_by_task: bool,
    ) -> None:
        from rclpy.action import ActionServer as RclActionServer

        self.name = name
        self.action_type = action_type
        self._node = node
        self._cls = action_class(action_type)
        self._closed = False
        self._goals: dict[str, _Goal] = {}
        self._early_cancels: set[str] = set()
        """Cancels taken before their goal's accepted callback ran (rclpy's threads race)."""
        self._lock = threading.Lock()
        self.core = ActionServerCore(
            name,
            action_type,
            execute,
            self,
            lambda coro, task_name: node.spawn(coro, task_name),
            node.log,
            cancel_by_task=cancel_by_task,
        )
        node.process.action_servers.append(self)
        self._server = RclActionServer(
            node.rcl,
            self._cls,
            name,
            execute_callback=self._execute,
            goal_callback=self._on_goal_request,
            handle_accepted_callback=self._on_accepted,
            cancel_callback=self._on_cancel_request,
            callback_group=node.spin.reentrant,
            result_timeout=RESULT_KEPT_SIMULATED if node.process.simulated else RESULT_KEPT_SECONDS,
        )

    @property
    def active_goal(self) -> ServerGoal[Any, Any, Any] | None:
        return self.core.active

    # -- the executor's thread ----------------------------------------------------
    def _on_goal_request(self, ros_goal: Any) -> Any:
        from rclpy.action import GoalResponse

        if self._closed:
            return GoalResponse.REJECT
        try:
            from_ros2(ros_goal, self.action_type.Goal)
        except (MessageError, TypeError, ValueError) as exc:
            self._node.log.warning("%s: rejected a malformed goal: %s", self.name, exc)
            return GoalResponse.REJECT
        return GoalResponse.ACCEPT

    def _on_accepted(self, handle: Any) -> None:
        goal_id = str(uuid.UUID(bytes=bytes(handle.goal_id.uuid)))
        goal = from_ros2(handle.request, self.action_type.Goal)
        entry = _Goal(handle, self._node.spin.future())
        # rclpy answers the goal request before it calls this, so the client's cancel can
        # be taken first (another executor task): the lock orders the two on the loop
        with self._lock:
            starts_at_once = not self._goals and not self._closed
            self._goals[goal_id] = entry
            entry.executed = starts_at_once
            self._node.call_threadsafe(self.core.receive_goal, goal_id, goal, "", entry)
            if starts_at_once:
                self._execute_now(entry)
            if goal_id in self._early_cancels:
                self._early_cancels.discard(goal_id)
                self._node.call_threadsafe(self.core.receive_cancel, goal_id)

    def _execute_now(self, entry: _Goal) -> None:
        """EXECUTING at once, from the executor's thread, as rclpy's own server does: the
        server holds no other goal (every goal the core has not ended is in `_goals`), so
        the core starts this one as soon as the loop takes it. Waiting for the loop to say
        so cost the composed robot its latency: the loop is shared by every module of the
        process, and the hop waited for whatever else it ran."""
        try:
            entry.handle.execute()
        except Exception as exc:  # the goal was ended meanwhile (shutdown)
            self._node.log.debug("%s: status not set: %r", self.name, exc)

    def _on_cancel_request(self, handle: Any) -> Any:
        from rclpy.action import CancelResponse

        goal_id = str(uuid.UUID(bytes=bytes(handle.goal_id.uuid)))
        with self._lock:
            if goal_id in self._goals:
                self._node.call_threadsafe(self.core.receive_cancel, goal_id)
            else:  # its accepted callback has not run yet: it delivers the cancel
                self._early_cancels.add(goal_id)
        return CancelResponse.ACCEPT

    async def _execute(self, handle: Any) -> Any:
        """rclpy's execute callback: await the core's outcome, then end the goal so."""
        goal_id = str(uuid.UUID(bytes=bytes(handle.goal_id.uuid)))
        with self._lock:
            entry = self._goals.get(goal_id)
        if entry is None:
            handle.abort()
            return self._cls.Result()
        status, result = await entry.outcome
        with self._lock:
            self._goals.pop(goal_id, None)
        try:
            if status is GoalStatus.SUCCEEDED:
                handle.succeed()
            elif status in (GoalStatus.PREEMPTED, GoalStatus.RECALLED):
                self._to_canceling(handle)
                handle.canceled()
            else:
                handle.abort()
        except Exception as exc:  # the goal was ended meanwhile (shutdown)
            self._node.log.debug("%s: final state not set: %r", self.name, exc)
        return result

    @staticmethod
    def _to_canceling(handle: Any) -> None:
        from rclpy.action.server import GoalEvent

        if handle.status in (_ACCEPTED, _EXECUTING):
            handle._update_state(GoalEvent.CANCEL_GOAL)

    # -- ServerTransport (the loop) ----------------------------------------------------
    def send_status(self, goal: ServerGoal[Any, Any, Any]) -> None:
        entry: _Goal = goal.reply_to
        try:
            if goal.status is GoalStatus.ACTIVE and not entry.executed:
                entry.executed = True
                entry.handle.execute()
            elif goal.status is GoalStatus.PREEMPTING and entry.handle.status == _EXECUTING:
                self._to_canceling(entry.handle)
        except Exception as exc:
            self._node.log.debug("%s: status not set: %r", self.name, exc)

    def send_feedback(self, goal: ServerGoal[Any, Any, Any], feedback: Message) -> None:
        entry: _Goal = goal.reply_to
        try:
            entry.handle.publish_feedback(to_ros2(feedback))
        except (MessageError, TypeError) as exc:
            self._node.log.warning("%s: feedback not sent: %s", self.name, exc)

    def send_result(self, goal: ServerGoal[Any, Any, Any], result: Message) -> None:
        entry: _Goal = goal.reply_to
        try:
            payload = to_ros2(result)
        except MessageError as exc:
            self._node.log.warning("%s: result not converted: %s", self.name, exc)
            payload = self._cls.Result()
        self._node.spin.settle(entry.outcome, (goal.status, payload))
        if not entry.executed:  # recalled (or refused) before it ran: rclpy still needs
            entry.executed = True  # the execute callback to give the client its result
            try:
                self._to_canceling(entry.handle)
                entry.handle.execute()
            except Exception as exc:
                self._node.log.debug("%s: recall not sent: %r", self.name, exc)

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        self.core.close()
        # the core aborts the active goal when its task ends; the rclpy server stays
        # until the process ends so that the client hears the outcome

    def abandon(self) -> None:
        """The loop has stopped: goals it never finished end ABORTED (their execute
        coroutines would otherwise wait for an outcome nobody sends)."""
        with self._lock:
            entries = list(self._goals.values())
        for entry in entries:
            self._node.spin.settle(entry.outcome, (GoalStatus.ABORTED, self._cls.Result()))


class _Client:
    """rclpy's ActionClient with its status updates forwarded (one subclass, made lazily)."""

    cls: Any = None

    @classmethod
    def make(
        cls, node: Any, action: Any, name: str, on_status: Callable[[Any], None], **kw: Any
    ) -> Any:
        if cls.cls is None:
            from rclpy.action import ActionClient as RclActionClient

            class ForwardingClient(RclActionClient):
                forward: Callable[[Any], None]
                on_result: dict[int, tuple[Any, Callable[[Any], None]]]

                def __init__(self, *args: Any, **kwargs: Any) -> None:
                    # rclpy makes its lock after adding the client to the node: an executor
                    # thread already spinning (a composed process's, busy with the other
                    # nodes) took its data first and failed ("no attribute '_lock'")
                    ours = self._lock = threading.Lock()
                    self._guard = False
                    super().__init__(*args, **kwargs)
                    # Kilted's rclpy replaces it with its own, taken around every send and
                    # take; Jazzy's has none, and there an executor thread could take a
                    # server's answer between the request going out and rclpy noting its
                    # sequence number: the answer was dropped ("Ignoring unexpected goal
                    # response") and the goal never accepted. Then ours guards both sides.
                    self._guard = self._lock is ours

                def take_data(self) -> Any:
                    if not self._guard:
                        return super().take_data()
                    with self._lock:
                        return super().take_data()

                def send_goal_async(self, *args: Any, **kwargs: Any) -> Any:
                    if not self._guard:
                        return super().send_goal_async(*args, **kwargs)
                    with self._lock:
                        return super().send_goal_async(*args, **kwargs)

                def _cancel_goal_async(self, goal_handle: Any) -> Any:
                    if not self._guard:
                        return super()._cancel_goal_async(goal_handle)
                    with self._lock:
                        return super()._cancel_goal_async(goal_handle)

                def _get_result_async(self, goal_handle: Any) -> Any:
                    if not self._guard:
                        return super()._get_result_async(goal_handle)
                    with self._lock:
                        return super()._get_result_async(goal_handle)

                async def execute(self, taken_data: Any) -> None:
                    if isinstance(taken_data, dict):
                        status = taken_data.get("status")
                        if status is not None:
                            self.forward(status)
                        if "result" in taken_data:
                            self._forward_result(*taken_data["result"])
                    await super().execute(taken_data)

                def _forward_result(self, sequence: int, response: Any) -> None:
                    # straight from the wire: rclpy's result future would run its done
                    # callbacks as one more executor task, a round of the wait set later
                    future = self._pending_result_requests.get(sequence)
                    entry = self.on_result.pop(id(future), None)
                    if entry is not None and entry[0] is future:
                        entry[1](response)

                def result_async(self, rcl_handle: Any, callback: Callable[[Any], None]) -> Any:
                    """The goal's result future; `callback(response)` as soon as it is taken."""
                    future = rcl_handle.get_result_async()
                    # an answer taken before this line comes through the future instead
                    self.on_result[id(future)] = (future, callback)
                    return future

                def cancel_before(self, stamp: Any) -> Any:
                    """ROS 2's cancel of every goal accepted at or before `stamp`."""
                    from action_msgs.srv import CancelGoal

                    request = CancelGoal.Request()
                    request.goal_info.stamp = stamp
                    from rclpy.task import Future

                    future: Any = Future()
                    # as rclpy's own cancel, under the lock (made in __init__: Jazzy's
                    # rclpy has none of its own, Kilted's is made too late)
                    with self._lock:
                        sequence = self._client_handle.send_cancel_request(request)
                        self._pending_cancel_requests[sequence] = future
                        future.add_done_callback(self._remove_pending_cancel_request)
                        self.add_future(future)
                    return future

            cls.cls = ForwardingClient
        client = cls.cls(node, action, name, **kw)
        client.forward = on_status
        client.on_result = {}
        return client


class Ros2ActionClient(GoalClient):
    _node: Ros2Node

    def __init__(
        self,
        node: Ros2Node,
        name: str,
        action_type: type[ActionSpec],
        status_timeout: float = STATUS_TIMEOUT,
    ) -> None:
        self.name = name
        self.action_type = action_type
        self.status_timeout = status_timeout
        self._node = node
        self._closed = False
        self.goals: dict[str, ClientGoal[Any, Any, Any]] = {}
        self._by_uuid: dict[bytes, ClientGoal[Any, Any, Any]] = {}
        self._rcl_handles: dict[str, Any] = {}
        self._cancel_when_accepted: set[str] = set()
        self._unreachable_since: float | None = None
        self._cancel_stamp: Any = None
        """A cancel-all not sent yet (no server then)."""
        self._cancel_sent_at: float | None = None
        """When the cancel-all in flight was sent (wall); goals wait for its answer."""
        self._deferred: list[tuple[ClientGoal[Any, Any, Any], Any]] = []
        self._client = _Client.make(
            node.rcl,
            action_class(action_type),
            name,
            lambda msg: node.call_threadsafe(self._receive_status, msg),
            callback_group=node.spin.reentrant,
        )
        self._stop_watchdog = node.ticker.every(min(0.1, status_timeout / 4), self._check_alive)

    @property
    def server_available(self) -> bool:
        return not self._closed and bool(self._client.server_is_ready())

    def send_goal(
        self,
        goal: Message,
        on_feedback: Callable[[ClientGoal[Any, Any, Any], Message], None] | None = None,
        on_status: Callable[[ClientGoal[Any, Any, Any]], None] | None = None,
    ) -> ClientGoal[Any, Any, Any]:
        handle, reachable = self._open(
            goal, on_feedback, on_status, lambda: not self._closed and self.server_available
        )
        if not reachable:
            return handle
        self._flush_cancel_all()
        if self._cancel_sent_at is not None:  # a cancel-all goes first: it must not hit this
            self._deferred.append((handle, to_ros2(goal)))
        else:
            self._send(handle, to_ros2(goal))
        return handle

    def _send(self, handle: ClientGoal[Any, Any, Any], ros_goal: Any) -> None:
        from unique_identifier_msgs.msg import UUID

        node = self._node
        key = uuid.uuid4().bytes
        self._by_uuid = {k: v for k, v in self._by_uuid.items() if not v.done}
        self._by_uuid[key] = handle
        future = self._client.send_goal_async(
            ros_goal,
            feedback_callback=lambda msg: node.call_threadsafe(self._receive_feedback, key, msg),
            goal_uuid=UUID(uuid=list(key)),
        )
        future.add_done_callback(
            lambda done: node.call_threadsafe(self._receive_goal_response, handle, done)
        )

    def _send_cancel(self, handle: ClientGoal[Any, Any, Any]) -> None:
        rcl_handle = self._rcl_handles.get(handle.goal_id)
        if rcl_handle is None:
            self._cancel_when_accepted.add(handle.goal_id)  # the answer to the goal is not in
        elif not self._closed:
            rcl_handle.cancel_goal_async()

    def cancel_all(self) -> None:
        """ROS 2's cancel of every goal accepted before now. A restarted controller calls
        this before the server is discovered: it is kept and sent once the server is there,
        and goals sent meanwhile wait for its answer (else it could cancel them too)."""
        if not self._closed:
            self._cancel_stamp = self._node.rcl.get_clock().now().to_msg()
            self._flush_cancel_all()

    def _flush_cancel_all(self) -> None:
        if self._cancel_stamp is None or self._closed or not self.server_available:
            return
        stamp, self._cancel_stamp = self._cancel_stamp, None
        self._cancel_sent_at = time.monotonic()
        future = self._client.cancel_before(stamp)
        future.add_done_callback(lambda _f: self._node.call_threadsafe(self._cancel_all_done))

    def _cancel_all_done(self) -> None:
        self._cancel_sent_at = None
        deferred, self._deferred = self._deferred, []
        for handle, ros_goal in deferred:
            if not handle.done and not self._closed:
                self._send(handle, ros_goal)

    # -- the loop ---------------------------------------------------------------------
    def _receive_goal_response(self, handle: ClientGoal[Any, Any, Any], done: Any) -> None:
        try:
            rcl_handle = done.result()
        except Exception as exc:
            handle.update_result(GoalStatus.ABORTED, None, f"goal not sent: {exc}")
            return
        if rcl_handle is None or not rcl_handle.accepted:
            handle.update_result(GoalStatus.REJECTED, None, "goal rejected")
            return
        self._rcl_handles[handle.goal_id] = rcl_handle
        self._client.result_async(
            rcl_handle,
            lambda response: self._node.call_threadsafe(self._receive_result, handle, response),
        ).add_done_callback(
            lambda done: self._node.call_threadsafe(self._receive_result_future, handle, done)
        )
        if handle.goal_id in self._cancel_when_accepted:
            self._cancel_when_accepted.discard(handle.goal_id)
            rcl_handle.cancel_goal_async()

    def _receive_status(self, msg: Any) -> None:
        for status in msg.status_list:
            handle = self._by_uuid.get(bytes(status.goal_info.goal_id.uuid))
            if handle is None:
                continue
            code = status.status
            if code == _ACCEPTED:
                handle.update_status(GoalStatus.PENDING)
            elif code == _EXECUTING:
                handle.update_status(GoalStatus.ACTIVE)
            elif code == _CANCELING:
                handle.update_status(
                    GoalStatus.PREEMPTING if handle.was_active else GoalStatus.RECALLING
                )

    def _receive_result_future(self, handle: ClientGoal[Any, Any, Any], done: Any) -> None:
        """rclpy's result future (the response was normally forwarded before)."""
        self._client.on_result.pop(id(done), None)
        if handle.done:
            return
        try:
            response = done.result()
        except Exception as exc:
            self._rcl_handles.pop(handle.goal_id, None)
            self.goals.pop(handle.goal_id, None)
            handle.update_result(GoalStatus.ABORTED, None, f"no result: {exc}")
            return
        self._receive_result(handle, response)

    def _receive_result(self, handle: ClientGoal[Any, Any, Any], response: Any) -> None:
        if handle.done:
            return
        self._rcl_handles.pop(handle.goal_id, None)
        self.goals.pop(handle.goal_id, None)
        try:
            result = from_ros2(response.result, self.action_type.Result)
        except Exception as exc:
            handle.update_result(GoalStatus.ABORTED, None, f"malformed result: {exc}")
            return
        code = response.status
        if code == _SUCCEEDED:
            status = GoalStatus.SUCCEEDED
        elif code == _CANCELED:
            status = GoalStatus.PREEMPTED if handle.was_active else GoalStatus.RECALLED
        elif code == _ABORTED:
            status = GoalStatus.ABORTED
        else:
            status = GoalStatus.LOST
        handle.update_result(status, result)

    def _receive_feedback(self, key: bytes, msg: Any) -> None:
        handle = self._by_uuid.get(key)
        if handle is None:
            return
        try:
            handle.update_feedback(from_ros2(msg.feedback, self.action_type.Feedback))
        except (MessageError, TypeError, ValueError) as exc:
            self._node.log.warning("%s: malformed feedback: %s", self.name, exc)

    def _check_alive(self) -> None:
        now = time.monotonic()
        self._flush_cancel_all()
        if self._cancel_sent_at is not None and now - self._cancel_sent_at > self.status_timeout:
            self._node.log.warning("%s: no answer to a cancel-all: goals sent anyway", self.name)
            self._cancel_all_done()
        open_goals = [h for h in self.goals.values() if not h.done]
        if self.server_available:
            self._unreachable_since = None
            return
        if self._unreachable_since is None:
            self._unreachable_since = now
        if not open_goals or now - self._unreachable_since <= self.status_timeout:
            return
        for handle in open_goals:
            self.goals.pop(handle.goal_id, None)
            self._rcl_handles.pop(handle.goal_id, None)
            handle.lost(f"action server {self.name}: server gone")

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        self._stop_watchdog()
        try:
            self._client.destroy()
        except Exception as exc:
            self._node.log.debug("%s: client not destroyed: %r", self.name, exc)
