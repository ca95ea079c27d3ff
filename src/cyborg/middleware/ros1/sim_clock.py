"""The simulated clock of a ROS 1 system: publishes `/clock` for `use_sim_time` nodes.

`cyborg ros up --sim-time` runs it as the node `cyborg_clock`. Simulated time
starts at `start` and runs `speed` times as fast as wall time, published at
`rate` Hz. `std_msgs/Float64` on `/cyborg_clock/set_time` (seconds since the
epoch) jumps the clock (nodes' periodic timers then catch up on the ticks
they missed); on `/cyborg_clock/set_speed` it changes the speed (0 holds the
clock: a scenario starts it once every node is up).
"""

from __future__ import annotations

import signal
import time
from typing import Any

from cyborg.launch.sim_clock import SimulatedClock
from cyborg.names import CLOCK, CLOCK_SET_SPEED, CLOCK_SET_TIME


def run_clock(start: float, speed: float = 1.0, rate: float = 100.0) -> None:
    """Publish `/clock` until SIGTERM/SIGINT (rospy's own signal handling ends it)."""
    import rospy
    from rosgraph_msgs.msg import Clock
    from std_msgs.msg import Float64

    rospy.init_node("cyborg_clock", disable_signals=True)
    for sig in (signal.SIGTERM, signal.SIGINT):
        signal.signal(sig, lambda *_: rospy.signal_shutdown("clock stopped"))
    clock = SimulatedClock(start, speed)
    pub = rospy.Publisher(CLOCK, Clock, queue_size=10, tcp_nodelay=True)

    def on_set(msg: Any) -> None:
        clock.jump(float(msg.data))

    def on_speed(msg: Any) -> None:
        clock.set_speed(float(msg.data))

    rospy.Subscriber(CLOCK_SET_TIME, Float64, on_set, queue_size=10, tcp_nodelay=True)
    rospy.Subscriber(CLOCK_SET_SPEED, Float64, on_speed, queue_size=10, tcp_nodelay=True)
    period = 1.0 / rate
    while not rospy.is_shutdown():
        pub.publish(Clock(clock=rospy.Time.from_sec(clock.now())))
        time.sleep(period)


def main(argv: list[str] | None = None) -> int:
    """Entry of the overlay's `cyborg_clock` script (roslaunch's ROS arguments are skipped)."""
    import argparse
    import sys

    parser = argparse.ArgumentParser(prog="cyborg_clock")
    parser.add_argument("--speed", type=float, default=1.0, help="0: held until set_speed")
    parser.add_argument("--start", type=float, help="seconds since the epoch (default: now)")
    args = parser.parse_args([a for a in (sys.argv[1:] if argv is None else argv) if ":=" not in a])
    run_clock(time.time() if args.start is None else args.start, args.speed)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
