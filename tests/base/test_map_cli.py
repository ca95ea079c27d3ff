"""`cyborg map info|render|route` and the shipped default map."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from cyborg.maps.arnl_map import format_map, read_map
from cyborg.maps.default_map import DEFAULT_MAP_PATH, build_glassgarden
from cyborg.maps.occupancy import grid_from_map
from cyborg.maps.planner import plan_route
from tests.cli import run_cli

GOALS = [
    "information desk",
    "cafeteria",
    "entrance",
    "entrance 2",
    "el5",
    "el6",
    "waiting area",
    "elevator",
]


run = run_cli


def test_shipped_map_is_what_the_generator_makes() -> None:
    assert DEFAULT_MAP_PATH.read_text() == format_map(build_glassgarden())


def test_default_map_goals_are_all_reachable_in_tens_of_seconds() -> None:
    m = read_map(DEFAULT_MAP_PATH)
    labels = {g.label: g for g in m.goals()}
    assert set(GOALS) <= set(labels)
    assert labels["home"].type in ("Dock", "RobotHome")
    assert len(m.forbidden_areas()) >= 2 and len(m.forbidden_lines()) >= 1
    assert any(a.theta % 90 for a in m.forbidden_areas())  # one of them rotated
    grid = grid_from_map(m)
    desk = labels["information desk"]
    for name in [*GOALS, "home"]:
        goal = labels[name]
        assert grid.is_free(goal.x / 1000, goal.y / 1000), name
        if name == "information desk":
            continue
        route = plan_route(grid, (desk.x / 1000, desk.y / 1000), (goal.x / 1000, goal.y / 1000))
        seconds = route.length_m / 0.75
        assert 3.0 < seconds < 90.0, (name, seconds)
    far = plan_route(
        grid,
        (labels["entrance 2"].x / 1000, labels["entrance 2"].y / 1000),
        (labels["elevator"].x / 1000, labels["elevator"].y / 1000),
    )
    assert far.length_m / 0.75 < 120.0  # the two far ends: still not minutes


def test_info_json(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "map", "info", "--json")
    assert code == 0
    info = json.loads(out)
    assert info["points"] > 1000 and info["lines"] > 20
    assert {g["name"] for g in info["goals"]} >= set(GOALS)
    assert info["forbidden_areas"] == 2 and info["forbidden_lines"] == 1
    desk = next(g for g in info["goals"] if g["name"] == "information desk")
    assert (desk["x"], desk["y"], desk["theta"]) == (10000, 9500, 90)
    assert desk["type"] == "GoalWithHeading"
    b = info["bounds"]
    assert b["max_x"] - b["min_x"] > 40_000


def test_info_text_on_a_given_file(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    path = tmp_path / "small.map"
    path.write_text('2D-Map\nCairn: Goal 1000 0 0 "" ICON "a b"\nDATA\n0 0\n5000 5000\n')
    code, out, _ = run(capsys, "map", "info", str(path))
    assert code == 0 and "'a b'" in out and "points: 2" in out


def test_route_json(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "map", "route", "information desk", "el6", "--json")
    assert code == 0
    r = json.loads(out)
    assert set(r) >= {"length_m", "plan_ms", "waypoints_m", "inflation_m", "footprint_m"}
    assert r["waypoints_m"][0] == [10.0, 9.5] and r["waypoints_m"][-1] == [33.25, 2.5]
    straight = math.dist((10.0, 9.5), (33.25, 2.5))
    assert straight <= r["length_m"] < straight * 1.3
    assert r["plan_ms"] > 0


def test_route_with_file_and_mm_coordinates(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    path = tmp_path / "box.map"
    path.write_text(
        "2D-Map\nLINES\n0 0 10000 0\n10000 0 10000 10000\n10000 10000 0 10000\n"
        "0 10000 0 0\n5000 0 5000 8000\nDATA\n"
    )
    code, out, _ = run(capsys, "map", "route", str(path), "2000,2000", "8000,2000", "--json")
    assert code == 0
    r = json.loads(out)
    assert r["length_m"] > 12.0  # around the wall's end at y = 8 m
    assert any(y > 8.0 for _, y in r["waypoints_m"])


def test_route_text_says_its_units(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "map", "route", "information desk", "el6")
    assert code == 0
    assert "waypoints (x, y in m): (10.00, 9.50)" in out and "(33.25, 2.50)" in out


def test_route_footprint_and_inflation_options(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """A 0.6 m door: closed to the Pioneer LX at 0.1 m cells, open to a smaller robot."""
    path = tmp_path / "door.map"
    path.write_text(
        "2D-Map\nLINES\n0 0 12000 0\n12000 0 12000 6000\n12000 6000 0 6000\n0 6000 0 0\n"
        "6000 0 6000 2800\n6000 3400 6000 6000\nDATA\n"
    )
    code, _, err = run(capsys, "map", "route", str(path), "2000,3000", "10000,3000")
    assert code == 1 and "no collision-free path" in err
    code, out, _ = run(
        capsys,
        "map",
        "route",
        str(path),
        "2000,3000",
        "10000,3000",
        "--footprint",
        "0.4x0.3",
        "--inflation",
        "0.4",
        "--json",
    )
    assert code == 0
    r = json.loads(out)
    assert r["footprint_m"] == [0.4, 0.3] and r["inflation_m"] == 0.4
    assert r["length_m"] == pytest.approx(8.0, abs=0.3)
    code, _, err = run(capsys, "map", "route", "cafeteria", "el6", "--footprint", "wide")
    assert code == 2 and "footprint must be LENGTHxWIDTH" in err


@pytest.mark.parametrize(
    ("args", "fragment"),
    [
        (["map", "route", "information desk", "mars"], "no goal named 'mars'"),
        (["map", "route", "information desk", "0,3000"], "no route"),
        (["map", "info", "/nonexistent/x.map"], "cannot read map"),
    ],
)
def test_user_mistakes_are_one_line_errors(
    capsys: pytest.CaptureFixture[str], args: list[str], fragment: str
) -> None:
    code, _out, err = run(capsys, *args)
    assert code == 1
    assert fragment in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1


def test_bad_map_file_reports_the_line(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    path = tmp_path / "bad.map"
    path.write_text("2D-Map\nDATA\n1 2\nthree four\n")
    code, _, err = run(capsys, "map", "info", str(path))
    assert code == 1 and "bad.map:4:" in err


def test_render_writes_a_png(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out_png = tmp_path / "map.png"
    code, _out, _ = run(capsys, "map", "render", "-o", str(out_png), "--route", "cafeteria", "el5")
    assert code == 0
    data = out_png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000
