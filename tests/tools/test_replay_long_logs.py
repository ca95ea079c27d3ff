"""Long replays: a seek folds a bounded number of records and shows the same page,
and the records take about what their file takes.

Before, a seek backwards folded the log again from its first record (a 100 MB log
held the server's loop 3.2 s), and the parsed records took about 7 times the file
(723 MB). The timeline now keeps a fold every `checkpoint_every` records, made once
at load, and the records stay JSON lines until a fold reads them.
"""

from __future__ import annotations

import json
import tracemalloc
from pathlib import Path
from typing import Any

import pytest

from cyborg.tools.dashboard.hub import to_json
from cyborg.tools.replay import timeline as timeline_module
from cyborg.tools.replay.log_file import read_log
from cyborg.tools.replay.server import load_replay
from tests.tools.replay_fixtures import record_scenario

EVERY = 40
"""A small interval, so that a scenario repeated a few times spans many checkpoints."""


@pytest.fixture(scope="module")
def long_log(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("replay-long")
    one = record_scenario(folder / "c.jsonl")
    records = [json.loads(line) for line in one.read_text().splitlines()]
    span = float(records[-1]["t"]) + 1.0
    path = folder / "long.jsonl"
    with path.open("w") as out:
        for k in range(4):
            for record in records:
                shifted = dict(record, t=round(float(record["t"]) + k * span, 3))
                if isinstance(record.get("stamp"), int | float):
                    shifted["stamp"] = record["stamp"] + k * span
                out.write(json.dumps(shifted) + "\n")
    return path


def _page(snapshot: dict[str, Any]) -> Any:
    return json.loads(to_json(snapshot))


def test_any_seek_folds_at_most_one_interval_and_shows_the_same_page(
    long_log: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    plain = load_replay(long_log).timeline  # its log is shorter than the default interval
    last = len(plain.records) - 1
    assert last > 10 * EVERY
    expected = {i: _page(plain.snapshot(i)) for i in range(-1, last + 1, 29)}

    monkeypatch.setattr(timeline_module, "CHECKPOINT_EVERY", EVERY, raising=False)
    # as many checkpoints as the interval needs, however long scenario C's log grows
    monkeypatch.setattr(timeline_module, "MAX_CHECKPOINTS", last // EVERY + 1, raising=False)
    kept = load_replay(long_log).timeline
    assert kept.checkpoint_every == EVERY
    applied = 0
    apply = timeline_module._Fold.apply

    def counted(fold: Any, record: dict[str, Any]) -> None:
        nonlocal applied
        applied += 1
        apply(fold, record)

    monkeypatch.setattr(timeline_module._Fold, "apply", counted)
    order = sorted(expected, key=lambda i: (i * 7919) % (last + 1))  # back and forth
    for index in order:
        applied = 0
        assert _page(kept.snapshot(index)) == expected[index], index
        assert applied <= EVERY, (index, applied)


def test_the_records_of_a_log_take_about_what_its_file_takes(long_log: Path) -> None:
    size = long_log.stat().st_size
    tracemalloc.start()
    try:
        records = read_log(long_log)
        kept, _ = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert len(records) > 1000 and records[0]["kind"]
    assert kept < 2 * size, f"{kept:,} bytes kept for a {size:,}-byte log"  # parsed: ~7x


def test_records_out_of_time_order_are_sorted_with_their_transitions(tmp_path: Path) -> None:
    log = tmp_path / "shuffled.jsonl"
    rows = [(3, "state", "c"), (1, "pose", ""), (2, "state", "b"), (1, "state", "a")]
    log.write_text(
        "".join(json.dumps({"t": t, "kind": kind, "to_state": to}) + "\n" for t, kind, to in rows)
    )
    timeline = load_replay(log).timeline
    assert timeline.times == [1, 1, 2, 3]
    assert [r["kind"] for r in timeline.records] == ["pose", "state", "state", "state"]
    assert [timeline.records[i]["to_state"] for i in timeline.transitions] == ["a", "b", "c"]
