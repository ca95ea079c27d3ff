"""Against a running `cyborg demo --dashboard`: websockets that never authenticate can
neither flood the server nor use up its descriptors (issue 34). Loopback only; every
loop is bounded in count and in time.
"""

from __future__ import annotations

import json
import os
import resource
import select
import socket
import struct
import time
import urllib.request
from typing import Any

import pytest

from tests.tools.demo_process import rss_kib

UPGRADE = (
    "GET /ws HTTP/1.1\r\nHost: {host}:{port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
    "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n"
)


def ping_frame(payload: bytes = b"p" * 125) -> bytes:
    """A masked client ping (a client must mask; the zero mask keeps the payload as is)."""
    return struct.pack("!BB", 0x89, 0x80 | len(payload)) + b"\0\0\0\0" + payload


def upgraded(demo: dict[str, Any]) -> socket.socket:
    """A websocket past its handshake that has sent no secret."""
    sock = socket.create_connection((demo["host"], demo["port"]), timeout=5)
    sock.sendall(UPGRADE.format(host=demo["host"], port=demo["port"]).encode())
    answer = b""
    while b"\r\n\r\n" not in answer:
        chunk = sock.recv(4096)
        assert chunk, answer
        answer += chunk
    assert answer.startswith(b"HTTP/1.1 101"), answer[:80]
    return sock


def snapshot(demo: dict[str, Any], timeout: float = 5.0) -> dict[str, Any]:
    with urllib.request.urlopen(demo["url"].rstrip("/") + "/api/snapshot", timeout=timeout) as r:
        data: dict[str, Any] = json.loads(r.read())
    return data


def test_pings_without_a_secret_get_no_pongs_and_do_not_stop_the_clock(
    demo: dict[str, Any],
) -> None:
    pid = demo["proc"].pid
    first = snapshot(demo)
    before = rss_kib(pid)
    batch = ping_frame() * 8000  # ~1 MiB of pings
    sent = 0
    pongs = 0
    started = time.monotonic()
    attempts = 0
    while time.monotonic() - started < 4.0:
        if attempts:  # cut: come back, as the client did, a few times a second
            time.sleep(0.2)
        attempts += 1
        sock = upgraded(demo)
        sock.setblocking(False)
        try:
            while time.monotonic() - started < 4.0:
                if select.select([], [sock], [], 0.2)[1]:
                    sent += sock.send(batch)
        except (BrokenPipeError, ConnectionResetError):
            pass
        finally:
            sock.setblocking(True)
            sock.settimeout(0.2)
            try:
                pongs += sock.recv(1 << 16).count(b"\x8a\x7d")
            except OSError:
                pass
            sock.close()
    spent = time.monotonic() - started
    grown = rss_kib(pid) - before
    later = snapshot(demo)
    moved = later["now"] - first["now"]
    assert grown < 16 * 1024, f"RSS grew by {grown} KiB after {sent} bytes of pings"
    assert pongs == 0, f"{pongs} pongs answered to a websocket without its secret"
    assert moved > spent * 0.5, f"the simulated clock moved {moved:.2f} s in {spent:.2f} s"


def test_websockets_without_a_secret_cannot_use_up_the_descriptors(
    demo: dict[str, Any],
) -> None:
    """The demo runs with 1,000 descriptors: held, they would shut out the operator."""
    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    if hard < 2500:
        pytest.skip(f"the hard descriptor limit ({hard}) is too low for 1,200 connections")
    resource.setrlimit(resource.RLIMIT_NOFILE, (max(soft, min(hard, 4096)), hard))
    held: list[socket.socket] = []
    started = time.monotonic()
    try:
        request = UPGRADE.format(host=demo["host"], port=demo["port"]).encode()
        for _ in range(1200):  # sent without waiting for the 101s: as fast as a client can
            if time.monotonic() - started > 20:
                break
            try:
                sock = socket.create_connection((demo["host"], demo["port"]), timeout=2)
                sock.sendall(request)
            except OSError:
                continue
            held.append(sock)
        time.sleep(1.0)  # let the server take in what it will
        in_use = len(os.listdir(f"/proc/{demo['proc'].pid}/fd"))
        answered = time.monotonic()
        assert snapshot(demo, timeout=5)["state"]
        assert time.monotonic() - answered < 5.0
        # at most 256 HTTP connections, 64 websockets without the secret, 32 with, and the
        # system's own files: far from the 1,000 the demo may open
        assert in_use < 600, f"{in_use} descriptors open with {len(held)} sockets held"
    finally:
        for sock in held:
            sock.close()
        resource.setrlimit(resource.RLIMIT_NOFILE, (soft, hard))
    log = demo["stderr"].read_text(errors="replace").splitlines()
    assert len(log) < 20, log[:5]  # refusals are rate-limited, no traceback flood
    assert not any("Traceback" in line for line in log), log[:20]
