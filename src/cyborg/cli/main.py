"""Entry point of the `cyborg` command.

Each part of the system contributes its sub-commands from its own module in
`cyborg.cli` through a `register(subparsers)` function; this file only wires
them together, sets up logging and turns user mistakes into one-line errors.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import os
import sys
from collections.abc import Sequence

from cyborg import __version__
from cyborg.errors import CyborgError
from cyborg.terminal import safe, undecodable

# One line per command module; each defines `register(subparsers) -> None`.
COMMAND_MODULES: tuple[str, ...] = (
    "cyborg.cli.behaviour_commands",
    "cyborg.cli.behaviour_change_commands",
    "cyborg.cli.bench_command",
    "cyborg.cli.demo_command",
    "cyborg.cli.listen_command",
    "cyborg.cli.map_commands",
    "cyborg.cli.motivator_commands",
    "cyborg.cli.navigation_commands",
    "cyborg.cli.tools_commands",
    "cyborg.cli.scenario_command",
    "cyborg.cli.up_command",
    "cyborg.cli.replay_command",
    "cyborg.cli.record_command",
    "cyborg.cli.ros_commands",
    "cyborg.cli.ros2_commands",
    "cyborg.cli.doctor_command",
)

COMMAND_MODULE_OF: dict[str, str] = {
    "behaviour": "cyborg.cli.behaviour_change_commands",
    "check": "cyborg.cli.behaviour_commands",
    "graph": "cyborg.cli.behaviour_commands",
    "schema": "cyborg.cli.behaviour_commands",
    "bench": "cyborg.cli.bench_command",
    "demo": "cyborg.cli.demo_command",
    "listen": "cyborg.cli.listen_command",
    "map": "cyborg.cli.map_commands",
    "motivator": "cyborg.cli.motivator_commands",
    "places": "cyborg.cli.navigation_commands",
    "schedule": "cyborg.cli.navigation_commands",
    "sentences": "cyborg.cli.navigation_commands",
    "understand": "cyborg.cli.navigation_commands",
    "dashboard": "cyborg.cli.tools_commands",
    "console": "cyborg.cli.tools_commands",
    "scenario": "cyborg.cli.scenario_command",
    "up": "cyborg.cli.up_command",
    "replay": "cyborg.cli.replay_command",
    "record": "cyborg.cli.record_command",
    "ros": "cyborg.cli.ros_commands",
    "ros2": "cyborg.cli.ros2_commands",
    "doctor": "cyborg.cli.doctor_command",
}
"""Which module registers a command: `cyborg ros node joke` imports only `ros_commands`,
not the dashboard's web stack or the map's scipy (a module process on a robot runs
this entry, one per module). A command missing here still works: an unknown
first word imports every module, as `--help` does."""


def command_word(argv: Sequence[str]) -> str | None:
    """The sub-command named in `argv` (skipping the top-level options), if any."""
    args = iter(argv)
    for arg in args:
        if arg == "--home":
            next(args, None)
        elif not arg.startswith("-"):
            return arg
    return None


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="cyborg",
        description="Behaviour controller for modular social robots.",
    )
    parser.add_argument("--version", action="version", version=f"cyborg {__version__}")
    parser.add_argument(
        "--home",
        metavar="DIR",
        help="folder for the project's databases and files (default: $CYBORG_HOME "
        "or a per-user data folder)",
    )
    parser.add_argument("-v", "--verbose", action="count", default=0, help="more log output")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    only = COMMAND_MODULE_OF.get(command or "")
    for module_name in COMMAND_MODULES if only is None else (only,):
        importlib.import_module(module_name).register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    for arg in argv:
        shown = undecodable(arg)
        if shown is not None:
            print(
                f"cyborg: error: the argument '{shown}' is not UTF-8 text: type it again "
                "in UTF-8 (is the terminal set to another encoding?)",
                file=sys.stderr,
            )
            return 1
    parser = build_parser(command_word(argv))
    args = parser.parse_args(argv)
    logging.basicConfig(
        level=logging.WARNING - 10 * min(args.verbose, 2),
        format="%(levelname)s %(name)s: %(message)s",
    )
    if args.home:
        os.environ["CYBORG_HOME"] = os.path.abspath(args.home)
    if getattr(args, "distro", None):
        from cyborg.middleware.ros2.env.distro import choose

        choose(args.distro)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        result = args.func(args)
    except CyborgError as exc:
        print(f"cyborg: error: {safe(exc)}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        return 0
    return int(result or 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
