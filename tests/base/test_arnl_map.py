"""The ARNL map reader and writer on handwritten snippets, plus the round trip."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cyborg.errors import CyborgError
from cyborg.maps.arnl_map import (
    ArnlMap,
    Cairn,
    MapError,
    format_map,
    parse_cairn,
    parse_map,
    read_map,
    write_map,
)

BASIC = """2D-Map
MinPos: -1000 -2000
MaxPos: 5000 3000
NumPoints: 3
Resolution: 100
LineMinPos: 0 0
LineMaxPos: 4000 0
NumLines: 1
PointsAreSorted: true
MapInfo: GoalType Name=Goal "Label=Goal" "Desc=A goal"
RouteInfo: Task Route1 goto "information desk"
Cairn: Goal 1000 2000 45 "" ICON "information desk"
Cairn: GoalWithHeading 3000 -500 -90.5 "g2" ICON "waiting area" "where people wait"
Cairn: RobotHome 0 0 0 "" ICON "home"
Cairn: Dock 100 200 180 "" ICON "dock one"
Cairn: ForbiddenLine 0 0 0 "" ICON "" -1000 500 2000 500
Cairn: ForbiddenArea 0 0 90 "" ICON "stairs" 1000 0 2000 1000 "no go"
Cairn: SecretSpot 7 8 9 "" ICON "custom thing"
LINES
0 0 4000 0
DATA
-1000 -2000
5000 3000
10 20
"""


def test_header_keys_are_kept_in_order_unknown_ones_too() -> None:
    m = parse_map(BASIC, "basic.map")
    keys = [k for k, _ in m.header]
    assert keys[:4] == ["MinPos", "MaxPos", "NumPoints", "Resolution"]
    assert m.header_value("RouteInfo") == 'Task Route1 goto "information desk"'
    assert m.header_value("PointsAreSorted") == "true"
    assert m.magic == "2D-Map"


def test_points_lines_and_cairns() -> None:
    m = parse_map(BASIC)
    assert m.points.tolist() == [[-1000, -2000], [5000, 3000], [10, 20]]
    assert m.lines.tolist() == [[0, 0, 4000, 0]]
    assert [c.type for c in m.cairns] == [
        "Goal",
        "GoalWithHeading",
        "RobotHome",
        "Dock",
        "ForbiddenLine",
        "ForbiddenArea",
        "SecretSpot",
    ]
    assert [c.label for c in m.goals()] == ["information desk", "waiting area", "home", "dock one"]


def test_quoted_values_with_spaces_and_optional_description() -> None:
    m = parse_map(BASIC)
    desk = m.goal("Information Desk")  # case-insensitive lookup
    assert (desk.x, desk.y, desk.theta) == (1000, 2000, 45)
    assert desk.description is None and desk.extra is None
    waiting = m.goal("waiting area")
    assert waiting.internal_name == "g2"
    assert waiting.description == "where people wait"
    assert waiting.theta == -90.5


def test_forbidden_line_endpoints_and_custom_types_kept() -> None:
    m = parse_map(BASIC)
    (line,) = m.forbidden_lines()
    assert line.extra == (-1000, 500, 2000, 500)
    custom = [c for c in m.cairns if c.type == "SecretSpot"]
    assert custom and custom[0].label == "custom thing"


def test_rotated_forbidden_area_corners() -> None:
    area = parse_map(BASIC).forbidden_areas()[0]
    assert area.description == "no go"
    corners = area.area_corners()
    # rectangle (1000,0)-(2000,1000) rotated by 90 degrees about the origin
    expected = [(0, 1000), (0, 2000), (-1000, 2000), (-1000, 1000)]
    for (x, y), (ex, ey) in zip(corners, expected, strict=True):
        assert math.isclose(x, ex, abs_tol=1e-6) and math.isclose(y, ey, abs_tol=1e-6)


def test_unrotated_area_is_its_rectangle() -> None:
    c = parse_cairn('ForbiddenArea 0 0 0 "" ICON "a" -10 -20 30 40')
    assert c.area_corners() == [(-10, -20), (30, -20), (30, 40), (-10, 40)]


def test_header_counts_that_disagree_with_data_are_ignored() -> None:
    text = "2D-Map\nNumPoints: 99\nNumLines: 7\nLINES\n0 0 1 1\nDATA\n1 2\n3 4\n"
    m = parse_map(text)
    assert len(m.points) == 2 and len(m.lines) == 1
    out = parse_map(format_map(m))
    assert out.header_value("NumPoints") == "2"
    assert out.header_value("NumLines") == "1"


def test_extended_format_sensor_sections() -> None:
    text = (
        "2D-Map-Ex2\nSources: sick sonar\nSONAR_NumPoints: 2\n"
        "DATA\n1 2\nSONAR_DATA\n5 6\n7 8\nSONAR_LINES\n0 0 10 10\nLINES\n1 1 2 2\n"
    )
    m = parse_map(text)
    assert m.magic == "2D-Map-Ex2"
    assert m.points.tolist() == [[1, 2]]
    assert m.lines.tolist() == [[1, 1, 2, 2]]
    assert m.sensor_points["SONAR"].tolist() == [[5, 6], [7, 8]]
    assert m.sensor_lines["SONAR"].tolist() == [[0, 0, 10, 10]]
    again = parse_map(format_map(m))
    assert again.sensor_points["SONAR"].tolist() == [[5, 6], [7, 8]]
    assert again.header_value("Sources") == "sick sonar"


def test_blank_lines_are_ignored_and_floats_accepted() -> None:
    m = parse_map("\n2D-Map-Ex\n\nResolution: 20\n\nDATA\n\n1.5 -2.25\n\n")
    assert m.points.tolist() == [[1.5, -2.25]]


@pytest.mark.parametrize(
    ("text", "line", "fragment"),
    [
        ("3D-Map\nDATA\n", 1, "not an ARNL map"),
        ("", 1, "empty"),
        ("2D-Map\nthis is garbage\nDATA\n", 2, "Key: values"),
        ("2D-Map\nDATA\n1 2\n3 4 5\n", 4, "expected 2 numbers"),
        ("2D-Map\nDATA\n1 2\nx y\n", 4, "not a number"),
        ("2D-Map\nDATA\n1 nan\n", 3, "finite"),
        ("2D-Map\nLINES\n1 2 3\n", 3, "expected 4 numbers"),
        ('2D-Map\nCairn: Goal 1 2 "" ICON "x"\n', 2, "Cairn"),
        ('2D-Map\nCairn: Goal one 2 3 "" ICON "x"\n', 2, "not a number"),
        ('2D-Map\nCairn: Goal 1 2 3 "unterminated ICON "x"\n', 2, "Cairn"),
        ('2D-Map\nCairn: ForbiddenLine 0 0 0 "" ICON "f"\n', 2, "x1 y1 x2 y2"),
        ('2D-Map\nCairn: ForbiddenArea 0 0 0 "" ICON "f" 1 2 3\n', 2, "4 region numbers"),
    ],
)
def test_malformed_lines_name_file_and_line(text: str, line: int, fragment: str) -> None:
    with pytest.raises(MapError) as info:
        parse_map(text, "bad.map")
    assert isinstance(info.value, CyborgError)
    assert info.value.filename == "bad.map"
    assert info.value.line == line
    assert f"bad.map:{line}:" in str(info.value)
    assert fragment in str(info.value)


def test_unknown_goal_lists_known_ones() -> None:
    with pytest.raises(MapError, match="information desk"):
        parse_map(BASIC).goal("nowhere")


def test_read_missing_file_is_a_clear_error(tmp_path) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(MapError, match="cannot read map"):
        read_map(tmp_path / "nope.map")


def _meaning(m: ArnlMap) -> tuple[object, ...]:
    header = [(k, v) for k, v in m.header if not k.startswith(("Num", "MinPos", "MaxPos", "Line"))]
    return (
        m.magic,
        header,
        m.points.tolist(),
        m.lines.tolist(),
        m.cairns,
        {k: v.tolist() for k, v in m.sensor_points.items()},
    )


def test_round_trip_of_every_syntax(tmp_path) -> None:  # type: ignore[no-untyped-def]
    original = parse_map(BASIC)
    path = tmp_path / "copy.map"
    write_map(original, path)
    copy = read_map(path)
    assert _meaning(copy) == _meaning(original)
    assert format_map(copy) == format_map(original)


_text = st.text(
    alphabet=st.characters(codec="ascii", categories=["L", "N", "Zs", "P"]), max_size=12
).filter(lambda s: s == s.strip() or not s)
_coord = st.integers(-100_000, 100_000).map(float) | st.floats(-1e5, 1e5).map(lambda v: round(v, 3))
_cairn = st.builds(
    Cairn,
    type=st.sampled_from(["Goal", "GoalWithHeading", "Dock", "RobotHome", "MyType"]),
    x=_coord,
    y=_coord,
    theta=st.floats(-180, 180).map(lambda v: round(v, 2)),
    internal_name=_text,
    icon=st.just("ICON"),
    label=_text,
    extra=st.none() | st.tuples(_coord, _coord, _coord, _coord),
    description=st.none() | _text.filter(lambda s: not _is_num(s)),
)


def _is_num(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True


@settings(max_examples=40, deadline=None)
@given(
    points=st.lists(st.tuples(_coord, _coord), max_size=30),
    lines=st.lists(st.tuples(_coord, _coord, _coord, _coord), max_size=10),
    cairns=st.lists(_cairn, max_size=6),
    magic=st.sampled_from(["2D-Map", "2D-Map-Ex", "2D-Map-Ex2"]),
)
def test_round_trip_property(
    points: list[tuple[float, float]],
    lines: list[tuple[float, ...]],
    cairns: list[Cairn],
    magic: str,
) -> None:
    m = ArnlMap(
        magic=magic,
        header=[("Resolution", "100"), ("Custom.Key", 'some "quoted value"')],
        points=np.array(points, dtype=np.float64).reshape(-1, 2),
        lines=np.array(lines, dtype=np.float64).reshape(-1, 4),
        cairns=cairns,
    )
    again = parse_map(format_map(m))
    assert _meaning(again) == _meaning(m)


def test_load_of_100k_points() -> None:
    """Its speed is measured by `cyborg bench` (bench_map_load), not asserted here."""
    rng = np.random.default_rng(1)
    points = np.round(rng.uniform(-5e4, 5e4, size=(100_000, 2)))
    m = parse_map(format_map(ArnlMap(points=points)))
    assert len(m.points) == 100_000
    assert np.array_equal(m.points, points)
