"""`cyborg demo` in a terminal (a pseudo-terminal): typing, the status line, /quit."""

from __future__ import annotations

import os
import select
import subprocess
import sys
import time
from pathlib import Path

import pytest

pty = pytest.importorskip("pty")


def _read_until(fd: int, wanted: str, timeout: float) -> str:
    seen = ""
    deadline = time.monotonic() + timeout
    while wanted not in seen and time.monotonic() < deadline:
        ready, _, _ = select.select([fd], [], [], 0.2)
        if ready:
            try:
                seen += os.read(fd, 65536).decode("utf-8", "replace")
            except OSError:
                break
    return seen


def test_typing_in_a_terminal(tmp_path: Path) -> None:
    main_fd, child_fd = pty.openpty()
    env = dict(os.environ, CYBORG_HOME=str(tmp_path / "home"), COLUMNS="120", LINES="30")
    proc = subprocess.Popen(
        [sys.executable, "-m", "cyborg.cli.main", "demo", "--speed", "20"],
        stdin=child_fd,
        stdout=child_fd,
        stderr=child_fd,
        env=env,
        close_fds=True,
    )
    os.close(child_fd)
    try:
        shown = _read_until(main_fd, "--start--> idle", 30)
        assert "--start--> idle" in shown
        os.write(main_fd, b"hel")
        shown = _read_until(main_fd, "\x1b[0m > hel", 10)
        assert "\x1b[0m > hel" in shown  # what is typed shows after the status line
        os.write(main_fd, b"lo\r")
        shown = _read_until(main_fd, 'you said: "hello"', 10)
        assert 'you said: "hello"' in shown
        os.write(main_fd, b"/quit\r")
        shown += _read_until(main_fd, "demo ended", 20)
        assert proc.wait(20) == 0
        assert "Traceback" not in shown
    finally:
        if proc.poll() is None:
            proc.kill()
        os.close(main_fd)
