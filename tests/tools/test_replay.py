"""Reading a --log back and folding it: the replay's model, without a browser."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import pytest

from cyborg.cli.main import main
from cyborg.errors import CyborgError
from cyborg.tools.commands import CommandError
from cyborg.tools.replay.log_file import read_log
from cyborg.tools.replay.server import load_replay
from tests.tools.replay_fixtures import record_scenario


@pytest.fixture(scope="module")
def scenario_c(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return record_scenario(tmp_path_factory.mktemp("replay") / "c.jsonl")


def test_the_log_has_what_a_replay_needs(scenario_c: Path) -> None:
    kinds = {r["kind"] for r in read_log(scenario_c)}
    # the kinds the recorder always wrote, and those added for replay
    assert {"state", "emotion", "say", "heard", "decision", "pose"} <= kinds
    assert {"pad", "spoken", "goal", "path_state"} <= kinds
    # since issue 28 the motivator holds back in C (the robot stays after each trip):
    # a decision held back has its candidates as a chosen one does
    weighed = [r for r in read_log(scenario_c) if r["kind"] == "decision" and r["state"] == "idle"]
    assert weighed and weighed[0]["candidates"], "a decision keeps its candidates"


def test_stepping_to_the_arrival_shows_navigation_talking_at_the_cafeteria(
    scenario_c: Path,
) -> None:
    source = load_replay(scenario_c)
    tl = source.timeline
    arrival = tl.first_index("state", from_state="navigation_moving", to_state="navigation_talking")
    assert arrival is not None
    # the module of navigation_talking succeeds in the same millisecond: by time alone the
    # moment would show idle, by record it shows the arrival
    assert tl.times[arrival + 1] == tl.times[arrival]
    by_time = tl.snapshot(tl.index_at(tl.times[arrival]))
    assert by_time["state"]["current"] == "idle"
    snap = tl.snapshot(arrival)
    assert snap["state"]["current"] == "navigation_talking"
    assert snap["highlight"]["nodes"] == ["navigation_talking"]
    cafeteria = next(g for g in snap["map"]["goals"] if g["name"] == "cafeteria")
    pose = snap["pose"]
    assert math.dist((pose["x"], pose["y"]), (cafeteria["x"], cafeteria["y"])) < 1.0
    assert snap["state_stats"]["navigation_moving"]["outcome"] == "succeeded"
    assert snap["state_stats"]["navigation_talking"]["entered"] == 1
    assert snap["replay"]["index"] == arrival
    # a moment earlier the robot is still under way, farther off
    before = tl.snapshot(tl.index_at(tl.times[arrival] - 10.0))
    assert before["state"]["current"] == "navigation_moving"
    far = math.dist((before["pose"]["x"], before["pose"]["y"]), (cafeteria["x"], cafeteria["y"]))
    assert far > 3.0


def test_snapshot_is_what_was_known_then(scenario_c: Path) -> None:
    tl = load_replay(scenario_c).timeline
    last = tl.snapshot(len(tl.records) - 1)
    early = tl.snapshot(tl.index_at(tl.start + 1.0))
    assert len(early["log"]) < len(last["log"])
    assert len(early["pad_history"]) <= len(last["pad_history"])
    said = [u["text"] for u in last["utterances"] if u["kind"] != "heard"]
    says = [r for r in read_log(scenario_c) if r["kind"] == "say"]
    # one entry per utterance said (its 'spoken' folded in), a text said twice twice
    assert len(said) == len(says), "an utterance said and then spoken is one entry"
    assert any(u["status"] == "cut off" for u in last["utterances"])
    assert "this is el6" in " ".join(said)


def test_the_last_choice_is_the_motivators_last_chosen_event(tmp_path: Path) -> None:
    log = record_scenario(tmp_path / "stay.jsonl", "STAY")  # it wanders after the stay
    last = load_replay(log).timeline
    snap = last.snapshot(len(last.records) - 1)
    chosen = [r for r in read_log(log) if r["kind"] == "decision" and r["chosen"]]
    assert chosen and snap["last_choice"] is not None
    assert snap["last_choice"]["chosen"] == chosen[-1]["chosen"]


def test_seek_resyncs_and_other_commands_are_refused(scenario_c: Path) -> None:
    source = load_replay(scenario_c)
    seen: list[Any] = []
    source.add_listener(seen.append)
    done = source.command({"cmd": "seek", "t": 50.0})
    assert "50.00 s" in done and seen == [[("resync", None)]]
    assert source.snapshot()["replay"]["t"] == 50.0
    source.command({"cmd": "seek", "index": 3})
    assert source.snapshot()["replay"]["index"] == 3
    source.command({"cmd": "seek", "t": 1e9})
    assert source.snapshot()["replay"]["t"] == source.timeline.end
    with pytest.raises(CommandError, match="cannot be steered"):
        source.command({"cmd": "stop"})
    with pytest.raises(CommandError, match="'t' must be"):
        source.command({"cmd": "seek", "t": "soon"})


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("", "has no records"),
        ('{"t": 0, "kind": "state"}\nnot json\n', ":2: not a JSON record"),
        ("[1, 2]\n", ":1: a record must be a JSON object"),
        ('{"kind": "state"}\n', ":1: the record has no time"),
        ('{"t": 1}\n', ":1: the record has no 'kind'"),
    ],
)
def test_a_broken_log_is_one_line_naming_file_and_line(
    tmp_path: Path, content: str, message: str
) -> None:
    path = tmp_path / "bad.jsonl"
    path.write_text(content)
    with pytest.raises(CyborgError, match=message):
        read_log(path)


def test_the_cli_says_what_is_wrong(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["replay", str(tmp_path / "missing.jsonl")]) != 0
    err = capsys.readouterr().err
    assert "no such log file" in err and "Traceback" not in err
    bad = tmp_path / "b.jsonl"
    bad.write_text(json.dumps({"t": 0, "kind": "state"}) + "\n")
    assert main(["replay", str(bad), "--port", "70000"]) != 0
    assert "--port must be in 0..65535" in capsys.readouterr().err


def test_the_emotions_switch_is_recorded_and_replayed(scenario_c: Path, tmp_path: Path) -> None:
    """The replay showed "EMOTIONS ?": the switch was not in the log. The recorder writes it
    (the emotion module's latched status), and a replay shows it as it was at each moment."""
    switches = [r for r in read_log(scenario_c) if r["kind"] == "emotions_enabled"]
    assert switches and switches[0]["on"] is True
    tl = load_replay(scenario_c).timeline
    assert tl.snapshot(len(tl.records) - 1)["emotions_enabled"] is True

    log = tmp_path / "switch.jsonl"
    records = [
        {"t": 0.0, "time": "2026-01-01T10:00:00", "kind": "state", "event": "",
         "from_state": "", "to_state": "idle", "sender": "cyborg_controller"},
        {"t": 1.0, "kind": "emotions_enabled", "on": True},
        {"t": 2.0, "kind": "emotions_enabled", "on": False},
        {"t": 3.0, "kind": "emotions_enabled", "on": "maybe"},  # malformed: kept as it was
    ]  # fmt: skip
    log.write_text("".join(json.dumps(r) + "\n" for r in records))
    tl = load_replay(log).timeline
    assert [tl.snapshot(i)["emotions_enabled"] for i in range(4)] == [None, True, False, False]
