"""Which base the navigation module drives: the simulated Pioneer (rosarnl) or a real Nav2.

Both take a pose goal and report the trip; they differ in names and in what else they
offer. The module is pointed at one by its `base` option (`cyborg ros2 up --base nav2`):

- `rosarnl` (the default): goal `/rosarnl_node/move_base` (MoveBase; NavigateToPose on
  ROS 2), pose `/rosarnl_node/amcl_pose`, the map file the system was started with,
  services `/rosarnl_node/wander` and `/rosarnl_node/stop`.
- `nav2`: goal `/navigate_to_pose` (nav2_msgs NavigateToPose, bt_navigator's name), pose
  `/amcl_pose` (Nav2's AMCL), map `/map` (map_server, transient local); no wander and no
  stop service: the goal's cancel stops it, and a wander aborts at once ("Nav2 cannot
  wander").

Nav2 reports the distance and time left in its feedback, and why it gave up in its result
(`error_code`, `error_msg`): the module tells "how long" from the former, and a failed
trip's state aborts with the latter as its reason (logged; the robot says it is stuck).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from cyborg.errors import CyborgError
from cyborg.msgs.base import ActionSpec, Message
from cyborg.msgs.geometry_msgs import PoseStamped
from cyborg.msgs.move_base_msgs import MoveBaseAction, MoveBaseGoal
from cyborg.msgs.nav2_msgs import NavigateToPoseAction, NavigateToPoseGoal
from cyborg.names import BASE_MOVE, BASE_POSE, BASE_STOP, BASE_WANDER, MAP, NAV2_NAVIGATE_TO_POSE


@dataclass(frozen=True)
class BaseInterface:
    """The names and types of one base's interface."""

    name: str
    """The `base` option's value."""
    label: str
    """How messages name it ("the base", "Nav2")."""
    move_action: str
    action_type: type[ActionSpec]
    goal: Callable[[PoseStamped], Message]
    pose_topic: str
    wander_service: str | None
    """None: the base cannot wander."""
    stop_service: str | None
    """None: cancelling the goal is how it stops."""
    map_topic: str | None
    """None: the module plans on the map file the system was started with."""

    def absent(self) -> str:
        """Why a trip cannot start when the base's action server is not there."""
        if self.name == "nav2":
            return f"Nav2 is not running: no action server {self.move_action}"
        return f"the base ({self.move_action}) is not available"

    def failure(self, result: Any) -> str:
        """Why the base gave up, from its result (Nav2's error code and message)."""
        code = getattr(result, "error_code", 0)
        text = getattr(result, "error_msg", "")
        if not code and not text:
            return ""
        return f"{self.label} error {code}: {text}" if text else f"{self.label} error {code}"


ROSARNL = BaseInterface(
    name="rosarnl",
    label="the base",
    move_action=BASE_MOVE,
    action_type=MoveBaseAction,
    goal=MoveBaseGoal,
    pose_topic=BASE_POSE,
    wander_service=BASE_WANDER,
    stop_service=BASE_STOP,
    map_topic=None,
)
NAV2 = BaseInterface(
    name="nav2",
    label="Nav2",
    move_action=NAV2_NAVIGATE_TO_POSE,
    action_type=NavigateToPoseAction,
    goal=lambda pose: NavigateToPoseGoal(pose, ""),
    pose_topic="/amcl_pose",
    wander_service=None,
    stop_service=None,
    map_topic=MAP,
)
BASES: dict[str, BaseInterface] = {b.name: b for b in (ROSARNL, NAV2)}


def base_interface(name: str) -> BaseInterface:
    """The base called `name`, or CyborgError naming the known ones."""
    try:
        return BASES[name]
    except KeyError:
        raise CyborgError(f"unknown base {name!r} (known: {', '.join(BASES)})") from None
