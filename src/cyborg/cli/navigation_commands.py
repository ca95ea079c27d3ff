"""`cyborg places|schedule|sentences|understand`: the navigation module's data and parser."""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import math
import sys
from collections.abc import Sequence
from typing import Any

from cyborg.errors import CyborgError
from cyborg.navigation.database import NavigationDatabase, utc_offset
from cyborg.navigation.map_places import read_map_goals
from cyborg.navigation.models import EMOTIONS, PURPOSES, RECURRENCES, CalendarEvent


def _db(args: argparse.Namespace, *, read_only: bool = False) -> NavigationDatabase:
    """The database; `read_only` for commands that only read (see NavigationDatabase)."""
    return NavigationDatabase(getattr(args, "db", None), read_only=read_only)


def _print_json(data: Any) -> None:
    print(json.dumps(data, indent=2, ensure_ascii=False))


def _bool(text: str) -> bool:
    value = text.strip().lower()
    if value in ("yes", "true", "1", "y"):
        return True
    if value in ("no", "false", "0", "n"):
        return False
    raise argparse.ArgumentTypeError(f"expected yes or no, got {text!r}")


def _table(rows: Sequence[Sequence[object]], header: Sequence[str]) -> None:
    cells = [list(map(str, header))] + [[str(c) for c in row] for row in rows]
    widths = [max(len(row[i]) for row in cells) for i in range(len(header))]
    for row in cells:
        print("  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True)).rstrip())


# -- places --------------------------------------------------------------------
def _places_list(args: argparse.Namespace) -> int:
    with _db(args, read_only=True) as db:
        places = db.locations()
    if args.json:
        _print_json([p.to_dict() for p in places])
        return 0
    _table(
        [
            (
                p.name,
                f"{p.x:.2f}",
                f"{p.y:.2f}",
                f"{p.heading:.0f}",
                "yes" if p.crowded else "no",
                f"{p.pleasantness:+.2f}",
                ", ".join(p.aliases),
                ", ".join(p.tags),
            )
            for p in places
        ],
        ("name", "x [m]", "y [m]", "heading", "crowded", "pleasant", "aliases", "tags"),
    )
    return 0


def _robot_map(args: argparse.Namespace) -> tuple[Any, Any]:
    """The grid of the map the robot drives on (--map, else the shipped map) and the
    robot's start (metres): where the simulated base is docked."""
    from pathlib import Path

    from cyborg.maps.arnl_map import start_pose
    from cyborg.maps.default_map import DEFAULT_MAP_PATH
    from cyborg.maps.map_files import load_map
    from cyborg.maps.occupancy import grid_from_map

    amap = load_map(Path(args.map) if args.map else DEFAULT_MAP_PATH)
    x, y, _ = start_pose(amap)
    return grid_from_map(amap), (x, y)


def _places_add(args: argparse.Namespace) -> int:
    from cyborg.maps.reachability import reach_problem

    problem = None
    if math.isfinite(args.x) and math.isfinite(args.y):  # else the database says why
        grid, start = _robot_map(args)
        problem = reach_problem(grid, start, args.x, args.y)
    if problem is not None and not args.force:
        raise CyborgError(f"place {args.name!r} refused: {problem} (--force keeps it anyway)")
    if problem is not None:
        print(
            f"cyborg: warning: place {args.name!r} kept though {problem}: the robot"
            " cannot go there",
            file=sys.stderr,
        )
    with _db(args) as db:
        place = db.add_location(
            args.name,
            args.x,
            args.y,
            args.heading,
            args.crowded,
            args.pleasantness,
            args.alias or (),
            replace=args.replace,
            tags=args.tag or (),
            untag=args.untag or (),
        )
    print(
        f"place {place.name!r} at ({place.x:.2f}, {place.y:.2f}) m, heading "
        f"{place.heading:g}, crowded {'yes' if place.crowded else 'no'}, "
        f"pleasantness {place.pleasantness:+.2f}, tags {', '.join(place.tags) or 'none'}"
    )
    return 0


def _places_check(args: argparse.Namespace) -> int:
    from cyborg.maps.reachability import reach_problem

    grid, start = _robot_map(args)
    with _db(args, read_only=True) as db:
        places = db.locations()
    problems = {p.name: reach_problem(grid, start, p.x, p.y) for p in places}
    bad = {name: why for name, why in problems.items() if why is not None}
    if args.json:
        _print_json(
            {
                "start_m": [round(start[0], 3), round(start[1], 3)],
                "places": len(places),
                "unreachable": [{"name": n, "reason": why} for n, why in bad.items()],
            }
        )
    else:
        for name, why in bad.items():
            print(f"{name}: {why}")
        print(
            f"{len(places) - len(bad)} of {len(places)} places reachable from the start"
            f" ({start[0]:.2f}, {start[1]:.2f}) m"
        )
    return 1 if bad else 0


def _places_remove(args: argparse.Namespace) -> int:
    with _db(args) as db:
        removed = db.remove_location(args.name, force=args.force)
    via = f" (alias {removed.alias!r})" if removed.alias is not None else ""
    events = f" and its {removed.events} calendar event(s)" if removed.events else ""
    print(f"removed place {removed.place.name!r}{via}{events}")
    return 0


def _places_import(args: argparse.Namespace) -> int:
    goals, skipped = read_map_goals(args.file)
    for reason in skipped:
        print(f"cyborg: warning: {reason}", file=sys.stderr)
    if not goals:
        raise CyborgError(f"{args.file} has no goals to import")
    with _db(args) as db:
        report = db.import_goals(goals)
    for reason in report.skipped:
        print(f"cyborg: warning: {reason}: skipped", file=sys.stderr)
    added, moved = len(report.added), len(report.moved)
    if args.json:
        _print_json({"added": added, "updated": moved, "goals": len(goals)})
    else:
        left = len(skipped) + len(report.skipped)
        print(
            f"{len(goals) + len(skipped)} goals: {added} places added, {moved} updated"
            + (f", {left} skipped" if left else "")
        )
    return 0


# -- schedule ------------------------------------------------------------------
def _schedule_list(args: argparse.Namespace) -> int:
    with _db(args, read_only=True) as db:
        events = db.calendar_events()
    if args.json:
        _print_json([e.to_dict() for e in events])
        return 0
    _events_table(events)
    return 0


def _events_table(events: Sequence[CalendarEvent]) -> None:
    _table(
        [
            (
                e.id,
                e.location,
                e.start.isoformat(),
                e.end.isoformat(),
                e.recurrence or "once",
                "ignored" if e.ignore else "",
            )
            for e in events
        ],
        ("id", "place", "start", "end", "repeats", ""),
    )


def _schedule_add(args: argparse.Namespace) -> int:
    with _db(args) as db:
        event = db.add_event(args.place, args.start, args.end, args.repeat, args.ignore)
    _events_table([event])
    offsets = {o for o in (utc_offset(args.start), utc_offset(args.end)) if o is not None}
    if offsets:
        local = _dt.datetime.now().astimezone().isoformat()[-6:]
        print(f"note: times with a UTC offset were converted to local time (UTC{local})")
    return 0


def _schedule_remove(args: argparse.Namespace) -> int:
    with _db(args) as db:
        db.remove_event(args.id)
    print(f"removed calendar event {args.id}")
    return 0


# -- sentences -----------------------------------------------------------------
def _sentences_list(args: argparse.Namespace) -> int:
    with _db(args, read_only=True) as db:
        sentences = db.sentences(args.purpose)
    if args.json:
        _print_json([s.to_dict() for s in sentences])
        return 0
    _table(
        [(s.id, s.purpose, s.emotion or "any", s.text) for s in sentences],
        ("id", "purpose", "emotion", "text"),
    )
    return 0


def _sentences_add(args: argparse.Namespace) -> int:
    with _db(args) as db:
        sentence = db.add_sentence(args.text, args.purpose, args.emotion)
    print(f"sentence {sentence.id}: {sentence.text}")
    return 0


def _sentences_remove(args: argparse.Namespace) -> int:
    with _db(args) as db:
        db.remove_sentence(args.id)
    print(f"removed sentence {args.id}")
    return 0


# -- understand ----------------------------------------------------------------
def _understand(args: argparse.Namespace) -> int:
    from cyborg.modules.understanding import default_understander
    from cyborg.navigation.understanding import understand

    with _db(args, read_only=True) as db:
        places = db.locations()
    heard = default_understander().parse(args.text, places)
    # why that place (its name, an alias, a tag, a correction): navigation's parser knows
    why = understand(args.text, places).reason if heard.place is not None else None
    if args.json:
        _print_json({**heard.to_dict(), "show_way": heard.show_way, "place_reason": why})
        return 0
    unknown_place = heard.slots.get("place_text")
    if heard.intent is None:
        guess = f" (unsure: perhaps {heard.candidate})" if heard.candidate else ""
        print(f"none{guess}")
    elif unknown_place is not None:
        print(f"none ({heard.intent} about an unknown place: {unknown_place})")
    elif heard.place is not None:
        print(f"{heard.intent} {heard.place}")
    else:
        print(heard.intent if heard.event else f"{heard.intent} (answered, no event)")
    runner = f", runner-up {heard.runner_up} {heard.runner_up_confidence:.2f}"
    print(f"confidence {heard.confidence:.2f}{runner if heard.runner_up else ''}")
    if why:
        print(f"place: {why}")
    if heard.answer is not None and (args.answer or heard.intent in ("yes", "no")):
        print(f"answer: {heard.answer}")
    return 0


def _common(parser: argparse.ArgumentParser, json_flag: bool = False) -> None:
    parser.add_argument("--db", metavar="FILE", help="database file (default: in CYBORG_HOME)")
    if json_flag:
        parser.add_argument("--json", action="store_true", help="print one JSON document")


def _map_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--map",
        metavar="FILE",
        help="the map the robot drives on, ARNL .map or map_server .yaml (default: the"
        " shipped map)",
    )


