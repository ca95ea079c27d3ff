"""`cyborg motivator list|add|remove|reset|explain`: the motivational events and decisions.

They work on `motivator.db` in the data folder (`--home` / `$CYBORG_HOME`),
created with the default events on first use, or on the file given by `--db`.
"""

from __future__ import annotations

import argparse
import json
from typing import Any

from cyborg.motivator.explain import render_decisions
from cyborg.motivator.store import MotivatorStore


def _store(args: argparse.Namespace) -> MotivatorStore:
    return MotivatorStore(args.db)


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


def _add(args: argparse.Namespace) -> int:
    with _store(args) as store:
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
    with _store(args) as store:
        decisions: list[dict[str, Any]] = store.decisions(args.last)
    if args.json:
        print(json.dumps({"decisions": decisions}))
    else:
        print(render_decisions(decisions, candidates=args.candidates))
    return 0


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "motivator", help="list, edit and explain the motivator's events and decisions"
    )
    parser.add_argument(
        "--db", metavar="FILE", help="database file (default: motivator.db in the data folder)"
    )
    commands = parser.add_subparsers(dest="motivator_command", metavar="ACTION", required=True)

    p = commands.add_parser("list", help="the motivational events")
    p.add_argument("--state", help="only this state's events")
    p.add_argument("--json", action="store_true", help="one JSON document")
    p.set_defaults(func=_list)

    p = commands.add_parser("add", help="add a motivational event")
    p.add_argument("state")
    p.add_argument("event")
    p.add_argument("dP", type=float, help="pleasure reward")
    p.add_argument("dA", type=float, help="arousal reward")
    p.add_argument("dD", type=float, help="dominance reward")
    p.add_argument("--step", type=float, default=0.33, help="saturation step (default 0.33)")
    p.add_argument("--description", default="")
    p.add_argument("--replace", action="store_true", help="overwrite an existing event")
    p.set_defaults(func=_add)

    p = commands.add_parser("remove", help="remove a motivational event")
    p.add_argument("state")
    p.add_argument("event")
    p.set_defaults(func=_remove)

    p = commands.add_parser("reset", help="go back to the default events")
    p.add_argument(
        "--saturations", action="store_true", help="only set every saturation to 0, keep the events"
    )
    p.set_defaults(func=_reset)

    p = commands.add_parser("explain", help="the last decisions and why they were taken")
    p.add_argument("-n", "--last", type=int, default=10, help="how many (default 10)")
    p.add_argument("--candidates", type=int, default=5, help="candidates shown per decision")
    p.add_argument("--json", action="store_true", help="one JSON document")
    p.set_defaults(func=_explain)
