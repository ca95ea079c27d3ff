"""How the robot does in the labelled conversations (src/cyborg/data/conversations).

Each conversation runs over the embedded demo on simulated time (a fresh data folder,
seed 0) and is judged from its records (`cyborg.bench.conversation_judge`). The test half
is what the figures without a suffix report; the dev half's come with `_dev`, so tuning on
dev that does not carry over shows as a gap. These are figures, not tests: today's robot
fails most of these conversations, and that is what they are for. Without the set (an
installed package, not a source checkout) it yields no figures and logs why.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Sequence

from cyborg.bench.conversation_run import Run, percent, route_lengths, run
from cyborg.bench.conversation_set import CONVERSATIONS, SPLIT_FILE, Conversation, half
from cyborg.bench.registry import Figure, benchmark
from cyborg.launch.config import SystemConfig

log = logging.getLogger("cyborg.bench.conversation")


def figures_of(runs: Sequence[Run], suffix: str, wall_s: float) -> list[Figure]:
    """The figures of one half's runs."""
    turns = [turn for r in runs for turn in r.verdict.turns]
    answered = [turn for turn in turns if turn.answered]
    directions = [t.direction_correct for t in turns if t.direction_correct is not None]
    distances = [t.distance_correct for t in turns if t.distance_correct is not None]
    checks = [c for r in runs for c in r.verdict.checks]
    passed = [r for r in runs if r.verdict.passed]
    n = len(runs)
    figures = [
        Figure(
            f"conversation.turns_answered_percent{suffix}",
            round(percent(len(answered), len(turns)), 1),
            "%",
            f"{len(answered)} of {len(turns)} visitor lines got a reply within 2 s simulated",
        ),
        Figure(
            f"conversation.direction_correct_percent{suffix}",
            round(percent(sum(directions), len(directions)), 1),
            "%",
            f"{sum(directions)} of {len(directions)} 'where is' answers name the map's direction",
        ),
        Figure(
            f"conversation.distance_correct_percent{suffix}",
            round(percent(sum(distances), len(distances)), 1),
            "%",
            f"{sum(distances)} of {len(distances)} give a distance that fits the route",
        ),
        Figure(
            f"conversation.fallback_share_percent{suffix}",
            round(percent(sum(t.fallback for t in answered), len(answered)), 1),
            "%",
            "of the first replies, the 'did not understand' one",
        ),
        Figure(
            f"conversation.checks_passed_percent{suffix}",
            round(percent(sum(c.passed for c in checks), len(checks)), 1),
            "%",
            f"{len(checks)} expectations",
        ),
        Figure(
            f"conversation.passed_percent{suffix}",
            round(percent(len(passed), n), 1),
            "%",
            f"{len(passed)} of {n} conversations meet every expectation",
        ),
        Figure(
            f"conversation.wall_s_per_conversation{suffix}",
            round(wall_s / max(1, n), 2),
            "s",
            "embedded demo, simulated time",
        ),
    ]
    return [f for f in figures if not math.isnan(f.value)]  # nothing counted: no figure


def run_half(conversations: Sequence[Conversation]) -> tuple[list[Run], float]:
    """Run and judge `conversations`; also the wall seconds it took."""
    lengths = route_lengths(SystemConfig().map_path)
    started = time.perf_counter()
    runs = [run(c, route_length=lengths) for c in conversations]
    return runs, time.perf_counter() - started


@benchmark("conversation")
def conversation_bench(quick: bool) -> list[Figure]:
    """The conversation figures: the test half; the dev half too unless quick
    (the whole test half takes about 15-30 s, so CI reports the real figure)."""
    if not (CONVERSATIONS / SPLIT_FILE).is_file():
        log.warning("conversation: no labelled set at %s (a source checkout has it)", CONVERSATIONS)
        return []
    figures: list[Figure] = []
    for name, suffix in (("test", ""), ("dev", "_dev")):
        if quick and name == "dev":
            break
        runs, wall = run_half(half(name))
        figures += figures_of(runs, suffix, wall)
    return figures
