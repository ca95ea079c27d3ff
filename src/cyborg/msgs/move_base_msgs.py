"""move_base_msgs/MoveBaseAction: what rosarnl_node's move_base server speaks."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

from cyborg.msgs.base import ActionSpec, Message
from cyborg.msgs.geometry_msgs import PoseStamped


@dataclass(frozen=True, slots=True)
class MoveBaseGoal(Message):
    _type: ClassVar[str] = "move_base_msgs/MoveBaseGoal"
    _slot_types: ClassVar[tuple[str, ...]] = ("geometry_msgs/PoseStamped",)
    target_pose: PoseStamped = field(default_factory=PoseStamped)


@dataclass(frozen=True, slots=True)
class MoveBaseResult(Message):
    _type: ClassVar[str] = "move_base_msgs/MoveBaseResult"


@dataclass(frozen=True, slots=True)
class MoveBaseFeedback(Message):
    _type: ClassVar[str] = "move_base_msgs/MoveBaseFeedback"
    _slot_types: ClassVar[tuple[str, ...]] = ("geometry_msgs/PoseStamped",)
    base_position: PoseStamped = field(default_factory=PoseStamped)


class MoveBaseAction(ActionSpec):
    _type = "move_base_msgs/MoveBaseAction"
    Goal = MoveBaseGoal
    Result = MoveBaseResult
    Feedback = MoveBaseFeedback
