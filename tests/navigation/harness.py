"""A navigation module on the embedded middleware with a small fake base and a
recorder standing in for the controller side (unit tests of the servers)."""

from __future__ import annotations

import datetime as dt
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from cyborg.middleware.embedded.system import EmbeddedNode, EmbeddedSystem
from cyborg.msgs.cyborg_controller import (
    EmotionalFeedback,
    EmotionalState,
    StateMachineAction,
    StateMachineGoal,
    SystemState,
)
from cyborg.msgs.geometry_msgs import Pose, PoseWithCovariance, PoseWithCovarianceStamped
from cyborg.msgs.move_base_msgs import MoveBaseAction, MoveBaseGoal
from cyborg.msgs.std_msgs import Empty, EmptyRequest, EmptyResponse, Header, String
from cyborg.navigation.database import NavigationDatabase
from cyborg.navigation.node import NavigationModule
from cyborg.node.actions import ClientGoal, ServerGoal
from cyborg.node.api import MessageInfo


class FakeBase:
    """rosarnl_node in a few lines: goals take `travel` s, `unreachable` ones abort."""

    def __init__(self, node: EmbeddedNode, travel: float = 3.0) -> None:
        self.node = node
        self.travel = travel
        self.unreachable: set[tuple[float, float]] = set()
        self.goals: list[MoveBaseGoal] = []
        self.cancelled = 0
        self.calls: list[str] = []
        self.wandering = False
        self._pose = node.publisher(
            "/rosarnl_node/amcl_pose", PoseWithCovarianceStamped, latch=True
        )
        node.action_server("/rosarnl_node/move_base", MoveBaseAction, self._move)
        node.serve("/rosarnl_node/wander", Empty, self._wander)
        node.serve("/rosarnl_node/stop", Empty, self._stop)
        self.put(0.0, 0.0)

    def put(self, x: float, y: float, yaw: float = 0.0) -> None:
        pose = Pose.from_xy_yaw(x, y, yaw)
        self._pose.publish(
            PoseWithCovarianceStamped(Header(frame_id="map"), PoseWithCovariance(pose))
        )

    async def _move(self, goal: ServerGoal[Any, Any, Any]) -> None:
        self.wandering = False
        target: MoveBaseGoal = goal.goal
        self.goals.append(target)
        where = (target.target_pose.pose.position.x, target.target_pose.pose.position.y)
        try:
            await self.node.sleep(self.travel)
        except BaseException:
            self.cancelled += 1
            raise
        if where in self.unreachable:
            goal.abort(text="Goal failed: no path to the goal")
            return
        self.put(*where)

    def _wander(self, request: EmptyRequest) -> EmptyResponse:
        self.calls.append("wander")
        self.wandering = True
        return EmptyResponse()

    def _stop(self, request: EmptyRequest) -> EmptyResponse:
        self.calls.append("stop")
        self.wandering = False
        return EmptyResponse()


@dataclass
class Recorder:
    events: list[str] = field(default_factory=list)
    speech: list[str] = field(default_factory=list)
    feedback: list[EmotionalFeedback] = field(default_factory=list)


class Harness:
    def __init__(self, tmp_path: Path, start: dt.datetime | None = None, **options: Any) -> None:
        self.system = EmbeddedSystem(seed=7, start=start)
        self.db = NavigationDatabase(tmp_path / "navigation.db")
        self.base = FakeBase(self.system.node("rosarnl_node"))
        self.test = self.system.node("test_controller")
        self.rec = Recorder()
        self.test.subscribe("/cyborg_controller/register_event", String, self._event)
        self.test.subscribe("/cyborg_text_to_speech/text_to_speech", String, self._speech)
        self.test.subscribe("/cyborg_controller/emotional_feedback", EmotionalFeedback, self._fb)
        self._state = self.test.publisher(
            "/cyborg_controller/state_change", SystemState, latch=True
        )
        self._emotion = self.test.publisher(
            "/cyborg_controller/emotional_state", EmotionalState, latch=True
        )
        self._text = self.test.publisher("/text_from_speech", String)
        options.setdefault("handover_timeout", 5.0)
        options.setdefault("answer_timeout", 10.0)
        self.module = NavigationModule(self.system.node("cyborg_navigation"), self.db, **options)
        self.ctx = self.module.ctx
        self.clients = {
            name: self.test.action_client(f"/cyborg_navigation/{name}", StateMachineAction)
            for name in ("planning", "moving", "talking")
        }
        self.system.run_for(0.1)

    def _event(self, msg: String, info: MessageInfo) -> None:
        self.rec.events.append(msg.data)

    def _speech(self, msg: String, info: MessageInfo) -> None:
        self.rec.speech.append(msg.data)

    def _fb(self, msg: EmotionalFeedback, info: MessageInfo) -> None:
        self.rec.feedback.append(msg)

    def state(self, state: str, event: str = "", previous: str = "idle") -> None:
        self._state.publish(SystemState(event, previous, state))
        self.system.run_for(0.05)

    def emotion(self, name: str) -> None:
        self._emotion.publish(EmotionalState(self.ctx.emotion, name, 0.0, 0.0, 0.0))
        self.system.run_for(0.05)

    def say(self, text: str) -> None:
        self._text.publish(String(text))
        self.system.run_for(0.05)

    def goal(self, server: str, event: str, previous: str = "idle") -> ClientGoal[Any, Any, Any]:
        current = f"navigation_{server}"
        handle = self.clients[server].send_goal(StateMachineGoal(previous, event, current))
        self.system.run_for(0.05)
        return handle

    def wait_event(self, name: str, timeout: float = 5.0) -> bool:
        return self.system.run_until(lambda: name in self.rec.events, timeout)

    def wait_done(self, handle: ClientGoal[Any, Any, Any], timeout: float = 30.0) -> bool:
        return self.system.run_until(lambda: handle.done, timeout)

    def place(self, name: str) -> Any:
        found = self.db.location(name)
        assert found is not None
        return found

    def close(self) -> None:
        self.system.shutdown()
        self.db.close()


def distance(goal: MoveBaseGoal, x: float, y: float) -> float:
    p = goal.target_pose.pose.position
    return math.hypot(p.x - x, p.y - y)
