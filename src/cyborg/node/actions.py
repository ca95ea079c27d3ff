"""Actionlib goal semantics, independent of the transport.

`ActionServerCore` holds a simple action server's policy (one active goal, a
new goal preempts it, cancel of a pending goal recalls it) and the server-side
goal state machine. `ClientGoal` follows a goal from the client's side and
accepts only the forward transitions actionlib allows, so a lost or reordered
status update cannot move it backwards. Adapters connect both to a wire.
"""

from __future__ import annotations

import asyncio
import inspect
import itertools
import logging
from collections.abc import Awaitable, Callable
from typing import Any, Generic, Protocol, TypeVar

from cyborg.msgs.actionlib_msgs import GoalStatus
from cyborg.msgs.base import ActionSpec, Message

G = TypeVar("G", bound=Message)
R = TypeVar("R", bound=Message)
F = TypeVar("F", bound=Message)

ExecuteCallback = Callable[["ServerGoal[Any, Any, Any]"], Awaitable[Message | None]]

# Server-side transitions actionlib allows (from -> allowed next states).
_SERVER_TRANSITIONS: dict[GoalStatus, frozenset[GoalStatus]] = {
    GoalStatus.PENDING: frozenset(
        {GoalStatus.ACTIVE, GoalStatus.RECALLING, GoalStatus.REJECTED, GoalStatus.RECALLED}
    ),
    GoalStatus.RECALLING: frozenset(
        {GoalStatus.RECALLED, GoalStatus.PREEMPTING, GoalStatus.REJECTED}
    ),
    GoalStatus.ACTIVE: frozenset(
        {GoalStatus.PREEMPTING, GoalStatus.SUCCEEDED, GoalStatus.ABORTED, GoalStatus.PREEMPTED}
    ),
    GoalStatus.PREEMPTING: frozenset(
        {GoalStatus.PREEMPTED, GoalStatus.SUCCEEDED, GoalStatus.ABORTED}
    ),
}


class InvalidGoalTransition(RuntimeError):
    """Server code tried a transition actionlib does not allow (e.g. succeed twice)."""


class ServerTransport(Protocol):
    """How a server core reaches the goal's client."""

    def send_status(self, goal: ServerGoal[Any, Any, Any]) -> None:
        """Tell the client a new non-terminal status; terminal ones go with `send_result`."""

    def send_feedback(self, goal: ServerGoal[Any, Any, Any], feedback: Message) -> None:
        """Deliver `feedback` to the goal's client; only called while the goal is not done."""

    def send_result(self, goal: ServerGoal[Any, Any, Any], result: Message) -> None:
        """Deliver the terminal status (`goal.status`) and `result`: once per goal, never None."""


class ServerGoal(Generic[G, R, F]):
    """A goal as its server sees it."""

    def __init__(
        self,
        core: ActionServerCore,
        goal_id: str,
        goal: G,
        sender: str,
        reply_to: Any,
    ) -> None:
        self._core = core
        self.goal_id = goal_id
        self.goal: G = goal
        self.sender = sender
        self.reply_to = reply_to
        self.status = GoalStatus.PENDING
        self.status_text = ""
        self.cancel_requested = asyncio.Event()
        self.task: asyncio.Task[Any] | None = None

    @property
    def is_active(self) -> bool:
        """True while the goal executes, including while a cancel is pending (PREEMPTING)."""
        return self.status in (GoalStatus.ACTIVE, GoalStatus.PREEMPTING)

    @property
    def done(self) -> bool:
        """True once the goal has a terminal status: its outcome can no longer change."""
        return self.status.is_terminal

    def publish_feedback(self, feedback: F) -> None:
        """Send `feedback` to the client; silently ignored once the goal is done."""
        if not self.done:
            self._core.transport.send_feedback(self, feedback)

    def succeed(self, result: R | None = None, text: str = "") -> None:
        """End the goal SUCCEEDED (empty result if None); InvalidGoalTransition if it has ended."""
        self._core.finish(self, GoalStatus.SUCCEEDED, result, text)

    def abort(self, result: R | None = None, text: str = "") -> None:
        """End the goal ABORTED (empty result if None); InvalidGoalTransition if it has ended."""
        self._core.finish(self, GoalStatus.ABORTED, result, text)

    def preempted(self, result: R | None = None, text: str = "") -> None:
        """Confirm a cancel request (cooperative servers)."""
        self._core.finish(self, GoalStatus.PREEMPTED, result, text)

    def __repr__(self) -> str:
        return f"ServerGoal({self.goal_id}, {self.status.name})"


