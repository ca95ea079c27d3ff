"""One active leaf state's module: wait for its server, send the goal, follow it.

A runner turns its goal's end into an outcome event (`succeeded` or `aborted`)
for the controller, and stops its module on a transition with a bounded wait:
a module that does not confirm the cancel in time is abandoned.
"""

from __future__ import annotations

import asyncio
import itertools
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from cyborg.behaviour.model import StateSpec
from cyborg.msgs.actionlib_msgs import GoalStatus
from cyborg.msgs.cyborg_controller import StateMachineAction, StateMachineGoal
from cyborg.node.actions import ClientGoal
from cyborg.node.api import ActionClient, Node

_tokens = itertools.count(1)


@dataclass(frozen=True, slots=True)
class Outcome:
    """A module's goal ended: the event to fire, from which leaf, and why."""

    event: str
    leaf: str
    token: int
    note: str


class LeafRunner:
    def __init__(
        self,
        node: Node,
        spec: StateSpec,
        client: ActionClient | None,
        post: Callable[[Outcome], None],
        on_active: Callable[[LeafRunner], None] | None = None,
    ) -> None:
        self.node = node
        self.spec = spec
        self.client = client
        self._post = post
        self._on_active = on_active
        self.token = next(_tokens)
        self.goal: ClientGoal[Any, Any, Any] | None = None
        self.task: asyncio.Task[None] | None = None
        self.stopping = False
        self.entered_at = node.now()
        self._deadline: asyncio.TimerHandle | None = None
        self._reported = False
        """An outcome was posted: the goal's later end (e.g. the cancel after max_duration)
        is not a second one."""

    def start(self, goal: StateMachineGoal) -> None:
        if self.client is None:
            return  # a leaf without module: it only waits for events
        self.task = self.node.spawn(self._run(goal), name=f"runner:{self.spec.name}")
        limit = self.spec.limits.max_duration
        if limit is not None:
            self._deadline = self.node.call_later(limit, self._expire)

    async def _run(self, goal: StateMachineGoal) -> None:
        assert self.client is not None
        limits = self.spec.limits
        if not self.client.server_available and not await self.client.wait_for_server(
            limits.server_timeout
        ):
            self._finish(
                "aborted",
                f"action server {self.client.name} not reachable "
                f"within {limits.server_timeout:g} s",
            )
            return
        if self.stopping:
            return
        self.goal = self.client.send_goal(goal, on_status=self._status)

    def _status(self, goal: ClientGoal[Any, Any, Any]) -> None:
        if goal is not self.goal:
            return
        if goal.status is GoalStatus.ACTIVE and self._on_active is not None:
            self._on_active(self)
        if not goal.done or self.stopping:
            return
        if goal.status is GoalStatus.SUCCEEDED:
            self._finish("succeeded", goal.status_text)
        else:
            self._finish(
                "aborted", f"goal {goal.status.name.lower()}: {goal.status_text}".rstrip(": ")
            )

    def _expire(self) -> None:
        if self.stopping:
            return
        self.node.log.warning(
            "state %s exceeded its max_duration of %g s: aborting its module",
            self.spec.name,
            self.spec.limits.max_duration,
        )
        if self.goal is not None:
            self.goal.cancel()
        self._finish("aborted", f"exceeded max_duration {self.spec.limits.max_duration:g} s")

    def _finish(self, event: str, note: str) -> None:
        if self._reported:
            return
        self._reported = True
        if self._deadline is not None:
            self._deadline.cancel()
            self._deadline = None
        self._post(Outcome(event, self.spec.name, self.token, note))

    async def stop(self) -> tuple[float, bool]:
        """Preempt the module; returns (seconds waited, whether it confirmed in time)."""
        self.stopping = True
        if self._deadline is not None:
            self._deadline.cancel()
        if self.task is not None and not self.task.done():
            self.task.cancel()
        goal = self.goal
        if goal is None or goal.done:
            return 0.0, True
        start = self.node.now()
        goal.cancel()
        confirmed = await goal.wait_done(self.spec.limits.preempt_timeout)
        waited = self.node.now() - start
        if not confirmed:
            self.node.log.warning(
                "module of state %s did not confirm the cancel within its preempt_timeout of "
                "%g s: abandoned, its resources revoked; if the module checks for preemption "
                "less often, give the state a longer one (limits: {preempt_timeout: SECONDS})",
                self.spec.name,
                self.spec.limits.preempt_timeout,
            )
        return waited, confirmed


def state_machine_client(node: Node, action: str) -> ActionClient:
    return node.action_client(
        action if action.startswith("/") else "/" + action, StateMachineAction
    )
