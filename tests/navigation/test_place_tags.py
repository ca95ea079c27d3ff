"""Places known by what they are for: tags in the database and in `cyborg places`."""

from __future__ import annotations

import json
import sqlite3
from pathlib import Path

import pytest

from cyborg.errors import CyborgError
from cyborg.navigation.database import MIGRATIONS, NavigationDatabase
from tests.cli import run_cli


def test_default_places_have_default_tags(db: NavigationDatabase) -> None:
    cafeteria = db.location("cafeteria")
    assert cafeteria is not None and {"food", "coffee", "lunch"} <= set(cafeteria.tags)
    waiting = db.location("waiting area")
    assert waiting is not None and {"sit", "wait"} <= set(waiting.tags)


def test_a_version_2_file_gets_the_default_tags_and_keeps_its_own_places(tmp_path: Path) -> None:
    path = tmp_path / "v2.db"
    conn = sqlite3.connect(path)
    for script in MIGRATIONS[:2]:
        conn.executescript(script)
    conn.execute("INSERT INTO locations (name, x, y) VALUES ('cafeteria', 1, 2)")
    conn.execute("INSERT INTO locations (name, x, y) VALUES ('roof', 3, 4)")
    conn.execute("PRAGMA user_version = 2")
    conn.commit()
    conn.close()
    with NavigationDatabase(path) as db:
        places = {p.name: p for p in db.locations()}
    assert "coffee" in places["cafeteria"].tags and (
        places["cafeteria"].x,
        places["cafeteria"].y,
    ) == (1, 2)
    assert places["roof"].tags == ()


def test_tags_are_added_removed_and_checked(db: NavigationDatabase) -> None:
    db.add_location("roof", 1, 2, tags=["view", "  fresh   air "])
    assert db.location("roof").tags == ("view", "fresh air")  # type: ignore[union-attr]
    db.add_location("roof", 1, 2, replace=True, tags=["sun"], untag=["view"])
    assert db.location("roof").tags == ("fresh air", "sun")  # type: ignore[union-attr]
    with pytest.raises(CyborgError, match=r"has no tag 'rain'.*nothing was changed"):
        db.add_location("roof", 5, 5, replace=True, untag=["rain"])
    with pytest.raises(CyborgError, match="longer than 4 words"):
        db.add_location("roof", 5, 5, replace=True, tags=["a place to sit in the sun"])
    with pytest.raises(CyborgError, match="no letters"):
        db.add_location("roof", 5, 5, replace=True, tags=["!!"])
    roof = db.location("roof")
    assert roof is not None and (roof.x, roof.tags) == (1, ("fresh air", "sun"))  # nothing lost
    db.remove_location("roof")  # the tags go with it (ON DELETE CASCADE)
    db.add_location("roof", 1, 2)
    assert db.location("roof").tags == ()  # type: ignore[union-attr]


@pytest.mark.usefixtures("home")
def test_places_command_edits_and_shows_tags(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(capsys, "places", "add", "roof", "1.5", "2", "--force", "--tag", "view")
    assert code == 0 and "tags view" in out
    code, out, _ = run_cli(
        capsys,
        "places",
        "add",
        "roof",
        "1.5",
        "2",
        "--force",
        "--replace",
        "--untag",
        "view",
        "--tag",
        "sun",
    )
    assert code == 0 and "tags sun" in out
    code, out, err = run_cli(
        capsys, "places", "add", "roof", "1.5", "2", "--force", "--replace", "--untag", "rain"
    )
    assert code != 0 and "has no tag 'rain'" in err and "Traceback" not in err
    listed = json.loads(run_cli(capsys, "places", "list", "--json")[1])
    assert [p["tags"] for p in listed if p["name"] == "roof"] == [["sun"]]
    table = run_cli(capsys, "places", "list")[1]
    assert "tags" in table.splitlines()[0] and "coffee" in table


@pytest.mark.usefixtures("home")
def test_understand_says_which_place_a_description_matched_and_why(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, out, _ = run_cli(capsys, "understand", "where can i get a coffee around here", "--json")
    data = json.loads(out)
    assert code == 0 and (data["event"], data["place"]) == ("navigation_information", "cafeteria")
    assert data["place_reason"] == "the cafeteria is known for 'coffee'"
    out = run_cli(capsys, "understand", "go to the cafeteria no wait the lift")[1]
    assert out.splitlines()[0] == "navigation_command elevator"
    assert "place: corrected from 'cafeteria'; 'lift' is another name for the elevator" in out
    assert json.loads(run_cli(capsys, "understand", "hello", "--json")[1])["place_reason"] is None
