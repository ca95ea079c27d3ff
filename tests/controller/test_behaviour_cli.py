"""`cyborg check` and `cyborg schema` through the real entry point."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from cyborg.cli.main import main

DATA = Path(__file__).parent.parent / "data"


def test_check_default_behaviour_exits_0_with_a_summary(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check"]) == 0
    out = capsys.readouterr().out.strip()
    assert out == "default.yaml: valid: 12 states (11 leaves), 64 transitions, 1 include"


def test_check_valid_file(capsys: pytest.CaptureFixture[str]) -> None:
    path = DATA / "valid" / "hierarchy.yaml"
    assert main(["check", str(path)]) == 0
    # named as given, like the problems of an invalid file
    assert capsys.readouterr().out.startswith(f"{path}: valid: 9 states (6 leaves)")


def test_check_a_folder_checks_its_fragments_with_the_files_that_include_them(
    capsys: pytest.CaptureFixture[str],
) -> None:
    from cyborg.behaviour.loader import default_behaviour_path

    folder = default_behaviour_path().parent  # default.yaml includes navigation.yaml
    assert main(["check", str(folder)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out == [
        f"{folder / 'default.yaml'}: valid: 12 states (11 leaves), 64 transitions, 1 include",
        f"{folder / 'thesis.yaml'}: valid: 11 states, 40 transitions, 0 includes",
    ]


def test_check_broken_file_exits_1_with_every_problem_on_stderr(
    capsys: pytest.CaptureFixture[str],
) -> None:
    path = DATA / "broken" / "several_problems.yaml"
    assert main(["check", str(path)]) == 1
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert [line.split(": ")[0] for line in lines[:3]] == [f"{path}:6", f"{path}:9", f"{path}:13"]
    assert lines[3] == f"{path}: invalid: 3 problems"


def test_check_a_folder_reports_each_file(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", str(DATA / "broken")]) == 1
    err = capsys.readouterr().err
    assert err.count(": invalid: ") == len(list((DATA / "broken").glob("*.yaml")))


def test_check_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", "--json", str(DATA / "broken" / "unknown_target.yaml")]) == 1
    document = json.loads(capsys.readouterr().out)
    assert document["valid"] is False
    (problem,) = document["files"][0]["problems"]
    assert problem["line"] == 8 and problem["hint"] == "did you mean 'idle'?"


def test_check_missing_file_exits_1(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", "/no/such/behaviour.yaml"]) == 1
    assert "behaviour file not found" in capsys.readouterr().err


def test_schema_to_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "schema.json"
    assert main(["schema", "-o", str(out)]) == 0
    schema = json.loads(out.read_text())
    assert "initial" in schema["required"]
    assert main(["schema", "--fragment"]) == 0
    fragment = json.loads(capsys.readouterr().out.split("\n", 1)[1])  # after "wrote ..."
    assert "initial" not in fragment["properties"]


def test_check_add_names_the_fragment_with_the_problems_not_the_behaviour(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("extend:\n  idle:\n    transitions: {x: nowhere}\nstates:\n  z: {action: a/b}\n")
    assert main(["check", "--add", str(bad)]) == 1
    lines = capsys.readouterr().err.strip().splitlines()
    assert [line.split(": ")[0] for line in lines[:2]] == [f"{bad}:3", f"{bad}:5"]
    assert lines[2] == f"{bad}: invalid: 2 problems (checked with the default behaviour)"


def test_check_names_an_included_file_with_the_problem_and_its_root(
    capsys: pytest.CaptureFixture[str],
) -> None:
    root = DATA / "broken" / "group_conflict.yaml"
    assert main(["check", str(root)]) == 1
    last = capsys.readouterr().err.strip().splitlines()[-1]
    fragment = DATA / "broken" / "fragments" / "waves_by_two_groups.yaml"
    assert last == f"{fragment}: invalid: 1 problem (checked with {root})"


GREETER = DATA.parents[1] / "examples" / "plain_rospy_module" / "greeter.yaml"


def test_check_add_says_from_which_states_the_new_state_is_reached(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["check", "--add", str(GREETER)]) == 0
    captured = capsys.readouterr()
    reached = captured.out.splitlines()[1]
    assert reached.startswith(f"{GREETER}:")
    assert reached.endswith(
        "state 'greeter' is reached from idle, music, conversation, navigation_moving "
        "(on greeter_greet)"
    )
    assert captured.err == ""


def test_check_add_warns_when_only_idle_leads_into_the_new_state(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    idle_only = tmp_path / "greeter.yaml"
    idle_only.write_text(
        GREETER.read_text().replace("extend:\n  free_to_talk:", "extend:\n  idle:")
    )
    assert main(["check", "--add", str(idle_only)]) == 0  # valid, but likely not what is meant
    captured = capsys.readouterr()
    assert "state 'greeter' is reached from idle (on greeter_greet)" in captured.out
    (warning,) = captured.err.splitlines()
    assert warning.startswith(f"warning: {idle_only}:")
    assert "state 'greeter' can be reached from idle only" in warning
    assert "extend a group ('free_to_talk', 'not_navigating')" in warning
    assert main(["check", "--json", "--add", str(idle_only)]) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["files"][0]["reached_from"] == {"greeter": ["idle"]}
    assert len(document["files"][0]["warnings"]) == 1


def test_check_prints_the_warning_of_a_group_transition_a_state_overrides(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    fragment = tmp_path / "music_again.yaml"
    fragment.write_text(
        "extend:\n  free_to_talk:\n    transitions: {music_play: again}\n"
        "states:\n  again: {action: a/b, transitions: {aborted: idle}}\n"
    )
    assert main(["check", "--add", str(fragment)]) == 0
    err = capsys.readouterr().err
    assert f"warning: {fragment}:3: state 'idle' keeps its own 'music_play: music'" in err


def test_check_add_counts_only_states_outside_the_fragment_as_entries(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    fragment = tmp_path / "two.yaml"
    fragment.write_text(
        "extend:\n  free_to_talk:\n    transitions: {wave: waving}\nstates:\n"
        "  waving: {action: a/b, transitions: {aborted: idle, more: waving_more}}\n"
        "  waving_more: {action: a/c, transitions: {aborted: idle}}\n"
    )
    assert main(["check", "--add", str(fragment)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[1].endswith(
        "state 'waving' is reached from idle, music, conversation, navigation_moving (on wave)"
    )
    assert (
        out[2] == f"{fragment}:6: state 'waving_more' is reached only through the fragment's states"
    )
