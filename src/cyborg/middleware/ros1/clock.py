"""Simulated time on ROS 1: `/clock` drives the process's `SimTimeLoop`."""

from __future__ import annotations

from typing import Any

from cyborg.middleware.sim_loop import SimTimeLoop
from cyborg.names import CLOCK


def follow_clock(loop: SimTimeLoop) -> Any:
    """Subscribe to `/clock` and drive `loop` by it; returns the rospy subscriber."""
    import rospy
    from rosgraph_msgs.msg import Clock as ClockMsg

    def on_clock(msg: Any) -> None:
        loop.advance(msg.clock.to_sec())

    return rospy.Subscriber(CLOCK, ClockMsg, on_clock, queue_size=1, tcp_nodelay=True)
