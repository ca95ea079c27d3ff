"""Judging a run: the expected transition sequence and the thesis's observable checks.

`contains_sequence` asks whether the observed transitions contain the expected
ones in order (other transitions may come in between: the motivator acts on
its own). A `Check` is one row of the thesis's table 11.3 made observable on a
recorded run.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

from cyborg.scenarios.handle import ScenarioHandle, TransitionRecord

Step = tuple[str, str, str]
"""(from_state, event, to_state); '*' matches anything."""


def _matches(step: Step, record: TransitionRecord) -> bool:
    source, event, target = step
    return (
        source in ("*", record.from_state)
        and event in ("*", record.event)
        and target in ("*", record.to_state)
    )


def contains_sequence(
    records: Sequence[TransitionRecord], expected: Sequence[Step]
) -> tuple[bool, int]:
    """(all found in order, how many of `expected` were found)."""
    found = 0
    for record in records:
        if found < len(expected) and _matches(expected[found], record):
            found += 1
    return found == len(expected), found


@dataclass(frozen=True, slots=True)
class Check:
    name: str
    """The observable of table 11.3, e.g. 'a user interrupts music (preemption)'."""
    test: Callable[[ScenarioHandle], bool]


@dataclass(frozen=True, slots=True)
class CheckResult:
    name: str
    passed: bool


def state_always_defined(handle: ScenarioHandle) -> bool:
    """Every transition goes from the state the previous one entered, to a named state."""
    previous = ""
    for record in handle.transitions:
        if not record.to_state or (previous and record.from_state != previous):
            return False
        previous = record.to_state
    return bool(handle.transitions)


def emotion_changes(handle: ScenarioHandle) -> bool:
    return len({e.emotion for e in handle.emotions}) >= 2


def acts_on_its_own(handle: ScenarioHandle) -> bool:
    return any(t.sender == "cyborg_motivator" for t in handle.transitions)


def wanders_by_motivator(handle: ScenarioHandle) -> bool:
    events = [(t.event, t.sender) for t in handle.transitions]
    for i, (event, sender) in enumerate(events):
        if (
            event == "navigation_emotional"
            and sender == "cyborg_motivator"
            and any(e == "navigation_start_wandering" for e, _ in events[i + 1 : i + 3])
        ):
            return True
    return False


def robot_moved(handle: ScenarioHandle, metres: float = 1.0) -> bool:
    if len(handle.poses) < 2:
        return False
    first = handle.poses[0]
    return any(abs(p.x - first.x) + abs(p.y - first.y) >= metres for p in handle.poses)


def said(fragment: str) -> Callable[[ScenarioHandle], bool]:
    wanted = fragment.lower()
    return lambda handle: any(wanted in u.text.lower() for u in handle.utterances)


def transition(source: str, event: str, target: str) -> Callable[[ScenarioHandle], bool]:
    step = (source, event, target)
    return lambda handle: any(_matches(step, t) for t in handle.transitions)


def run_checks(handle: ScenarioHandle, checks: Sequence[Check]) -> list[CheckResult]:
    results = []
    for check in checks:
        try:
            passed = bool(check.test(handle))
        except Exception:
            passed = False
        results.append(CheckResult(check.name, passed))
    return results
