"""`cyborg bench [AREA ...] [--middleware embedded|ros1|ros2] [--json] [--quick]`: every
benchmark of the project, or those of one middleware (each starts its own private system:
a master on a free port, a private network namespace)."""

from __future__ import annotations

import argparse
import json
import platform
import sys
from typing import Any

from cyborg.bench.registry import load_all, middleware_of
from cyborg.cli.middleware_options import LABELS, add_middleware_options, chosen_middleware
from cyborg.cli.ros2_distro import add_distro_option
from cyborg.errors import CyborgError


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "bench", help="run the benchmarks and print their figures", description=__doc__
    )
    parser.add_argument("areas", nargs="*", metavar="AREA", help="areas to run (default: all)")
    parser.add_argument("--json", action="store_true", help="one JSON object per line")
    parser.add_argument("--quick", action="store_true", help="the short form (CI)")
    parser.add_argument("--list", action="store_true", help="list the areas and benchmarks")
    add_middleware_options(parser, default="all", attach=False)
    add_distro_option(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    registry = load_all()
    middleware = chosen_middleware(args, distro_alone=True)
    if args.list:
        for area, benches in sorted(registry.items()):
            if middleware in (None, middleware_of(area)):
                on = LABELS[middleware_of(area)]
                print(f"{area} ({on}): {', '.join(name for name, _ in benches)}")
        return 0
    unknown = [a for a in args.areas if a not in registry]
    if unknown:
        raise CyborgError(
            f"unknown benchmark area {', '.join(unknown)}; known: {', '.join(sorted(registry))}"
        )
    if middleware is not None:
        other = [a for a in args.areas if middleware_of(a) != middleware]
        if other:
            raise CyborgError(
                f"benchmark area {other[0]} runs on {LABELS[middleware_of(other[0])]}, "
                f"not {LABELS[middleware]}: leave out one of the two"
            )
    areas = args.areas or sorted(a for a in registry if middleware in (None, middleware_of(a)))
    if not args.json:
        print(
            f"# {platform.node()}: {platform.processor() or platform.machine()}, "
            f"Python {platform.python_version()}{' (quick)' if args.quick else ''}"
        )
    failed = 0
    for area in areas:
        for name, fn in registry[area]:
            try:
                figures = list(fn(args.quick))
            except Exception as exc:  # a broken benchmark must not hide the others
                failed += 1
                print(f"cyborg: benchmark {area}.{name} failed: {exc!r}", file=sys.stderr)
                continue
            for figure in figures:
                if args.json:
                    value = round(figure.value, 6)
                    row = {"name": figure.name, "value": value, "unit": figure.unit}
                    if figure.note:  # what was measured how (docs/performance.md's note column)
                        row["note"] = figure.note
                    print(json.dumps(row), flush=True)
                else:
                    note = f"  ({figure.note})" if figure.note else ""
                    print(f"{figure.name:48s} {figure.value:12.3f} {figure.unit}{note}", flush=True)
    return 1 if failed else 0
