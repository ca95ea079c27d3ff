"""Issue 28's scenarios (`cyborg.scenarios.conversation_scenarios`) on the embedded system;
tests/ros and tests/ros2 run the same ones over ROS."""

from __future__ import annotations

import pytest

from cyborg.scenarios.runner import run_scenario


@pytest.mark.parametrize("name", ["ABOUT_ITSELF", "OFFER_REQUEST", "COOL_DOWN", "STAY"])
def test_the_conversation_scenarios_pass(name: str) -> None:
    result = run_scenario(name, seed=0)
    assert [c.name for c in result.checks if not c.passed] == []
    assert result.passed
