"""`cyborg listen` and `cyborg demo --audio/--listen`: recordings in, what the robot
understood and answered out; mistakes and missing devices as one line."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from cyborg.voice.audio import RATE, write_wav
from tests.cli import run_cli
from tests.voice.speech import spoken


@pytest.fixture(autouse=True)
def home(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("CYBORG_HOME", str(tmp_path / "home"))
    return tmp_path / "home"


@pytest.fixture
def where(tmp_path: Path) -> Path:
    path = tmp_path / "where.wav"
    write_wav(path, spoken("where is the cafeteria"))
    return path


def test_listen_json_says_what_was_heard_and_understood(
    where: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = run_cli(capsys, "listen", str(where), "--json")
    assert code == 0
    [line] = out.splitlines()
    heard = json.loads(line)
    assert heard["transcript"] == "where is the cafeteria"
    assert heard["event"] == "navigation_information"
    assert heard["place"] == "cafeteria"
    assert 0.0 <= heard["confidence"] <= 1.0


def test_listen_mistakes_are_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.wav"
    bad.write_text("not sound")
    for argv, words in (
        (("listen", str(tmp_path / "none.wav")), "no such file"),
        (("listen", str(bad)), "not a PCM WAV file"),
        (("listen", str(bad), "--recogniser", "vosk"), "not a PCM WAV file"),
    ):
        code, _, err = run_cli(capsys, *argv)
        assert code == 1 and len(err.strip().splitlines()) == 1 and words in err, err


def test_a_recogniser_without_its_model_says_so_in_one_line(
    where: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    for backend in ("vosk", "whisper"):
        code, _, err = run_cli(capsys, "listen", str(where), "--recogniser", backend)
        assert code == 1 and "needs a model folder" in err and len(err.splitlines()) == 1
        empty = tmp_path / f"{backend}-model"
        empty.mkdir()
        code, _, err = run_cli(
            capsys, "listen", str(where), "--recogniser", backend, "--model", str(empty)
        )
        assert code == 1 and f"no {backend} model there" in err, err


def test_where_is_the_cafeteria_spoken_into_the_demo_gets_an_answer_about_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A recording of a user asking, waiting for the robot's offer, and accepting it."""
    pause = np.zeros(8 * RATE, np.int16)  # the robot offers to show the way meanwhile
    talk = tmp_path / "talk.wav"
    write_wav(talk, np.concatenate([spoken("where is the cafeteria"), pause, spoken("yes")]))
    script = tmp_path / "then.txt"
    script.write_text("/until idle 400\n")
    log = tmp_path / "run.jsonl"
    code, out, err = run_cli(
        capsys, "demo", "--audio", str(talk), "--script", str(script), "--log", str(log)
    )
    assert code == 0, err
    records = [json.loads(line) for line in log.read_text().splitlines()]
    heard = [r["text"] for r in records if r["kind"] == "heard"]
    events = [r["event"] for r in records if r["kind"] == "state"]
    said = [str(r["text"]) for r in records if r["kind"] == "say"]
    assert heard == ["where is the cafeteria", "yes"]
    assert "navigation_information" in events and "navigation_command" in events
    assert said[-1] == "Here we are, this is the cafeteria.", said
    assert 'you said: "where is the cafeteria"' in out


def test_listen_without_a_microphone_is_one_line(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    from cyborg.voice import sources

    if sources.has_input():
        pytest.skip("this machine has a microphone")
    code, _, err = run_cli(capsys, "demo", "--listen")
    assert code == 1 and "no microphone" in err and len(err.strip().splitlines()) == 1, err
