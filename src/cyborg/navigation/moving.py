"""The moving state: drive the base to the planned place, or wander (thesis fig. 7.3).

The base is reached only through its interface (`base_interface.py`): the
simulated base's rosarnl one (action `move_base`, services `wander` and `stop`) or
a real Nav2's (action `/navigate_to_pose`; it stops by the goal's cancel and cannot
wander). A trip Nav2 gives up on aborts the state with Nav2's error code and message;
Nav2 not running aborts it at once, naming the action server it did not find.
Leaving the state in any way (arrival, failure, preemption) leaves the base idle:
the goal is cancelled, wandering stopped. While moving, the pleasantness of the place
(the target, or when wandering the
nearest known place) is fed back as pleasure. A wander lasts at least `MIN_WANDER`
seconds, then as long as the emotion is bored, curious or unconcerned.

`halt()` stops the base at once, whatever the controller is doing: the node calls
it when it hears "stop" (the words or the `stop` event), before the controller's
transition preempts this state.

A new destination on the way (`ctx.retargeting`, set by the node when it sends
the command) is the one exception to "leaving leaves the base idle": the goal of
the old trip is left running while planning decides, and the next trip's goal
replaces it, so the robot does not stop in between. If the behaviour goes
anywhere but on to the next trip, `stop_coasting()` (called by the node on the
state change) stops the base.
"""

from __future__ import annotations

import asyncio
import math
from collections.abc import Callable, Sequence
from typing import Any

from cyborg.msgs.actionlib_msgs import GoalStatus
from cyborg.msgs.cyborg_controller import StateMachineResult
from cyborg.msgs.geometry_msgs import Pose, PoseStamped
from cyborg.msgs.std_msgs import Empty, EmptyRequest, Header
from cyborg.names import WANDERING
from cyborg.navigation.base_interface import ROSARNL, BaseInterface
from cyborg.navigation.context import NavigationContext, Outputs
from cyborg.navigation.models import Location
from cyborg.navigation.planning import WANDER_EMOTIONS
from cyborg.node.actions import ServerGoal
from cyborg.node.api import Node, ServiceError

WANDERING_COMPLETED = "navigation_wandering_completed"
MIN_WANDER = 15.0
"""Seconds a wander lasts at least, whatever the emotion does meanwhile. The reward of
choosing to wander often lifts the mood out of bored / unconcerned at once; without a
floor the robot set off and stopped within two seconds (and whether it did depended on
which message came first between processes)."""


