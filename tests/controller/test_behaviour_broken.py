"""Each broken behaviour file gives its own precise problem: file, line and the fix."""

from __future__ import annotations

from pathlib import Path

import pytest

from cyborg.behaviour.loader import load_behaviour
from cyborg.behaviour.problems import BehaviourError, Problem

BROKEN = Path(__file__).parent.parent / "data" / "broken"

# file -> (file the problem is in, relative to BROKEN; line; words the message must contain)
EXPECTED: dict[str, tuple[str, int, tuple[str, ...]]] = {
    "syntax_error.yaml": ("syntax_error.yaml", 5, ("YAML syntax error", "indentation")),
    "duplicate_key.yaml": ("duplicate_key.yaml", 8, ("duplicate key 'music'", "line 6")),
    "unknown_target.yaml": (
        "unknown_target.yaml",
        8,
        ("unknown target 'idel'", "state 'music'", "event 'succeeded'", "did you mean 'idle'?"),
    ),
    "missing_aborted.yaml": (
        "missing_aborted.yaml",
        5,
        ("state 'music'", "no 'aborted' transition", "`aborted: idle`"),
    ),
    "duplicate_state_include.yaml": (
        "fragments/has_idle.yaml",
        3,
        ("duplicate state name 'idle'", "duplicate_state_include.yaml:4"),
    ),
    "invalid_state_name.yaml": (
        "invalid_state_name.yaml",
        5,
        ("invalid state name 'Music'", "did you mean 'music'?"),
    ),
    "invalid_event_name.yaml": (
        "invalid_event_name.yaml",
        4,
        ("invalid event name 'music-play'", "did you mean 'music_play'?"),
    ),
    "invalid_action.yaml": ("invalid_action.yaml", 4, ("invalid action name 'cyborg idle/idle'",)),
    "unreachable.yaml": (
        "unreachable.yaml",
        7,
        ("state 'selfie' is unreachable", "initial state 'idle'", "add a transition to it"),
    ),
    "no_way_back.yaml": (
        "no_way_back.yaml",
        7,
        ("can never be reached again", "state 'music_done'", "`aborted: idle`"),
    ),
    "parallel_shared_resource.yaml": (
        "parallel_shared_resource.yaml",
        12,
        ("regions 'music' and 'dance'", "state 'both'", "share resource 'speaker'"),
    ),
    "unknown_key.yaml": (
        "unknown_key.yaml",
        5,
        ("unknown key 'transitons'", "state 'idle'", "did you mean 'transitions'?"),
    ),
    "transitions_list.yaml": (
        "transitions_list.yaml",
        4,
        ("'transitions' in state 'idle' must be a mapping", "not a list"),
    ),
    "negative_limit.yaml": (
        "negative_limit.yaml",
        6,
        ("limit 'preempt_timeout'", "state 'idle'", "0 or more", "-1"),
    ),
    "limit_not_number.yaml": (
        "limit_not_number.yaml",
        3,
        ("limit 'server_timeout' in 'defaults'", "number of seconds", "'five'"),
    ),
    "resources_wrong_type.yaml": (
        "resources_wrong_type.yaml",
        7,
        ("resource 'speaker'", "node name or a list of node names", "not a mapping"),
    ),
    "include_cycle.yaml": (
        "fragments/cycle_b.yaml",
        2,
        ("include cycle", "include_cycle.yaml -> cycle_b.yaml -> include_cycle.yaml"),
    ),
    "missing_include.yaml": (
        "missing_include.yaml",
        3,
        ("include 'fragments/no_such_file.yaml' not found",),
    ),
    "compound_no_initial.yaml": (
        "compound_no_initial.yaml",
        5,
        ("compound state 'navigation' has no 'initial'", "`initial: navigation_planning`"),
    ),
    "compound_bad_initial.yaml": (
        "compound_bad_initial.yaml",
        6,
        ("initial 'navigation_planing'", "not one of its children", "'navigation_planning'?"),
    ),
    "parallel_one_region.yaml": (
        "parallel_one_region.yaml",
        6,
        ("parallel state 'both' has 1 region", "at least 2"),
    ),
    "empty.yaml": ("empty.yaml", 1, ("the file is empty",)),
    "missing_initial.yaml": ("missing_initial.yaml", 1, ("missing 'initial'", "root file")),
    "unknown_initial.yaml": (
        "unknown_initial.yaml",
        1,
        ("unknown initial state 'idel'", "did you mean 'idle'?"),
    ),
    "initial_in_fragment.yaml": (
        "fragments/with_initial.yaml",
        1,
        ("'initial' is not allowed in an included file", "root file"),
    ),
    "boolean_event.yaml": ("boolean_event.yaml", 5, ("the boolean true", "quote it")),
    "state_not_mapping.yaml": (
        "state_not_mapping.yaml",
        3,
        ("state 'idle' must be a mapping", "`idle: {action: cyborg_idle/idle}`"),
    ),
    "unsupported_version.yaml": ("unsupported_version.yaml", 1, ("unsupported version 2",)),
    "extend_unknown_state.yaml": (
        "fragments/extends_idel.yaml",
        3,
        ("'extend' names state 'idel'", "no file defines", "did you mean 'idle'?"),
    ),
    "extend_conflict.yaml": (
        "fragments/extends_music_play.yaml",
        5,
        ("state 'idle' already has a transition on 'music_play'", "extend_conflict.yaml:7"),
    ),
    "extend_own_state.yaml": (
        "extend_own_state.yaml",
        4,
        ("state 'idle' is defined in this file (line 7)", "write these transitions"),
    ),
    "extend_unknown_key.yaml": (
        "fragments/extends_with_typo.yaml",
        4,
        ("unknown key 'transitons'", "extension of state 'idle'", "did you mean 'transitions'?"),
    ),
    "extend_unknown_target.yaml": (
        "fragments/extends_to_musci.yaml",
        5,
        ("unknown target 'musci'", "state 'idle'", "did you mean 'music'?"),
    ),
    "group_unknown_state.yaml": (
        "group_unknown_state.yaml",
        4,
        ("group 'free' names state 'musik'", "no file defines", "did you mean 'music'?"),
    ),
    "group_named_like_state.yaml": (
        "group_named_like_state.yaml",
        4,
        ("group 'idle' has the name of a state", "group_named_like_state.yaml:6", "rename"),
    ),
    "group_empty.yaml": ("group_empty.yaml", 4, ("group 'free' is empty", "`free: [idle]`")),
    "group_not_a_list.yaml": (
        "group_not_a_list.yaml",
        4,
        ("group 'free' in the root file must be a list of states", "`free: [idle]`"),
    ),
    "group_member_not_a_name.yaml": (
        "group_member_not_a_name.yaml",
        4,
        ("state 2 of group 'free'", "must be a state name, not the number 3"),
    ),
    "group_conflict.yaml": (
        "fragments/waves_by_two_groups.yaml",
        6,
        (
            "group 'quiet' gives state 'idle' 'wave: resting'",
            "group 'free' gives it 'wave: waving'",
            "waves_by_two_groups.yaml:4",
            "one target per event",
        ),
    ),
    "group_unknown_target.yaml": (
        "fragments/waves_to_wavng.yaml",
        4,
        ("unknown target 'wavng' in group 'free'", "event 'wave'", "did you mean 'waving'?"),
    ),
    "group_unknown.yaml": (
        "fragments/extends_fre_to_talk.yaml",
        3,
        ("'extend' names state 'fre_to_talk'", "nor a group", "did you mean 'free_to_talk'?"),
    ),
}


