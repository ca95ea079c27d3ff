"""The dashboard's second hardening round (issue 34) on a live embedded system, over
real loopback sockets: total deadlines, websockets without the secret, frame
protection, the graph download, token guesses and token strength.

Deadlines are shortened through `Limits` to keep wall time small; the real
default values are checked on their own below.
"""

from __future__ import annotations

import contextlib
import http.client
import json
import logging
import socket
import time
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

import pytest
import websockets.sync.client
from websockets.exceptions import ConnectionClosed

from cyborg.names import GO_TO
from cyborg.tools import graph_view
from cyborg.tools.dashboard import server as server_module
from cyborg.tools.dashboard.graph_cache import GRAPH_INTERVAL
from cyborg.tools.dashboard.limits import Limits
from cyborg.tools.dashboard.throttle import BURST, MAX_WAIT, RATE, GuessThrottle, peer_key
from cyborg.tools.token_source import TOKEN_ENV, console_hint, given_token
from tests.tools.test_dashboard_guard import request

SHORT = Limits(header_timeout=1.0, body_timeout=1.0, auth_timeout=1.0)


def connect(system: Any) -> socket.socket:
    parts = urlsplit(system.url)
    return socket.create_connection((parts.hostname, parts.port), timeout=10)


def trickle(sock: socket.socket, data: bytes, every: float, limit: float) -> float:
    """Send `data` a byte every `every` s until the server closes (or `limit` s): how long
    the server held the socket."""
    started = time.monotonic()
    for byte in data:
        if time.monotonic() - started > limit:
            break
        try:
            sock.sendall(bytes([byte]))
        except OSError:
            break
        sock.settimeout(every)
        try:
            if sock.recv(100) == b"":
                break
        except TimeoutError:
            pass
        except OSError:
            break
    return time.monotonic() - started


def test_the_default_limits_are_the_documented_ones() -> None:
    limits = Limits()
    assert (limits.header_timeout, limits.body_timeout, limits.auth_timeout) == (10.0, 10.0, 5.0)
    assert (limits.max_connections, limits.max_pending, limits.max_pending_per_peer) == (256, 64, 8)
    assert (BURST, RATE, MAX_WAIT, GRAPH_INTERVAL) == (10, 2.0, 5.0, 1.0)
    assert server_module.MIN_TOKEN_LENGTH == 16


def test_a_header_sent_a_byte_at_a_time_is_cut_at_its_total_deadline(live_system: Any) -> None:
    system = live_system(speed=1.0, modules=["emotion"], limits=SHORT)
    sock = connect(system)
    head = b"GET /api/snapshot HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: " + b"a" * 200
    try:
        held = trickle(sock, head, every=0.3, limit=6.0)
    finally:
        sock.close()
    assert held < 2.5, f"held {held:.1f} s: the deadline reset on every byte"
    counts = system.server.app.state.refusals.counts
    assert counts["a connection that sent no request in time"] >= 1, counts


class Kept(logging.Handler):
    """Every record of the loggers it is put on (uvicorn's do not reach the root)."""

    def __init__(self) -> None:
        super().__init__(logging.DEBUG)
        self.records: list[logging.LogRecord] = []

    def emit(self, record: logging.LogRecord) -> None:
        self.records.append(record)


def test_a_body_sent_a_byte_at_a_time_is_cut_and_logs_no_traceback(live_system: Any) -> None:
    system = live_system(speed=1.0, modules=["emotion"], limits=SHORT)
    port = urlsplit(system.url).port
    kept = Kept()
    loggers = [logging.getLogger(n) for n in ("uvicorn.error", "asyncio", "cyborg")]
    for logger in loggers:
        logger.addHandler(kept)
    try:
        sock = connect(system)
        body = json.dumps({"cmd": "speech", "text": "x" * 200}).encode()
        sock.sendall(
            f"POST /api/command HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n"
            f"Content-Type: application/json\r\nContent-Length: {len(body)}\r\n\r\n".encode()
        )
        try:
            held = trickle(sock, body, every=0.3, limit=6.0)
        finally:
            sock.close()
        assert held < 2.5, f"held {held:.1f} s: the deadline reset on every byte"
        refusals = system.server.app.state.refusals.counts
        assert refusals["a request whose body did not arrive in time"]
        time.sleep(0.3)  # the app's end of the cut request
        assert request(system, "GET", "/api/snapshot")[0] == 200
    finally:
        for logger in loggers:
            logger.removeHandler(kept)
    tracebacks = [r.getMessage() for r in kept.records if r.exc_info]
    assert not tracebacks, tracebacks


