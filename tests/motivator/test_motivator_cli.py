"""`cyborg motivator ...` on the database under CYBORG_HOME, and the explanations' rendering."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from cyborg.motivator.decision import EventTable, decide
from cyborg.motivator.explain import render_decision, render_decisions
from cyborg.motivator.store import MotivatorStore
from tests.cli import run_cli


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    return run_cli(capsys, "motivator", *argv)


def test_list_creates_defaults(home: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "list")
    assert code == 0 and "navigation_emotional" in out and "follower_follow" in out
    assert (home / "motivator.db").is_file()
    code, out, _ = run(capsys, "list", "--json", "--state", "idle")
    data = json.loads(out)
    assert [e["event"] for e in data["events"]] == ["navigation_emotional", "music_play"]


def test_add_remove_reset(home: Path, capsys: pytest.CaptureFixture[str]) -> None:
    event = "conversation_interest"  # a transition of idle in the built-in behaviour
    assert run(capsys, "add", "idle", event, "0.1", "-0.05", "0", "--step", "0.5")[0] == 0
    events = json.loads(run(capsys, "list", "--json")[1])["events"]
    added = next(e for e in events if e["event"] == event)
    assert added["reward"] == [0.1, -0.05, 0.0] and added["saturation_step"] == 0.5
    code, _, err = run(capsys, "add", "idle", event, "0", "0", "0")
    assert code == 1 and "already exists" in err and "Traceback" not in err
    assert run(capsys, "remove", "idle", event)[0] == 0
    code, _, err = run(capsys, "remove", "idle", event)
    assert code == 1 and err.count("\n") == 1
    assert run(capsys, "remove", "idle", "music_play")[0] == 0
    assert run(capsys, "reset")[0] == 0
    events = json.loads(run(capsys, "list", "--json")[1])["events"]
    assert "music_play" in {e["event"] for e in events}


def test_corrupt_database_is_one_line(home: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (home / "motivator.db").write_bytes(b"garbage" * 200)
    code, _, err = run(capsys, "list")
    assert code == 1 and "not a usable motivator database" in err and err.count("\n") == 1


def test_explain_shows_recorded_decisions(home: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert "no decisions" in run(capsys, "explain")[1]
    with MotivatorStore() as store:
        table = EventTable(store.events())
        for state in ("idle", "conversation", "navigation_moving"):
            decision = decide(table, state, (0.0, 0.0, 0.0), stamp=1.0, emotion="neutral")
            store.add_decision(decision.explanation)
            table.apply(decision.chosen)
    code, out, _ = run(capsys, "explain", "-n", "2")
    assert code == 0
    assert "chose joke_tell" in out and "no motivational events in state 'navigation_moving'" in out
    assert "navigation_emotional" not in out
    data = json.loads(run(capsys, "explain", "--json")[1])
    assert [d["state"] for d in data["decisions"]] == ["idle", "conversation", "navigation_moving"]


def test_render_lists_candidates_and_the_rest() -> None:
    from cyborg.motivator.store import StoredEvent

    events = [
        StoredEvent(i, "s", f"e{i}", (0.01 * i, 0.0, 0.0), 0.0, 0.33, "") for i in range(1, 9)
    ]
    decision = decide(EventTable(events), "s", (0.0, 0.0, 0.0), listed=4).explanation
    assert decision["chosen"] == "e8"
    assert [c["event"] for c in decision["candidates"]] == ["e8", "e7", "e6", "e5"]
    text = render_decision(decision, candidates=3)
    assert "chose e8" in text and "e6" in text and "e5" not in text
    assert "5 more of 8 (8 eligible)" in text
    assert render_decisions([]) == "no decisions recorded yet"