def problems_of(name: str) -> list[Problem]:
    with pytest.raises(BehaviourError) as caught:
        load_behaviour(BROKEN / name)
    return caught.value.problems


def test_every_broken_file_has_an_expectation() -> None:
    on_disk = {p.name for p in BROKEN.glob("*.yaml")} - {"several_problems.yaml"}
    assert on_disk == set(EXPECTED)
    assert len(on_disk) >= 15


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_broken_file_gives_its_one_precise_problem(name: str) -> None:
    file, line, words = EXPECTED[name]
    problems = problems_of(name)
    assert len(problems) == 1, [str(p) for p in problems]
    (problem,) = problems
    assert problem.file == BROKEN / file
    assert problem.line == line
    text = str(problem)
    assert text.startswith(f"{BROKEN / file}:{line}: ")
    for word in words:
        assert word in text


def test_each_broken_file_has_its_own_message() -> None:
    messages = [problems_of(name)[0].message for name in EXPECTED]
    assert len(set(messages)) == len(messages)


def test_several_problems_are_reported_at_once_in_line_order() -> None:
    problems = problems_of("several_problems.yaml")
    assert [p.line for p in problems] == [6, 9, 13]
    assert "unknown target 'musik'" in problems[0].message
    assert problems[0].hint == "did you mean 'music'?"
    assert "unknown key 'transitons'" in problems[1].message
    assert "max_duration" in problems[2].message


def test_error_text_is_one_line_per_problem() -> None:
    with pytest.raises(BehaviourError) as caught:
        load_behaviour(BROKEN / "several_problems.yaml")
    lines = str(caught.value).splitlines()
    assert len(lines) == 3
    assert all(line.startswith(f"{BROKEN / 'several_problems.yaml'}:") for line in lines)
