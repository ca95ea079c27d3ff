"""How a command chooses its middleware: the same options on every command that runs a
system or attaches to one.

`--middleware embedded|ros1|ros2` names it (`--ros` and `--ros2` are its short
spellings); `--master URI` goes with ROS 1, `--domain-id N` and `--distro` with ROS 2.
Two middlewares, or an option of another middleware than the chosen one, is a one-line
error that says what to give, so nothing switches middleware silently.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from typing import Any

from cyborg.cli.ros2_distro import add_distro_option
from cyborg.errors import CyborgError

MIDDLEWARES: tuple[str, ...] = ("embedded", "ros1", "ros2")
"""Every middleware a command can name (cyborg.launch.middlewares: those of processes)."""

SHORT = {"ros1": "--ros", "ros2": "--ros2"}
"""The short spelling of `--middleware NAME`."""

DOMAIN_IDS = range(0, 233)
"""The ROS 2 domain ids a machine can use (DDS maps larger ones outside the port range)."""

_SPELLED = "_middleware_spelled"
"""Where the options note how each middleware named was spelled (for the error)."""


class _Choose(argparse.Action):
    """Store the middleware named, noting every spelling, so that two are one clear error
    (argparse's own exclusive groups print the usage besides)."""

    def __call__(
        self,
        parser: argparse.ArgumentParser,
        namespace: argparse.Namespace,
        values: str | Sequence[Any] | None,
        option_string: str | None = None,
    ) -> None:
        name = self.const if self.const is not None else str(values)
        spelled = dict(getattr(namespace, _SPELLED, None) or {})
        said = option_string if self.const is not None else f"--middleware {name}"
        spelled.setdefault(name, said)
        setattr(namespace, _SPELLED, spelled)
        setattr(namespace, self.dest, name)


def add_domain_option(parser: Any) -> None:
    """`--domain-id N` (ROS 2's ROS_DOMAIN_ID; `check_domain_id` checks it)."""
    parser.add_argument(
        "--domain-id",
        type=int,
        metavar="N",
        help="with ROS 2: ROS_DOMAIN_ID, 0-232 (default: the environment's)",
    )


def check_domain_id(domain: int | None) -> None:
    """A CyborgError for a domain id no machine can use."""
    if domain is not None and domain not in DOMAIN_IDS:
        raise CyborgError(f"--domain-id must be 0-232, got {domain}")


def add_middleware_options(
    parser: Any,
    choices: tuple[str, ...] = MIDDLEWARES,
    default: str = "embedded",
    *,
    attach: bool = True,
) -> None:
    """`--middleware` among `choices` (`default`: what the command does without one, for
    its help), its short spellings, and (`attach`) the options that say where a ROS
    system runs: not for a command that starts its own private ones (`bench`)."""
    parser.add_argument(
        "--middleware",
        choices=choices,
        action=_Choose,
        default=None,
        help=f"what the system runs over (default: {default})",
    )
    for name in choices:
        if name in SHORT:
            parser.add_argument(
                SHORT[name],
                dest="middleware",
                nargs=0,
                action=_Choose,
                const=name,
                help=f"the same as --middleware {name}",
            )
    if attach and "ros1" in choices:
        parser.add_argument(
            "--master",
            metavar="URI",
            help="with ROS 1: the master (default: $ROS_MASTER_URI, else localhost:11311)",
        )
    if attach and "ros2" in choices:
        add_domain_option(parser)
        add_distro_option(parser)


LABELS = {"embedded": "embedded", "ros1": "ROS 1", "ros2": "ROS 2"}
"""How a message names each middleware."""


def check_belongs(chosen: str | None, options: Sequence[tuple[str, object, object, str]]) -> None:
    """A CyborgError for an option given without its middleware: each entry is (option,
    value, the value when not given, the middleware it belongs to)."""
    for option, value, unset, belongs in options:
        if value != unset and chosen != belongs:
            raise CyborgError(f"{option} is for {LABELS[belongs]}: give {SHORT[belongs]} too")


def chosen_middleware(args: argparse.Namespace, *, distro_alone: bool = False) -> str | None:
    """The middleware `args` name (None: none named); a CyborgError for two of them, or
    for an option of another middleware than the one named (`distro_alone`: `--distro`
    may come without `--ros2`, where the command's other arguments name ROS 2)."""
    spelled: dict[str, str] = getattr(args, _SPELLED, None) or {}
    if len(spelled) > 1:
        first, second = list(spelled.values())[:2]
        raise CyborgError(f"{first} and {second} exclude each other: choose one middleware")
    chosen = getattr(args, "middleware", None)
    check_belongs(
        chosen,
        [
            ("--master", getattr(args, "master", None), None, "ros1"),
            ("--domain-id", getattr(args, "domain_id", None), None, "ros2"),
            ("--distro", None if distro_alone else getattr(args, "distro", None), None, "ros2"),
        ],
    )
    check_domain_id(getattr(args, "domain_id", None))
    return str(chosen) if chosen is not None else None
