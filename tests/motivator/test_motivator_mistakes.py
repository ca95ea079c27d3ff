"""A user's mistakes with the motivator's store and CLI: one clear line, nothing lost."""

from __future__ import annotations

import json
import logging
import re
import shutil
import sqlite3
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cyborg.behaviour.loader import default_behaviour_path, load_behaviour
from cyborg.middleware.embedded.system import EmbeddedSystem
from cyborg.motivator import defaults
from cyborg.motivator.node import Motivator
from cyborg.motivator.store import MotivatorStore, MotivatorStoreError
from cyborg.msgs.cyborg_controller import SystemState
from cyborg.msgs.std_msgs import String
from cyborg.names import REGISTER_EVENT, STATE_CHANGE
from cyborg.navigation.database import NavigationDatabase
from tests.cli import run_cli

REPO = Path(__file__).resolve().parents[2]


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    return run_cli(capsys, "motivator", *argv)


def one_line_error(code: int, err: str) -> bool:
    return code == 1 and err.count("\n") == 1 and err.startswith("cyborg: error: ")


def listed(capsys: pytest.CaptureFixture[str], *db: str) -> list[dict]:
    code, out, err = run(capsys, "list", "--json", *db)
    assert code == 0, err
    return json.loads(out)["events"]


# -- 1. events that can never work --------------------------------------------------


@pytest.mark.parametrize("outcome", ["succeeded", "aborted"])
def test_add_refuses_outcomes(home: Path, capsys: pytest.CaptureFixture[str], outcome: str) -> None:
    before = listed(capsys)
    code, _, err = run(capsys, "add", "idle", outcome, "2", "2", "2", "--step", "0", "--force")
    assert one_line_error(code, err) and "outcome" in err and "controller" in err
    assert listed(capsys) == before


def test_store_refuses_outcomes_too(tmp_path: Path) -> None:
    with MotivatorStore(tmp_path / "m.db") as store:
        with pytest.raises(MotivatorStoreError, match="outcome"):
            store.add_event("idle", "aborted", 0.1, 0.0, 0.0)
        with pytest.raises(MotivatorStoreError, match="outcome"):
            store.add_events([defaults.EventSpec("conversation", "succeeded", (0.1, 0, 0))])


def test_add_refuses_upper_case_with_a_hint(home: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, "add", "Idle", "Music_Play", "0.1", "0", "0")
    assert one_line_error(code, err) and "lower case" in err and "'idle'" in err
    code, _, err = run(capsys, "add", "idle", "Music_Play", "0.1", "0", "0")
    assert one_line_error(code, err) and "'music_play'" in err


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.text(alphabet="aZ_9 -é\n", min_size=1, max_size=6))
def test_names_follow_the_behaviour_rule(
    tmp_path_factory: pytest.TempPathFactory, name: str
) -> None:
    path = tmp_path_factory.mktemp("names") / "m.db"
    with MotivatorStore(path) as store:
        valid = re.fullmatch(r"[a-z][a-z0-9_]*", name) is not None
        if valid:
            store.add_event(name, "x", 0.1, 0.0, 0.0)
        else:
            with pytest.raises(MotivatorStoreError, match="state name"):
                store.add_event(name, "x", 0.1, 0.0, 0.0)