class ActionServerCore:
    """Policy and goal states of a simple action server."""

    def __init__(
        self,
        name: str,
        action_type: type[ActionSpec],
        execute: ExecuteCallback,
        transport: ServerTransport,
        spawn: Callable[[Any, str], asyncio.Task[Any]],
        log: logging.Logger,
        cancel_by_task: bool = True,
    ) -> None:
        self.name = name
        self.action_type = action_type
        self._execute = execute
        self.transport = transport
        self._spawn = spawn
        self.log = log
        self.cancel_by_task = cancel_by_task
        self.active: ServerGoal[Any, Any, Any] | None = None
        self.pending: ServerGoal[Any, Any, Any] | None = None
        self.goals: dict[str, ServerGoal[Any, Any, Any]] = {}
        self.closed = False

    # -- from the wire -------------------------------------------------------
    def receive_goal(self, goal_id: str, goal: Message, sender: str, reply_to: Any) -> None:
        """A goal from the wire: rejected if of the wrong type, ignored once closed; it replaces
        a pending goal (RECALLED) and preempts the active one, then starts when that ends."""
        if self.closed:
            return
        handle: ServerGoal[Any, Any, Any] = ServerGoal(self, goal_id, goal, sender, reply_to)
        self.goals[goal_id] = handle
        if not isinstance(goal, self.action_type.Goal):
            self._set(handle, GoalStatus.REJECTED, f"expected {self.action_type.Goal._type}")
            self._send_result(handle, None)
            return
        self.transport.send_status(handle)  # PENDING
        if self.pending is not None:
            old = self.pending
            self._set(old, GoalStatus.RECALLED, "replaced by a newer goal")
            self._send_result(old, None)
        self.pending = handle
        if self.active is not None and not self.active.done:
            self._request_preempt(self.active, "preempted by a newer goal")
        else:
            self._start_pending()

    def receive_cancel(self, goal_id: str) -> None:
        """Cancel from the wire: a pending goal is recalled, an active one preempted; unknown or
        finished goals are ignored (a cancel may cross the result on the wire)."""
        handle = self.goals.get(goal_id)
        if handle is None or handle.done:
            return
        if handle.status is GoalStatus.PENDING:
            self._set(handle, GoalStatus.RECALLING, "cancel requested")
            self._set(handle, GoalStatus.RECALLED, "canceled before it started")
            if self.pending is handle:
                self.pending = None
            self._send_result(handle, None)
        elif handle.status is GoalStatus.ACTIVE:
            self._request_preempt(handle, "cancel requested")

    def receive_cancel_all(self) -> None:
        """Cancel every goal the server holds, pending and active (actionlib's empty GoalID)."""
        for goal_id in list(self.goals):  # the active goal too: it is listed until it ends
            self.receive_cancel(goal_id)

    # -- server side ---------------------------------------------------------
    def _request_preempt(self, handle: ServerGoal[Any, Any, Any], why: str) -> None:
        if handle.status is not GoalStatus.ACTIVE:
            return
        self._set(handle, GoalStatus.PREEMPTING, why)
        handle.cancel_requested.set()
        if self.cancel_by_task and handle.task is not None:
            handle.task.cancel()

    def _start_pending(self) -> None:
        handle = self.pending
        self.pending = None
        if handle is None or self.closed:
            return
        self.active = handle
        self._set(handle, GoalStatus.ACTIVE, "")
        handle.task = self._spawn(self._run(handle), f"{self.name}:{handle.goal_id}")
        handle.task.add_done_callback(lambda _task: self._ended(handle))

    def _ended(self, handle: ServerGoal[Any, Any, Any]) -> None:
        # runs even when the task was cancelled before its first step
        if not handle.done:
            if handle.status is GoalStatus.PREEMPTING:
                self.finish(handle, GoalStatus.PREEMPTED, None, handle.status_text)
            else:
                self.finish(handle, GoalStatus.ABORTED, None, "server shutting down")
        if self.active is handle:
            self.active = None
            self._start_pending()

    async def _run(self, handle: ServerGoal[Any, Any, Any]) -> None:
        """Execute the goal; a cancelled task is finished by `_ended`, its done callback."""
        try:
            out = self._execute(handle)
            result = await out if inspect.isawaitable(out) else out
            if not handle.done:
                if handle.status is GoalStatus.PREEMPTING and not self.cancel_by_task:
                    self.finish(handle, GoalStatus.PREEMPTED, result, handle.status_text)
                else:
                    self.finish(handle, GoalStatus.SUCCEEDED, result, "")
        except Exception as exc:
            self.log.error("%s: execute failed: %r", self.name, exc, exc_info=exc)
            if not handle.done:
                self.finish(handle, GoalStatus.ABORTED, None, f"exception in execute: {exc!r}")

    def finish(
        self,
        handle: ServerGoal[Any, Any, Any],
        status: GoalStatus,
        result: Message | None,
        text: str,
    ) -> None:
        """Give the goal its terminal `status` and send the result; stops the execute task when
        called from outside it. InvalidGoalTransition if the goal ended or cannot go there."""
        if handle.done:
            raise InvalidGoalTransition(
                f"{self.name}: goal {handle.goal_id} is already {handle.status.name}"
            )
        if status is GoalStatus.PREEMPTED and handle.status is GoalStatus.ACTIVE:
            self._set(handle, GoalStatus.PREEMPTING, text)
        self._set(handle, status, text)
        self._send_result(handle, result)
        if (
            handle.task is not None
            and not handle.task.done()
            and handle.task is not asyncio.current_task()
        ):
            # the outcome was set from outside the execute task: stop it quietly
            handle.task.cancel()

    def _set(self, handle: ServerGoal[Any, Any, Any], status: GoalStatus, text: str) -> None:
        allowed = _SERVER_TRANSITIONS.get(handle.status, frozenset())
        if status not in allowed:
            raise InvalidGoalTransition(
                f"{self.name}: goal {handle.goal_id} cannot go "
                f"{handle.status.name} -> {status.name}"
            )
        handle.status = status
        handle.status_text = text
        if not status.is_terminal:
            self.transport.send_status(handle)

    def _send_result(self, handle: ServerGoal[Any, Any, Any], result: Message | None) -> None:
        if result is None or not isinstance(result, self.action_type.Result):
            if result is not None:
                self.log.warning(
                    "%s: result of type %s ignored, expected %s",
                    self.name,
                    type(result).__name__,
                    self.action_type.Result._type,
                )
            result = self.action_type.Result()
        self.transport.send_result(handle, result)
        self.goals.pop(handle.goal_id, None)

    def close(self) -> None:
        """Stop serving; the active goal's task is cancelled (ABORTED: shutting down)."""
        self.closed = True
        if self.pending is not None:
            pending, self.pending = self.pending, None
            self._set(pending, GoalStatus.RECALLED, "server shutting down")
            self._send_result(pending, None)
        if self.active is not None and self.active.task is not None:
            self.active.task.cancel()


