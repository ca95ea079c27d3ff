"""What every middleware's action client does alike when it sends a goal.

A goal is opened (`cyborg.node.actions.open_goal`) before the middleware sees it;
with no reachable server it is LOST at once, on the next loop turn, so the
caller always gets its handle first.
"""

from __future__ import annotations

from abc import abstractmethod
from collections.abc import Callable
from typing import Any

from cyborg.msgs.base import ActionSpec, Message
from cyborg.node.actions import ClientGoal, open_goal
from cyborg.node.api import ActionClient, Node

GoalFeedback = Callable[[ClientGoal[Any, Any, Any], Message], None]
GoalStatusCallback = Callable[[ClientGoal[Any, Any, Any]], None]


class GoalClient(ActionClient):
    """An action client's shared goal opening; adapters send the goal itself."""

    name: str
    action_type: type[ActionSpec]
    goals: dict[str, ClientGoal[Any, Any, Any]]
    _node: Node

    @abstractmethod
    def _send_cancel(self, handle: ClientGoal[Any, Any, Any]) -> None: ...

    def _open(
        self,
        goal: Message,
        on_feedback: GoalFeedback | None,
        on_status: GoalStatusCallback | None,
        reachable: Callable[[], bool],
    ) -> tuple[ClientGoal[Any, Any, Any], bool]:
        """The goal's handle, and whether to send it: False when `reachable()` says no
        server takes it (the handle is then LOST on the next loop turn)."""
        node = self._node
        handle = open_goal(
            self.name,
            self.action_type,
            goal,
            node.name,
            node.clock.now,
            self._send_cancel,
            self.goals,
            on_feedback,
            on_status,
        )
        if not reachable():
            del self.goals[handle.goal_id]
            node.loop.call_soon(handle.lost, f"no action server {self.name}")
            return handle, False
        return handle, True

    async def wait_for_server(self, timeout: float) -> bool:
        return await self._node.wait_until(lambda: self.server_available, timeout)
