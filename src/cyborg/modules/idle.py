"""The idle module (`cyborg_idle`, action `/cyborg_idle/idle`): the initial state.

While active it lowers the PAD a little every `period` seconds (boredom), so
that the robot drifts towards `unconcerned` and the motivator finds something
to do. It never ends by itself; the controller preempts it.

Default: (-0.02, -0.06, 0.0) every second. One update already puts the robot
within `unconcerned`'s 0.4 radius (0.375 from its prototype), so the
motivator's first decision (after 2 s) finds it unconcerned and sends it
wandering, as in the thesis's scenario A. With the emotion system's decay
(r = 0.15) a steady feedback d settles at |E| = sqrt(d / r), here near
(-0.37, -0.63, 0): still `unconcerned` (0.34 from it, 0.43 from `bored`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from cyborg.msgs.cyborg_controller import EmotionalFeedback, StateMachineAction, StateMachineResult
from cyborg.names import EMOTIONAL_FEEDBACK
from cyborg.node.actions import ServerGoal
from cyborg.node.api import Node


class IdleModule:
    def __init__(
        self,
        node: Node,
        *,
        delta: Sequence[float] = (-0.02, -0.06, 0.0),
        period: float = 1.0,
    ) -> None:
        values = tuple(float(v) for v in delta)
        if len(values) != 3 or not all(math.isfinite(v) and abs(v) <= 1 for v in values):
            raise ValueError(f"idle delta must be three numbers in [-1, 1], got {delta!r}")
        if not (math.isfinite(period) and period > 0):
            raise ValueError(f"idle period must be positive, got {period!r}")
        self.node = node
        self.delta = values
        self.period = period
        self.updates = 0
        self._feedback = node.publisher(EMOTIONAL_FEEDBACK, EmotionalFeedback)
        self._server = node.action_server("/cyborg_idle/idle", StateMachineAction, self.execute)

    async def execute(self, goal: ServerGoal[Any, Any, Any]) -> StateMachineResult | None:
        while True:
            await self.node.sleep(self.period)
            self.updates += 1
            self._feedback.publish(EmotionalFeedback(*self.delta))
