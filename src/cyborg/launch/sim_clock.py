"""The simulated clock a middleware's nodes follow, and its control topics.

The clock process (`cyborg ros clock`, `cyborg ros2 clock`) publishes `/clock`
for `use_sim_time` nodes. Simulated time starts at `start` and runs `speed`
times as fast as wall time. `std_msgs/Float64` on `/cyborg_clock/set_time`
(seconds since the epoch) jumps the clock (nodes' periodic timers then catch up
on the ticks they missed); on `/cyborg_clock/set_speed` it changes the speed
(0 holds the clock: a scenario starts it once every node is up).
"""

from __future__ import annotations

import threading
import time


class SimulatedClock:
    """Simulated seconds = start + speed * elapsed wall time; speed 0 holds the clock."""

    def __init__(self, start: float, speed: float = 1.0) -> None:
        if not speed >= 0:
            raise ValueError(f"clock speed must not be negative, got {speed!r}")
        self.speed = speed
        self._lock = threading.Lock()
        self._base_sim = start
        self._base_wall = time.monotonic()

    def now(self) -> float:
        with self._lock:
            return self._base_sim + (time.monotonic() - self._base_wall) * self.speed

    def jump(self, to: float) -> None:
        with self._lock:
            self._base_sim = to
            self._base_wall = time.monotonic()

    def set_speed(self, speed: float) -> None:
        if not speed >= 0:
            return
        now = self.now()
        with self._lock:
            self._base_sim, self._base_wall, self.speed = now, time.monotonic(), speed
