"""Only promises it can keep (issue 15): a place the robot has no route to is named
as known but out of reach, in a conversation and from idle, and no trip is made."""

from __future__ import annotations

from cyborg.scenarios.runner import run_scenario


def test_a_place_out_of_reach_is_refused_without_a_trip() -> None:
    result = run_scenario("UNREACHABLE", seed=0)
    assert [c.name for c in result.checks if not c.passed] == []
    assert result.found == len(result.expected)
    assert result.passed
