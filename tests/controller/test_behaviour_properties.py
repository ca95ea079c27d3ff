"""Property tests: random valid behaviours load, round-trip, and typos are pinpointed."""

from __future__ import annotations

import dataclasses
import re
from typing import Any

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cyborg.behaviour.dump import behaviour_to_text
from cyborg.behaviour.loader import load_behaviour_text
from cyborg.behaviour.model import Behaviour
from cyborg.behaviour.problems import BehaviourError
from tests.controller.behaviour_strategies import behaviours

SETTINGS = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def without_sources(b: Behaviour) -> dict[str, Any]:
    return {name: dataclasses.replace(s, source=None) for name, s in b.states.items()}


@SETTINGS
@given(behaviours())
def test_generated_behaviours_load_into_a_consistent_model(document: dict[str, Any]) -> None:
    text = yaml.safe_dump(document, sort_keys=False)
    b = load_behaviour_text(text, "random.yaml")
    assert b.initial == document["initial"]
    for spec in b.states.values():
        for child in spec.children:
            assert b.states[child].parent == spec.name
        if spec.kind == "compound":
            assert spec.initial in spec.children
        if spec.kind == "parallel":
            assert len(spec.children) >= 2
        if spec.kind == "leaf":
            assert b.transitions_of(spec.name)["aborted"] == b.initial
        for nodes in spec.resources.values():
            assert all(not node.startswith("/") for node in nodes)
        assert spec.source is not None and spec.source.line >= 1
        assert text.splitlines()[spec.source.line - 1].strip().startswith(f"{spec.name}:")


@SETTINGS
@given(behaviours())
def test_round_trip_through_text_gives_the_same_model(document: dict[str, Any]) -> None:
    first = load_behaviour_text(yaml.safe_dump(document, sort_keys=False), "a.yaml")
    second = load_behaviour_text(behaviour_to_text(first), "b.yaml")
    assert without_sources(second) == without_sources(first)
    assert second.initial == first.initial


@SETTINGS
@given(behaviours(), st.data())
def test_a_mistyped_target_is_reported_at_its_line(document: dict[str, Any], data: Any) -> None:
    text = behaviour_to_text(load_behaviour_text(yaml.safe_dump(document), "a.yaml"))
    lines = text.splitlines()
    transition_lines = [
        i
        for i, line in enumerate(lines)
        if re.match(r"^\s+(next|aborted|step_d\d|x_\d): s\d+$", line)
    ]
    index = data.draw(st.sampled_from(transition_lines))
    event = lines[index].split(":")[0].strip()
    lines[index] = lines[index].rsplit(":", 1)[0] + ": zz_missing"
    try:
        load_behaviour_text("\n".join(lines) + "\n", "typo.yaml")
    except BehaviourError as exc:
        assert [(p.line, "unknown target 'zz_missing'" in p.message) for p in exc.problems] == [
            (index + 1, True)
        ]
        assert f"(event '{event}')" in exc.problems[0].message
    else:
        raise AssertionError("a mistyped target was accepted")


KEYS = st.sampled_from(
    ["initial", "states", "include", "defaults", "transitions", "action", "resources", "limits",
     "parallel", "description", "max_duration", "idle", "music", "aborted", "succeeded", "x"]
)  # fmt: skip
SCALARS = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-5, 5),
    st.floats(allow_nan=True),
    KEYS,
    st.text(max_size=5),
)
DOCUMENTS = st.recursive(
    SCALARS,
    lambda inner: st.one_of(st.lists(inner, max_size=3), st.dictionaries(KEYS, inner, max_size=4)),
    max_leaves=25,
)


@settings(max_examples=150, deadline=None)
@given(DOCUMENTS)
def test_any_document_gives_a_behaviour_or_problems_never_a_crash(document: Any) -> None:
    try:
        load_behaviour_text(yaml.safe_dump(document), "fuzz.yaml")
    except BehaviourError as exc:
        assert exc.problems and all(p.line >= 0 and p.message for p in exc.problems)


@settings(max_examples=150, deadline=None)
@given(st.text(alphabet=" \t\n:-[]{}&*!|>'\"#%@`,?abc01", max_size=60))
def test_any_text_gives_a_behaviour_or_problems_never_a_crash(text: str) -> None:
    try:
        load_behaviour_text(text, "fuzz.yaml")
    except BehaviourError as exc:
        assert exc.problems
