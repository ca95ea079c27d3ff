"""`cyborg record` on ROS 1: a rosmaster on a free port, the real controller node and the
recorder as separate processes; the log it writes is replayed."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.tools.test_dashboard_ros import free_port, ros_env, starter, stop  # skips w/o ROS 1


def test_record_writes_a_log_that_replays(tmp_path: Path) -> None:
    import rosgraph

    from cyborg.tools.replay.server import load_replay

    uri = f"http://localhost:{free_port()}"
    env = ros_env(tmp_path, uri)
    log = tmp_path / "live.jsonl"
    cyborg = [sys.executable, "-m", "cyborg.cli.main"]
    procs: list[subprocess.Popen[bytes]] = []
    start = starter(env, procs)

    try:
        start(["rosmaster", "--core", "-p", uri.rsplit(":", 1)[1]])
        deadline = time.monotonic() + 10
        while not rosgraph.is_master_online(uri):
            assert time.monotonic() < deadline, "rosmaster did not start"
            time.sleep(0.1)
        record = start([*cyborg, "record", "--log", str(log)])
        assert record.stdout is not None
        line = record.stdout.readline().decode()
        found = f"cyborg: attaching to the ROS 1 system at {uri} (from ROS_MASTER_URI)"
        assert line.startswith(found), line  # it says how it found the master
        line = record.stdout.readline().decode()
        assert line.startswith("recording as /cyborg_record to "), line
        start([*cyborg, "ros", "node", "controller"])

        def states() -> list[dict[str, object]]:
            if not log.exists():
                return []
            lines = log.read_text().splitlines()
            return [r for r in map(json.loads, lines) if r["kind"] == "state"]

        deadline = time.monotonic() + 30
        while not any(r["to_state"] == "idle" for r in states()):
            assert time.monotonic() < deadline, "the recorder never saw the controller start"
            time.sleep(0.2)
        os.killpg(record.pid, signal.SIGINT)  # Ctrl+C
        assert record.wait(10) == 0
    finally:
        for proc in reversed(procs):
            stop(proc)
    snapshot = load_replay(log).snapshot()
    assert snapshot["state"]["current"] == "idle"
    assert snapshot["highlight"]["nodes"] == ["idle"]


def test_record_without_ros_is_one_line(home: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # `home`: a system this user runs (its run file) must not be found instead
    from cyborg.cli.main import main

    old = os.environ.pop("ROS_MASTER_URI", None)
    try:
        assert main(["record", "--log", "/tmp/never-written.jsonl"]) != 0
    finally:
        if old is not None:
            os.environ["ROS_MASTER_URI"] = old
    err = capsys.readouterr().err
    assert "attaches to a running ROS system" in err and "Traceback" not in err


def test_record_finds_the_system_ros_up_runs_without_any_variable(tmp_path: Path) -> None:
    """The README's pair: `cyborg ros up` in one shell, `cyborg record --log live.jsonl` in
    another, no ROS_MASTER_URI anywhere; record says how it found the system."""
    uri = f"http://localhost:{free_port()}"
    env = ros_env(tmp_path, uri)
    del env["ROS_MASTER_URI"]
    log = tmp_path / "live.jsonl"
    cyborg = [sys.executable, "-m", "cyborg.cli.main"]
    procs: list[subprocess.Popen[bytes]] = []
    start = starter(env, procs)
    try:
        up = start([*cyborg, "ros", "up", "--master", uri, "--modules", "emotion,idle,controller"])
        assert up.stdout is not None
        line = up.stdout.readline().decode()
        while "nodes on" not in line:
            assert line, "ros up ended before its nodes started"
            line = up.stdout.readline().decode()
        assert f"ROS 1, master {uri}" in line, line
        announced = up.stdout.readline().decode()
        assert "record, dashboard and console find this system through" in announced, announced
        record = subprocess.Popen(
            [*cyborg, "record", "--log", str(log)],
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            start_new_session=True,
            cwd=tmp_path,
        )
        procs.append(record)
        assert record.stderr is not None
        found = record.stderr.readline().decode()
        assert f"attaching to the ROS 1 system at {uri} (from " in found, found

        def states() -> list[dict[str, object]]:
            if not log.exists():
                return []
            records = map(json.loads, log.read_text().splitlines())
            return [r for r in records if r["kind"] == "state"]

        deadline = time.monotonic() + 30
        while not states():  # the controller's latched state change, or the next one
            assert record.poll() is None, record.stderr.read().decode()
            assert time.monotonic() < deadline, "the recorder wrote no state change"
            time.sleep(0.2)
        os.killpg(record.pid, signal.SIGINT)
        assert record.wait(10) == 0
        os.killpg(up.pid, signal.SIGTERM)
        assert up.wait(20) == 0
    finally:
        for proc in reversed(procs):
            stop(proc)
    assert not (tmp_path / "home" / "run" / "system.json").exists()
    # the system is gone: record says so in one line instead of attaching to nothing
    out = subprocess.run(
        [*cyborg, "record", "--log", str(tmp_path / "none.jsonl")],
        env=env, capture_output=True, text=True, timeout=60, check=False,
    )  # fmt: skip
    assert out.returncode != 0 and "none runs here" in out.stderr, out.stderr
    assert "Traceback" not in out.stderr
