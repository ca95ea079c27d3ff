"""The simulated clock as an operator sees and steers it: pause, step and speed.

For an embedded run the clock is the `VirtualTimeLoop` itself: pausing holds
its time (sockets are still served, so the page can resume it), a step runs
that many simulated seconds flat out and holds again, and the speed is the
loop's `rate` (None: as fast as the CPU allows). On any other loop (ROS, wall
time) the clock is shown but cannot be steered from here.
"""

from __future__ import annotations

import asyncio
from typing import Any

from cyborg.middleware.embedded.virtual_loop import VirtualTimeLoop

MAX_STEP = 3600.0
MAX_SPEED = 1000.0


class ClockControl:
    def __init__(self, loop: asyncio.AbstractEventLoop) -> None:
        self.loop = loop

    @property
    def controllable(self) -> bool:
        return isinstance(self.loop, VirtualTimeLoop)

    def status(self, now: float) -> dict[str, Any]:
        """What the page shows: the simulated time, held or not, the speed."""
        loop = self.loop
        if not isinstance(loop, VirtualTimeLoop):
            return {"now": now, "controllable": False, "paused": False, "speed": 1.0}
        return {
            "now": now,
            "controllable": True,
            "paused": loop.paused,
            "speed": loop.rate,
            "step_left": round(loop.step_left, 3),
        }

    def _virtual(self) -> VirtualTimeLoop:
        if not isinstance(self.loop, VirtualTimeLoop):
            raise ValueError("this system's clock is not simulated here: it cannot be steered")
        return self.loop

    def pause(self) -> str:
        loop = self._virtual()
        loop.paused, loop.step_left = True, 0.0
        return "paused the simulated clock"

    def resume(self) -> str:
        loop = self._virtual()
        loop.paused, loop.step_left = False, 0.0
        return "resumed the simulated clock"

    def step(self, seconds: float) -> str:
        loop = self._virtual()
        loop.paused = True
        loop.step_left += seconds
        return f"stepping {seconds:g} simulated s"

    def set_speed(self, speed: float | None) -> str:
        loop = self._virtual()
        loop.rate = speed
        return "clock speed: as fast as possible" if speed is None else f"clock speed {speed:g}x"
