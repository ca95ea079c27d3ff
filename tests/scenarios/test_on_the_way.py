"""Listening on the way, the whole robot embedded on simulated time: a change of mind,
"never mind" and questions mid-trip (scenarios CHANGE_OF_MIND, NEVER_MIND, ON_THE_WAY),
and that the base is not stopped when the destination changes."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from cyborg.base.simulator import BaseSimulator
from cyborg.launch.config import SystemConfig
from cyborg.launch.embedded import EmbeddedLauncher
from cyborg.node.actions import ClientGoal
from cyborg.scenarios.embedded_handle import EmbeddedHandle
from cyborg.scenarios.runner import run_scenario


@pytest.mark.parametrize("name", ["CHANGE_OF_MIND", "NEVER_MIND", "ON_THE_WAY"])
def test_the_on_the_way_scenarios_pass(name: str) -> None:
    result = run_scenario(name, seed=0)
    assert [c.name for c in result.checks if not c.passed] == []
    assert result.passed


def test_a_change_of_mind_never_cancels_the_trip_goal_nor_stops_the_base(
    tmp_path: Path,
) -> None:
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0)) as launcher:
        handle = EmbeddedHandle(launcher)
        base: BaseSimulator = launcher.modules["base"]
        client = launcher.modules["navigation"].moving.client
        sent: list[ClientGoal[Any, Any, Any]] = []
        send_goal = client.send_goal

        def keep(goal: Any) -> ClientGoal[Any, Any, Any]:  # a spy: the goal still goes out
            sent.append(send_goal(goal))
            return sent[-1]

        client.send_goal = keep
        assert handle.run_until(lambda: handle.state == "idle", 10)
        handle.say("take me to the cafeteria")
        assert handle.run_until(lambda: handle.state == "navigation_moving", 10)
        handle.run_for(10.0)
        handle.say("no wait, I want to go to el6 instead")
        modes: list[str] = []
        for _ in range(40):  # the re-planning, tick by tick
            handle.run_for(0.1)
            modes.append(base.mode)
        assert handle.state == "navigation_moving"
        assert modes == ["goal"] * 40  # never stopped ("idle") in between
        assert len(sent) == 2
        # navigation never cancelled the cafeteria's goal (a cancel makes ARNL brake):
        # the base dropped it for the newer one
        assert sent[0].cancel_sent_at is None
        assert "newer goal" in sent[0].status_text
