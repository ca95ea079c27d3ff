"""The thesis's four scenarios end to end, and the sequence matcher they are judged by."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cyborg.scenarios.checks import contains_sequence
from cyborg.scenarios.handle import TransitionRecord
from cyborg.scenarios.runner import run_scenario


@pytest.mark.parametrize("name", ["A", "B", "C", "D"])
def test_scenario_passes(name: str) -> None:
    """Its wall time (the CI bar is 30 s) is measured by `cyborg bench` (scenario_bench)."""
    result = run_scenario(name, seed=0)
    failed = [c.name for c in result.checks if not c.passed]
    assert result.found == len(result.expected), (
        f"missing {result.expected[result.found]}" if result.found < len(result.expected) else ""
    )
    assert failed == []
    assert result.passed


def test_a_scenario_is_deterministic_under_its_seed() -> None:
    first = run_scenario("D", seed=5)
    second = run_scenario("D", seed=5)
    assert first.trace == second.trace


def test_scenario_b_the_user_really_interrupts_the_music() -> None:
    result = run_scenario("B")
    music = [r for r in result.trace if r["kind"] == "state"]
    interrupted = [
        r for r in music if r["from_state"] == "music" and r["event"] == "conversation_detected"
    ]
    assert interrupted, "music was never interrupted"
    entered = max(
        r["t"] for r in music if r["to_state"] == "music" and r["t"] <= interrupted[0]["t"]
    )
    assert interrupted[0]["t"] - entered < 20.0  # before the clip's end


def _record(step: tuple[str, str, str]) -> TransitionRecord:
    return TransitionRecord(0.0, "", step[1], step[0], step[2], "x")


STEP = st.tuples(st.sampled_from("abc"), st.sampled_from("xy"), st.sampled_from("abc"))


@settings(max_examples=60, deadline=None)
@given(st.lists(STEP, max_size=8), st.lists(STEP, max_size=8), st.lists(STEP, max_size=4))
def test_a_sequence_is_found_with_anything_in_between(
    expected: list[tuple[str, str, str]],
    noise: list[tuple[str, str, str]],
    tail: list[tuple[str, str, str]],
) -> None:
    mixed: list[tuple[str, str, str]] = []
    for i, step in enumerate(expected):
        mixed.extend(noise[i : i + 1])
        mixed.append(step)
    mixed.extend(tail)
    ok, found = contains_sequence([_record(s) for s in mixed], expected)
    assert ok and found == len(expected)


def test_order_matters_and_wildcards_match() -> None:
    records = [_record(("a", "x", "b")), _record(("b", "y", "c"))]
    assert contains_sequence(records, [("b", "y", "c"), ("a", "x", "b")]) == (False, 1)
    assert contains_sequence(records, [("*", "*", "b"), ("b", "*", "*")]) == (True, 2)
    assert contains_sequence(records, [("a", "z", "b")]) == (False, 0)
