"""Telling the way and understanding a visitor, over the whole embedded system.

`cyborg demo --script` runs every module on simulated time, as a visitor would meet
the robot; the checks read the JSON-lines log. Distances and sides are checked
against the map: the base planner's route from the pose the log shows, and the
bearing to the place relative to the logged heading.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path
from typing import Any

import pytest

from cyborg.cli.main import main
from cyborg.maps.default_map import DEFAULT_MAP_PATH
from cyborg.maps.planner import plan_route
from cyborg.navigation.database import NavigationDatabase
from cyborg.navigation.reach import RouteCheck

TOLERANCE = 0.3  # metres: ARNL's goal tolerance is 0.2 m
TOLD = re.compile(
    r"(?:The )?(?P<place>[\w ]+?) is (?:about )?(?P<m>\d+) metres? away, "
    r"(?P<side>ahead of me|to my left|to my right|behind me)"
    r"|You will find (?:the )?(?P<place2>[\w ]+?) (?:about )?(?P<m2>\d+) metres? away, "
    r"(?P<side2>ahead of me|to my left|to my right|behind me)",
    re.IGNORECASE,
)
SIDES = {
    "ahead of me": "ahead",
    "to my left": "left",
    "to my right": "right",
    "behind me": "behind",
}


@pytest.fixture(autouse=True)
def home(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("CYBORG_HOME", str(tmp_path / "home"))
    return tmp_path / "home"


def run(tmp_path: Path, script: str, seed: int = 5) -> list[dict[str, Any]]:
    path = tmp_path / "visit.txt"
    path.write_text(script)
    log = tmp_path / "visit.jsonl"
    assert main(["demo", "--script", str(path), "--log", str(log), "--seed", str(seed)]) == 0
    return [json.loads(line) for line in log.read_text().splitlines()]


def said(records: list[dict[str, Any]]) -> list[str]:
    return [str(r["text"]) for r in records if r["kind"] == "say"]


def pose_at(records: list[dict[str, Any]], t: float) -> tuple[float, float, float]:
    """The last pose logged at or before `t` (x, y in metres, yaw in radians)."""
    poses = [r for r in records if r["kind"] == "pose" and r["t"] <= t]
    last = poses[-1]
    return last["x"], last["y"], math.radians(last["yaw"])


def side(x: float, y: float, yaw: float, there: tuple[float, float]) -> str:
    fx, fy = math.cos(yaw), math.sin(yaw)
    tx, ty = there[0] - x, there[1] - y
    dot, cross, norm = fx * tx + fy * ty, fx * ty - fy * tx, math.hypot(tx, ty)
    if dot >= norm * math.cos(math.radians(45)):
        return "ahead"
    if dot <= -norm * math.cos(math.radians(45)):
        return "behind"
    return "left" if cross > 0 else "right"


def check_told(records: list[dict[str, Any]], home: Path, name: str) -> str:
    """The first 'where is' answer about `name` agrees with the map; returns it."""
    with NavigationDatabase(home / "navigation.db") as db:
        place = db.location(name)
    assert place is not None
    grid = RouteCheck.from_map_file(DEFAULT_MAP_PATH).grid
    for record in records:
        if record["kind"] != "say" or not (told := TOLD.search(str(record["text"]))):
            continue
        heard_place = (told["place"] or told["place2"]).lower()
        if heard_place not in (name, f"the {name}"):
            continue
        x, y, yaw = pose_at(records, record["t"])
        length = plan_route(grid, (x, y), (place.x, place.y)).length_m
        metres = int(told["m"] or told["m2"])
        step = 5 if length >= 10 else 1
        assert abs(metres - length) <= step / 2 + 0.5, (record["text"], length)
        assert SIDES[(told["side"] or told["side2"]).lower()] == side(x, y, yaw, (place.x, place.y))
        return str(record["text"])
    raise AssertionError(f"no directions to {name}: {said(records)}")


def arrived_at(records: list[dict[str, Any]], home: Path, name: str) -> bool:
    with NavigationDatabase(home / "navigation.db") as db:
        place = db.location(name)
    assert place is not None
    x, y, _ = pose_at(records, records[-1]["t"])
    return math.dist((x, y), (place.x, place.y)) <= TOLERANCE


def test_where_is_is_answered_from_where_the_robot_stands(tmp_path: Path, home: Path) -> None:
    records = run(
        tmp_path,
        "/until idle 300\nhello\n/wait 3\nwhere is el6\n/wait 8\nno thanks\n/wait 3\n"
        "would you mind taking me to el five\n/until idle 400\nhi again\n/wait 3\n"
        "where is the cafeteria from here\n/wait 8\nno\n/wait 3\n",
    )
    first = check_told(records, home, "el6")
    assert "past the waiting area" in first and first.endswith("show you the way?")
    later = check_told(records, home, "cafeteria")  # from el5, facing where it stopped
    assert "past the waiting area and the information desk" in later
    assert "Here we are, this is el5." in said(records)


def test_a_described_place_a_correction_and_the_time(tmp_path: Path, home: Path) -> None:
    records = run(
        tmp_path,
        "/until idle 300\nhello\n/wait 3\nwhat time is it\n/wait 4\n"
        "how do i get upstairs\n/wait 8\nno\n/wait 3\n"
        "go to the cafeteria no wait the lift\n/until idle 400\n",
    )
    lines = said(records)
    time_answers = [s for s in lines if "in the morning" in s]
    assert len(time_answers) == 1 and "9 o'clock" in time_answers[0], lines
    check_told(records, home, "elevator")  # upstairs: the elevator, told the way
    assert "Sorry, I did not get that." not in " ".join(lines)
    assert arrived_at(records, home, "elevator"), lines  # the lift, not the cafeteria


def test_bring_me_somewhere_i_can_sit_takes_the_visitor_there(tmp_path: Path, home: Path) -> None:
    records = run(
        tmp_path,
        "/until idle 300\nhello\n/wait 3\ncan you bring me somewhere i can sit and wait\n"
        "/until idle 400\n",
    )
    assert "Here we are, this is the waiting area." in said(records)
    assert arrived_at(records, home, "waiting area")
