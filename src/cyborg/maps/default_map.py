"""The default map: a two-wing hallway building standing in for Glassgarden (NTNU).

A glass-roofed atrium (20 x 16 m) with the information desk, the main entrance
and a waiting area; a west wing with the cafeteria and a second entrance; an
east wing with the lecture halls EL5 and EL6 and the elevator. A staircase and an
art display are forbidden areas (the display rotated), the cafeteria's serving
line is a forbidden line. Goals are 10 to 55 m apart, 15 to 75 s at ARNL's path
speed. Regenerate the shipped file with `python -m cyborg.maps.default_map`.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from cyborg.maps.arnl_map import ArnlMap, Cairn, read_map, write_map

DEFAULT_MAP_PATH = Path(__file__).resolve().parent.parent / "data" / "maps" / "glassgarden.map"
DEFAULT_MAP_SERVER_PATH = DEFAULT_MAP_PATH.with_suffix(".yaml")
"""The same map as a ROS map_server map (+ .pgm, + .places.yaml), converted from the
ARNL file by `main` (tests check that the shipped files are that conversion)."""

# walls in metres: (x1, y1, x2, y2)
_WALLS: list[tuple[float, float, float, float]] = [
    # atrium, openings to the wings at y 6..9.5 on both sides
    (0, 0, 20, 0),
    (0, 16, 20, 16),
    (0, 0, 0, 6),
    (0, 9.5, 0, 16),
    (20, 0, 20, 6),
    (20, 9.5, 20, 16),
    # west wing corridor x -18..0, y 6..9.5; cafeteria door at x -13..-11
    (-18, 6, 0, 6),
    (-18, 9.5, -13, 9.5),
    (-11, 9.5, 0, 9.5),
    (-18, 6, -18, 9.5),
    # cafeteria x -16..-6, y 9.5..19.5
    (-16, 9.5, -16, 19.5),
    (-6, 9.5, -6, 19.5),
    (-16, 19.5, -6, 19.5),
    # east wing corridor x 20..38, y 6..9.5; doors to EL5 (x 25..27) and EL6 (x 32..34)
    (20, 6, 25, 6),
    (27, 6, 32, 6),
    (34, 6, 38, 6),
    (20, 9.5, 34, 9.5),
    (38, 6, 38, 9.5),
    # elevator alcove x 34..38, y 9.5..12.5, open towards the corridor
    (34, 9.5, 34, 12.5),
    (38, 9.5, 38, 12.5),
    (34, 12.5, 38, 12.5),
    # EL5 x 22..29.5 and EL6 x 29.5..37, y -2..6
    (22, -2, 22, 6),
    (22, -2, 37, -2),
    (29.5, -2, 29.5, 6),
    (37, -2, 37, 6),
]


def _box(cx: float, cy: float, w: float, h: float) -> list[tuple[float, float, float, float]]:
    x0, y0, x1, y1 = cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2
    return [(x0, y0, x1, y0), (x1, y0, x1, y1), (x1, y1, x0, y1), (x0, y1, x0, y0)]


_FURNITURE: list[tuple[float, float, float, float]] = [
    *_box(10, 11.5, 3.0, 1.0),  # information desk counter
    *_box(4, 4, 0.6, 0.6),
    *_box(16, 4, 0.6, 0.6),  # atrium pillars
    *_box(4, 12, 0.6, 0.6),
    *_box(16, 12, 0.6, 0.6),
    *_box(17, 14.8, 3.0, 0.6),  # waiting area bench
    *_box(-13, 13, 1.2, 1.2),
    *_box(-9, 13, 1.2, 1.2),
    *_box(-9, 17, 1.2, 1.2),  # tables
    *_box(25.75, -0.5, 4.0, 0.8),
    *_box(33.25, -0.5, 4.0, 0.8),  # lecterns
]

# goals: label -> (type, x m, y m, heading deg)
_GOALS: dict[str, tuple[str, float, float, float]] = {
    "information desk": ("GoalWithHeading", 10.0, 9.5, 90.0),
    "entrance": ("GoalWithHeading", 10.0, 1.5, -90.0),
    "waiting area": ("Goal", 15.5, 13.5, 0.0),
    "cafeteria": ("Goal", -11.0, 15.0, 0.0),
    "entrance 2": ("GoalWithHeading", -16.5, 7.75, 180.0),
    "el5": ("Goal", 25.75, 2.5, 0.0),
    "el6": ("Goal", 33.25, 2.5, 0.0),
    "elevator": ("GoalWithHeading", 36.0, 11.0, 90.0),
}
_HOME = ("Dock", 6.5, 9.5, 90.0)


def _rotated_area(cx: float, cy: float, w: float, h: float, theta: float) -> tuple[float, ...]:
    """x1 y1 x2 y2 of a w x h area centred at (cx, cy) once ARNL rotates it by theta
    about the map origin (metres in, mm out)."""
    c, s = math.cos(math.radians(-theta)), math.sin(math.radians(-theta))
    ux, uy = c * cx - s * cy, s * cx + c * cy
    return tuple(round(v * 1000) for v in (ux - w / 2, uy - h / 2, ux + w / 2, uy + h / 2))


def _points_along(walls: list[tuple[float, float, float, float]], spacing: float) -> np.ndarray:
    out: list[tuple[float, float]] = []
    for x1, y1, x2, y2 in walls:
        n = max(1, round(math.hypot(x2 - x1, y2 - y1) / spacing))
        for i in range(n + 1):
            t = i / n
            out.append((round((x1 + t * (x2 - x1)) * 1000), round((y1 + t * (y2 - y1)) * 1000)))
    return np.unique(np.array(out, dtype=np.float64), axis=0)


def build_glassgarden() -> ArnlMap:
    walls = _WALLS + _FURNITURE
    lines = np.array([[round(v * 1000) for v in w] for w in walls], dtype=np.float64)
    cairns = [
        Cairn(kind, x * 1000, y * 1000, theta, "", "ICON", label)
        for label, (kind, x, y, theta) in _GOALS.items()
    ]
    kind, x, y, theta = _HOME
    cairns.append(Cairn(kind, x * 1000, y * 1000, theta, "", "ICON", "home"))
    cairns += [
        Cairn(
            "ForbiddenArea",
            2500,
            14500,
            0,
            "",
            "ICON",
            "staircase",
            (500.0, 13300.0, 4500.0, 15700.0),
            "stairs down to the basement",
        ),
        Cairn(
            "ForbiddenArea",
            0,
            0,
            30,
            "",
            "ICON",
            "art display",
            tuple(float(v) for v in _rotated_area(14.0, 7.5, 2.0, 1.0, 30.0)),
            "glass sculpture, keep clear",
        ),
        Cairn(
            "ForbiddenLine",
            0,
            0,
            0,
            "",
            "ICON",
            "serving line",
            (-16000.0, 17500.0, -12000.0, 17500.0),
            None,
        ),
    ]
    header = [
        ("Resolution", "100"),
        ("Display", '"Glassgarden (simulated)"'),
        ("MapInfo", 'GoalType Name=Goal "Label=Goal" "Desc=A named place"'),
        ("MapInfo", 'DockType Name=Dock "Label=Dock" "Desc=Charging station"'),
        ("MetaInfo", "generated by cyborg.maps.default_map"),
    ]
    return ArnlMap(
        magic="2D-Map",
        header=header,
        points=_points_along(walls, 0.1),
        lines=lines,
        cairns=cairns,
        filename=str(DEFAULT_MAP_PATH),
    )


def load_default_map() -> ArnlMap:
    """The shipped map (falls back to building it when the file is missing)."""
    if DEFAULT_MAP_PATH.exists():
        return read_map(DEFAULT_MAP_PATH)
    return build_glassgarden()  # pragma: no cover - only in a broken install


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    target = Path(args[0]) if args else DEFAULT_MAP_PATH
    target.parent.mkdir(parents=True, exist_ok=True)
    write_map(build_glassgarden(), target)
    print(f"wrote {target}")
    from cyborg.maps.map_files import save_map

    for line in save_map(read_map(target), target.with_suffix(".yaml")):
        print(line)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
