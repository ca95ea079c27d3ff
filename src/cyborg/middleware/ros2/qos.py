"""QoS chosen per topic (the table is in docs/ros2.md).

- a latched topic (`LATCHED_TOPICS`: state_change, transition, emotional state,
  the base's state; or a publisher with `latch=True`) and the parameter stream:
  RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1 (parameters: 100 per writer), so a
  node that joins late gets the last value at once, as a ROS 1 latched topic
  does;
- `/clock`: BEST_EFFORT, VOLATILE, KEEP_LAST 1 for subscribers (only the newest
  tick matters; it matches a reliable or best-effort clock publisher), RELIABLE
  KEEP_LAST 10 for our clock publisher;
- everything else (events, speech, feedback, commands): RELIABLE, VOLATILE,
  KEEP_LAST of the subscriber's queue size (100 by default), like a ROS 1 topic
  with its queue;
- actions and services: rclpy's defaults (`rclpy.action` status is
  transient-local).
"""

from __future__ import annotations

from typing import Any

CLOCK_TOPIC = "/clock"
LATCHED_TOPICS = frozenset(
    {
        "/cyborg_controller/state_change",
        "/cyborg_controller/state_resources",
        "/cyborg_controller/transition",
        "/cyborg_controller/emotional_state",
        "/cyborg_controller/emotional_controller_status",
        "/rosarnl_node/current_goal",
        "/rosarnl_node/arnl_path_state",
        "/rosarnl_node/battery_status",
        "/map",
    }
)
"""Topics whose publishers latch: subscribers must ask for TRANSIENT_LOCAL to get the last
value (a transient-local reader does not match a volatile writer, so both sides of these
topics are transient-local, whatever a publisher says)."""
PARAMETER_TOPIC = "/cyborg/parameters"
PARAMETER_DEPTH = 100


def topic_qos(topic: str, *, latch: bool = False, depth: int = 100, publisher: bool) -> Any:
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    if topic == CLOCK_TOPIC:
        reliability = ReliabilityPolicy.RELIABLE if publisher else ReliabilityPolicy.BEST_EFFORT
        return QoSProfile(
            history=HistoryPolicy.KEEP_LAST,
            depth=10 if publisher else 1,
            reliability=reliability,
            durability=DurabilityPolicy.VOLATILE,
        )
    if topic == PARAMETER_TOPIC:
        return QoSProfile(
            history=HistoryPolicy.KEEP_LAST,
            depth=PARAMETER_DEPTH,
            reliability=ReliabilityPolicy.RELIABLE,
            durability=DurabilityPolicy.TRANSIENT_LOCAL,
        )
    latch = latch if publisher else False
    latch = latch or topic in LATCHED_TOPICS
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=1 if latch and publisher else max(1, depth),
        reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latch else DurabilityPolicy.VOLATILE,
    )
