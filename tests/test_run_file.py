"""Run files (`cyborg.launch.run_file`): a tool finds a running system, never a gone one."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from cyborg.launch import run_file


def test_an_entry_reads_back_with_its_writer_and_only_the_user_may_read_it(home: Path) -> None:
    path = run_file.write(run_file.SYSTEM, {"middleware": "ros1", "master_uri": "http://x:1"})
    entry = run_file.read(run_file.SYSTEM)
    assert entry is not None and entry.path == path and entry.pid == os.getpid()
    assert entry.get_str("master_uri") == "http://x:1" and entry.get_int("master_uri") is None
    assert path.stat().st_mode & 0o077 == 0  # a dashboard's entry holds its token


def test_the_entry_of_a_process_that_is_gone_is_ignored_and_removed(home: Path) -> None:
    gone = subprocess.Popen([sys.executable, "-c", "pass"])
    gone.wait()
    path = run_file.run_file(run_file.SYSTEM, home)
    path.parent.mkdir(parents=True)
    path.write_text(json.dumps({"middleware": "ros1", "master_uri": "u", "pid": gone.pid}))
    assert run_file.read(run_file.SYSTEM) is None
    assert not path.exists()


def test_a_broken_file_is_no_system(home: Path) -> None:
    path = run_file.run_file(run_file.DASHBOARD, home)
    path.parent.mkdir(parents=True)
    for text in ("{not json", "[1, 2]", '{"pid": "12"}', '{"pid": true}'):
        path.write_text(text)
        assert run_file.read(run_file.DASHBOARD) is None


def test_a_writer_removes_only_its_own_entry(home: Path) -> None:
    other = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
    try:
        path = run_file.run_file(run_file.SYSTEM, home)
        with run_file.announced(run_file.SYSTEM, {"middleware": "ros2", "domain_id": 3}):
            assert run_file.read(run_file.SYSTEM) is not None
            # another `up` replaced it meanwhile: that one's entry stays
            path.write_text(json.dumps({"middleware": "ros2", "domain_id": 4, "pid": other.pid}))
        entry = run_file.read(run_file.SYSTEM)
        assert entry is not None and entry.get_int("domain_id") == 4
        run_file.remove(run_file.SYSTEM)
        assert path.exists()
    finally:
        other.kill()
        other.wait()
    with run_file.announced(run_file.SYSTEM, {"middleware": "ros2", "domain_id": 3}):
        pass
    assert not path.exists()