def test_a_websocket_without_the_secret_is_closed_in_real_time_even_with_the_clock_paused(
    live_system: Any,
) -> None:
    system = live_system(speed=1.0, modules=["emotion"], limits=SHORT)
    with websockets.sync.client.connect(system.ws_url) as operator:
        operator.send(json.dumps({"cmd": "clock", "action": "pause"}))
        deadline = time.monotonic() + 5
        while time.monotonic() < deadline:
            reply = json.loads(operator.recv(timeout=5))
            if reply.get("type") == "reply":
                assert reply["ok"], reply
                break
        with websockets.sync.client.connect(system.bare_ws_url) as bare:
            started = time.monotonic()
            with pytest.raises(ConnectionClosed) as closed:
                bare.recv(timeout=6)
            waited = time.monotonic() - started
        operator.send(json.dumps({"cmd": "clock", "action": "resume"}))
        assert closed.value.rcvd is not None and closed.value.rcvd.code == 4401
        assert waited < 2.5, waited


@pytest.mark.parametrize(
    ("limits", "reason"),
    [
        (
            Limits(auth_timeout=30.0, max_pending_per_peer=3, max_pending=100),
            "a websocket without the secret over the per-peer limit",
        ),
        (
            Limits(auth_timeout=30.0, max_pending_per_peer=100, max_pending=3),
            "a websocket without the secret over the limit",
        ),
    ],
)
def test_websockets_without_the_secret_are_capped_and_the_operator_gets_in(
    live_system: Any, limits: Limits, reason: str
) -> None:
    system = live_system(speed=1.0, modules=["emotion"], limits=limits)
    with contextlib.ExitStack() as stack:
        bare = [
            stack.enter_context(websockets.sync.client.connect(system.bare_ws_url))
            for _ in range(6)
        ]
        cut = 0
        for ws in bare[:3]:  # the oldest were evicted for the newer ones
            with pytest.raises(ConnectionClosed):
                ws.recv(timeout=5)
            cut += 1
        assert len(system.server.limits.pending) <= 3
        with websockets.sync.client.connect(system.bare_ws_url) as ws:
            ws.send(json.dumps({"cmd": "auth", "token": system.server.secret}))
            assert json.loads(ws.recv(timeout=5))["type"]  # the operator's data flows
    assert cut == 3
    counts = system.server.app.state.refusals.counts
    assert counts[reason] >= 3, counts


def test_every_answer_forbids_framing_and_carries_the_csp(live_system: Any) -> None:
    system = live_system(speed=1.0, modules=["emotion"], token="tok-0123456789abcdef")
    parts = urlsplit(system.url)
    probes = [
        ("/?token=tok-0123456789abcdef", {}, 200),
        ("/static/app.js?token=tok-0123456789abcdef", {}, 200),
        ("/api/snapshot", {}, 401),
        ("/", {"Host": f"evil.example:{parts.port}"}, 403),
    ]
    for path, headers, status in probes:
        conn = http.client.HTTPConnection(parts.hostname, parts.port, timeout=10)
        try:
            conn.putrequest("GET", path, skip_host="Host" in headers)
            for name, value in headers.items():
                conn.putheader(name, value)
            conn.endheaders()
            response = conn.getresponse()
            response.read()
        finally:
            conn.close()
        assert response.status == status, path
        assert response.getheader("X-Frame-Options") == "DENY", path
        csp = response.getheader("Content-Security-Policy") or ""
        assert "frame-ancestors 'none'" in csp and "script-src 'self'" in csp, (path, csp)


