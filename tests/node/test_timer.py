"""The node API's periodic timer on simulated time: exact ticks, one loop turn each."""

from __future__ import annotations

import itertools

from cyborg.middleware.embedded import EmbeddedSystem
from cyborg.middleware.embedded.virtual_loop import VirtualTimeLoop


def test_ticks_land_exactly_on_their_grid_one_loop_turn_apart(system: EmbeddedSystem) -> None:
    node = system.node("ticker")
    loop = system.loop
    assert isinstance(loop, VirtualTimeLoop)
    seen: list[tuple[float, int]] = []
    node.every(0.1, lambda: seen.append((loop.time(), loop.turns)), delay=0.0)
    system.run_for(10.0)
    start = seen[0][0]
    assert [t for t, _ in seen[:101]] == [start + k * 0.1 for k in range(101)]
    # the timer itself runs the callback: no turn between a tick's timer and its callback
    assert {b - a for (_, a), (_, b) in itertools.pairwise(seen[1:])} == {1}


def test_a_timer_whose_callback_is_slow_catches_up_without_drifting(
    system: EmbeddedSystem,
) -> None:
    node = system.node("ticker")
    stamps: list[float] = []

    async def slow() -> None:
        stamps.append(system.loop.time())
        await node.sleep(0.25 if len(stamps) == 1 else 0.0)

    node.every(0.1, slow, delay=0.0)
    system.run_for(1.0)
    start = stamps[0]
    # ticks 1 and 2 were due while the first ran: they run at once, the rest on the grid
    assert stamps[1] == stamps[2] == start + 0.25
    assert stamps[3:6] == [start + k * 0.1 for k in range(3, 6)]
