"""`cyborg demo` non-interactively: a script, a pipe, mistakes, the JSON-lines log."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from cyborg.cli.main import main

CONVERSATION = """\
# greet the robot, ask for a place, accept, arrive
/until idle 300
hello
/wait 2
Where is the cafeteria?
/wait 6
yes
/until idle 400
"""


@pytest.fixture(autouse=True)
def home(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("CYBORG_HOME", str(tmp_path / "home"))
    return tmp_path / "home"


def _records(path: Path) -> list[dict[str, object]]:
    return [json.loads(line) for line in path.read_text().splitlines()]


def test_a_scripted_conversation_shows_in_the_log_and_the_view(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    script = tmp_path / "talk.txt"
    script.write_text(CONVERSATION)
    log = tmp_path / "run.jsonl"
    assert main(["demo", "--script", str(script), "--log", str(log), "--seed", "3"]) == 0
    out = capsys.readouterr().out
    records = _records(log)
    kinds = {r["kind"] for r in records}
    assert {"state", "say", "heard", "emotion", "decision", "pose"} <= kinds
    heard = [r["text"] for r in records if r["kind"] == "heard"]
    said = [str(r["text"]) for r in records if r["kind"] == "say"]
    events = [r["event"] for r in records if r["kind"] == "state"]
    assert heard == ["hello", "Where is the cafeteria?", "yes"]
    assert any("show you" in s for s in said)
    assert "At once." in said
    assert said[-1] == "Human, this is cafeteria."
    for event in ("conversation_detected", "navigation_information", "navigation_command"):
        assert event in events
    assert records[-1]["kind"] in ("say", "state", "pose", "decision", "emotion")
    assert "Traceback" not in out
    assert 'robot says: "Human, this is cafeteria."' in out
    assert "demo ended after" in out.splitlines()[-1]


def test_mistakes_in_a_script_are_one_line_each_and_the_demo_goes_on(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    script = tmp_path / "bad.txt"
    script.write_text(
        "/pad 2 0 0\n/pad a b c\n/emotion sleepy\n/event Not-An-Event\n/nope\n/wait 1\n"
    )
    assert main(["demo", "--script", str(script)]) == 0
    out = capsys.readouterr().out
    assert "usage: /pad P A D" in out
    assert "bad arguments for /pad" in out
    assert "usage: /emotion NAME" in out
    assert "usage: /event NAME" in out
    assert "unknown command /nope" in out
    assert "Traceback" not in out


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["demo", "--script", "/nonexistent/script.txt"], "does not exist"),
        (["demo", "--script", "-", "--speed", "0"], "--speed must be above 0"),
        (["demo", "--log", "/nonexistent/dir/log.jsonl", "--script", "/dev/null"], "cannot write"),
    ],
)
def test_user_mistakes_are_one_line_errors(
    argv: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1


def test_piped_input_runs_until_end_of_input(tmp_path: Path) -> None:
    env = dict(os.environ, CYBORG_HOME=str(tmp_path / "pipehome"))
    done = subprocess.run(
        [sys.executable, "-m", "cyborg.cli.main", "demo", "--speed", "50"],
        input="hello\n/wait 3\n",
        capture_output=True,
        text=True,
        timeout=60,
        env=env,
    )
    assert done.returncode == 0, done.stderr
    assert "--start--> idle" in done.stdout
    assert 'you said: "hello"' in done.stdout
    assert "Traceback" not in done.stdout + done.stderr


def test_no_input_at_all_starts_and_ends_cleanly(tmp_path: Path) -> None:
    env = dict(os.environ, CYBORG_HOME=str(tmp_path / "nullhome"))
    done = subprocess.run(
        [sys.executable, "-m", "cyborg.cli.main", "demo"],
        stdin=subprocess.DEVNULL,
        capture_output=True,
        text=True,
        timeout=60,
        env=env,
    )
    assert done.returncode == 0, done.stderr
    assert "--start--> idle" in done.stdout
    assert done.stderr == ""
