"""Against a running `cyborg demo --dashboard`: idle connections, a huge body and foreign
pages do not get the robot (issue 17). Loopback only.

The demo runs with a limit of 1,000 descriptors, so 1,000 connections held open
would use them all up (the issue's finding) unless it sheds idle ones; the test
raises its own limit to hold them.
"""

from __future__ import annotations

import json
import resource
import select
import socket
import time
import urllib.request
from typing import Any

import pytest
import websockets.sync.client
from websockets.exceptions import ConnectionClosed, InvalidStatus

from tests.tools.demo_process import rss_kib

FRAMINGS = ("Content-Length: 400000000\r\n", "Transfer-Encoding: chunked\r\n")


def test_a_thousand_idle_connections_do_not_shut_out_a_request(demo: dict[str, Any]) -> None:
    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    if hard < 2200:
        pytest.skip(f"the hard descriptor limit ({hard}) is too low for 1,000 connections")
    resource.setrlimit(resource.RLIMIT_NOFILE, (max(soft, min(hard, 4096)), hard))
    idle: list[socket.socket] = []
    try:
        for i in range(1000):
            sock = socket.create_connection((demo["host"], demo["port"]), timeout=5)
            if i % 10 == 0:  # some send half a request and stop
                sock.sendall(b"GET / HTTP/1.1\r\nHost: 127.0.")
            idle.append(sock)
        # let the server take them all in: it keeps at most its cap open and closes the
        # oldest waiting ones (today's server closes none: the wait then just ends)
        poller = select.poll()
        for sock in idle:
            poller.register(sock, select.POLLIN)
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and len(poller.poll(200)) < 700:
            pass
        # shut out, the request would wait for the idle ones' 10 s header deadline (or be
        # refused); answered well before it, it was not (a bound on behaviour, not speed:
        # on a loaded machine this took 2.6 s)
        started = time.monotonic()
        with urllib.request.urlopen(demo["url"].rstrip("/") + "/api/snapshot", timeout=5) as r:
            assert r.status == 200 and json.loads(r.read())["state"]
        answered = time.monotonic() - started
        assert answered < 5.0, answered
    finally:
        for sock in idle:
            sock.close()
        resource.setrlimit(resource.RLIMIT_NOFILE, (soft, hard))
    log = demo["stderr"].read_text(errors="replace").splitlines()
    assert len(log) < 20, log[:5]  # refusals are rate-limited, no flood


def test_a_400_mb_body_is_refused_with_413_and_not_read(demo: dict[str, Any]) -> None:
    pid = demo["proc"].pid
    with urllib.request.urlopen(demo["url"].rstrip("/") + "/api/snapshot", timeout=10):
        pass
    before = rss_kib(pid)
    head = (
        f"POST /api/command HTTP/1.1\r\nHost: {demo['host']}:{demo['port']}\r\n"
        "Content-Type: application/json\r\n"
    )
    for framing in FRAMINGS:
        sock = socket.create_connection((demo["host"], demo["port"]), timeout=30)
        sock.sendall((head + framing + "\r\n").encode())
        chunk = b"[" * (1 << 20)
        if "chunked" in framing:
            chunk = b"%x\r\n" % len(chunk) + chunk + b"\r\n"
        sent = 0
        try:
            while sent < 400_000_000 and not select.select([sock], [], [], 0)[0]:
                sock.sendall(chunk)
                sent += len(chunk)
        except (BrokenPipeError, ConnectionResetError):
            pass
        answer = sock.recv(4096)
        sock.close()
        assert answer.startswith(b"HTTP/1.1 413"), (framing, answer[:80], sent)
        assert sent < 50_000_000, sent  # refused early, not after reading it all
    grown = rss_kib(pid) - before
    assert grown < 20 * 1024, f"RSS grew by {grown} KiB"


def test_foreign_pages_cannot_command_the_running_demo(demo: dict[str, Any]) -> None:
    base = demo["url"].rstrip("/")
    body = json.dumps({"cmd": "speech", "text": "go to the cafeteria"}).encode()
    probes = [
        ({"Content-Type": "text/plain", "Origin": "http://evil.example"}, 403),
        ({"Content-Type": "application/json", "Origin": "http://evil.example"}, 403),
        (
            {"Content-Type": "application/json", "Origin": f"http://127.0.0.1:{demo['port'] + 1}"},
            403,
        ),
        ({"Content-Type": "text/plain"}, 415),
    ]
    for headers, status in probes:
        request = urllib.request.Request(base + "/api/command", body, headers, method="POST")
        with pytest.raises(urllib.error.HTTPError) as err:
            urllib.request.urlopen(request, timeout=10)
        assert err.value.code == status, headers
    sock = socket.create_connection((demo["host"], demo["port"]), timeout=10)
    sock.sendall(f"GET / HTTP/1.1\r\nHost: attacker.example:{demo['port']}\r\n\r\n".encode())
    assert sock.recv(4096).startswith(b"HTTP/1.1 403")
    sock.close()
    ws_url = f"ws://{demo['host']}:{demo['port']}/ws"
    with pytest.raises(InvalidStatus) as refused:
        websockets.sync.client.connect(ws_url, origin="http://evil.example")  # type: ignore[arg-type]
    assert refused.value.response.status_code == 403
    with websockets.sync.client.connect(ws_url) as ws:  # no secret: closed before any data
        ws.send(json.dumps({"cmd": "emotions", "on": False}))
        with pytest.raises(ConnectionClosed) as closed:
            ws.recv(timeout=10)
        assert closed.value.rcvd is not None and closed.value.rcvd.code == 4401
    with urllib.request.urlopen(base + "/api/snapshot", timeout=10) as r:
        snapshot = json.loads(r.read())
    assert snapshot["emotions_enabled"] is True
    assert not any("cafeteria" in str(u.get("text")) for u in snapshot.get("utterances", []))
