"""Fault: the controller restarted while the modules run (the whole system).

Injected: while the robot drives to a place, the controller dies (killed as a
crashed process: no goodbye) or is shut down, and a new one starts.
Expected recovery: the new controller first cancels every goal its
predecessor left running (the base stops driving), enters the initial state,
re-publishes the state so every module follows it, and the system then works
as usual. The invariants hold for both controllers' transitions.
"""

from __future__ import annotations

import pytest

from tests.faults.world import World


@pytest.mark.parametrize("kill", [True, False], ids=["killed", "shut_down"])
def test_controller_restart_while_driving(world: World, kill: bool) -> None:
    base = world.module("base")
    world.launcher.say("go to the cafeteria")
    assert world.wait_state("navigation_moving", 10)
    world.run(3.0)
    assert base.mode == "goal"
    new = world.restart_controller(kill=kill)
    world.run(2.0)
    assert new.active_leaves() == ("idle",)
    assert base.mode != "goal"  # the leftover moving goal was cancelled: the base stopped
    assert world.module("navigation").ctx.state == "idle"
    assert world.module("motivator").state == "idle"
    assert world.recorder.state == "idle"
    world.launcher.send_event("music_play")
    assert world.wait_state("music", 2)
    world.launcher.say("hello")
    assert world.wait_state("conversation", 5)
    assert world.wait_state("idle", 60)
    assert len(world.watch.controllers) == 2
    world.assert_healthy()
