"""Quitting with viewers attached prints no traceback: `cyborg demo --dashboard` with a
websocket client and the console attached, ended by /quit or Ctrl+C, and `cyborg dashboard`
ended by Ctrl+C. Real processes, real sockets, the real console app (headless)."""

from __future__ import annotations

import asyncio
import json
import os
import queue
import signal
import subprocess
import sys
import threading
from pathlib import Path

import pytest
import websockets

from cyborg.tools.console.app import ConsoleApp, fetch_secret


def start(tmp_path: Path, *argv: str) -> tuple[subprocess.Popen[str], str]:
    """Start `cyborg ARGV` and return it with the dashboard's address once it prints it."""
    env = {**os.environ, "CYBORG_HOME": str(tmp_path / "home")}
    proc = subprocess.Popen(
        [sys.executable, "-m", "cyborg.cli.main", *argv],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )
    lines: queue.Queue[str] = queue.Queue()
    assert proc.stdout is not None
    threading.Thread(target=lambda: [lines.put(x) for x in proc.stdout], daemon=True).start()  # type: ignore[union-attr]
    while True:
        try:
            line = lines.get(timeout=120)
        except queue.Empty:
            proc.kill()
            pytest.fail("the dashboard did not print its address")
        if line.startswith("dashboard: "):
            return proc, line.split()[1].rstrip("/")


async def attach_and_quit(url: str, quit: object) -> str:
    """Attach a websocket client and the console, then call `quit()`; the console's status
    line once the system is gone (it must survive the server going away)."""
    ws_url = url.replace("http", "ws", 1) + "/ws"
    secret = await asyncio.to_thread(fetch_secret, ws_url)  # as the console gets it
    headers = {"Authorization": f"Bearer {secret}"}
    async with websockets.connect(ws_url, additional_headers=headers) as client:
        assert json.loads(await asyncio.wait_for(client.recv(), 60))["type"] == "snapshot"
        app = ConsoleApp(ws_url)
        async with app.run_test(size=(140, 45)) as pilot:
            await asyncio.wait_for(app.connected.wait(), 60)
            await pilot.pause()
            quit()  # type: ignore[operator]
            with pytest.raises(websockets.ConnectionClosed):
                while True:
                    await asyncio.wait_for(client.recv(), 60)
            for _ in range(600):
                if not app.connected.is_set():
                    break
                await asyncio.sleep(0.1)
            await pilot.pause()
            return str(app.query_one("#status").render())


def finish(proc: subprocess.Popen[str]) -> tuple[int, str]:
    try:
        _, err = proc.communicate(timeout=120)
    except subprocess.TimeoutExpired:
        proc.kill()
        pytest.fail("the process did not exit")
    return proc.returncode, err


@pytest.mark.parametrize("how", ["quit", "sigint"])
def test_the_demo_quits_with_a_browser_and_a_console_attached(tmp_path: Path, how: str) -> None:
    proc, url = start(tmp_path, "demo", "--dashboard", "--port", "0")

    def quit() -> None:
        if how == "quit":
            assert proc.stdin is not None
            proc.stdin.write("/quit\n")
            proc.stdin.flush()
        else:
            proc.send_signal(signal.SIGINT)

    status = asyncio.run(attach_and_quit(url, quit))
    code, err = finish(proc)
    assert code == (0 if how == "quit" else 130)
    assert "Traceback" not in err and "ERROR" not in err, err
    assert "no connection" in status  # the console noticed, and is still running


def test_the_dashboard_stops_on_ctrl_c_with_a_console_attached(tmp_path: Path) -> None:
    proc, url = start(tmp_path, "dashboard", "--port", "0")
    status = asyncio.run(attach_and_quit(url, lambda: proc.send_signal(signal.SIGINT)))
    code, err = finish(proc)
    assert code == 0
    assert "Traceback" not in err and "ERROR" not in err, err
    assert "no connection" in status


def test_ctrl_c_cancels_the_demo_instead_of_raising_inside_a_task() -> None:
    """Python's own handler raises KeyboardInterrupt in the task running at that instant (a
    dashboard connection: uvicorn prints its traceback); the demo's cancels its input task and
    raises KeyboardInterrupt only once the loop is back with the caller."""
    from cyborg.cli.demo_command import run_interruptible

    seen: list[str] = []

    async def busy() -> None:
        try:
            os.kill(os.getpid(), signal.SIGINT)
            for _ in range(10_000):
                await asyncio.sleep(0)
            seen.append("finished")
        except asyncio.CancelledError:
            seen.append("cancelled")
            raise
        except KeyboardInterrupt:
            seen.append("interrupted inside the task")
            raise

    loop = asyncio.new_event_loop()
    try:
        with pytest.raises(KeyboardInterrupt):
            run_interruptible(loop, busy())
        assert seen == ["cancelled"]
        loop.run_until_complete(asyncio.sleep(0))  # the loop is still usable for shutdown
    finally:
        loop.close()
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
