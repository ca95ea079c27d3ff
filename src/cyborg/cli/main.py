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
    "cyborg.cli.bench_command",
    "cyborg.cli.demo_command",
    "cyborg.cli.listen_command",
    "cyborg.cli.map_commands",
    "cyborg.cli.motivator_commands",
    "cyborg.cli.navigation_commands",
    "cyborg.cli.tools_commands",
    "cyborg.cli.scenario_command",
    "cyborg.cli.ros_commands",
    "cyborg.cli.ros2_commands",
    "cyborg.cli.doctor_command",
)


def build_parser() -> argparse.ArgumentParser:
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
    for module_name in COMMAND_MODULES:
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as exc:
            if exc.name != module_name:
                raise
            continue  # a part not built yet
        module.register(subparsers)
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
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(
        level=logging.WARNING - 10 * min(args.verbose, 2),
        format="%(levelname)s %(name)s: %(message)s",
    )
    if args.home:
        os.environ["CYBORG_HOME"] = os.path.abspath(args.home)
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
