"""The options that bring a user's module into a system: `--behaviour`, `--add`, `--plugin`."""

from __future__ import annotations

import argparse
from pathlib import Path

from cyborg.launch.config import SystemConfig


def add_fragment_option(parser: argparse.ArgumentParser) -> None:
    """`--add FRAGMENT` (repeatable): read after the behaviour, as if it included it."""
    parser.add_argument(
        "--add",
        metavar="FRAGMENT",
        action="append",
        default=[],
        type=Path,
        help="a behaviour fragment read as if the behaviour included it (repeatable): "
        "a module's states and, with `extend:`, the transitions into them",
    )


def add_plugin_options(parser: argparse.ArgumentParser, behaviour: bool = True) -> None:
    if behaviour:
        parser.add_argument(
            "--behaviour", metavar="FILE", help="behaviour file (default: the built-in one)"
        )
    add_fragment_option(parser)
    parser.add_argument(
        "--plugin",
        metavar="NODE=TARGET",
        action="append",
        default=[],
        help="start your module on node NODE: TARGET is package.module:function or "
        "file.py:function, called with the node (repeatable)",
    )


def plugin_config(args: argparse.Namespace, config: SystemConfig) -> SystemConfig:
    """`config` with the behaviour and fragments of the command line."""
    if getattr(args, "behaviour", None):
        config.behaviour_path = Path(args.behaviour)
    config.fragments = tuple(args.add)
    return config