def test_add_refuses_what_the_behaviour_cannot_do(
    home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    before = listed(capsys)
    code, _, err = run(capsys, "add", "idle", "navigation_feedback", "0.1", "0", "0")
    assert one_line_error(code, err) and "not a transition of 'idle'" in err and "--force" in err
    code, _, err = run(capsys, "add", "dancing", "music_play", "0.1", "0", "0")
    assert one_line_error(code, err) and "state 'dancing' is not in the behaviour" in err
    assert listed(capsys) == before
    # a transition of the state is taken without --force
    assert run(capsys, "add", "conversation", "navigation_information", "0.1", "0", "0")[0] == 0


def test_force_adds_with_a_warning(home: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "add", "idle", "dance", "0.1", "0", "0", "--force")
    assert code == 0 and "added idle/dance" in out
    assert "warning" in err and "not a transition of 'idle'" in err
    assert ("idle", "dance") in {(e["state"], e["event"]) for e in listed(capsys)}


def test_add_checks_against_a_given_behaviour(
    home: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = shutil.copytree(default_behaviour_path().parent, tmp_path / "behaviours")
    text = default_behaviour_path().read_text()
    assert "      music_play: music\n" in text  # the idle transition this test extends
    custom = folder / "custom.yaml"
    custom.write_text(
        text.replace(
            "      music_play: music\n", "      music_play: music\n      dance: music\n", 1
        )
    )
    assert "dance" in load_behaviour(custom).transitions_of("idle")
    code, _, err = run(capsys, "add", "idle", "dance", "0.1", "0", "0", "--behaviour", str(custom))
    assert code == 0 and err == ""


def test_the_node_never_chooses_an_outcome(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    path = tmp_path / "old.db"
    MotivatorStore(path).close()
    with sqlite3.connect(path) as conn:  # an old database, written before add refused these
        conn.execute("DELETE FROM events")
        conn.execute(
            "INSERT INTO events (state, event, reward_pleasure, reward_arousal, "
            "reward_dominance, saturation_step) VALUES ('idle', 'aborted', 2, 2, 2, 0)"
        )
    conn.close()
    sent: list[str] = []
    caplog.set_level(logging.WARNING)
    with EmbeddedSystem(seed=1) as system, MotivatorStore(path) as store:
        controller = system.node("fake_controller")
        controller.subscribe(REGISTER_EVENT, String, lambda msg, info: sent.append(msg.data))
        state = controller.publisher(STATE_CHANGE, SystemState, latch=True)
        state.publish(SystemState("", "", "idle"))
        motivator = Motivator(system.node("cyborg_motivator"), store, period=2.0)
        system.run_for(10.5)
        motivator.reload()  # as after a change on disk: still said only once
        system.run_for(4.0)
        assert sent == []
        assert motivator.decisions[-1]["candidates_total"] == 0
        motivator.close()
    warnings = [r.getMessage() for r in caplog.records if "idle/aborted" in r.getMessage()]
    assert warnings == [
        "motivational event idle/aborted left out: an outcome is raised only by the "
        "controller (remove it with `cyborg motivator remove idle aborted`)"
    ]


# -- 2. --replace keeps what is not given ---------------------------------------------


def test_replace_keeps_the_fields_not_given(home: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert run(capsys, "add", "idle", "music_play", "0.1", "0.1", "0.1", "--replace")[0] == 0
    music = next(e for e in listed(capsys) if e["event"] == "music_play")
    shipped = next(e for e in defaults.DEFAULT_EVENTS if e.event == "music_play")
    assert music["reward"] == [0.1, 0.1, 0.1]
    assert music["description"] == shipped.description != ""
    assert music["saturation_step"] == shipped.saturation_step
    args = ("add", "idle", "music_play", "0", "0.2", "0", "--replace", "--step", "0.5")
    assert run(capsys, *args, "--description", "louder")[0] == 0
    music = next(e for e in listed(capsys) if e["event"] == "music_play")
    assert (music["saturation_step"], music["description"]) == (0.5, "louder")
    assert run(capsys, "add", "idle", "music_play", "0", "0.2", "0", "--replace")[0] == 0
    music = next(e for e in listed(capsys) if e["event"] == "music_play")
    assert (music["saturation_step"], music["description"]) == (0.5, "louder")


def test_store_replace_keeps_the_fields_not_given(tmp_path: Path) -> None:
    with MotivatorStore(tmp_path / "m.db") as store:
        store.add_event("idle", "dance", 0.1, 0.0, 0.0, 0.5, "a dance")
        kept = store.add_event("idle", "dance", 0.2, 0.0, 0.0, replace=True)
        assert (kept.reward, kept.saturation_step, kept.description) == (
            (0.2, 0.0, 0.0),
            0.5,
            "a dance",
        )
        fresh = store.add_event("idle", "hum", 0.1, 0.0, 0.0)
        assert (fresh.saturation_step, fresh.description) == (0.33, "")


# -- 3. explain's numbers -------------------------------------------------------------


def record_decisions(count: int) -> None:
    with MotivatorStore() as store:
        for i in range(count):
            store.add_decision({"stamp": float(i), "state": "idle", "chosen": None, "reason": "r"})


@pytest.mark.parametrize(
    "argv",
    [
        ("-n", "0"),
        ("-n", "-5"),
        ("--candidates", "0"),
        ("--candidates", "-1"),
        ("--json", "-n", "0"),
    ],
)
def test_explain_refuses_numbers_below_one(
    home: Path, capsys: pytest.CaptureFixture[str], argv: tuple[str, ...]
) -> None:
    record_decisions(3)
    code, out, err = run(capsys, "explain", *argv)
    assert one_line_error(code, err) and "positive integer" in err and out == ""


def test_explain_takes_huge_numbers(home: Path, capsys: pytest.CaptureFixture[str]) -> None:
    record_decisions(3)
    huge = "99999999999999999999999"
    code, out, err = run(capsys, "explain", "--json", "-n", huge, "--candidates", huge)
    assert code == 0, err
    assert [d["stamp"] for d in json.loads(out)["decisions"]] == [0.0, 1.0, 2.0]


def test_store_decisions_refuses_a_bad_limit(tmp_path: Path) -> None:
    with MotivatorStore(tmp_path / "m.db") as store:
        store.add_decision({"stamp": 1.0, "state": "idle", "chosen": None})
        for bad in (0, -5, True):
            with pytest.raises(MotivatorStoreError, match="positive integer"):
                store.decisions(bad)
        assert len(store.decisions(10**30)) == 1


# -- 4. a locked database -------------------------------------------------------------


def test_locked_database_is_one_clear_sentence(
    home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    run(capsys, "list")
    holder = sqlite3.connect(home / "motivator.db", isolation_level=None, timeout=0.1)
    holder.execute("BEGIN EXCLUSIVE")
    try:
        code, _, err = run(capsys, "list")
    finally:
        holder.execute("ROLLBACK")
        holder.close()
    assert one_line_error(code, err)
    assert str(home / "motivator.db") in err and "locked by another program" in err
    said = err.replace(str(home / "motivator.db"), "FILE")
    assert said.count("motivator database") == 1 and said.count("locked") == 1


def test_list_works_while_another_program_writes(
    home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    before = listed(capsys)
    holder = sqlite3.connect(home / "motivator.db", isolation_level=None, timeout=0.1)
    holder.execute("BEGIN IMMEDIATE")
    holder.execute("UPDATE events SET saturation = 0.5")  # not committed yet
    try:
        assert listed(capsys) == before
        code, _, err = run(capsys, "add", "idle", "conversation_interest", "0.1", "0", "0")
        assert one_line_error(code, err) and "locked by another program" in err
    finally:
        holder.execute("ROLLBACK")
        holder.close()
    assert listed(capsys) == before


# -- 5. a database of another program -------------------------------------------------


def test_navigation_database_is_not_a_motivator_database(
    home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    nav = home / "navigation.db"
    NavigationDatabase(nav).close()
    content = nav.read_bytes()
    code, _, err = run(capsys, "list", "--db", str(nav))
    assert one_line_error(code, err)
    assert f"{nav} is not a motivator database" in err and "update cyborg" not in err
    assert nav.read_bytes() == content


@pytest.mark.parametrize(
    "setup",
    [
        "PRAGMA user_version = 1",  # marked by another program, no tables
        "CREATE TABLE events (x)",  # one table of the same name
        "CREATE VIEW v AS SELECT 1",  # no table, but not empty
    ],
)
def test_another_programs_file_is_not_adopted(tmp_path: Path, setup: str) -> None:
    path = tmp_path / "other.db"
    conn = sqlite3.connect(path)
    conn.execute(setup)
    conn.commit()
    conn.close()
    content = path.read_bytes()
    with pytest.raises(MotivatorStoreError, match="not a motivator database") as caught:
        MotivatorStore(path)
    assert str(path) in str(caught.value)
    assert path.read_bytes() == content


def test_an_empty_file_is_adopted(tmp_path: Path) -> None:
    path = tmp_path / "touched.db"
    path.touch()
    with MotivatorStore(path) as store:
        assert len(store.events()) == len(defaults.DEFAULT_EVENTS)


# -- 6. the duplicate's hint ----------------------------------------------------------


def test_duplicate_hint_names_only_the_option(
    home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, _, err = run(capsys, "add", "idle", "music_play", "0", "0", "0")
    assert one_line_error(code, err) and "already exists" in err
    assert "--replace" in err and "replace=True" not in err


# -- 7. --db after the action ---------------------------------------------------------


def test_db_before_or_after_the_action(
    home: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    other = tmp_path / "elsewhere.db"
    assert (
        run(capsys, "add", "idle", "conversation_interest", "0.1", "0", "0", "--db", str(other))[0]
        == 0
    )
    assert not (home / "motivator.db").exists()
    after = listed(capsys, "--db", str(other))
    code, out, _ = run(capsys, "--db", str(other), "list", "--json")
    assert code == 0 and json.loads(out)["events"] == after
    assert "conversation_interest" in {e["event"] for e in after}
    code, _, err = run(capsys, "--db", str(home / "a.db"), "list", "--db", str(other))
    assert one_line_error(code, err) and "--db given twice" in err


# -- 8. the docs show the shipped rewards ---------------------------------------------


def test_docs_show_the_default_rewards() -> None:
    page = (REPO / "docs" / "emotion-and-motivator.md").read_text()
    rows = {}
    for line in page.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) >= 3 and cells[0] in {"idle", "conversation"}:
            for event in cells[1].split(","):
                rows[(cells[0], event.strip())] = cells[2]
    for spec in defaults.DEFAULT_EVENTS:
        numbers = [float(v) for v in re.findall(r"[+-]?\d+\.\d+", rows[(spec.state, spec.event)])]
        assert numbers == list(spec.reward), (spec.event, rows[(spec.state, spec.event)])
