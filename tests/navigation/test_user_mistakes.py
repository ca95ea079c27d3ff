"""A user's mistakes with the navigation database and commands: a clear error, nothing lost."""

from __future__ import annotations

import datetime as _dt
import math
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path
from types import SimpleNamespace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cyborg.errors import CyborgError
from cyborg.maps import arnl_map
from cyborg.navigation import database as database_module
from cyborg.navigation import map_places
from cyborg.navigation.database import SCHEMA_VERSION, NavigationDatabase, parse_time
from cyborg.navigation.map_places import MapGoal
from cyborg.navigation.models import normalise_heading
from tests.cli import run_cli

run = run_cli


# 1 -- names are cleaned the same way when stored and looked up -----------------
@pytest.mark.parametrize(
    ("typed", "stored"),
    [(" spaced  out ", "spaced out"), ("new\nline", "new line"), ("tab\tname", "tab name")],
)
def test_messy_names_are_cleaned_and_a_second_add_is_a_clear_duplicate(
    db: NavigationDatabase, typed: str, stored: str
) -> None:
    place = db.add_location(typed, 1, 2)
    assert place.name == stored
    assert db.location(typed) == place
    before = db.locations()
    with pytest.raises(CyborgError, match="already exists"):
        db.add_location(typed, 1, 2)
    with pytest.raises(CyborgError, match="already exists"):
        db.add_location(stored.upper(), 3, 4)
    assert db.locations() == before


def test_a_duplicate_add_on_the_command_line(
    capsys: pytest.CaptureFixture[str], home: Path
) -> None:
    assert run(capsys, "places", "add", " spaced  out ", "1", "2")[0] == 0
    code, _, err = run(capsys, "places", "add", " spaced  out ", "1", "2")
    assert code == 1 and "already exists" in err and "UNIQUE" not in err


def test_a_map_goal_differing_only_in_spacing_moves_the_place(db: NavigationDatabase) -> None:
    db.add_location("big hall", 1, 1, crowded=True)
    report = db.import_goals([MapGoal("  big   hall ", "Goal", 7.0, 8.0, 0.0)])
    assert report.moved == ["big hall"] and not report.added and not report.skipped
    hall = db.location("big hall")
    assert hall is not None and (hall.x, hall.y, hall.crowded) == (7.0, 8.0, True)


# 2 -- times ----------------------------------------------------------------------
@pytest.mark.parametrize(
    "text", ["0001-01-01T00:00+14:00", "9999-12-31T23:00-12:00", "9999-12-31T24:00"]
)
def test_times_at_the_ends_of_the_calendar_are_refused(text: str) -> None:
    with pytest.raises(CyborgError, match="out of range"):
        parse_time(text)


def test_24_00_is_the_next_midnight_and_bad_dates_say_what_is_wrong() -> None:
    assert parse_time("2026-12-14T24:00") == _dt.datetime(2026, 12, 15)
    assert parse_time("2026-12-31T24:00:00") == _dt.datetime(2027, 1, 1)
    with pytest.raises(CyborgError, match="day is out of range for month"):
        parse_time("2026-02-30T15:00")
    with pytest.raises(CyborgError, match="hour must be in"):
        parse_time("2026-12-14T25:00")
    with pytest.raises(CyborgError, match="ISO 8601"):
        parse_time("tomorrow")


def test_schedule_add_prints_like_schedule_list_and_notes_a_converted_offset(
    capsys: pytest.CaptureFixture[str], home: Path
) -> None:
    code, added, _ = run(
        capsys, "schedule", "add", "cafeteria", "2026-12-14T15:00", "2026-12-14T16:00",
        "--repeat", "weekdays", "--ignore",
    )  # fmt: skip
    assert code == 0
    assert "2026-12-14T15:00:00" in added and "weekdays" in added and "ignored" in added
    listed = run(capsys, "schedule", "list")[1]
    assert added.splitlines()[1] == listed.splitlines()[1]
    assert "offset" not in added
    code, out, _ = run(
        capsys, "schedule", "add", "el6", "2026-12-14T15:00+05:00", "2026-12-14T16:00+05:00"
    )
    assert code == 0 and "converted to local time" in out
    start = parse_time("2026-12-14T15:00+05:00").isoformat()
    assert start in out


def test_schedule_add_of_an_impossible_time_from_the_command_line(
    capsys: pytest.CaptureFixture[str], home: Path
) -> None:
    code, _, err = run(
        capsys, "schedule", "add", "cafeteria", "0001-01-01T00:00+14:00", "0001-01-01T02:00+14:00"
    )
    assert code == 1 and "out of range" in err and "Traceback" not in err


