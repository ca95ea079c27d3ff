"""The ROS 2 greeter's watcher (run as `cyborg ros2 run watch_ros2.py`): says "good morning"
as a user would, every 3 s, until the controller has entered the greeter's state and left
it again, the greeting done (exit 0)."""

from __future__ import annotations

import sys
import time

import rclpy
from cyborg_controller.msg import SystemState
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile
from std_msgs.msg import String


def main(timeout: float = 60.0) -> int:
    rclpy.init()
    node = Node("readme_watcher")
    seen: list[str] = []
    latched = QoSProfile(depth=10, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    node.create_subscription(
        SystemState,
        "/cyborg_controller/state_change",
        lambda m: seen.append(f"{m.event} {m.from_system_state}->{m.to_system_state}"),
        latched,
    )
    say = node.create_publisher(String, "/text_from_speech", 10)
    deadline = time.monotonic() + timeout
    next_say = time.monotonic() + 2.0
    try:
        while time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.2)
            entered = [s for s in seen if s.endswith("->greeter")]
            left = [s for s in seen if " greeter->" in s]
            if entered and left:  # the greeting done: the README's flow is complete
                print("ENTERED", entered[0], "LEFT", left[0], flush=True)
                return 0
            if time.monotonic() >= next_say and not entered:
                say.publish(String(data="good morning"))
                next_say = time.monotonic() + 3.0
        print("NOT ENTERED; state changes seen:", seen, flush=True)
        return 1
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    sys.exit(main())
