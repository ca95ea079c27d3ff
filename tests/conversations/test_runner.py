"""The runner and its judging on today's robot, over the real embedded demo (simulated
time): a conversation the robot can hold passes, one it cannot fails for the right reasons,
and the same verdict comes from the `--log` file of a real `cyborg demo --script` process."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from cyborg.bench.conversation_bench import figures_of
from cyborg.bench.conversation_judge import Judge
from cyborg.bench.conversation_run import route_lengths, run
from cyborg.bench.conversation_set import Conversation, Line, read_all
from cyborg.launch.config import SystemConfig
from cyborg.navigation.database import NavigationDatabase

TRIP = Conversation(
    "trip",
    "test",
    (
        Line("hello", True),
        Line("/wait 2", False),
        Line("take me to the cafeteria", True, {"state": "navigation_moving"}),
        Line("/wait 50", False),
    ),
    {"reaches": "cafeteria", "never_reaches": "el6"},
    "test",
)
"""What today's robot does well: a greeting and a trip on command."""


def by_id(cid: str) -> Conversation:
    return next(c for c in read_all() if c.id == cid)


def test_a_conversation_the_robot_can_hold_passes() -> None:
    result = run(TRIP)
    assert result.verdict.passed, result.verdict.failures()
    assert "robot says" in result.transcript


def test_a_change_of_mind_on_the_way_is_answered_and_followed() -> None:
    # on the landed main before issue 28 this failed: silence, and the robot drove on to
    # the cafeteria; the judge's failures are checked on hand-made records elsewhere
    result = run(by_id("mind-01"), route_length=route_lengths(SystemConfig().map_path))
    passed = {c.what for c in result.verdict.checks if c.passed}
    line = '"no wait, I want to go to el6 instead"'
    assert f"{line} answered within 2 s" in passed
    assert {"reaches el6", "never reaches cafeteria"} <= passed
    assert result.verdict.passed, result.verdict.failures()


def test_where_is_with_a_direction_counts_in_the_figures() -> None:
    result = run(by_id("where-01"), route_length=route_lengths(SystemConfig().map_path))
    turn = result.verdict.turns[1]
    assert turn.answered and turn.direction_correct is True and turn.distance_correct is True
    figures = {f.name: f.value for f in figures_of([result], "", 1.0)}
    assert figures["conversation.direction_correct_percent"] == 100.0
    assert figures["conversation.turns_answered_percent"] == 100.0


def test_the_demo_log_of_a_real_process_gives_the_same_verdict(tmp_path: Path) -> None:
    conversation = by_id("mind-01")
    script, log = tmp_path / "talk.txt", tmp_path / "run.jsonl"
    script.write_text("\n".join(conversation.script) + "\n", encoding="utf-8")
    env = dict(os.environ, CYBORG_HOME=str(tmp_path / "home"))
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "cyborg.cli.main",
            "demo",
            "--script",
            str(script),
            "--log",
            str(log),
        ],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    records = [json.loads(line) for line in log.read_text(encoding="utf-8").splitlines()]
    places = NavigationDatabase(tmp_path / "home" / "navigation.db").locations()
    from_log = Judge(places).judge(conversation, records)
    in_process = run(conversation).verdict
    assert [(c.what, c.passed) for c in from_log.checks] == [
        (c.what, c.passed) for c in in_process.checks
    ]