# ---------------------------------------------------------------------------
# client side

_CLIENT_ORDER = {
    GoalStatus.PENDING: 0,
    GoalStatus.RECALLING: 1,
    GoalStatus.ACTIVE: 2,
    GoalStatus.PREEMPTING: 3,
}
_goal_counter = itertools.count(1)


def new_goal_id(node_name: str, stamp: float) -> str:
    """Unique goal ids in actionlib's style: node-counter-stamp."""
    return f"{node_name}-{next(_goal_counter)}-{stamp:.6f}"


class ClientGoal(Generic[G, R, F]):
    """A goal as its client sees it, until a terminal status."""

    def __init__(
        self,
        goal_id: str,
        goal: G,
        cancel: Callable[[ClientGoal[Any, Any, Any]], None],
        now: Callable[[], float],
        on_feedback: Callable[[ClientGoal[Any, Any, Any], Message], None] | None = None,
        on_status: Callable[[ClientGoal[Any, Any, Any]], None] | None = None,
    ) -> None:
        self.goal_id = goal_id
        self.goal: G = goal
        self.status = GoalStatus.PENDING
        self.status_text = ""
        self.result: R | None = None
        self.feedback: F | None = None
        self._cancel = cancel
        self._now = now
        self._on_feedback = on_feedback
        self._on_status = on_status
        self.sent_at = now()
        self.active_at: float | None = None
        self.done_at: float | None = None
        self.cancel_sent_at: float | None = None
        self._changed = asyncio.Event()

    @property
    def done(self) -> bool:
        """True once the result (or LOST) arrived: the status no longer changes."""
        return self.status.is_terminal

    @property
    def was_active(self) -> bool:
        """Whether the server ever started the goal; stays True after it ends."""
        return self.active_at is not None

    def cancel(self) -> None:
        """Ask the server to cancel (recall if pending, preempt if active)."""
        if self.done or self.cancel_sent_at is not None:
            return
        self.cancel_sent_at = self._now()
        self._cancel(self)

    # -- from the transport --------------------------------------------------
    def update_status(self, status: GoalStatus, text: str = "") -> None:
        """Apply a status update; stale or backward updates are ignored."""
        if self.done or status.is_terminal:
            return  # terminal states only arrive with the result
        if _CLIENT_ORDER[status] <= _CLIENT_ORDER[self.status]:  # both not terminal here
            return
        if status in (GoalStatus.ACTIVE, GoalStatus.PREEMPTING) and self.active_at is None:
            self.active_at = self._now()
        self.status = status
        self.status_text = text
        self._notify()

    def update_feedback(self, feedback: F) -> None:
        """Record feedback and call `on_feedback`; ignored once done, callback errors are logged."""
        if self.done:
            return
        self.feedback = feedback
        if self._on_feedback is not None:
            try:
                self._on_feedback(self, feedback)
            except Exception:
                logging.getLogger("cyborg.actions").exception("feedback callback failed")

    def update_result(self, status: GoalStatus, result: R | None, text: str = "") -> None:
        """Apply the terminal status and result; later updates are ignored. A finished outcome
        without an ACTIVE update before it still counts the goal as having been active."""
        if self.done:
            return
        if status in (GoalStatus.SUCCEEDED, GoalStatus.ABORTED, GoalStatus.PREEMPTED) and (
            self.active_at is None
        ):
            # the ACTIVE update was lost or overtaken (cf. ros/actionlib#206): it was active
            self.active_at = self._now()
        self.status = status
        self.status_text = text
        self.result = result
        self.done_at = self._now()
        self._notify()

    def lost(self, why: str) -> None:
        """The server vanished: the goal will never finish normally."""
        self.update_result(GoalStatus.LOST, None, why)

    def _notify(self) -> None:
        self._changed.set()
        if self._on_status is not None:
            try:
                self._on_status(self)
            except Exception:
                logging.getLogger("cyborg.actions").exception("status callback failed")

    # -- waiting -------------------------------------------------------------
    async def wait_for(self, predicate: Callable[[], bool], timeout: float | None) -> bool:
        """True once `predicate()` holds, rechecked on each status change; after `timeout`
        seconds, whatever it says then. `timeout` None waits forever."""

        async def waiter() -> None:
            while not predicate():
                self._changed.clear()
                await self._changed.wait()

        try:
            await asyncio.wait_for(waiter(), timeout)
        except TimeoutError:
            return predicate()
        return True

    async def wait_active(self, timeout: float | None = None) -> bool:
        """True once the goal is (or was) active."""
        return await self.wait_for(lambda: self.was_active or self.done, timeout) and (
            self.was_active
        )

    async def wait_done(self, timeout: float | None = None) -> bool:
        """True once the goal has a terminal status; False if `timeout` passes first."""
        return await self.wait_for(lambda: self.done, timeout)

    def __repr__(self) -> str:
        return f"ClientGoal({self.goal_id}, {self.status.name})"


def open_goal(
    client_name: str,
    action_type: type[ActionSpec],
    goal: Message,
    node_name: str,
    now: Callable[[], float],
    cancel: Callable[[ClientGoal[Any, Any, Any]], None],
    goals: dict[str, ClientGoal[Any, Any, Any]],
    on_feedback: Callable[[ClientGoal[Any, Any, Any], Message], None] | None,
    on_status: Callable[[ClientGoal[Any, Any, Any]], None] | None,
) -> ClientGoal[Any, Any, Any]:
    """A new client-side goal, entered in `goals` (whose finished goals are pruned).

    Shared by the adapters' `send_goal`; they then put the goal on their wire."""
    from cyborg.msgs.base import MessageError

    if not isinstance(goal, action_type.Goal):
        raise MessageError(f"{client_name} takes {action_type.Goal._type} goals")
    handle: ClientGoal[Any, Any, Any] = ClientGoal(
        new_goal_id(node_name, now()),
        goal,
        cancel,
        now,
        on_feedback=on_feedback,
        on_status=on_status,
    )
    for goal_id in [k for k, v in goals.items() if v.done]:
        del goals[goal_id]
    goals[handle.goal_id] = handle
    return handle
