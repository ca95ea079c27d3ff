"""QoS chosen per topic (the table is in docs/ros2.md).

- a latched topic (`cyborg.names.LATCHED`: state_change, transition, emotional
  state, the behaviour, the base's state, the map; or a publisher with `latch=True`
  and a subscriber with `latched=True`) and the parameter stream:
  RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1 (parameters: 100 per writer), so a
  node that joins late gets the last value at once, as a ROS 1 latched topic
  does;
- `/clock`: BEST_EFFORT, VOLATILE, KEEP_LAST 1 for subscribers (only the newest
  tick matters; it matches a reliable or best-effort clock publisher), RELIABLE
  KEEP_LAST 10 for our clock publisher;
- everything else (events, speech, feedback, commands): RELIABLE, VOLATILE,
  KEEP_LAST of the depth asked for (a subscriber asks for its queue size, 100 by
  default, plus `topics.READER_HEADROOM`), like a ROS 1 topic with its queue;
- actions and services: rclpy's defaults (`rclpy.action` status is
  transient-local).
"""

from __future__ import annotations

from typing import Any

from cyborg.names import CLOCK, LATCHED, PARAMETERS

PARAMETER_DEPTH = 100


def topic_qos(topic: str, *, latch: bool = False, depth: int = 100, publisher: bool) -> Any:
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    if topic == CLOCK:
        reliability = ReliabilityPolicy.RELIABLE if publisher else ReliabilityPolicy.BEST_EFFORT
        return QoSProfile(
            history=HistoryPolicy.KEEP_LAST,
            depth=10 if publisher else 1,
            reliability=reliability,
            durability=DurabilityPolicy.VOLATILE,
        )
    if topic == PARAMETERS:
        return QoSProfile(
            history=HistoryPolicy.KEEP_LAST,
            depth=PARAMETER_DEPTH,
            reliability=ReliabilityPolicy.RELIABLE,
            durability=DurabilityPolicy.TRANSIENT_LOCAL,
        )
    latch = latch or topic in LATCHED
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=1 if latch and publisher else max(1, depth),
        reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latch else DurabilityPolicy.VOLATILE,
    )
