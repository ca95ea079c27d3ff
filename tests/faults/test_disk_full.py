"""Fault: the disk fills up under `--log`, and a log cut in the middle of a line.

Injected: a 30-minute demo (about 500 KB of records) whose log may grow to 320 KB
only: the process's file-size limit (RLIMIT_FSIZE, SIGXFSZ ignored, so the write
fails with EFBIG as a full disk fails with ENOSPC) and, where the tests may mount,
a 128 KiB tmpfs that really fills up (ENOSPC). Before: 743 "recorder listener
failed" lines with tracebacks, a traceback at exit and rc 1. Then `cyborg replay`
of a log whose last line is cut (it refused the whole log), of /dev/zero and of a
pipe (they passed the 512 MB cap and ran into a MemoryError).
Expected: the demo runs to its end with rc 0, one line says logging stopped, the
log holds only complete records; replay reads every complete line and names the
cut one; a device or a pipe is refused at once.
"""

from __future__ import annotations

import contextlib
import json
import os
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from cyborg.tools.replay.log_file import read_log
from tests.faults.cli_process import limited, run_cyborg

LIMIT = 320_000
"""Bytes the log may reach: the home's databases stay below (about 240 KB together)."""
SCRIPT = "hello\n/wait 3600\n/quit\n"
"""An hour: long enough for the log to pass `LIMIT` (half an hour did until issue 32, when
the motivator stopped recording decisions that only repeated the last)."""


@contextlib.contextmanager
def small_disk(where: Path) -> Iterator[Path]:
    """A 128 KiB tmpfs mounted at `where` (skips the test where mounting is not allowed)."""
    where.mkdir()
    mounted = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", "size=128k", "tmpfs", str(where)],
        capture_output=True,
        check=False,
    )
    if mounted.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {mounted.stderr.decode().strip()}")
    try:
        yield where
    finally:
        subprocess.run(["umount", str(where)], check=True)


def _script(tmp_path: Path) -> list[str]:
    script = tmp_path / "talk.txt"
    script.write_text(SCRIPT)
    return ["--script", str(script)]


def _assert_the_log_stopped_and_the_run_went_on(
    done: subprocess.CompletedProcess[str], log: Path
) -> None:
    assert done.returncode == 0, done.stderr[-1500:]
    assert "Traceback" not in done.stderr + done.stdout
    assert "listener failed" not in done.stderr + done.stdout
    output = done.stdout + done.stderr
    stopped = [line for line in output.splitlines() if "logging stopped" in line]
    assert len(stopped) == 1, stopped
    assert f"cannot write {log}" in stopped[0]
    assert "demo ended after 3601 s of simulated time" in done.stdout  # the run went on
    text = log.read_text()
    assert text.endswith("\n")
    records = [json.loads(line) for line in text.splitlines()]
    assert len(records) > 100 and records[-1]["t"] < 3600
    assert f"(stopped after {len(records)} records" in done.stdout


def test_a_log_past_the_file_size_limit_stops_logging_not_the_robot(tmp_path: Path) -> None:
    log = tmp_path / "run.jsonl"
    done = run_cyborg(
        tmp_path / "home",
        "demo",
        *_script(tmp_path),
        "--log",
        str(log),
        preexec=limited(file_size=LIMIT),
    )
    _assert_the_log_stopped_and_the_run_went_on(done, log)
    assert log.stat().st_size <= LIMIT


def test_a_log_on_a_full_disk_stops_logging_not_the_robot(tmp_path: Path) -> None:
    with small_disk(tmp_path / "small") as disk:
        log = disk / "run.jsonl"
        done = run_cyborg(tmp_path / "home", "demo", *_script(tmp_path), "--log", str(log))
        assert "No space left on device" in done.stdout
        _assert_the_log_stopped_and_the_run_went_on(done, log)


def _cut_log(tmp_path: Path) -> Path:
    log = tmp_path / "cut.jsonl"
    lines = [json.dumps({"t": n, "kind": "state", "to_state": "idle"}) for n in range(5)]
    log.write_text("\n".join(lines) + '\n{"t": 5, "kind": "sta')
    return log


def test_replay_reads_every_complete_line_of_a_cut_log(tmp_path: Path) -> None:
    log = _cut_log(tmp_path)
    warnings: list[str] = []
    assert [r["t"] for r in read_log(log, warnings.append)] == [0, 1, 2, 3, 4]
    assert warnings == [
        f"{log}:6: the last line is cut (21 characters, no end: the run stopped while "
        "writing it); the 5 complete records before it are replayed"
    ]
    env = {**os.environ, "CYBORG_HOME": str(tmp_path / "home")}
    main = "import sys; from cyborg.cli.main import main; sys.exit(main())"
    proc = subprocess.Popen(
        [sys.executable, "-c", main, "replay", str(log), "--port", "0"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )
    try:
        assert proc.stdout is not None and proc.stderr is not None
        deadline = time.monotonic() + 60
        line = proc.stdout.readline()
        assert time.monotonic() < deadline
        assert line.startswith(f"replay of {log} (5 records over 4 s)"), line
    finally:
        proc.terminate()
        _, err = proc.communicate(timeout=30)
    assert f"cyborg replay: warning: {log}:6: the last line is cut" in err
    assert "Traceback" not in err


def test_replay_refuses_a_device_and_a_pipe_at_once(tmp_path: Path) -> None:
    fifo = tmp_path / "log.fifo"
    os.mkfifo(fifo)
    for source in ("/dev/zero", str(fifo), "/dev/stdin"):
        done = run_cyborg(
            tmp_path / "home", "replay", source, "--port", "0", stdin="x" * 100, timeout=30
        )
        assert done.returncode == 1, (source, done.stderr[-500:])
        assert done.stderr == (
            f"cyborg: error: {source} is not a regular file (a pipe or a device): give the "
            ".jsonl file that --log wrote\n"
        )
