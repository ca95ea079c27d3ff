"""`cyborg demo --dashboard` in a subprocess with a lowered descriptor limit, for the
tests that attack it over loopback (issues 17 and 34)."""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

import pytest

DEMO_FILES = 1000


def _limit_files() -> None:
    _, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    resource.setrlimit(resource.RLIMIT_NOFILE, (min(DEMO_FILES, hard), hard))


@pytest.fixture
def demo(tmp_path: Path) -> Iterator[dict[str, Any]]:
    stderr = (tmp_path / "stderr.txt").open("wb")
    proc = subprocess.Popen(
        [sys.executable, "-m", "cyborg.cli.main", "demo", "--dashboard", "--port", "0"],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=stderr,
        env={**os.environ, "CYBORG_HOME": str(tmp_path / "home")},
        preexec_fn=_limit_files,
    )
    try:
        assert proc.stdout is not None
        deadline = time.monotonic() + 60
        url = ""
        while not url:
            line = proc.stdout.readline().decode()
            assert line and time.monotonic() < deadline, "the demo printed no dashboard URL"
            if line.startswith("dashboard: "):
                url = line.split()[1]
        parts = urlsplit(url)
        yield {
            "proc": proc,
            "url": url,
            "host": parts.hostname,
            "port": parts.port,
            "stderr": tmp_path / "stderr.txt",
        }
    finally:
        if proc.stdin is not None:
            proc.stdin.close()
        proc.terminate()
        try:
            proc.wait(15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        stderr.close()


def rss_kib(pid: int) -> int:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
    raise AssertionError("no VmRSS")