# 3 -- ids no row can have -----------------------------------------------------------
def test_huge_ids_are_just_missing(db: NavigationDatabase) -> None:
    huge = 99999999999999999999999
    with pytest.raises(CyborgError, match="no calendar event"):
        db.remove_event(huge)
    with pytest.raises(CyborgError, match="no calendar event"):
        db.set_event_ignored(huge, True)
    with pytest.raises(CyborgError, match="no sentence"):
        db.remove_sentence(huge)
    with pytest.raises(CyborgError, match="no sentence"):
        db.remove_sentence(-huge)


# 4 -- --replace keeps what was not given --------------------------------------------
def test_replace_changes_only_the_fields_given(db: NavigationDatabase) -> None:
    before = db.location("cafeteria")
    assert before is not None and before.crowded and before.pleasantness > 0
    moved = db.add_location("cafeteria", 1, 1, replace=True)
    assert (moved.x, moved.y) == (1, 1)
    assert (moved.heading, moved.crowded, moved.pleasantness, moved.aliases) == (
        before.heading,
        before.crowded,
        before.pleasantness,
        before.aliases,
    )
    changed = db.add_location("cafeteria", 2, 2, crowded=False, replace=True)
    assert not changed.crowded and changed.pleasantness == before.pleasantness


def test_replace_on_the_command_line_keeps_what_was_not_given(
    capsys: pytest.CaptureFixture[str], home: Path
) -> None:
    with NavigationDatabase(home / "navigation.db") as cli_db:
        before = cli_db.location("cafeteria")
    assert before is not None and before.crowded and before.pleasantness > 0
    assert run(capsys, "places", "add", "cafeteria", "1", "1", "--replace")[0] == 0
    assert (
        run(capsys, "places", "add", "cafeteria", "1", "1", "--replace", "--heading", "45")[0] == 0
    )
    with NavigationDatabase(home / "navigation.db") as cli_db:
        cafe = cli_db.location("cafeteria")
    assert cafe is not None and cafe.crowded and cafe.pleasantness == before.pleasantness
    assert cafe.heading == 45


# 5 -- another program's file, missing folders ------------------------------------
def test_another_programs_database_is_not_adopted(
    capsys: pytest.CaptureFixture[str], home: Path
) -> None:
    other = home / "other.sqlite"
    conn = sqlite3.connect(other)
    conn.execute("CREATE TABLE invoices (id INTEGER PRIMARY KEY, amount REAL)")
    conn.commit()
    conn.close()
    before = other.read_bytes()
    for argv in (("places", "list"), ("places", "add", "x", "1", "1")):
        code, _, err = run(capsys, *argv, "--db", str(other))
        assert code == 1 and "another program" in err and str(other) in err
    assert other.read_bytes() == before


def test_a_read_only_command_does_not_create_a_missing_folder(
    capsys: pytest.CaptureFixture[str], home: Path
) -> None:
    target = home / "nonexist" / "dir" / "x.db"
    for argv in (("places", "list"), ("schedule", "list"), ("sentences", "list")):
        code, _, err = run(capsys, *argv, "--db", str(target))
        assert code == 1 and "does not exist" in err
    assert not (home / "nonexist").exists()