def register(subparsers: Any) -> None:
    places = subparsers.add_parser("places", help="known places of the navigation module")
    psub = places.add_subparsers(dest="places_command", metavar="ACTION", required=True)
    p = psub.add_parser("list", help="list the places")
    _common(p, True)
    p.set_defaults(func=_places_list)
    p = psub.add_parser("add", help="add a place (metres, degrees)")
    p.add_argument("name")
    p.add_argument("x", type=float)
    p.add_argument("y", type=float)
    p.add_argument("--heading", type=float, help="degrees (default 0)")
    p.add_argument("--crowded", type=_bool, metavar="yes|no", help="(default no)")
    p.add_argument("--pleasantness", type=float, help="-1..1 (default 0)")
    p.add_argument("--alias", action="append", help="another name (repeatable)")
    p.add_argument(
        "--tag",
        action="append",
        help="what the place is for, a word or short phrase a visitor may use ('coffee',"
        " 'upper floor'; repeatable)",
    )
    p.add_argument("--untag", action="append", help="remove this tag (with --replace; repeatable)")
    p.add_argument(
        "--replace",
        action="store_true",
        help="update the place if it exists (only the values given change)",
    )
    p.add_argument(
        "--force",
        action="store_true",
        help="keep a place the robot cannot reach (in a wall, off the map, walled off),"
        " with a warning",
    )
    _map_option(p)
    _common(p)
    p.set_defaults(func=_places_add)
    p = psub.add_parser("check", help="list the places the robot cannot reach from where it starts")
    _map_option(p)
    _common(p, True)
    p.set_defaults(func=_places_check)
    p = psub.add_parser("remove", help="remove a place")
    p.add_argument("name")
    p.add_argument("--force", action="store_true", help="also remove its calendar events")
    _common(p)
    p.set_defaults(func=_places_remove)
    p = psub.add_parser(
        "import-map", help="make places of the goals of a map (.map, or .yaml with its places file)"
    )
    p.add_argument("file", metavar="FILE")
    _common(p, True)
    p.set_defaults(func=_places_import)

    schedule = subparsers.add_parser("schedule", help="calendar events: where to be when")
    ssub = schedule.add_subparsers(dest="schedule_command", metavar="ACTION", required=True)
    p = ssub.add_parser("list", help="list the calendar events")
    _common(p, True)
    p.set_defaults(func=_schedule_list)
    p = ssub.add_parser("add", help="add a calendar event (ISO 8601 times)")
    p.add_argument("place")
    p.add_argument("start", help="e.g. 2026-12-14T15:00")
    p.add_argument("end", help="e.g. 2026-12-14T15:59")
    p.add_argument("--repeat", choices=RECURRENCES, help="repeat the event (default: once)")
    p.add_argument("--ignore", action="store_true", help="keep it but do not act on it")
    _common(p)
    p.set_defaults(func=_schedule_add)
    p = ssub.add_parser("remove", help="remove a calendar event")
    p.add_argument("id", type=int)
    _common(p)
    p.set_defaults(func=_schedule_remove)

    sentences = subparsers.add_parser("sentences", help="what the robot says about places")
    tsub = sentences.add_subparsers(dest="sentences_command", metavar="ACTION", required=True)
    p = tsub.add_parser("list", help="list the sentences")
    p.add_argument("--purpose", choices=list(PURPOSES))
    _common(p, True)
    p.set_defaults(func=_sentences_list)
    p = tsub.add_parser("add", help="add a sentence ('LOCATION' stands for the place)")
    p.add_argument("text")
    p.add_argument("--purpose", choices=list(PURPOSES), default="opinion")
    p.add_argument("--emotion", choices=[*EMOTIONS, "any"], default="any")
    _common(p)
    p.set_defaults(func=_sentences_add)
    p = tsub.add_parser("remove", help="remove a sentence")
    p.add_argument("id", type=int)
    _common(p)
    p.set_defaults(func=_sentences_remove)

    p = subparsers.add_parser(
        "understand", help="what the robot understands in a text: intent, slots, confidence"
    )
    p.add_argument("text")
    p.add_argument("--answer", action="store_true", help="read it as an answer (yes/no)")
    _common(p, True)
    p.set_defaults(func=_understand)
