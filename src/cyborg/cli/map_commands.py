"""`cyborg map info|render|route|convert`: look at a map, plan on it, convert it.

FILE is an ARNL `.map` or a ROS map_server `.yaml` (with its image); it is
optional everywhere: without it the shipped Glassgarden map is used.
Positions on the command line are goal names or `x,y` in millimetres (the map's
units); waypoints are printed in metres, and `route --json` names the unit in
every key (`length_m`, `plan_ms`, `waypoints_m`, ...).
Problems the map reader survived are shown by `info` and printed to stderr as
`cyborg: warning: ...` by `route` and `render`.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections import Counter
from collections.abc import Callable
from pathlib import Path
from typing import Any

from cyborg.cli.output_files import guarded_output, in_use, refuse_live
from cyborg.errors import CyborgError
from cyborg.maps.arnl_map import ArnlMap, MapError
from cyborg.maps.default_map import DEFAULT_MAP_PATH
from cyborg.maps.map_files import is_map_server, load_map
from cyborg.maps.occupancy import (
    DEFAULT_INFLATION,
    DEFAULT_RESOLUTION,
    MAX_GRID_CELLS,
    PIONEER_LX,
    Footprint,
    GridError,
    grid_from_map,
)
from cyborg.maps.planner import PlanningError, Route, plan_route


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "map", help="inspect maps (ARNL .map, map_server .yaml), render, plan routes, convert"
    )
    sub = parser.add_subparsers(dest="map_command", metavar="SUBCOMMAND", required=True)

    info = sub.add_parser("info", help="counts, goals, forbidden zones and bounds of a map")
    _add_file(info)
    info.add_argument("--json", action="store_true", help="print one JSON object")
    info.set_defaults(func=cmd_info)

    render = sub.add_parser(
        "render", help="draw the map (and a route) to an image: PNG, SVG, PDF, JPEG, ..."
    )
    _add_file(render)
    render.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="IMAGE",
        help="image file to write; its suffix chooses the format (.png, .svg, .pdf, .jpg, ...)",
    )
    render.add_argument("--route", nargs=2, metavar=("FROM", "TO"), help="also draw this route")
    render.add_argument(
        "--force", action="store_true", help="replace IMAGE even if it is not an earlier image"
    )
    render.set_defaults(func=cmd_render)

    route = sub.add_parser(
        "route",
        help="plan the cheapest collision-free route (clear of walls where there is room)",
        usage="%(prog)s [-h] [--json] [--resolution M] [--inflation M] [--footprint LxW]"
        " [FILE] FROM TO",
    )
    route.add_argument(
        "positions",
        nargs="+",
        action=_RoutePositions,
        metavar="[FILE] FROM TO",
        help="optional map file, then two goal names or x,y in mm",
    )
    route.add_argument("--json", action="store_true", help="print one JSON object")
    route.add_argument(
        "--resolution",
        type=_metres(positive=True),
        default=DEFAULT_RESOLUTION,
        metavar="M",
        help=f"grid cell size in metres (default %(default)s; a grid may have at most"
        f" {MAX_GRID_CELLS:,} cells)",
    )
    route.add_argument(
        "--inflation",
        type=_metres(positive=False),
        default=DEFAULT_INFLATION,
        metavar="M",
        help="inflation radius in metres: out to it, cells near obstacles cost more, so"
        " routes keep clear of walls where there is room (default %(default)s)",
    )
    route.add_argument(
        "--footprint",
        type=_footprint,
        default=PIONEER_LX,
        metavar="LxW",
        help="robot footprint, length x width in metres; within half the smaller side of"
        " an obstacle no route may pass (default: the Pioneer LX's 0.70x0.50)",
    )
    route.set_defaults(func=cmd_route)

    convert = sub.add_parser(
        "convert",
        help="convert between ARNL .map and map_server .yaml (+ .pgm image, + .places.yaml)",
        description="Convert a map; OUT's suffix chooses the format. A .yaml gets a PGM image"
        " beside it, and the goals and forbidden areas an image cannot hold go to"
        " OUT-stem.places.yaml, which is read back with the map.",
    )
    convert.add_argument("input", metavar="IN", help="ARNL .map or map_server .yaml")
    convert.add_argument("output", metavar="OUT", help="the .map or .yaml to write")
    convert.add_argument(
        "--resolution",
        type=_metres(positive=True),
        default=DEFAULT_RESOLUTION,
        metavar="M",
        help="cell size in metres of a map_server image (default %(default)s, the planner's)",
    )
    convert.add_argument(
        "--force", action="store_true", help="replace files that are not earlier maps"
    )
    convert.set_defaults(func=cmd_convert)


def _footprint(text: str) -> Footprint:
    try:
        return Footprint.parse(text)
    except GridError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


ROUTE_USAGE = "cyborg map route [FILE] FROM TO"


class _RoutePositions(argparse.Action):
    """`[FILE] FROM TO`: a wrong count is a usage error (exit 2) like any other, and
    `FILE FROM` with TO forgotten says so instead of looking for a goal named FILE."""

    def __call__(
        self,
        parser: argparse.ArgumentParser,
        namespace: argparse.Namespace,
        values: Any,
        option_string: str | None = None,
    ) -> None:
        positions = list(values)
        if len(positions) == 2 and positions[0].lower().endswith((".map", ".yaml", ".yml")):
            parser.error(
                f"{positions[0]!r} is a map file: give both FROM and TO after it"
                f" (only {positions[1]!r} follows)"
            )
        if len(positions) not in (2, 3):
            parser.error(
                f"expected FROM and TO after an optional FILE, got {len(positions)}"
                f" argument{'s' if len(positions) > 1 else ''}: {' '.join(positions)}"
            )
        setattr(namespace, self.dest, positions)


def _metres(positive: bool) -> Callable[[str], float]:
    """An argparse type: a finite number of metres, > 0 or (positive=False) >= 0."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
        if not math.isfinite(value) or value < 0 or (positive and value == 0):
            raise argparse.ArgumentTypeError(
                f"{text!r} must be a finite number {'> 0' if positive else '>= 0'}"
            )
        return value

    return parse


