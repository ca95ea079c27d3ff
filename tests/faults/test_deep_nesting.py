"""Fault: documents nested tens of thousands of levels deep.

Injected: a behaviour YAML 50,000 levels deep in flow (`[[[...]]]`) and block
(`- - - ...`) style, through `cyborg check` and `demo --behaviour` / `--add`; a
map_server YAML and a places file 3,000 levels deep; a replay log line 100,000
levels deep.
Expected: one clean error naming the file and the line, exit code 1, no crash
(PyYAML's C composer used to end the process with SIGSEGV, rc 139) and no
traceback (RecursionError).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from cyborg.nesting import MAX_DEPTH, json_too_deep, yaml_too_deep
from tests.faults.cli_process import run_cyborg

LEVELS = 50_000
FLOW = "initial: a\nstates:\n  a: " + "[" * LEVELS + "]" * LEVELS + "\n"
BLOCK = "initial: a\nstates:\n  a:\n    " + "- " * LEVELS + "x\n"


@pytest.mark.parametrize("text", [FLOW, BLOCK], ids=["flow", "block"])
def test_a_50000_deep_behaviour_is_one_clean_error(tmp_path: Path, text: str) -> None:
    deep = tmp_path / "deep.yaml"
    deep.write_text(text)
    for argv in (
        ("check", str(deep)),
        ("demo", "--behaviour", str(deep), "--script", "/dev/null"),
        ("demo", "--add", str(deep), "--script", "/dev/null"),
    ):
        done = run_cyborg(tmp_path / "home", *argv)
        assert done.returncode == 1, (argv, done.returncode, done.stderr[-500:])
        assert "Traceback" not in done.stderr
        assert f"{deep}:" in done.stderr + done.stdout
        assert "nested too deeply" in done.stderr + done.stdout


def test_a_3000_deep_map_server_yaml_is_one_clean_error(tmp_path: Path) -> None:
    (tmp_path / "m.pgm").write_bytes(b"P5\n1 1\n255\n\xff")
    deep = tmp_path / "deep.yaml"
    deep.write_text("image: m.pgm\nresolution: 0.05\norigin: " + "[" * 3000 + "]" * 3000 + "\n")
    done = run_cyborg(tmp_path / "home", "map", "info", str(deep))
    assert done.returncode == 1 and "Traceback" not in done.stderr, done.stderr[-500:]
    assert f"{deep}:3: nested deeper than {MAX_DEPTH} levels" in done.stderr


def test_a_deep_places_file_beside_a_map_is_one_clean_error(tmp_path: Path) -> None:
    (tmp_path / "m.pgm").write_bytes(b"P5\n1 1\n255\n\xff")
    (tmp_path / "m.yaml").write_text("image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n")
    places = tmp_path / "m.places.yaml"
    places.write_text("goals:\n  - " + "[" * 3000 + "]" * 3000 + "\n")
    done = run_cyborg(tmp_path / "home", "map", "info", str(tmp_path / "m.yaml"))
    assert done.returncode == 1 and "Traceback" not in done.stderr, done.stderr[-500:]
    assert f"{places}:2: nested deeper than {MAX_DEPTH} levels" in done.stderr


def test_a_deep_replay_line_is_one_clean_error(tmp_path: Path) -> None:
    log = tmp_path / "deep.jsonl"
    good = '{"t": 0.0, "kind": "transition", "state": "idle"}\n'
    log.write_text(good + '{"t": 1.0, "kind": "x", "v": ' + "[" * 100_000 + "]" * 100_000 + "}\n")
    done = run_cyborg(tmp_path / "home", "replay", str(log), "--port", "0", timeout=60)
    assert done.returncode == 1 and "Traceback" not in done.stderr, done.stderr[-500:]
    assert f"{log}:2: nested deeper than {MAX_DEPTH} levels" in done.stderr


def test_the_measures_stop_at_the_limit_and_pass_what_is_within_it() -> None:
    within = "[" * MAX_DEPTH + "]" * MAX_DEPTH
    beyond = "[" * (MAX_DEPTH + 1) + "]" * (MAX_DEPTH + 1)
    assert yaml_too_deep(within) is None
    assert yaml_too_deep("a: b\nc: " + within) == 2  # the mapping is one level more
    assert not json_too_deep(within)
    assert json_too_deep(beyond)
    assert not json_too_deep('{"s": "' + "[" * 1000 + '", "n": [1]}')  # brackets in a string
    assert not json_too_deep("[]" * 10_000)  # many, but shallow
