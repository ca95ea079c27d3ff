"""Only the operator's own page and tools can use the dashboard (issue 17).

Every probe is real traffic on loopback against a live embedded system: another
site's page (its Origin), a DNS-rebound name (its Host), a text/plain command a
browser sends cross-site without a preflight, the token's cookie from a page on
another port, wrong tokens, bodies and messages too big or too deep.
"""

from __future__ import annotations

import http.client
import json
import logging
from typing import Any
from urllib.parse import urlsplit

import pytest
import websockets.sync.client
from websockets.exceptions import ConnectionClosed, InvalidStatus

from cyborg.names import TEXT_FROM_SPEECH
from cyborg.tools.dashboard.guard import MAX_JSON_DEPTH, Addresses, RefusalLog, loads_limited
from cyborg.tools.dashboard.limits import Limits
from tests.tools.conftest import wait_for

EMOTION_TOPIC = "/cyborg_controller/set_emotional_state"


def request(
    system: Any,
    method: str,
    path: str,
    *,
    headers: dict[str, str] | None = None,
    body: bytes | None = None,
) -> tuple[int, bytes]:
    parts = urlsplit(system.url)
    conn = http.client.HTTPConnection(parts.hostname, parts.port, timeout=10)
    try:
        conn.putrequest(method, path, skip_host="Host" in (headers or {}))
        for name, value in (headers or {}).items():
            conn.putheader(name, value)
        if body is not None:
            conn.putheader("Content-Length", str(len(body)))
        conn.endheaders(body)
        response = conn.getresponse()
        return response.status, response.read()
    finally:
        conn.close()


def own_origin(system: Any) -> str:
    parts = urlsplit(system.url)
    return f"http://{parts.hostname}:{parts.port}"


def speech(text: str) -> bytes:
    return json.dumps({"cmd": "speech", "text": text}).encode()


def ws_connect(system: Any, suffix: str = "", **kwargs: Any) -> Any:
    return websockets.sync.client.connect(system.bare_ws_url + suffix, **kwargs)


def test_a_cross_origin_or_text_plain_command_is_refused_and_nothing_published(
    live_system: Any,
) -> None:
    system = live_system(speed=1.0, modules=["emotion"])
    port = urlsplit(system.url).port
    json_type = {"Content-Type": "application/json"}
    for origin in ("http://evil.example", f"http://127.0.0.1:{port + 1}", "null"):
        status, _ = request(
            system,
            "POST",
            "/api/command",
            headers={**json_type, "Origin": origin},
            body=speech("go to the cafeteria"),
        )
        assert status == 403, origin
    # the curl of the issue: a text/plain body a browser sends cross-site without a preflight
    status, body = request(
        system,
        "POST",
        "/api/command",
        headers={"Content-Type": "text/plain"},
        body=speech("go to the cafeteria"),
    )
    assert status == 415 and b"application/json" in body
    assert system.published(TEXT_FROM_SPEECH) == []
    # the page's own origin, as JSON, still works
    status, body = request(
        system,
        "POST",
        "/api/command",
        headers={**json_type, "Origin": own_origin(system)},
        body=json.dumps({"cmd": "emotion", "name": "bored"}).encode(),
    )
    assert status == 200 and json.loads(body)["ok"] is True
    wait_for(lambda: [m.data for m in system.published(EMOTION_TOPIC)] == ["bored"])


@pytest.mark.parametrize("path", ["/", "/api/snapshot", "/api/session", "/static/app.js"])
def test_a_foreign_host_is_refused(live_system: Any, path: str) -> None:
    """DNS rebinding: the attacker's name resolves to 127.0.0.1, the Host stays theirs."""
    system = live_system(speed=1.0, modules=["emotion"])
    port = urlsplit(system.url).port
    for host in (f"attacker.example:{port}", "attacker.example", f"127.0.0.1:{port + 1}"):
        status, body = request(system, "GET", path, headers={"Host": host})
        assert status == 403, host
        assert b"cyborg-secret" not in body and b'"secret"' not in body
    for host in (f"127.0.0.1:{port}", f"localhost:{port}"):
        assert request(system, "GET", path, headers={"Host": host})[0] == 200, host


def test_a_websocket_from_another_origin_or_host_is_refused(live_system: Any) -> None:
    system = live_system(speed=1.0, modules=["emotion"])
    port = urlsplit(system.url).port
    secret = system.server.secret
    for origin in ("http://evil.example", f"http://127.0.0.1:{port + 1}"):
        with pytest.raises(InvalidStatus) as refused:
            ws_connect(system, f"?token={secret}", origin=origin)  # type: ignore[arg-type]
        assert refused.value.response.status_code == 403
    upgrade = {
        "Upgrade": "websocket",
        "Connection": "Upgrade",
        "Sec-WebSocket-Key": "dGhlIHNhbXBsZSBub25jZQ==",
        "Sec-WebSocket-Version": "13",
    }
    status, _ = request(
        system,
        "GET",
        f"/ws?token={secret}",
        headers={**upgrade, "Host": f"attacker.example:{port}"},
    )
    assert status == 403
    assert request(system, "GET", f"/ws?token={secret}", headers=upgrade)[0] == 101
    # the page's origin without the page's secret (another site cannot read it) is closed
    with ws_connect(system, origin=own_origin(system)) as ws:  # type: ignore[arg-type]
        ws.send(json.dumps({"cmd": "emotions", "on": False}))
        with pytest.raises(ConnectionClosed) as closed:
            ws.recv(timeout=10)
        assert closed.value.rcvd is not None and closed.value.rcvd.code == 4401
    with ws_connect(system, origin=own_origin(system)) as ws:  # type: ignore[arg-type]
        ws.send(json.dumps({"cmd": "auth", "token": secret}))  # what the page sends
        assert json.loads(ws.recv(timeout=10))["type"] == "snapshot"
    assert system.published("/cyborg_controller/emotional_controller") == []


