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
    assert any(s.startswith("At once.") and "the cafeteria" in s for s in said)
    assert said[-1] == "Here we are, this is the cafeteria."
    for event in ("conversation_detected", "navigation_information", "navigation_command"):
        assert event in events
    assert records[-1]["kind"] in ("say", "state", "pose", "decision", "emotion")
    assert "Traceback" not in out
    assert 'robot says: "Here we are, this is the cafeteria."' in out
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
    assert out.count("usage: /pad P A D") == 2  # out of range, then not numbers
    assert "usage: /emotion NAME" in out
    assert "usage: /event NAME" in out
    assert "unknown command /nope" in out
    assert "Traceback" not in out


def test_script_commands_say_exactly_what_is_wrong(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    script = tmp_path / "bom.txt"
    script.write_text(
        "\ufeff/wait 1\n/wait nan\n/until idle abc\n/until nowhere 5\n/event succeeded\n"
        "/event no_such_event\n/emotion angry\n",
        encoding="utf-8",
    )
    assert main(["demo", "--script", str(script)]) == 0
    out = capsys.readouterr().out
    assert "you said" not in out  # the BOM did not turn the first command into speech
    assert "usage: /wait SECONDS" in out
    assert "usage: /until STATE [SECONDS]" in out
    assert "no state nowhere in the behaviour" in out
    assert "succeeded is raised by the controller" in out
    dropped = [line for line in out.splitlines() if "dropped: no_such_event" in line]
    assert len(dropped) == 1, out  # the controller's reason, in whatever state it was then
    assert "is not valid in " in dropped[0]
    assert dropped[0].endswith(": no state of the behaviour has it")
    assert "emotion set to angry" in out


def test_the_log_never_overwrites_the_script(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    script = tmp_path / "same.txt"
    script.write_text("hello\n")
    assert main(["demo", "--script", str(script), "--log", str(script)]) == 1
    assert "is the script" in capsys.readouterr().err
    assert script.read_text() == "hello\n"


def test_a_reader_that_goes_away_is_no_error(tmp_path: Path) -> None:
    """`cyborg demo --script talk.txt | head -1`: no BrokenPipeError, no traceback."""
    script = tmp_path / "talk.txt"
    script.write_text(CONVERSATION)
    proc = subprocess.Popen(
        [sys.executable, "-m", "cyborg.cli.main", "demo", "--script", str(script)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env={**os.environ, "CYBORG_HOME": str(tmp_path / "home")},
    )
    assert proc.stdout is not None and proc.stderr is not None
    assert proc.stdout.readline()
    proc.stdout.close()  # like `head -1` exiting
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == 0
    assert "Traceback" not in err and "BrokenPipe" not in err, err


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["demo", "--script", "/nonexistent/script.txt"], "does not exist"),
        (["demo", "--script", "-", "--speed", "0"], "--speed must be above 0"),
        (["demo", "--log", "/nonexistent/dir/log.jsonl", "--script", "/dev/null"], "cannot write"),
        (["demo", "--script", "/dev/null", "--port", "9999"], "add --dashboard"),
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


def test_on_the_way_the_robot_answers_and_is_not_called_busy(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    script = tmp_path / "trip.txt"
    script.write_text("/until idle 300\ntake me to el6\n/wait 5\nhow far is it\n/wait 3\n")
    assert main(["demo", "--script", str(script), "--seed", "3"]) == 0
    out = capsys.readouterr().out
    assert 'you said: "how far is it"' in out
    assert 'robot says: "El6 is about' in out  # no article before a room code
    assert "busy in navigation_moving" not in out


def test_a_line_said_during_a_question_gets_no_busy_hint_and_is_answered(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    script = tmp_path / "talk.txt"
    script.write_text(
        "/until idle 300\nhello\n/wait 3\n/event simon_says_play\n/wait 1\n"
        "what is your name\n/wait 5\n"
    )
    assert main(["demo", "--script", str(script), "--seed", "3"]) == 0
    out = capsys.readouterr().out
    assert "busy in simon_says" not in out
    after = out.split('you said: "what is your name"', 1)[1]
    assert "robot says:" in after and "Cyborg" in after.split("robot says:", 1)[1]


BUSY_LINES = """\
/until idle 300
/event joke_tell
/until joke 30
/wait 1
yes
/until conversation 120
/event stop
/until conversation 30
/wait 6
Where is the cafeteria?
/wait 6
yes
/until navigation_moving 60
/wait 3
the sky is blue today
/wait 10
stop
/until conversation 30
/wait 6
"""


def test_the_busy_hint_comes_only_for_a_line_nothing_came_of(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """ "yes" to the joke's question tells the joke, "stop" while moving stops: no hint for
    them; a remark while the robot drives is not taken up, and the hint says so."""
    script = tmp_path / "busy.txt"
    script.write_text(BUSY_LINES)
    log = tmp_path / "run.jsonl"
    assert main(["demo", "--script", str(script), "--log", str(log), "--seed", "3"]) == 0
    out = capsys.readouterr().out
    events = [r["event"] for r in _records(log) if r["kind"] == "state"]
    assert "joke_tell" in events and "navigation_start_moving" in events, events
    assert events[-1] == "stop"  # the "stop" was acted on
    hints = [line for line in out.splitlines() if "(busy in" in line]
    assert len(hints) == 1, out
    assert "busy in navigation_moving, nothing came of 'the sky is blue today'" in hints[0]
