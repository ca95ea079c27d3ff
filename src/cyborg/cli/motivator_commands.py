"""`cyborg motivator list|add|remove|reset|explain`: the motivational events and decisions.

They work on `motivator.db` in the data folder (`--home` / `$CYBORG_HOME`),
created with the default events on first use, or on the file given by `--db`
(before or after the action).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from cyborg.behaviour.loader import default_behaviour_path, load_behaviour
from cyborg.errors import CyborgError
from cyborg.motivator.behaviour_check import transition_problem
from cyborg.motivator.explain import render_decisions
from cyborg.motivator.store import EventExistsError, MotivatorStore, check_event

_DB_HELP = "database file (default: motivator.db in the data folder)"


def _store(args: argparse.Namespace) -> MotivatorStore:
    before, after = args.db, getattr(args, "db_after", None)
    if before is not None and after is not None and Path(before) != Path(after):
        raise CyborgError(f"--db given twice ({before} and {after}): give one file")
    return MotivatorStore(after if after is not None else before)


def _positive(option: str, value: int) -> int:
    if value < 1:
        raise CyborgError(f"{option} must be a positive integer (1 or more), not {value}")
    return value


def _list(args: argparse.Namespace) -> int:
    with _store(args) as store:
        events = store.events(args.state)
        path = store.path
    if args.json:
        print(json.dumps({"database": str(path), "events": [e.to_dict() for e in events]}))
        return 0
    if not events:
        print(f"no motivational events{f' in state {args.state}' if args.state else ''} ({path})")
        return 0
    print(
        f"{'state':<14} {'event':<24} {'dP':>6} {'dA':>6} {'dD':>6} {'sat':>5} {'step':>5}  "
        "description"
    )
    for e in events:
        p, a, d = e.reward
        print(
            f"{e.state:<14} {e.event:<24} {p:>+6.2f} {a:>+6.2f} {d:>+6.2f} "
            f"{e.saturation:>5.2f} {e.saturation_step:>5.2f}  {e.description}"
        )
    return 0


def _check_against_behaviour(args: argparse.Namespace) -> None:
    """Refuse (or with --force, warn about) an event the behaviour cannot act on."""
    path = Path(args.behaviour) if args.behaviour else default_behaviour_path()
    problem = transition_problem(args.state, args.event, load_behaviour(path))
    if problem is None:
        return
    which = f"behaviour {path}" if args.behaviour else "the built-in behaviour"
    if not args.force:
        raise CyborgError(
            f"{problem} in {which}, so the robot could never act on it; "
            "add --force if your own behaviour has it (or check with --behaviour FILE)"
        )
    print(f"cyborg: warning: {problem} in {which}; added anyway (--force)", file=sys.stderr)


def _add(args: argparse.Namespace) -> int:
    check_event(args.state, args.event)
    _check_against_behaviour(args)
    with _store(args) as store:
        try:
            event = store.add_event(
                args.state,
                args.event,
                args.dP,
                args.dA,
                args.dD,
                saturation_step=args.step,
                description=args.description,
                replace=args.replace,
            )
        except EventExistsError as exc:
            raise EventExistsError(exc.state, exc.event, "--replace overwrites it") from None
    print(f"added {event.state}/{event.event} reward {event.reward}")
    return 0


def _remove(args: argparse.Namespace) -> int:
    with _store(args) as store:
        store.remove_event(args.state, args.event)
    print(f"removed {args.state}/{args.event}")
    return 0


def _reset(args: argparse.Namespace) -> int:
    with _store(args) as store:
        store.reset(saturations_only=args.saturations)
    print("saturations set to 0" if args.saturations else "motivational events reset to defaults")
    return 0


def _explain(args: argparse.Namespace) -> int:
    last = _positive("-n/--last", args.last)
    candidates = _positive("--candidates", args.candidates)
    with _store(args) as store:
        decisions: list[dict[str, Any]] = store.decisions(last)
    if args.json:
        print(json.dumps({"decisions": decisions}))
    else:
        print(render_decisions(decisions, candidates=candidates))
    return 0


def _action(commands: Any, name: str, help_text: str) -> argparse.ArgumentParser:
    parser: argparse.ArgumentParser = commands.add_parser(name, help=help_text)
    # a separate dest: a sub-parser's default would otherwise hide `motivator --db F ACTION`
    parser.add_argument("--db", dest="db_after", metavar="FILE", help=_DB_HELP)
    return parser


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "motivator", help="list, edit and explain the motivator's events and decisions"
    )
    parser.add_argument("--db", metavar="FILE", help=_DB_HELP)
    commands = parser.add_subparsers(dest="motivator_command", metavar="ACTION", required=True)

    p = _action(commands, "list", "the motivational events")
    p.add_argument("--state", help="only this state's events")
    p.add_argument("--json", action="store_true", help="one JSON document")
    p.set_defaults(func=_list)

    p = _action(commands, "add", "add a motivational event")
    p.add_argument("state")
    p.add_argument("event", help="a transition of STATE in the behaviour (not an outcome)")
    p.add_argument("dP", type=float, help="pleasure reward")
    p.add_argument("dA", type=float, help="arousal reward")
    p.add_argument("dD", type=float, help="dominance reward")
    p.add_argument(
        "--step", type=float, help="saturation step (default 0.33; --replace: keep the old one)"
    )
    p.add_argument("--description", help="what it does (--replace: keep the old one)")
    p.add_argument(
        "--replace",
        action="store_true",
        help="overwrite an existing event's reward, and the fields given",
    )
    p.add_argument(
        "--behaviour",
        metavar="FILE",
        help="check the event against this behaviour (default: the built-in one)",
    )
    p.add_argument(
        "--force",
        action="store_true",
        help="add it even if the behaviour has no such transition (with a warning)",
    )
    p.set_defaults(func=_add)

    p = _action(commands, "remove", "remove a motivational event")
    p.add_argument("state")
    p.add_argument("event")
    p.set_defaults(func=_remove)

    p = _action(commands, "reset", "go back to the default events")
    p.add_argument(
        "--saturations", action="store_true", help="only set every saturation to 0, keep the events"
    )
    p.set_defaults(func=_reset)

    p = _action(commands, "explain", "the last decisions and why they were taken")
    p.add_argument("-n", "--last", type=int, default=10, help="how many (default 10)")
    p.add_argument(
        "--candidates", type=int, default=5, help="candidates shown per decision (default 5)"
    )
    p.add_argument("--json", action="store_true", help="one JSON document")
    p.set_defaults(func=_explain)