def test_the_page_carries_a_per_run_secret(live_system: Any) -> None:
    one = live_system(speed=1.0, modules=["emotion"])
    two = live_system(speed=1.0, modules=["emotion"])
    page = request(one, "GET", "/")[1].decode()
    assert f'<meta name="cyborg-secret" content="{one.server.secret}">' in page
    assert len(one.server.secret) >= 20 and one.server.secret != two.server.secret
    with pytest.raises(InvalidStatus) as refused:
        ws_connect(one, f"?token={two.server.secret}")
    assert refused.value.response.status_code == 403


def test_with_a_token_the_cookie_alone_does_not_open_the_websocket(live_system: Any) -> None:
    """Cookies ignore ports: a page on another port of this host sends the cookie too."""
    system = live_system(speed=1.0, modules=["emotion"], token="tok-123")
    port = urlsplit(system.url).port
    cookie = {"Cookie": "cyborg_dashboard_token=tok-123"}
    with pytest.raises(InvalidStatus) as refused:
        ws_connect(
            system,
            additional_headers=cookie,
            origin=f"http://127.0.0.1:{port + 1}",  # type: ignore[arg-type]
        )
    assert refused.value.response.status_code == 403
    with ws_connect(system, additional_headers=cookie) as ws:  # same origin, cookie only
        ws.send(json.dumps({"cmd": "emotions", "on": False}))
        with pytest.raises(ConnectionClosed) as closed:
            ws.recv(timeout=10)
        assert closed.value.rcvd is not None and closed.value.rcvd.code == 4401
    status, _ = request(
        system,
        "POST",
        "/api/command",
        headers={
            **cookie,
            "Content-Type": "application/json",
            "Origin": f"http://127.0.0.1:{port + 1}",
        },
        body=json.dumps({"cmd": "emotions", "on": False}).encode(),
    )
    assert status == 403
    assert system.published("/cyborg_controller/emotional_controller") == []


def test_a_wrong_token_is_refused_everywhere(live_system: Any) -> None:
    system = live_system(speed=1.0, modules=["emotion"], token="tok-123")
    for path in ("/", "/static/app.js", "/static/style.css", "/api/snapshot", "/graph.svg"):
        for query in ("", "?token=wrong"):
            assert request(system, "GET", path + query)[0] == 401, path + query
        assert request(system, "GET", path, headers={"Authorization": "Bearer wrong"})[0] == 401
    assert request(system, "GET", "/static/app.js?token=tok-123")[0] == 200
    assert (
        request(
            system, "GET", "/static/app.js", headers={"Cookie": "cyborg_dashboard_token=tok-123"}
        )[0]
        == 200
    )
    for extra in ({}, {"Authorization": "Bearer wrong"}, {"Cookie": "cyborg_dashboard_token=x"}):
        status, _ = request(
            system,
            "POST",
            "/api/command",
            headers={"Content-Type": "application/json", **extra},
            body=json.dumps({"cmd": "emotion", "name": "bored"}).encode(),
        )
        assert status == 401, extra
    for suffix, headers in (("?token=wrong", {}), ("", {"Authorization": "Bearer wrong"})):
        with pytest.raises(InvalidStatus) as refused:
            ws_connect(system, suffix, additional_headers=headers)
        assert refused.value.response.status_code == 403
    with ws_connect(system) as ws:
        ws.send(json.dumps({"cmd": "auth", "token": "wrong"}))
        with pytest.raises(ConnectionClosed) as closed:
            ws.recv(timeout=10)
        assert closed.value.rcvd is not None and closed.value.rcvd.code == 4401
    assert system.published(EMOTION_TOPIC) == []
    status, _ = request(
        system,
        "POST",
        "/api/command",
        headers={"Content-Type": "application/json", "Authorization": "Bearer tok-123"},
        body=json.dumps({"cmd": "emotion", "name": "bored"}).encode(),
    )
    assert status == 200