class MovingServer:
    """The `navigation_moving` action server."""

    def __init__(
        self,
        node: Node,
        ctx: NavigationContext,
        out: Outputs,
        places: Callable[[], Sequence[Location]],
        *,
        base: BaseInterface = ROSARNL,
        server_timeout: float = 5.0,
        handover_timeout: float = 10.0,
        feedback_period: float = 5.0,
        pleasure_gain: float = 0.03,
        nearby: float = 5.0,
        poll: float = 0.5,
        min_wander: float = MIN_WANDER,
    ) -> None:
        self.node = node
        self.ctx = ctx
        self.out = out
        self._places = places
        self.base = base
        self.client = node.action_client(base.move_action, base.action_type)
        # known from the start, so a reader (the conversation, `rosparam get`) finds it
        # before the first wander, and the node's parameters do not change with its history
        node.set_param(WANDERING, False)
        self.server_timeout = server_timeout
        self.handover_timeout = handover_timeout
        self.feedback_period = feedback_period
        self.pleasure_gain = pleasure_gain
        self.nearby = nearby
        self.poll = poll
        self.min_wander = min_wander
        self._handle: Any = None
        """The base's goal of the current trip, while it runs."""
        self._halted: asyncio.Event | None = None
        """Set by `halt()` while this state runs."""
        self.halts = 0
        self.coasting: Any = None
        """The old trip's goal, left running after a new destination was asked for."""
        self._after_wander: str | None = None
        """The event that ends the current wander early, sent right after it ends."""

    def halt(self) -> None:
        """Stop the base now: cancel the trip's goal and call the base's stop service."""
        self.halts += 1
        if self._halted is not None:
            self._halted.set()
        self.ctx.retargeting = False
        for handle in (self._handle, self.coasting):
            if handle is not None and not handle.done:
                handle.cancel()
        self.coasting = None
        self.node.spawn(self._stop(), name="navigation:halt")

    def end_wander(self, then: str) -> None:
        """End the current wander now and send `then` right after its
        `navigation_wandering_completed`: the controller takes both in order (idle, then
        `then` from idle), so nothing of the robot's own gets in between. The schedule
        uses it: an appointment ends passing time, with the behaviour's own transitions."""
        self._after_wander = then

    def stop_coasting(self) -> None:
        """The behaviour did not go on to a new trip after a change of destination:
        the old trip's goal must not drive the base on alone."""
        self.ctx.retargeting = False
        handle, self.coasting = self.coasting, None
        if handle is not None and not handle.done:
            self.node.log.info("moving: no new trip after the change of destination: stop")
            handle.cancel()
            self.node.spawn(self._stop(), name="navigation:stop-coasting")

    async def _halted_result(self, goal: ServerGoal[Any, Any, Any]) -> StateMachineResult | None:
        """After a halt: the controller's `stop` transition preempts this state soon;
        if it does not come, the state ends (stopped, not stuck)."""
        await self.node.sleep(self.handover_timeout)
        return self._abort(goal, "stopped by the user")

    async def execute(self, goal: ServerGoal[Any, Any, Any]) -> StateMachineResult | None:
        self._halted = asyncio.Event()
        try:
            if self.ctx.wander:
                return await self._wander(goal)
            place = self.ctx.target
            if place is None:
                return self._abort(goal, "no place was planned")
            return await self._drive(goal, place)
        finally:
            self._halted = None

    def _was_halted(self) -> bool:
        return self._halted is not None and self._halted.is_set()

    def _abort(self, goal: ServerGoal[Any, Any, Any], why: str) -> StateMachineResult | None:
        self.node.log.warning("moving: %s", why)
        goal.abort(StateMachineResult("aborted", why), why)
        return None

    def _pleasure(self, pleasantness: float) -> None:
        self.out.feedback(self.pleasure_gain * pleasantness, 0.0, 0.0)

    # -- to a place ------------------------------------------------------------
    async def _drive(
        self, goal: ServerGoal[Any, Any, Any], place: Location
    ) -> StateMachineResult | None:
        base = self.base
        if not await self.client.wait_for_server(self.server_timeout):
            return self._abort(goal, base.absent())
        target = base.goal(
            PoseStamped(
                Header(stamp=self.node.now(), frame_id="map"),
                Pose.from_xy_yaw(place.x, place.y, math.radians(place.heading)),
            )
        )
        handle = self.client.send_goal(target)  # replaces a goal left coasting
        self._handle = handle
        self.coasting = None
        self.ctx.retargeting = False
        timer = self.node.every(self.feedback_period, lambda: self._pleasure(place.pleasantness))
        try:
            await handle.wait_done()
        finally:
            timer.cancel()
            self._handle = None
            if not handle.done:
                if self.ctx.retargeting:
                    self.coasting = handle  # replaced by the next trip's goal
                else:
                    handle.cancel()  # preempted: the base must not drive on
        if handle.status is GoalStatus.SUCCEEDED:
            return StateMachineResult("succeeded", f"arrived at {place.name}")
        if self._was_halted():
            return await self._halted_result(goal)
        why = base.failure(handle.result) or handle.status_text or handle.status.name.lower()
        return self._abort(goal, f"could not reach {place.name}: {why}")

    @property
    def progress(self) -> Any:
        """The base's latest feedback of the trip under way (Nav2's distance and time
        left), or None."""
        handle = self._handle
        return None if handle is None else handle.feedback

    # -- wandering -------------------------------------------------------------
    async def _wander(self, goal: ServerGoal[Any, Any, Any]) -> StateMachineResult | None:
        service = self.base.wander_service
        if service is None:
            return self._abort(goal, f"{self.base.label} cannot wander")
        try:
            await self.node.call(service, Empty, EmptyRequest(), self.server_timeout)
        except ServiceError as exc:
            return self._abort(goal, f"the base cannot wander: {exc}")
        stopped = False
        self._after_wander = None
        self.node.set_param(WANDERING, True)
        try:
            last_feedback = began = self.node.now()
            while self._after_wander is None and (
                self.ctx.emotion in WANDER_EMOTIONS or self.node.now() - began < self.min_wander
            ):
                if self._was_halted():
                    stopped = True  # halt() stopped the base
                    return await self._halted_result(goal)
                await self.node.sleep(self.poll)
                if self.node.now() - last_feedback >= self.feedback_period:
                    last_feedback = self.node.now()
                    self._nearby_feedback()
            await self._stop()
            stopped = True
            self.out.emit(WANDERING_COMPLETED)
            then, self._after_wander = self._after_wander, None
            if then is not None:
                self.out.emit(then)
            await self.node.sleep(self.handover_timeout)
            return self._abort(goal, f"the controller did not take {WANDERING_COMPLETED}")
        finally:
            self.node.set_param(WANDERING, False)
            if not stopped:
                self.node.spawn(self._stop(), name="navigation:stop-wander")

    async def _stop(self) -> None:
        service = self.base.stop_service
        if service is None:
            return  # the goal's cancel stops it
        try:
            await self.node.call(service, Empty, EmptyRequest(), self.server_timeout)
        except ServiceError as exc:
            self.node.log.warning("moving: could not stop the base: %r", exc)

    def _nearby_feedback(self) -> None:
        here = self.ctx.position
        if here is None:
            return
        try:
            places = self._places()
        except Exception as exc:
            self.node.log.warning("moving: no places for feedback: %s", exc)
            return
        near = [(math.dist(here, (p.x, p.y)), p) for p in places]
        near = [(d, p) for d, p in near if d <= self.nearby]
        if near:
            self._pleasure(min(near, key=lambda item: item[0])[1].pleasantness)
