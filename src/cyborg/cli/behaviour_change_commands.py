"""`cyborg behaviour apply|undo|diff`: change the behaviour of a running robot.

`apply` reads the files here (a problem is printed with its file:line and nothing is
sent), then asks the running controller to switch; the controller keeps the active
state and its goal when the new behaviour has it, and otherwise refuses with the reason
(or, with `--go-to STATE`, enters that state). `undo` goes back one change. `diff` shows
what a change would do, without a robot.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from cyborg.behaviour.change_request import ChangeRequest, ChangeResult
from cyborg.behaviour.diff import diff_behaviours
from cyborg.behaviour.loader import load_behaviour
from cyborg.behaviour.problems import BehaviourError
from cyborg.cli.plugin_options import add_fragment_option
from cyborg.errors import CyborgError

OPERATOR_NODE = "cyborg_behaviour_change"


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    parser = subparsers.add_parser(
        "behaviour",
        help="change the behaviour of a running robot (apply, undo, diff)",
        description=__doc__.split("\n\n")[1] if __doc__ else None,
    )
    sub = parser.add_subparsers(dest="behaviour_command", required=True, metavar="COMMAND")
    apply = sub.add_parser("apply", help="switch the running robot to a behaviour file")
    apply.add_argument(
        "file",
        nargs="?",
        type=Path,
        metavar="FILE",
        help="the new behaviour (default: the default)",
    )
    add_fragment_option(apply)
    apply.add_argument(
        "--go-to", metavar="STATE", help="when the active state is not in FILE: enter STATE"
    )
    _attach_options(apply)
    apply.set_defaults(func=run_apply)
    undo = sub.add_parser("undo", help="go back to the behaviour before the last change")
    _attach_options(undo)
    undo.set_defaults(func=run_undo)
    diff = sub.add_parser("diff", help="states and transitions B adds to and removes from A")
    diff.add_argument("old", type=Path, metavar="A")
    diff.add_argument("new", type=Path, metavar="B")
    add_fragment_option(diff)
    diff.set_defaults(func=run_diff)


def _attach_options(parser: argparse.ArgumentParser) -> None:
    from cyborg.cli.middleware_options import add_middleware_options
    from cyborg.launch.middlewares import PROCESS_MIDDLEWARES

    add_middleware_options(parser, PROCESS_MIDDLEWARES, default="the robot running on this machine")


def run_diff(args: argparse.Namespace) -> int:
    for path in (args.old, args.new, *args.add):
        if not Path(path).is_file():
            raise CyborgError(f"no behaviour file at '{path}'")
    try:
        old, new = load_behaviour(args.old), load_behaviour(args.new, args.add)
    except BehaviourError as exc:
        print(f"cyborg: {exc}", file=sys.stderr)
        return 1
    lines = diff_behaviours(old, new).lines()
    print("\n".join(lines) if lines else "no change")
    return 0


def run_apply(args: argparse.Namespace) -> int:
    from cyborg.behaviour.loader import default_behaviour_path
    from cyborg.tools.behaviour_change import apply_request

    if args.file is None:
        args.file = default_behaviour_path()
    for path in (args.file, *args.add):
        if not Path(path).is_file():
            raise CyborgError(f"no behaviour file at '{path}'")
    try:
        request = apply_request(args.file, args.add, args.go_to)
    except BehaviourError as exc:
        print(f"cyborg: {exc}\nnothing was sent: the running behaviour is unchanged",
              file=sys.stderr)  # fmt: skip
        return 1
    return _send(args, request)


def run_undo(args: argparse.Namespace) -> int:
    from cyborg.tools.behaviour_change import undo_request

    return _send(args, undo_request())


def _send(args: argparse.Namespace, request: ChangeRequest) -> int:
    from cyborg.cli.attach_target import START_ONE, attach, require_target
    from cyborg.cli.middleware_options import chosen_middleware

    target = require_target(
        chosen_middleware(args),
        args.domain_id,
        f"no running robot found: {START_ONE}; an embedded robot runs in one process: change "
        "it from its dashboard (`cyborg demo --dashboard`, the Behaviour panel)",
        args.master,
    )
    process = attach(target, OPERATOR_NODE)
    try:
        result = process.run(_await_answer(process.node, request))
    finally:
        process.shutdown()
    return _report(result)


async def _await_answer(node: Any, request: ChangeRequest) -> ChangeResult:
    from cyborg.tools.behaviour_change import NoAnswer, send_change

    try:
        return await send_change(node, request)
    except NoAnswer as exc:
        raise CyborgError(f"{exc}: is the robot's controller running?") from None


def _report(result: ChangeResult) -> int:
    if not result.applied:
        print(f"cyborg: refused: {result.reason}", file=sys.stderr)
        for problem in result.problems:
            print(f"  {problem}", file=sys.stderr)
        return 1
    what = "undone" if result.op == "undo" else "applied"
    extra = f" ({result.reason})" if result.reason else ""
    print(f"cyborg: {what}{extra}: revision {result.revision}, active {', '.join(result.active)}")
    for line in result.lines or ["no change to states or transitions"]:
        print(f"  {line}")
    return 0
