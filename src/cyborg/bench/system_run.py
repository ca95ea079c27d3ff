"""The whole system driven by a scripted user: one line of speech a simulated minute.

Shared by the `system` benchmarks and the seeded-identity test, so the run the
benchmark times is the run whose transitions the test compares with its reference.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

from cyborg.launch.embedded import EmbeddedLauncher

LINES = (
    "hello",
    "where is the cafeteria?",
    "yes",
    "go to entrance 2",
    "tell me a joke",
    "no",
)

Checkpoint = Callable[[EmbeddedLauncher, float], None]


def drive(
    launcher: EmbeddedLauncher,
    seconds: float,
    *,
    every: Checkpoint | None = None,
) -> None:
    """Run `seconds` of simulated time, saying the next line of `LINES` each minute;
    `every(launcher, elapsed)` is called after each minute."""
    elapsed, line = 0.0, 0
    while elapsed < seconds:
        step = min(60.0, seconds - elapsed)
        launcher.run_for(step)
        elapsed += step
        launcher.say(LINES[line % len(LINES)])
        line += 1
        if every is not None:
            every(launcher, elapsed)


def trace(launcher: EmbeddedLauncher) -> dict[str, list[list[Any]]]:
    """What the run did, as JSON-ready rows (stamps in ms): every transition (time, event,
    from, to, sender), every utterance (text, state) and every emotion change (PAD)."""
    rec = launcher.recorder
    return {
        "transitions": [
            [_ms(r.stamp), r.time, r.event, r.from_state, r.to_state, r.sender]
            for r in rec.transitions
        ],
        "utterances": [[_ms(u.stamp), u.text, u.state] for u in rec.utterances],
        "emotions": [
            [_ms(e.stamp), e.emotion, *(round(v, 9) for v in e.pad)] for e in rec.emotions
        ],
    }


def _ms(stamp: float) -> float:
    return round(stamp * 1000.0, 3)


def seeded_trace(seconds: float, seed: int = 0) -> dict[str, list[list[Any]]]:
    """The transitions of a fresh seeded run of `seconds` (a temporary home)."""
    from cyborg.launch.config import SystemConfig

    logging.disable(logging.WARNING)
    try:
        with (
            tempfile.TemporaryDirectory(prefix="cyborg-trace-") as home,
            EmbeddedLauncher(SystemConfig(home=Path(home), seed=seed)) as launcher,
        ):
            drive(launcher, seconds)
            return trace(launcher)
    finally:
        logging.disable(logging.NOTSET)


def dumps(run: dict[str, list[list[Any]]]) -> str:
    """`run` as JSON with one row a line, so a reference file diffs by row."""
    parts = []
    for kind, rows in run.items():
        body = ",\n".join(json.dumps(row) for row in rows)
        parts.append(f"{json.dumps(kind)}: [\n{body}\n]")
    return "{\n" + ",\n".join(parts) + "\n}\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="Write a seeded run's trace as JSON.")
    parser.add_argument("output", type=Path)
    parser.add_argument("--seconds", type=float, default=3600.0, help="simulated seconds")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    args.output.write_text(dumps(seeded_trace(args.seconds, args.seed)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
