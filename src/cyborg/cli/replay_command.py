"""`cyborg replay LOG.jsonl [--port P]`: the dashboard over a recorded run.

The log is what `cyborg demo --log`, `cyborg scenario X --log` (embedded, `--ros`
or `--ros2`) write: the same recorder on every middleware, so every log
replays the same way. The page gets a time slider, previous/next transition
and play at a speed; the controls that would steer a robot are off.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import signal
import sys
from pathlib import Path
from typing import Any

from cyborg.errors import CyborgError
from cyborg.tools.dashboard.server import DEFAULT_HOST, DEFAULT_PORT
from cyborg.tools.token_source import TOKEN_ENV, given_token


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "replay",
        help="serve the dashboard over a recorded run (a --log file)",
        description="Serve the web dashboard over a run recorded with --log, with a time "
        "slider: the graph, PAD, map, utterances, decisions and log as they were.",
    )
    parser.add_argument("log", metavar="LOG.jsonl", type=Path, help="the --log file")
    parser.add_argument("--host", default=DEFAULT_HOST, help=f"address (default {DEFAULT_HOST})")
    parser.add_argument("--port", type=int, default=DEFAULT_PORT, help=f"default {DEFAULT_PORT}")
    parser.add_argument(
        "--token",
        help=f"access token (default: ${TOKEN_ENV}, else none on loopback and a new one "
        "elsewhere); visible in ps: prefer the variable",
    )
    parser.add_argument(
        "--behaviour", type=Path, help="the behaviour the run used (default: the shipped one)"
    )
    parser.add_argument("--map", type=Path, help="the .map the run used (default: the shipped one)")
    parser.add_argument(
        "--allow-origin",
        metavar="NAME",
        action="append",
        default=[],
        help="another name the page may be reached by (host, host:port or origin; repeatable)",
    )
    parser.set_defaults(func=run_replay)


def run_replay(args: argparse.Namespace) -> int:
    from cyborg.tools.replay.server import load_replay, replay_server

    if not 0 <= args.port <= 65535:
        raise CyborgError(f"--port must be in 0..65535, got {args.port}")
    for option, path in (("--behaviour", args.behaviour), ("--map", args.map)):
        if path is not None and not path.is_file():
            raise CyborgError(f"{option}: no file at '{path}'")
    source = load_replay(
        args.log,
        behaviour_path=args.behaviour,
        map_path=args.map,
        warn=lambda text: print(f"cyborg replay: warning: {text}", file=sys.stderr),
    )
    loop = asyncio.new_event_loop()
    try:
        server = replay_server(
            source,
            loop,
            args.host,
            args.port,
            token=given_token(args.token),
            allow_origins=tuple(args.allow_origin),
        )

        async def serve() -> None:
            await server.wait_started()
            records = len(source.timeline.records)
            span = source.timeline.end - source.timeline.start
            print(f"replay of {args.log} ({records} records over {span:.0f} s): {server.url}")
            assert server.task is not None
            # Ctrl+C stops uvicorn in order (it closes the websockets), as `cyborg dashboard`
            with contextlib.suppress(NotImplementedError, RuntimeError, ValueError):
                loop.add_signal_handler(signal.SIGINT, server.stop)
            await server.task

        loop.run_until_complete(serve())
    except KeyboardInterrupt:
        return 0
    finally:
        loop.close()
    return 0
