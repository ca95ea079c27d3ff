"""Replay seek time: how long `cyborg replay` takes to show a moment of a long log.

A real scenario C is recorded (as `--log` writes it) and repeated end to end
into a long log (quick: 20 runs, about 9,000 records; full: 200 runs, about
92,000 records, some 13 simulated hours). Figures: loading it (which folds it
once, keeping a fold every 5,000 records), a seek far back (from the nearest kept
fold), a step forward (only the new records are folded), each including the JSON
the page is sent.
"""

from __future__ import annotations

import json
import tempfile
import time
from pathlib import Path
from typing import Any

from cyborg.bench.registry import Figure, benchmark


def _long_log(path: Path, copies: int) -> int:
    from cyborg.scenarios.runner import run_scenario

    records: list[dict[str, Any]] = []
    run_scenario("C", record=records.append)
    span = float(records[-1]["t"]) + 1.0
    with path.open("w", encoding="utf-8") as out:
        for k in range(copies):
            for record in records:
                shifted = dict(record, t=round(float(record["t"]) + k * span, 3))
                if isinstance(record.get("stamp"), int | float):
                    shifted["stamp"] = record["stamp"] + k * span
                out.write(json.dumps(shifted) + "\n")
    return copies * len(records)


@benchmark("replay")
def replay_seek(quick: bool) -> list[Figure]:
    from cyborg.tools.dashboard.hub import to_json
    from cyborg.tools.replay.server import load_replay

    copies = 20 if quick else 200
    with tempfile.TemporaryDirectory(prefix="cyborg-bench-replay-") as tmp:
        log = Path(tmp) / "long.jsonl"
        count = _long_log(log, copies)
        started = time.perf_counter()
        timeline = load_replay(log).timeline
        load_s = time.perf_counter() - started

    def seek_ms(index: int) -> float:
        t0 = time.perf_counter()
        to_json(timeline.snapshot(index))
        return (time.perf_counter() - t0) * 1000

    last = len(timeline.records) - 1
    seek_ms(last)  # the whole fold once
    far = [seek_ms(i) for i in ((3 * last) // 4, last // 2, last // 4)]  # back: a kept fold
    base = last // 2
    seek_ms(base)
    steps = [seek_ms(base + 10 * k) for k in range(1, 21)]  # playing forward
    note = f"{count} records"
    return [
        Figure("replay.records", count, "count", note),
        Figure("replay.load_s", round(load_s, 3), "s", note),
        Figure("replay.seek_far_ms", round(max(far), 1), "ms", note + ", from a kept fold"),
        Figure("replay.seek_step_ms", round(sorted(steps)[len(steps) // 2], 1), "ms", note),
    ]
