"""Scenario WAY (issue 28): telling the way, a described place, the time, a correction."""

from __future__ import annotations

from cyborg.scenarios.runner import run_scenario


def test_scenario_way_passes() -> None:
    result = run_scenario("WAY", seed=0)
    failed = [c.name for c in result.checks if not c.passed]
    assert result.found == len(result.expected), result.expected[result.found :]
    assert failed == []


def test_scenario_way_passes_under_other_seeds() -> None:
    for seed in (1, 2):
        result = run_scenario("WAY", seed=seed)
        assert result.passed, (seed, [c.name for c in result.checks if not c.passed])
