"""nav2_msgs/action/NavigateToPose: the action a real Nav2 stack serves (bt_navigator).

Field for field Nav2's own definition (src/cyborg/data/ros2/nav2_msgs, Jazzy's file), so
that the navigation module drives Nav2 with its goal and reads its feedback
(`distance_remaining`, `estimated_time_remaining`, ...) and its result's error code and
message. The simulated base keeps `move_base_msgs/MoveBaseAction` (rosarnl's interface).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

from cyborg.msgs.base import ActionSpec, Message
from cyborg.msgs.geometry_msgs import PoseStamped


@dataclass(frozen=True, slots=True)
class NavigateToPoseGoal(Message):
    _type: ClassVar[str] = "nav2_msgs/NavigateToPoseGoal"
    _slot_types: ClassVar[tuple[str, ...]] = ("geometry_msgs/PoseStamped", "string")
    pose: PoseStamped = field(default_factory=PoseStamped)
    behavior_tree: str = ""
    """Empty: Nav2's default behaviour tree."""


@dataclass(frozen=True, slots=True)
class NavigateToPoseResult(Message):
    _type: ClassVar[str] = "nav2_msgs/NavigateToPoseResult"
    _slot_types: ClassVar[tuple[str, ...]] = ("uint16", "string")
    NONE: ClassVar[int] = 0
    error_code: int = 0
    error_msg: str = ""


@dataclass(frozen=True, slots=True)
class NavigateToPoseFeedback(Message):
    _type: ClassVar[str] = "nav2_msgs/NavigateToPoseFeedback"
    _slot_types: ClassVar[tuple[str, ...]] = (
        "geometry_msgs/PoseStamped",
        "duration",
        "duration",
        "int16",
        "float32",
    )
    current_pose: PoseStamped = field(default_factory=PoseStamped)
    navigation_time: float = 0.0
    estimated_time_remaining: float = 0.0
    number_of_recoveries: int = 0
    distance_remaining: float = 0.0


class NavigateToPoseAction(ActionSpec):
    _type = "nav2_msgs/NavigateToPoseAction"
    Goal = NavigateToPoseGoal
    Result = NavigateToPoseResult
    Feedback = NavigateToPoseFeedback
