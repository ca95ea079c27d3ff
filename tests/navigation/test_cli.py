"""The navigation commands, as a user runs them (under CYBORG_HOME)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tests.cli import run_cli

pytestmark = pytest.mark.usefixtures("home")


run = run_cli


def test_places(capsys: pytest.CaptureFixture[str], home: Path) -> None:
    code, out, _ = run(capsys, "places", "list", "--json")
    assert code == 0 and (home / "navigation.db").exists()
    names = [p["name"] for p in json.loads(out)]
    assert "entrance 2" in names and "cafeteria" in names
    assert (
        run(
            capsys,
            "places",
            "add",
            "roof",
            "1.5",
            "2",
            "--alias",
            "terrace",
            "--crowded",
            "yes",
            "--pleasantness",
            "0.8",
            "--tag",
            "view",
        )[0]
        == 0
    )
    roof = [
        p for p in json.loads(run(capsys, "places", "list", "--json")[1]) if p["name"] == "roof"
    ]
    assert roof == [
        {
            "id": roof[0]["id"],
            "name": "roof",
            "aliases": ["terrace"],
            "tags": ["view"],
            "x": 1.5,
            "y": 2.0,
            "heading": 0.0,
            "crowded": True,
            "pleasantness": 0.8,
        }
    ]
    code, _, err = run(capsys, "places", "add", "bad", "nan", "0")
    assert code == 1 and "finite" in err and "Traceback" not in err
    assert run(capsys, "places", "remove", "terrace")[0] == 0
    code, _, err = run(capsys, "places", "remove", "roof")
    assert code == 1 and "no place" in err


def test_import_map(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    path = tmp_path / "small.map"
    path.write_text(
        "2D-Map\nMinPos: 0 0\nMaxPos: 10000 10000\n"
        'Cairn: GoalWithHeading 1000 2000 90 "" ICON "kitchen"\n'
        'Cairn: Goal 3000 -500 0 "" ICON "cafeteria"\n'
        "DATA\n0 0\n"
    )
    code, out, _ = run(capsys, "places", "import-map", str(path), "--json")
    assert code == 0 and json.loads(out) == {"added": 1, "updated": 1, "goals": 2}
    places = {p["name"]: p for p in json.loads(run(capsys, "places", "list", "--json")[1])}
    assert (places["kitchen"]["x"], places["kitchen"]["y"], places["kitchen"]["heading"]) == (
        1.0,
        2.0,
        90.0,
    )
    assert (places["cafeteria"]["x"], places["cafeteria"]["y"]) == (3.0, -0.5)
    assert places["cafeteria"]["crowded"]  # what the map does not say is kept
    code, _, err = run(capsys, "places", "import-map", str(tmp_path / "missing.map"))
    assert code == 1 and "does not exist" in err


def test_schedule(capsys: pytest.CaptureFixture[str]) -> None:
    assert (
        run(
            capsys,
            "schedule",
            "add",
            "cafeteria",
            "2026-12-14T15:00",
            "2026-12-14T15:59",
            "--repeat",
            "weekdays",
        )[0]
        == 0
    )
    (event,) = json.loads(run(capsys, "schedule", "list", "--json")[1])
    assert event["location"] == "cafeteria" and event["recurrence"] == "weekdays"
    assert event["start"] == "2026-12-14T15:00:00"
    code, _, err = run(capsys, "schedule", "add", "cafeteria", "15:00", "soon")
    assert code == 1 and "ISO 8601" in err
    assert run(capsys, "schedule", "remove", str(event["id"]))[0] == 0
    assert json.loads(run(capsys, "schedule", "list", "--json")[1]) == []


def test_sentences(capsys: pytest.CaptureFixture[str]) -> None:
    assert run(capsys, "sentences", "add", "The LOCATION is cosy.", "--emotion", "loved")[0] == 0
    listed = json.loads(run(capsys, "sentences", "list", "--purpose", "opinion", "--json")[1])
    mine = [s for s in listed if s["text"] == "The LOCATION is cosy."]
    assert mine and mine[0]["emotion"] == "loved"
    assert run(capsys, "sentences", "remove", str(mine[0]["id"]))[0] == 0


def test_understand(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "understand", "where is the cafeteria?", "--json")
    assert code == 0
    data = json.loads(out)
    assert (data["event"], data["place"]) == ("navigation_information", "cafeteria")
    assert run(capsys, "understand", "go to EL6")[1].splitlines()[0] == "navigation_command el6"
    assert run(capsys, "understand", "where is the library")[1].startswith("none")