def _add_file(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "file", nargs="?", help="ARNL .map or map_server .yaml (default: the shipped map)"
    )


def _load(file: str | None) -> ArnlMap:
    return load_map(Path(file) if file else DEFAULT_MAP_PATH)


def resolve_position(arnl_map: ArnlMap, text: str) -> tuple[float, float]:
    """A goal name or `x,y` (mm) as metres."""
    parts = text.split(",")
    if len(parts) == 2:
        try:
            x, y = float(parts[0]), float(parts[1])
        except ValueError:
            pass
        else:
            if not (math.isfinite(x) and math.isfinite(y)):
                raise CyborgError(f"position {text!r} is not finite")
            return x / 1000.0, y / 1000.0
    goal = arnl_map.goal(text)
    return goal.x / 1000.0, goal.y / 1000.0


def map_info(arnl_map: ArnlMap) -> dict[str, Any]:
    min_x, min_y, max_x, max_y = arnl_map.bounds()
    return {
        "file": arnl_map.filename,
        "format": "map_server" if is_map_server(arnl_map.filename) else arnl_map.magic,
        "points": len(arnl_map.points),
        "lines": len(arnl_map.lines),
        "goals": [
            {"name": c.label, "type": c.type, "x": c.x, "y": c.y, "theta": c.theta}
            for c in arnl_map.goals()
        ],
        "goals_by_type": dict(Counter(c.type for c in arnl_map.goals())),
        "forbidden_areas": len(arnl_map.forbidden_areas()),
        "forbidden_lines": len(arnl_map.forbidden_lines()),
        "other_objects": dict(
            Counter(
                c.type
                for c in arnl_map.cairns
                if not c.is_goal and c.type not in ("ForbiddenArea", "ForbiddenLine")
            )
        ),
        "sensor_points": {k: len(v) for k, v in arnl_map.sensor_points.items()},
        "bounds": {"min_x": min_x, "min_y": min_y, "max_x": max_x, "max_y": max_y},
        "warnings": list(arnl_map.warnings),
    }


def _print_warnings(arnl_map: ArnlMap) -> None:
    for warning in arnl_map.warnings:
        print(f"cyborg: warning: {warning}", file=sys.stderr)


def cmd_info(args: argparse.Namespace) -> int:
    info = map_info(_load(args.file))
    if args.json:
        print(json.dumps(info))
        return 0
    b = info["bounds"]
    print(f"{info['file']} ({info['format']})")
    for warning in info["warnings"]:
        print(f"  warning: {warning}")
    print(f"  points: {info['points']}  lines: {info['lines']}")
    print(
        f"  bounds: x {b['min_x']:.0f}..{b['max_x']:.0f} mm,"
        f" y {b['min_y']:.0f}..{b['max_y']:.0f} mm"
        f" ({(b['max_x'] - b['min_x']) / 1000:.1f} x {(b['max_y'] - b['min_y']) / 1000:.1f} m)"
    )
    by_type = ", ".join(f"{n} {t}" for t, n in sorted(info["goals_by_type"].items())) or "none"
    print(f"  goals: {len(info['goals'])} ({by_type})")
    for goal in info["goals"]:
        print(
            f"    {goal['name']!r:24} {goal['type']:16} {goal['x']:8.0f} {goal['y']:8.0f}"
            f" {goal['theta']:6.1f} deg"
        )
    print(
        f"  forbidden areas: {info['forbidden_areas']}  forbidden lines: {info['forbidden_lines']}"
    )
    return 0


def _plan(
    arnl_map: ArnlMap,
    start: str,
    goal: str,
    resolution: float = DEFAULT_RESOLUTION,
    inflation: float = DEFAULT_INFLATION,
    footprint: Footprint = PIONEER_LX,
) -> Route:
    a = resolve_position(arnl_map, start)
    b = resolve_position(arnl_map, goal)
    grid = grid_from_map(arnl_map, resolution, inflation, footprint=footprint)
    try:
        return plan_route(grid, a, b)
    except PlanningError as exc:
        raise CyborgError(f"no route from {start!r} to {goal!r}: {exc.reason}") from exc