# 6 -- undecodable labels ------------------------------------------------------------
def test_a_goal_label_that_was_not_utf8_is_skipped_with_its_name(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    goals = [
        {"type": "Goal", "label": "Kantina \ufffdst", "x": 1000.0, "y": 2000.0},
        {"type": "Goal", "label": "kitchen", "x": 3000.0, "y": 4000.0},
    ]
    monkeypatch.setattr(
        arnl_map, "read_map", lambda path: SimpleNamespace(goals=lambda: list(goals))
    )
    path = tmp_path / "latin1.map"
    path.write_bytes(b"2D-Map\n")
    found, skipped = map_places.read_map_goals(path)
    assert [g.name for g in found] == ["kitchen"]
    assert len(skipped) == 1 and "Kantina \ufffdst" in skipped[0] and "UTF-8" in skipped[0]


def test_the_database_refuses_an_undecoded_name(db: NavigationDatabase) -> None:
    with pytest.raises(CyborgError, match="U\\+FFFD"):
        db.add_location("Kantina \ufffdst", 1, 1)


# 7, 12 -- what remove says -----------------------------------------------------------
def test_remove_says_which_place_an_alias_named_and_how_many_events_went(
    capsys: pytest.CaptureFixture[str], home: Path
) -> None:
    code, out, _ = run(capsys, "places", "remove", "lift")
    assert code == 0 and "'elevator'" in out and "(alias 'lift')" in out
    for hour in (10, 12):
        start, end = f"2026-12-14T{hour}:00", f"2026-12-14T{hour + 1}:00"
        assert run(capsys, "schedule", "add", "el6", start, end)[0] == 0
    code, out, _ = run(capsys, "places", "remove", "el6", "--force")
    assert code == 0 and "2 calendar event" in out and "alias" not in out


# 8 -- names speech cannot tell apart --------------------------------------------------
@pytest.mark.parametrize(
    ("name", "clash"),
    [("Café", "cafe"), ("el-6", "el6"), ("El-5", "el5"), ("Entrance-2", "entrance 2")],
)
def test_a_name_that_sounds_like_another_place_is_refused(
    db: NavigationDatabase, name: str, clash: str
) -> None:
    before = db.locations()
    with pytest.raises(CyborgError, match=f"clashes with '{clash}'"):
        db.add_location(name, 1, 2)
    with pytest.raises(CyborgError, match="another place"):
        db.add_location("brand new room", 1, 2, aliases=[name])
    assert db.locations() == before


def test_a_name_without_letters_or_digits_is_refused(db: NavigationDatabase) -> None:
    with pytest.raises(CyborgError, match="no letters or digits"):
        db.add_location("?!", 1, 2)


# 9 -- coordinates and headings -----------------------------------------------------------
@pytest.mark.parametrize("x", [1e308, -1e7, 1e6 + 1])
def test_coordinates_beyond_the_bound_are_refused(db: NavigationDatabase, x: float) -> None:
    with pytest.raises(CyborgError, match="beyond"):
        db.add_location("far", x, 0)
    with pytest.raises(CyborgError, match="beyond"):
        db.add_location("far", 0, x)
    with pytest.raises(CyborgError, match="beyond"):
        db.move_location("cafeteria", x, 0, 0)
    assert db.location("far") is None


def test_coordinates_at_the_bound_are_accepted(db: NavigationDatabase) -> None:
    place = db.add_location("edge", 1e6, -1e6)
    assert (place.x, place.y) == (1e6, -1e6)


@settings(max_examples=60, deadline=None)
@given(st.floats(min_value=-1e9, max_value=1e9, allow_nan=False))
def test_headings_are_normalised_to_the_same_direction(degrees: float) -> None:
    turned = normalise_heading(degrees)
    assert -180.0 < turned <= 180.0
    assert math.cos(math.radians(turned)) == pytest.approx(
        math.cos(math.radians(degrees)), abs=1e-6
    )
    assert math.sin(math.radians(turned)) == pytest.approx(
        math.sin(math.radians(degrees)), abs=1e-6
    )


def test_stored_headings_are_normalised(db: NavigationDatabase) -> None:
    assert db.add_location("a", 0, 0, heading=270).heading == -90
    assert db.add_location("b", 0, 0, heading=-180).heading == 180
    assert db.add_location("c", 0, 0, heading=720).heading == 0


def test_import_skips_a_goal_with_huge_coordinates(db: NavigationDatabase) -> None:
    cafe = db.location("cafeteria")
    report = db.import_goals(
        [MapGoal("cafeteria", "Goal", 1e27, 1e27, 0.0), MapGoal("kitchen", "Goal", 1, 2, 0)]
    )
    assert report.added == ["kitchen"] and not report.moved
    assert len(report.skipped) == 1 and "cafeteria" in report.skipped[0]
    assert db.location("cafeteria") == cafe


def test_the_map_reader_side_skips_huge_goals(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    goals = [{"type": "Goal", "label": "moon", "x": 1e30, "y": 0.0}]
    monkeypatch.setattr(
        arnl_map, "read_map", lambda path: SimpleNamespace(goals=lambda: list(goals))
    )
    path = tmp_path / "huge.map"
    path.write_bytes(b"2D-Map\n")
    found, skipped = map_places.read_map_goals(path)
    assert found == [] and len(skipped) == 1 and "'moon'" in skipped[0]


# 10 -- identical duplicates -----------------------------------------------------------------
def test_identical_sentences_and_events_are_refused(db: NavigationDatabase) -> None:
    db.add_sentence("The LOCATION is cosy.", "opinion", "loved")
    with pytest.raises(CyborgError, match="already says"):
        db.add_sentence("  The LOCATION   is cosy. ", "opinion", "loved")
    db.add_sentence("The LOCATION is cosy.", "opinion", "elated")  # another emotion: fine
    db.add_sentence("The LOCATION is cosy.", "opinion")  # any emotion: fine
    assert len([s for s in db.sentences() if s.text == "The LOCATION is cosy."]) == 3

    db.add_event("cafeteria", "2026-12-14T15:00", "2026-12-14T16:00", "weekly")
    with pytest.raises(CyborgError, match="is the same"):
        db.add_event("cafe", "2026-12-14T15:00:00", "2026-12-14T16:00", "weekly", ignore=True)
    db.add_event("cafeteria", "2026-12-14T15:00", "2026-12-14T16:00")  # once: another event
    assert len(db.calendar_events()) == 2


# 11 -- a database this user may not write --------------------------------------------------
def _read_only_for_us(monkeypatch: pytest.MonkeyPatch, path: Path) -> None:
    real = os.access

    def access(target: object, mode: int, **kwargs: object) -> bool:
        if mode & os.W_OK and Path(str(target)).resolve() in (
            path.resolve(),
            path.parent.resolve(),
        ):
            return False
        return real(target, mode, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(database_module.os, "access", access)


def test_a_read_only_database_can_be_listed_but_not_changed(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    path = tmp_path / "navigation.db"
    NavigationDatabase(path).close()
    _read_only_for_us(monkeypatch, path)
    with NavigationDatabase(path, read_only=True) as db:
        assert db.read_only and db.location("cafeteria") is not None
    with pytest.raises(CyborgError, match="read-only"):
        NavigationDatabase(path)


def test_a_read_only_database_of_an_old_schema_says_what_to_do(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    path = tmp_path / "navigation.db"
    NavigationDatabase(path).close()
    conn = sqlite3.connect(path)
    conn.execute(f"PRAGMA user_version = {SCHEMA_VERSION - 1}")
    conn.close()
    _read_only_for_us(monkeypatch, path)
    with pytest.raises(CyborgError, match=r"read-only .* needs upgrading"):
        NavigationDatabase(path, read_only=True)


@pytest.fixture
def shared_folder() -> Iterator[Path]:
    folder = Path(tempfile.mkdtemp(prefix="cyborg-nav-ro-"))
    folder.chmod(0o755)
    yield folder
    shutil.rmtree(folder)


@pytest.mark.skipif(
    not hasattr(os, "geteuid") or os.geteuid() != 0 or shutil.which("setpriv") is None,
    reason="needs root and setpriv to run as another user",
)
def test_another_user_can_list_a_database_they_cannot_write(shared_folder: Path) -> None:
    path = shared_folder / "navigation.db"
    NavigationDatabase(path).close()
    path.chmod(0o644)
    before = path.read_bytes()
    as_nobody = ["setpriv", "--reuid=nobody", "--regid=nogroup", "--clear-groups"]
    env = {**os.environ, "CYBORG_HOME": str(shared_folder)}
    script = "import sys; from cyborg.cli.main import main; sys.exit(main(sys.argv[1:]))"

    def cyborg(*argv: str) -> subprocess.CompletedProcess[str]:
        command = [*as_nobody, sys.executable, "-c", script, *argv]
        return subprocess.run(command, env=env, capture_output=True, text=True, timeout=60)

    listed = cyborg("places", "list")
    unreadable = (
        "Permission denied" in listed.stderr and "cyborg" not in (listed.stderr.splitlines()[-1])
    )
    if unreadable or "No module named 'cyborg'" in listed.stderr:  # e.g. a clone in a 0700 dir
        pytest.skip("the project's files are not readable by nobody here")
    assert listed.returncode == 0, listed.stderr
    assert "cafeteria" in listed.stdout
    changed = cyborg("places", "add", "roof", "1", "1")
    assert changed.returncode == 1 and "read-only" in changed.stderr
    assert "Traceback" not in changed.stderr
    assert path.read_bytes() == before


def test_import_map_shows_what_the_map_reader_skipped(
    home: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A goal 1e30 mm away is dropped by the reader; import-map says so, by line."""
    far = tmp_path / "far.map"
    far.write_text(
        '2D-Map\nCairn: Goal 1e30 0 0 "" ICON "moon"\n'
        'Cairn: Goal 1000 2000 0 "" ICON "desk"\nDATA\n0 0\n'
    )
    code, out, err = run(capsys, "places", "import-map", str(far))
    assert code == 0, err
    assert f"{far}:2:" in err and "'moon'" in err
    code, out, err = run(capsys, "places", "list")
    assert "desk" in out and "moon" not in out
