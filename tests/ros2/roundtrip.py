"""Two ROS 2 processes exchange cyborg_controller messages (run with the ROS 2 env's python).

`listener`: answers every SystemState on /roundtrip/ping with a Transition on /roundtrip/pong
that carries the ping's fields back (event, from/to state as one-element arrays), and exits
after answering once and seeing the talker leave. `talker N`: publishes SystemState pings
until N pongs with matching fields came back, prints one JSON line per pong, exits 0; exits
1 after 60 s without them.
"""

from __future__ import annotations

import json
import sys
import time

import rclpy
from cyborg_controller.msg import SystemState, Transition
from rclpy.node import Node

PING = "/roundtrip/ping"
PONG = "/roundtrip/pong"


def listener() -> int:
    rclpy.init()
    node = Node("roundtrip_listener")
    pub = node.create_publisher(Transition, PONG, 10)
    answered = [0]

    def on_ping(msg: SystemState) -> None:
        pub.publish(
            Transition(
                event=msg.event,
                sender="roundtrip_listener",
                from_states=[msg.from_system_state],
                to_states=[msg.to_system_state],
                stamp=time.time(),
            )
        )
        answered[0] += 1

    node.create_subscription(SystemState, PING, on_ping, 10)
    deadline = time.monotonic() + 90
    while time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.1)
        if answered[0] and node.count_subscribers(PONG) == 0:
            break  # the talker got its answers and left
    node.destroy_node()
    rclpy.shutdown()
    return 0 if answered[0] else 1


def talker(wanted: int) -> int:
    rclpy.init()
    node = Node("roundtrip_talker")
    pub = node.create_publisher(SystemState, PING, 10)
    got: list[Transition] = []
    node.create_subscription(Transition, PONG, got.append, 10)
    sent = 0
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and len(got) < wanted:
        pub.publish(SystemState(event=f"ev{sent}", from_system_state="idle", to_system_state="x"))
        sent += 1
        rclpy.spin_once(node, timeout_sec=0.2)
    for msg in got[:wanted]:
        print(
            json.dumps(
                {
                    "event": msg.event,
                    "sender": msg.sender,
                    "from": list(msg.from_states),
                    "to": list(msg.to_states),
                }
            )
        )
    node.destroy_node()
    rclpy.shutdown()
    return 0 if len(got) >= wanted else 1


if __name__ == "__main__":
    if sys.argv[1] == "listener":
        sys.exit(listener())
    sys.exit(talker(int(sys.argv[2])))
