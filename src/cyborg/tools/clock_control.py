"""The simulated clock as an operator sees and steers it: pause, step and speed.

For an embedded run the clock is the `VirtualTimeLoop` itself: pausing holds
its time (sockets are still served, so the page can resume it), a step runs
that many simulated seconds flat out and holds again, and the speed is the
loop's `rate` (None: as fast as the CPU allows). On ROS simulated time (a
`SimTimeLoop` following `/clock`) pause and speed go to the clock process as
`/cyborg_clock/set_speed` (0 holds it), and the speed shown is measured from
the clock's progress; a step needs the embedded loop. On wall time the clock is
shown but cannot be steered, and `status()` says so (`simulated`: False), so the page
labels it "wall clock", not "sim clock".
"""

from __future__ import annotations

import asyncio
import time
from collections.abc import Callable
from typing import Any

from cyborg.middleware.embedded.virtual_loop import VirtualTimeLoop
from cyborg.middleware.sim_loop import SimTimeLoop

MAX_STEP = 3600.0
MAX_SPEED = 1000.0


class ClockControl:
    def __init__(
        self,
        loop: asyncio.AbstractEventLoop,
        publish_speed: Callable[[float], None] | None = None,
    ) -> None:
        self.loop = loop
        self.publish_speed = publish_speed if isinstance(loop, SimTimeLoop) else None
        """Sends `/cyborg_clock/set_speed` (ROS simulated time only)."""
        self._paused = False
        self._speed: float | None = None
        self._mark: tuple[float, float] | None = None
        self._measured: float | None = None

    @property
    def controllable(self) -> bool:
        return isinstance(self.loop, VirtualTimeLoop) or self.publish_speed is not None

    def _measure(self) -> float | None:
        """Simulated seconds per wall second over the last second or more of wall time."""
        wall, sim = time.monotonic(), self.loop.time()
        if self._mark is None:
            self._mark = (wall, sim)
        elif wall - self._mark[0] >= 1.0:
            self._measured = round((sim - self._mark[1]) / (wall - self._mark[0]), 2)
            self._mark = (wall, sim)
        return self._measured

    @property
    def simulated(self) -> bool:
        """Whether the clock shown is simulated time (the embedded virtual loop, or ROS
        `/clock`), not the wall clock (ROS without `use_sim_time`, an embedded wall run)."""
        return isinstance(self.loop, VirtualTimeLoop | SimTimeLoop)

    def status(self, now: float) -> dict[str, Any]:
        """What the page shows: the time, whether it is simulated, held or not, the speed."""
        return {**self._status(now), "simulated": self.simulated}

    def _status(self, now: float) -> dict[str, Any]:
        loop = self.loop
        if self.publish_speed is not None:
            measured = self._measure()
            return {
                "now": now,
                "controllable": True,
                "kind": "ros",
                "paused": self._paused,
                "speed": measured if measured is not None else self._speed or 1.0,
                "step_left": 0.0,
            }
        if not isinstance(loop, VirtualTimeLoop):
            return {"now": now, "controllable": False, "paused": False, "speed": 1.0}
        return {
            "now": now,
            "controllable": True,
            "kind": "embedded",
            "paused": loop.paused,
            "speed": loop.rate,
            "step_left": round(loop.step_left, 3),
        }

    def _virtual(self) -> VirtualTimeLoop:
        if not isinstance(self.loop, VirtualTimeLoop):
            raise ValueError("this system's clock is not simulated here: it cannot be steered")
        return self.loop

    def pause(self) -> str:
        if self.publish_speed is not None:
            if not self._paused and self._measured:
                self._speed = self._measured  # what resume goes back to
            self.publish_speed(0.0)
            self._paused = True
            return "held the ROS clock (set_speed 0)"
        loop = self._virtual()
        loop.paused, loop.step_left = True, 0.0
        return "paused the simulated clock"

    def resume(self) -> str:
        if self.publish_speed is not None:
            speed = self._speed or 1.0
            self.publish_speed(speed)
            self._paused = False
            return f"resumed the ROS clock at {speed:g}x"
        loop = self._virtual()
        loop.paused, loop.step_left = False, 0.0
        return "resumed the simulated clock"

    def step(self, seconds: float) -> str:
        if self.publish_speed is not None:
            raise ValueError("a step needs the embedded clock: on ROS, pause and set the speed")
        loop = self._virtual()
        loop.paused = True
        loop.step_left += seconds
        return f"stepping {seconds:g} simulated s"

    def set_speed(self, speed: float | None) -> str:
        if self.publish_speed is not None:
            if speed is None:
                raise ValueError("'as fast as possible' needs the embedded clock: give a speed")
            self.publish_speed(speed)
            self._speed, self._paused, self._mark, self._measured = speed, False, None, None
            return f"ROS clock speed {speed:g}x"
        loop = self._virtual()
        loop.rate = speed
        return "clock speed: as fast as possible" if speed is None else f"clock speed {speed:g}x"
