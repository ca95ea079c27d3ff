"""The dashboard server on a live embedded system: websocket protocol, tokens, errors."""

from __future__ import annotations

import json
import socket
import urllib.error
import urllib.request
from typing import Any

import pytest
import websockets.sync.client

from cyborg.cli.main import main
from cyborg.errors import CyborgError
from cyborg.middleware.embedded import EmbeddedSystem
from cyborg.middleware.ros1 import node as ros_node
from cyborg.tools.dashboard import serve_embedded
from cyborg.tools.dashboard.server import choose_token, is_loopback


def next_reply(ws: Any) -> dict[str, Any]:
    """The next reply, skipping the live deltas the server streams in between."""
    while True:
        message: dict[str, Any] = json.loads(ws.recv(timeout=5))
        if message["type"] == "reply":
            return message
        assert message["type"] == "delta", message


def test_snapshot_then_commands_over_the_websocket(live_system: Any) -> None:
    system = live_system(speed=1.0, modules=["emotion", "base"])
    with websockets.sync.client.connect(system.ws_url) as ws:
        first = json.loads(ws.recv(timeout=5))
        assert first["type"] == "snapshot"
        data = first["data"]
        assert data["graph"]["svg"].lstrip().startswith("<?xml")
        assert {g["name"] for g in data["map"]["goals"]} >= {"information desk", "el5"}
        assert "elated" in data["emotion_names"]
        ws.send("not json")
        assert next_reply(ws) == {"type": "reply", "ok": False, "error": "a message must be JSON"}
        ws.send(json.dumps({"cmd": "emotion", "name": "bored", "id": 7}))
        assert next_reply(ws) == {
            "type": "reply",
            "id": 7,
            "ok": True,
            "done": "set emotion bored",
        }
    assert [m.data for m in system.published("/cyborg_controller/set_emotional_state")] == ["bored"]


def test_token_guards_page_api_and_websocket(live_system: Any) -> None:
    system = live_system(speed=1.0, modules=["emotion"], token="tok-123")
    base = system.url.split("?")[0].rstrip("/")
    for path in ("/", "/api/snapshot", "/graph.svg"):
        with pytest.raises(urllib.error.HTTPError) as err:
            urllib.request.urlopen(base + path, timeout=5)
        assert err.value.code == 401
    assert urllib.request.urlopen(base + "/api/snapshot?token=tok-123", timeout=5).status == 200
    with pytest.raises(websockets.exceptions.InvalidStatus) as refused:
        websockets.sync.client.connect(system.bare_ws_url + "?token=wrong").recv(timeout=5)
    assert refused.value.response.status_code == 403
    with websockets.sync.client.connect(system.bare_ws_url) as ws:  # no credential: must auth
        ws.send(json.dumps({"cmd": "event", "name": "music"}))
        with pytest.raises(websockets.exceptions.ConnectionClosed) as closed:
            ws.recv(timeout=5)
        assert closed.value.rcvd is not None and closed.value.rcvd.code == 4401
    with websockets.sync.client.connect(system.bare_ws_url + "?token=tok-123") as ws:
        assert json.loads(ws.recv(timeout=5))["type"] == "snapshot"


def test_token_rules() -> None:
    assert is_loopback("127.0.0.1") and is_loopback("::1") and is_loopback("localhost")
    assert not is_loopback("0.0.0.0") and not is_loopback("192.168.1.4")
    assert choose_token("127.0.0.1", None) is None
    generated = choose_token("0.0.0.0", None)
    assert generated and len(generated) >= 20
    assert choose_token("0.0.0.0", None) != generated
    assert choose_token("127.0.0.1", "given") == "given"
    with pytest.raises(CyborgError, match="empty"):
        choose_token("0.0.0.0", "  ")


def test_a_port_in_use_is_a_clear_error() -> None:
    busy = socket.socket()
    busy.bind(("127.0.0.1", 0))
    busy.listen()
    port = busy.getsockname()[1]
    try:
        with EmbeddedSystem(simulated=False) as system:
            server = serve_embedded(system, "127.0.0.1", port)
            with pytest.raises(CyborgError, match="cannot listen"):
                system.run(server.wait_started())
    finally:
        busy.close()


def test_serve_embedded_needs_a_system() -> None:
    with pytest.raises(CyborgError, match="EmbeddedSystem"):
        serve_embedded(object())


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["dashboard", "--speed", "0"], "--speed must be positive"),
        (["dashboard", "--behaviour", "/nonexistent.yaml"], "no behaviour file"),
        (["dashboard", "--port", "70000"], "--port must be in"),
        (["console", "--url", "http://127.0.0.1:1/"], "ws://"),
        (
            ["dashboard", "--port", "0", "--allow-origin", "http://a b"],
            "--allow-origin 'http://a b'",
        ),
        (["demo", "--allow-origin", "robot.lan"], "--allow-origin is for the dashboard"),
    ],
)
def test_cli_mistakes_are_one_line(
    argv: list[str],
    message: str,
    capsys: pytest.CaptureFixture[str],
    tmp_path: Any,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setenv("CYBORG_HOME", str(tmp_path))
    monkeypatch.delenv("ROS_MASTER_URI", raising=False)
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_dashboard_on_ros_without_ros_is_a_clear_error(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    if ros_node.ros_installed():
        pytest.skip("ROS is installed here: the not-installed error cannot be exercised")
    monkeypatch.setenv("ROS_MASTER_URI", "http://127.0.0.1:9")
    assert main(["dashboard"]) == 1
    err = capsys.readouterr().err
    assert "ROS_MASTER_URI is set, but" in err and "ROS 1 is not installed" in err
    assert "Traceback" not in err
