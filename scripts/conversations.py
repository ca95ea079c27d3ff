#!/usr/bin/env python3
"""Read labelled conversations as a visitor met them: the transcript and the verdict.

    .venv/bin/python scripts/conversations.py mind-01 where-03     # these conversations
    .venv/bin/python scripts/conversations.py --half dev --failed   # the dev half's failures
    .venv/bin/python scripts/conversations.py --topic where_is --log out/  # and their --log files

Each runs over the embedded demo on simulated time (as `cyborg demo --script`), in a
fresh data folder; the verdict lists every expectation that did not hold. Look at the dev
half; the test half is for `cyborg bench conversation` only.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from cyborg.bench.conversation_run import route_lengths, run
from cyborg.bench.conversation_set import half, read_all
from cyborg.launch.config import SystemConfig


def main(argv: list[str]) -> int:
    """Run the chosen conversations and print each transcript with its verdict."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("ids", nargs="*", help="conversation ids (default: all of --half)")
    parser.add_argument("--half", choices=("dev", "test"), default="dev")
    parser.add_argument("--topic", help="only this topic")
    parser.add_argument("--failed", action="store_true", help="print only failed conversations")
    parser.add_argument("--log", type=Path, help="write each run's records to DIR/ID.jsonl")
    args = parser.parse_args(argv)
    chosen = read_all() if args.ids else half(args.half)
    if args.ids:
        unknown = set(args.ids) - {c.id for c in chosen}
        if unknown:
            print(f"unknown conversation {', '.join(sorted(unknown))}", file=sys.stderr)
            return 2
        chosen = [c for c in chosen if c.id in args.ids]
    if args.topic:
        chosen = [c for c in chosen if c.topic == args.topic]
    lengths = route_lengths(SystemConfig().map_path)
    passed = 0
    for conversation in chosen:
        result = run(conversation, route_length=lengths)
        passed += result.verdict.passed
        if args.log:
            args.log.mkdir(parents=True, exist_ok=True)
            with (args.log / f"{conversation.id}.jsonl").open("w", encoding="utf-8") as out:
                out.writelines(json.dumps(record) + "\n" for record in result.records)
        if args.failed and result.verdict.passed:
            continue
        verdict = "passed" if result.verdict.passed else "FAILED"
        print(f"=== {conversation.id} ({conversation.topic}): {verdict}")
        print(result.transcript.rstrip())
        for failure in result.verdict.failures():
            print(f"  x {failure}")
        print()
    print(f"{passed} of {len(chosen)} passed")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
