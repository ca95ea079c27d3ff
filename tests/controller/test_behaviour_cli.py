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
    from cyborg.controller.behaviour.loader import default_behaviour_path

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