def test_the_graph_download_is_not_rendered_once_per_request(
    live_system: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    system = live_system(speed=1.0, modules=["emotion"])
    runs: list[float] = []
    real = graph_view.render_svg

    def counted(dot: str) -> str:
        runs.append(time.monotonic())
        return real(dot)

    monkeypatch.setattr(graph_view, "render_svg", counted)
    started = time.monotonic()
    for _ in range(30):
        status, body = request(system, "GET", "/graph.svg")
        assert status == 200 and b"<svg" in body[:1000]
    spent = time.monotonic() - started
    assert len(runs) <= 1 + spent / GRAPH_INTERVAL, f"{len(runs)} graphviz runs in {spent:.1f} s"


def test_wrong_token_guesses_are_throttled_and_the_right_one_still_gets_in(
    live_system: Any,
) -> None:
    token = "tok-0123456789abcdef"
    system = live_system(speed=1.0, modules=["emotion"], token=token)
    started = time.monotonic()
    statuses = []
    for i in range(BURST + 6):  # the burst, then six that wait their turn
        wrong = {"Authorization": f"Bearer guess-{i}"}
        statuses.append(request(system, "GET", "/api/snapshot", headers=wrong)[0])
    spent = time.monotonic() - started
    assert set(statuses) == {401}, statuses
    assert spent >= 6 / RATE * 0.8, f"{len(statuses)} guesses in {spent:.2f} s"
    status, _ = request(system, "GET", f"/api/snapshot?token={token}")
    assert status == 200
    counts = system.server.app.state.refusals.counts
    assert counts["a request without the right token"] >= BURST + 6


def test_a_peer_that_would_wait_too_long_is_refused_without_a_check() -> None:
    throttle = GuessThrottle(burst=2, rate=1.0, max_wait=1.5)
    for _ in range(2):
        assert throttle.reserve("p") == 0.0
        throttle.settled("p", right=False, waited=False)
    assert throttle.reserve("p") == pytest.approx(1.0, abs=0.05)  # waits its turn
    assert throttle.reserve("p") is None  # a second in the queue would wait 2 s
    assert throttle.reserve("other") == 0.0  # another peer is not held up


def test_peers_are_counted_by_address_with_loopback_as_one() -> None:
    assert peer_key(("127.0.0.1", 1)) == peer_key(("127.9.9.9", 2)) == peer_key(("::1", 3))
    assert peer_key(("2001:db8::1", 1)) == peer_key(("2001:db8::2", 1))
    assert peer_key(("192.0.2.1", 1)) != peer_key(("192.0.2.2", 1))


def test_a_weak_or_missing_token_off_loopback_is_replaced_and_said() -> None:
    token, notice = server_module.choose_token_saying("0.0.0.0", "a")
    assert token is not None and token != "a" and len(token) >= 16
    assert notice is not None and "too weak" in notice
    token, notice = server_module.choose_token_saying("0.0.0.0", None)
    assert token is not None and len(token) >= 16 and notice is None
    strong = "k" * server_module.MIN_TOKEN_LENGTH
    assert server_module.choose_token_saying("0.0.0.0", strong) == (strong, None)
    assert server_module.choose_token_saying("127.0.0.1", "a") == ("a", None)


def test_the_token_comes_from_the_environment_and_the_hint_keeps_it_out_of_ps(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setenv(TOKEN_ENV, "from-env")
    assert given_token(None) == "from-env"
    assert capsys.readouterr().err == ""
    assert given_token("on-the-line") == "on-the-line"
    assert "visible" in capsys.readouterr().err
    monkeypatch.setenv(TOKEN_ENV, " ")
    assert given_token(None) is None
    hint = console_hint("ws://10.0.0.2:8765/ws", "s3cret")
    assert hint == f"{TOKEN_ENV}=s3cret cyborg console --url ws://10.0.0.2:8765/ws"
    assert "--token" not in hint


def test_the_servers_own_error_lines_are_rate_limited_without_repeated_tracebacks() -> None:
    from cyborg.tools.dashboard.quiet_log import RateFilter

    records: list[logging.LogRecord] = []

    class Keep(logging.Handler):
        def emit(self, record: logging.LogRecord) -> None:
            records.append(record)

    logger = logging.getLogger("test.quiet_log")
    logger.propagate = False
    logger.addHandler(Keep())
    rate = RateFilter(interval=0.2)
    logger.addFilter(rate)
    try:
        for _ in range(500):  # a flood of one kind, each with a traceback
            try:
                raise OSError(24, "Too many open files")
            except OSError:
                logger.exception("socket.accept() out of system resource")
        time.sleep(0.25)
        logger.error("socket.accept() out of system resource")
    finally:
        logger.removeFilter(rate)
    assert len(records) == 2, len(records)
    assert records[0].exc_info is not None  # the first in full
    assert records[1].exc_info is None and "499 more" in records[1].getMessage()


def test_graph_views_asked_for_at_once_run_graphviz_one_at_a_time(
    live_system: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    import itertools
    import threading

    hierarchy = Path(__file__).resolve().parents[1] / "data" / "valid" / "hierarchy.yaml"
    system = live_system(speed=1.0, modules=["emotion"], behaviour_path=hierarchy)
    names = sorted(graph_view.collapsible(system.server.bridge.behaviour))
    subsets = (itertools.combinations(names, k) for k in range(1, len(names) + 1))
    sets = [",".join(c) for c in itertools.chain.from_iterable(subsets)][:8]
    assert len(sets) >= 3, names
    running, most = [0], [0]
    guard = threading.Lock()
    real = graph_view.render_svg

    def counted(dot: str) -> str:
        with guard:
            running[0] += 1
            most[0] = max(most[0], running[0])
        try:
            time.sleep(0.05)  # widen the window in which two runs would overlap
            return real(dot)
        finally:
            with guard:
                running[0] -= 1

    monkeypatch.setattr(graph_view, "render_svg", counted)
    statuses: list[int] = []

    def ask(collapse: str) -> None:
        statuses.append(request(system, "GET", f"/graph/view.svg?collapse={collapse}")[0])

    threads = [threading.Thread(target=ask, args=(c,)) for c in sets]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(30)
    assert statuses == [200] * len(sets), statuses
    assert most[0] == 1, f"{most[0]} graphviz runs at once"


def test_a_server_off_loopback_with_a_weak_token_uses_a_new_one_and_warns(
    caplog: pytest.LogCaptureFixture,
) -> None:
    """Built, never started: no socket is bound off loopback."""
    import asyncio

    class Quiet:  # the one piece under test is the server's token choice
        def add_listener(self, listener: Any) -> None:
            pass

        def close(self) -> None:
            pass

        def download_svg(self) -> str:
            return "<svg/>"

    loop = asyncio.new_event_loop()
    try:
        with caplog.at_level(logging.WARNING):
            server = server_module.DashboardServer(Quiet(), loop, "0.0.0.0", 0, "a")  # type: ignore[arg-type]
    finally:
        loop.close()
    assert server.token is not None and server.token != "a" and len(server.token) >= 16
    assert server.secret == server.token and f"token={server.token}" in server.url
    assert any("too weak" in r.getMessage() for r in caplog.records)
    assert server.token not in caplog.text  # never logged


def test_cyborg_dashboard_takes_the_token_from_the_environment_and_keeps_it_out_of_ps(
    tmp_path: Path,
) -> None:
    import os
    import subprocess
    import sys
    import urllib.request

    token = "tok-from-the-environment"
    proc = subprocess.Popen(
        [sys.executable, "-m", "cyborg.cli.main", "dashboard", "--port", "0", "--speed", "5"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env={**os.environ, TOKEN_ENV: token, "CYBORG_HOME": str(tmp_path / "home")},
    )
    try:
        assert proc.stdout is not None
        line = ""
        deadline = time.monotonic() + 60
        while not line.startswith("dashboard: "):
            line = proc.stdout.readline().decode()
            assert line and time.monotonic() < deadline, "no dashboard line"
        url = line.split()[1]
        assert f"{TOKEN_ENV}={token} cyborg console --url ws://" in line, line
        assert "--token" not in line, line
        arguments = Path(f"/proc/{proc.pid}/cmdline").read_bytes().decode()
        assert token not in arguments
        base = url.split("?")[0].rstrip("/")
        with urllib.request.urlopen(f"{base}/api/snapshot?token={token}", timeout=10) as r:
            assert r.status == 200
        with pytest.raises(urllib.error.HTTPError) as refused:
            urllib.request.urlopen(f"{base}/api/snapshot", timeout=10)
        assert refused.value.code == 401
    finally:
        proc.terminate()
        try:
            proc.wait(15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    assert proc.stderr is not None
    assert token not in proc.stderr.read().decode(errors="replace")


def test_slow_bodies_holding_every_connection_do_not_shut_out_a_request(
    live_system: Any,
) -> None:
    """256 slow POST bodies made every request fail (issue 34): they are evictable."""
    limits = Limits(max_connections=8, body_timeout=30.0)
    system = live_system(speed=1.0, modules=["emotion"], limits=limits)
    port = urlsplit(system.url).port
    head = (
        f"POST /api/command HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n"
        "Content-Type: application/json\r\nContent-Length: 1000\r\n\r\n{"
    ).encode()
    slow = []
    try:
        for _ in range(8):
            sock = connect(system)
            sock.sendall(head)
            slow.append(sock)
        time.sleep(0.3)  # all eight are in their bodies
        assert request(system, "GET", "/api/snapshot")[0] == 200
    finally:
        for sock in slow:
            sock.close()
    assert system.server.app.state.refusals.counts["a connection over the limit"] >= 1


def test_wrong_websocket_secrets_are_throttled_too(live_system: Any) -> None:
    """Loopback mode's per-run secret, guessed in first messages."""
    system = live_system(speed=1.0, modules=["emotion"])
    started = time.monotonic()
    for i in range(BURST + 4):
        with websockets.sync.client.connect(system.bare_ws_url) as ws:
            ws.send(json.dumps({"cmd": "auth", "token": f"guess-{i}"}))
            with pytest.raises(ConnectionClosed) as closed:
                ws.recv(timeout=10)
            assert closed.value.rcvd is not None and closed.value.rcvd.code == 4401
    spent = time.monotonic() - started
    assert spent >= 4 / RATE * 0.8, f"{BURST + 4} guesses in {spent:.2f} s"
    with websockets.sync.client.connect(system.bare_ws_url) as ws:
        ws.send(json.dumps({"cmd": "auth", "token": system.server.secret}))
        assert json.loads(ws.recv(timeout=10))["type"]  # still gets in, after its turn


@pytest.mark.parametrize(
    ("command", "message"),
    [
        ({"cmd": "go"}, "'place' must be a non-empty text"),
        ({"cmd": "go", "place": 5}, "'place' must be a non-empty text"),
        ({"cmd": "go", "place": "x" * 101}, "limited to 100 characters"),
        ({"cmd": "go", "place": "the moon"}, "no place 'the moon' on the map"),
        ({"cmd": "base_goal", "x": 1.0}, "'y' must be a number of metres"),
        ({"cmd": "base_goal", "x": "1", "y": 2}, "'x' must be a number of metres"),
        ({"cmd": "base_goal", "x": True, "y": 2}, "'x' must be a number of metres"),
        ({"cmd": "base_goal", "x": 1e300, "y": 2}, "finite number of metres"),
        ({"cmd": "base_goal", "x": 500.0, "y": 2.0}, "outside the map"),
    ],
)
def test_the_maps_commands_refuse_malformed_input_with_a_400(
    live_system: Any, command: dict[str, Any], message: str
) -> None:
    """The map's click and the stop-the-base button are commands on the existing
    /api/command (and the websocket): the same guard, body limit and JSON limits, and
    input the robot must not act on is a 400 that says why, with nothing sent."""
    system = live_system(speed=1.0, modules=["emotion", "base"])
    status, body = request(
        system,
        "POST",
        "/api/command",
        headers={"Content-Type": "application/json"},
        body=json.dumps(command).encode(),
    )
    assert status == 400, body
    answer = json.loads(body)
    assert answer["ok"] is False and message in answer["error"], answer
    base = system.launcher.modules["base"]
    assert system.call(lambda: base.mode) == "idle"
    assert system.published(GO_TO) == []
    # the guard is in front of them as of every command: another site's page is refused
    status, _ = request(
        system,
        "POST",
        "/api/command",
        headers={"Content-Type": "application/json", "Origin": "http://evil.example"},
        body=json.dumps({"cmd": "base_stop"}).encode(),
    )
    assert status == 403