def test_big_and_deep_bodies_are_refused_cleanly(live_system: Any) -> None:
    system = live_system(speed=1.0, modules=["emotion"])
    json_type = {"Content-Type": "application/json"}
    status, body = request(system, "POST", "/api/command", headers=json_type, body=b" " * 200_000)
    assert status == 413 and b"at most" in body
    deep = b"[" * 100_000 + b"]" * 100_000
    status, body = request(system, "POST", "/api/command", headers=json_type, body=b"[" * 60_000)
    assert (
        status == 400
        and json.loads(body)["error"] == f"JSON nested deeper than {MAX_JSON_DEPTH} levels"
    )
    with ws_connect(system, f"?token={system.server.secret}") as ws:
        assert json.loads(ws.recv(timeout=10))["type"] == "snapshot"
        ws.send(deep[:60_000].decode())
        while (reply := json.loads(ws.recv(timeout=10)))["type"] != "reply":
            pass
        assert reply["ok"] is False and "nested deeper" in reply["error"]
        ws.send(json.dumps({"cmd": "emotion", "name": "bored", "id": 3}))  # still open
        while (reply := json.loads(ws.recv(timeout=10)))["type"] != "reply":
            pass
        assert reply["ok"] is True
        ws.send("x" * 200_000)  # over the message limit: closed with 1009, not dropped
        with pytest.raises(ConnectionClosed) as closed:
            while True:
                ws.recv(timeout=10)
        assert closed.value.rcvd is not None and closed.value.rcvd.code == 1009
    with ws_connect(system, f"?token={system.server.secret}") as ws:
        ws.recv(timeout=10)
        ws.send(b"\x00\x01binary")
        with pytest.raises(ConnectionClosed) as closed:
            while True:
                ws.recv(timeout=10)
        assert closed.value.rcvd is not None and closed.value.rcvd.code == 1003


def test_refusals_are_counted_and_the_log_rate_limited(
    live_system: Any, caplog: pytest.LogCaptureFixture
) -> None:
    system = live_system(speed=1.0, modules=["emotion"])
    caplog.set_level(logging.WARNING)
    with ws_connect(system, f"?token={system.server.secret}") as ws:
        ws.recv(timeout=10)
        for i in range(300):
            ws.send(json.dumps({"cmd": "emotion", "name": "furious", "id": i}))
        wait_for(lambda: system.server.app.state.refusals.counts["an operator command"] == 300)
    lines = [r for r in caplog.records if "refused" in r.getMessage()]
    assert 1 <= len(lines) <= 3, [r.getMessage() for r in lines]


def test_the_token_is_never_logged(live_system: Any, caplog: pytest.LogCaptureFixture) -> None:
    caplog.set_level(logging.DEBUG)
    system = live_system(speed=1.0, modules=["emotion"], token="tok-never-logged")
    assert "tok-never-logged" in system.url  # printed for the operator, not logged
    assert any("dashboard on" in r.getMessage() for r in caplog.records)
    assert not any("tok-never-logged" in r.getMessage() for r in caplog.records)


def test_json_depth_and_address_rules() -> None:
    assert loads_limited('{"a": "[[[[[[[[[[[[[[[[[[[[[[[["}') == {"a": "[" * 24}
    with pytest.raises(ValueError, match="deeper"):
        loads_limited("[" * 17 + "]" * 17)
    with pytest.raises(ValueError, match="must be JSON"):
        loads_limited("{")
    local = Addresses("127.0.0.1", ["robot.lan", "proxy.lan:80"])
    scope = lambda host, origin=None: {  # noqa: E731
        "server": ("127.0.0.1", 8765),
        "headers": [(b"host", host.encode())] + ([(b"origin", origin.encode())] if origin else []),
    }
    assert local.problem(scope("127.0.0.1:8765")) is None
    assert local.problem(scope("[::1]:8765")) is None
    assert local.problem(scope("robot.lan:8765", "http://robot.lan:8765")) is None
    assert local.problem(scope("proxy.lan", "http://proxy.lan")) is None
    assert local.problem(scope("robot.lan:9999")) is not None
    assert local.problem(scope("127.0.0.1:8765", "http://robot.lan:9999")) is not None
    wild = Addresses("0.0.0.0")
    assert wild.problem(scope("192.168.1.4:8765", "http://192.168.1.4:8765")) is None
    assert wild.problem(scope("evil.example:8765")) is not None
    with pytest.raises(ValueError, match="allow-origin"):
        Addresses("127.0.0.1", ["http://a b"])
    log = RefusalLog(interval=3600, logger=logging.getLogger("test.refusals"))
    for _ in range(5):
        log.refuse("x")
    assert log.total == 5


def test_a_connection_that_sends_no_request_in_time_is_closed(live_system: Any) -> None:
    import socket

    system = live_system(speed=1.0, modules=["emotion"], limits=Limits(header_timeout=0.5))
    parts = urlsplit(system.url)
    silent = socket.create_connection((parts.hostname, parts.port), timeout=10)
    half = socket.create_connection((parts.hostname, parts.port), timeout=10)
    half.sendall(b"GET / HTTP/1.1\r\nHost: 127")
    try:
        for sock in (silent, half):
            assert sock.recv(100) == b""  # closed by the server, not held forever
    finally:
        silent.close()
        half.close()
    assert system.server.app.state.refusals.counts["a connection that sent no request in time"] >= 2
    assert request(system, "GET", "/api/snapshot")[0] == 200