def cmd_route(args: argparse.Namespace) -> int:
    positions: list[str] = args.positions
    if len(positions) == 3:
        file, start, goal = positions
    elif len(positions) == 2:
        file, (start, goal) = None, positions
    else:  # argparse (`_RoutePositions`) allows only these two
        raise CyborgError(f"usage: {ROUTE_USAGE}")
    arnl_map = _load(file)
    if file is None and Path(start).is_file() and not _is_position(arnl_map, start):
        raise CyborgError(
            f"{start!r} is a file, not a goal of the shipped map: to plan on it give"
            f" FROM and TO after it: {ROUTE_USAGE}"
        )
    _print_warnings(arnl_map)
    footprint: Footprint = args.footprint
    route = _plan(arnl_map, start, goal, args.resolution, args.inflation, footprint)
    waypoints = [[round(x, 3), round(y, 3)] for x, y in route.waypoints]
    if args.json:
        print(
            json.dumps(
                {
                    "from": start,
                    "to": goal,
                    "length_m": round(route.length_m, 3),
                    "grid_length_m": round(route.grid_length_m, 3),
                    "cost_cells": round(route.cost, 3),
                    "plan_ms": round(route.plan_ms, 2),
                    "resolution_m": args.resolution,
                    "inflation_m": args.inflation,
                    "footprint_m": [footprint.length, footprint.width],
                    "waypoints_m": waypoints,
                }
            )
        )
        return 0
    print(
        f"{start} -> {goal}: {route.length_m:.2f} m ({len(waypoints)} waypoints), "
        f"planned in {route.plan_ms:.1f} ms"
    )
    print("  waypoints (x, y in m): " + "  ".join(f"({x:.2f}, {y:.2f})" for x, y in waypoints))
    return 0


def cmd_render(args: argparse.Namespace) -> int:
    from cyborg.maps.render import check_output, render_map  # matplotlib only here

    output = check_output(args.output)  # before the work, not after it
    map_file = Path(args.file) if args.file else DEFAULT_MAP_PATH
    guarded_output(output, output.suffix[1:].lower(), args, [map_file])
    arnl_map = _load(args.file)
    _print_warnings(arnl_map)
    route = _plan(arnl_map, *args.route) if args.route else None
    try:
        render_map(arnl_map, output, route)
    except OSError as exc:
        raise MapError(f"cannot write image: {exc.strerror or exc}", args.output) from exc
    print(f"wrote {output}")
    return 0


def _is_position(arnl_map: ArnlMap, text: str) -> bool:
    try:
        resolve_position(arnl_map, text)
    except CyborgError:
        return False
    return True


_EARLIER_MAP = (b"2D-Map", b"P5", b"P2", b"# map_server map", b"# What the image of this map")


def _check_convert_target(source: Path, target: Path, force: bool) -> None:
    """Never write over the input, a folder, a database, a file in use (the home's
    databases and their companions, the behaviour), or (without --force) a file that is
    not an earlier map output."""
    from cyborg.home import home_dir

    refuse_live(target, in_use(home_dir(create=False)))
    with_head = b""
    if target.is_file():
        with target.open("rb") as handle:
            with_head = handle.read(64)
    try:
        same = target.exists() and target.resolve() == source.resolve()
    except OSError:
        same = False
    if same:
        raise CyborgError(f"{target} is the map being converted: choose another OUT")
    if target.is_dir():
        raise CyborgError(f"{target} is a folder; give a file name")
    if with_head.startswith(b"SQLite format 3"):
        raise CyborgError(f"{target} is an SQLite database: not overwritten, even with --force")
    if (
        target.exists()
        and not force
        and with_head.strip()
        and not with_head.startswith(_EARLIER_MAP)
    ):
        raise CyborgError(
            f"{target} exists and is not an earlier map file: not overwritten (choose another"
            " OUT, or add --force to replace it)"
        )


def cmd_convert(args: argparse.Namespace) -> int:
    from cyborg.maps.map_files import save_map, wall_agreement
    from cyborg.maps.places_file import places_path

    source, target = Path(args.input), Path(args.output)
    if target.suffix.lower() not in (".map", ".yaml", ".yml"):
        raise CyborgError(
            f"{target}: OUT must end in .map (ARNL) or .yaml (map_server); the suffix"
            " chooses the format"
        )
    outputs = [target]
    if is_map_server(target):
        outputs += [target.with_suffix(".pgm"), places_path(target)]
    for path in outputs:
        _check_convert_target(source, path, args.force)
    arnl_map = load_map(source)
    _print_warnings(arnl_map)
    for line in save_map(arnl_map, target, args.resolution):
        print(line)
    back = load_map(target)  # what a user of OUT will get
    agree = wall_agreement(arnl_map, back, args.resolution)
    print(
        f"walls agree with {source.name} on {agree * 100:.2f} % of {args.resolution:g} m"
        f" cells; {len(back.goals())} of {len(arnl_map.goals())} goals kept"
    )
    return 0
