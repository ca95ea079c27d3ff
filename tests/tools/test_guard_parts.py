"""The dashboard guard's rules one by one, on ASGI scopes (the live probes are in
test_dashboard_guard.py; these are the cases the mutation run found untested)."""

from __future__ import annotations

import asyncio
import logging
import socket
from typing import Any

import pytest

from cyborg.tools.dashboard.guard import (
    MAX_JSON_DEPTH,
    TOKEN_COOKIE,
    Addresses,
    Guard,
    JsonRefused,
    RefusalLog,
    cookie_token,
    handshake_token,
    loads_limited,
    parse_allowed,
    send_text,
    token_ok,
)

PORT = 8765
REFUSED = b"refused: this dashboard only answers its own page"
NEEDS_TOKEN = "this dashboard needs its token: open the URL it printed (…?token=…)".encode()


def scope(
    kind: str = "http",
    host: str | None = f"localhost:{PORT}",
    origin: str | None = None,
    query: bytes = b"",
    headers: tuple[tuple[bytes, bytes], ...] = (),
    server: tuple[str, int] | None = ("127.0.0.1", PORT),
) -> dict[str, Any]:
    all_headers = list(headers)
    if host is not None:
        all_headers.append((b"host", host.encode("latin-1")))
    if origin is not None:
        all_headers.append((b"origin", origin.encode("latin-1")))
    out: dict[str, Any] = {
        "type": kind, "path": "/api/state", "query_string": query, "headers": all_headers,
        "server": server,
    }  # fmt: skip
    if kind == "http":
        out["method"] = "POST"
    return out


class Run:
    """One request through a Guard in front of an app that records what reached it."""

    def __init__(self, token: str | None = None, bound: str = "127.0.0.1", **kw: Any) -> None:
        self.reached: list[tuple[Any, Any, Any]] = []
        self.sent: list[dict[str, Any]] = []
        self.refusals = RefusalLog(interval=0.0)

        async def app(s: Any, receive: Any, send: Any) -> None:
            self.reached.append((s, receive, send))

        self.guard = Guard(app, addresses=Addresses(bound, **kw), token=token,
                           refusals=self.refusals)  # fmt: skip

    def __call__(self, s: dict[str, Any]) -> Run:
        async def receive() -> dict[str, Any]:
            return {"type": "http.request"}

        async def send(message: dict[str, Any]) -> None:
            self.sent.append(message)

        self.receive, self.send = receive, send
        asyncio.run(self.guard(s, receive, send))
        return self

    @property
    def passed(self) -> bool:
        return bool(self.reached) and not self.sent

    @property
    def reason(self) -> str:
        (reason,) = self.refusals.counts
        return reason


def test_what_is_neither_http_nor_websocket_goes_to_the_app_untouched() -> None:
    run = Run(token="t")
    lifespan = {"type": "lifespan"}
    run(lifespan)
    assert run.reached == [(lifespan, run.receive, run.send)] and not run.sent


def test_an_allowed_request_reaches_the_app_with_its_own_scope_receive_and_send() -> None:
    run = Run()
    request = scope()
    run(request)
    assert run.reached == [(request, run.receive, run.send)]


def test_a_refusal_is_a_403_text_counted_with_its_reason_and_request() -> None:
    run = Run()(scope(host=None))
    assert run.sent == [
        {"type": "http.response.start", "status": 403, "headers": [
            (b"content-type", b"text/plain; charset=utf-8"),
            (b"content-length", str(len(REFUSED)).encode()),
        ]},
        {"type": "http.response.body", "body": REFUSED},
    ]  # fmt: skip
    assert dict(run.refusals.counts) == {"a request without a Host header": 1}
    assert not run.reached


def test_a_refused_websocket_is_closed_with_policy_violation() -> None:
    run = Run()(scope("websocket", host="evil.example"))
    assert run.sent == [{"type": "websocket.close", "code": 1008, "reason": ""}]
    assert run.reason == "a request for a foreign Host 'evil.example'"


@pytest.mark.parametrize(
    ("host", "origin", "reason"),
    [
        ("evil.example:8765", None, "a request for a foreign Host 'evil.example:8765'"),
        ("x" * 100, None, f"a request for a foreign Host '{'x' * 80}'"),
        ("localhost:9999", None, "a request for a foreign Host 'localhost:9999'"),
        ("localhost:8765", "null", "a request from the origin 'null'"),
        ("localhost:8765", "ftp://localhost:8765", "a request from the origin 'ftp://localhost:8765'"),
        ("localhost:8765", "http://localhost:8765" + "/" * 100,
         f"a request from the origin '{'http://localhost:8765' + '/' * 59}'"),
        ("localhost:8765", "http://evil.example:8765",
         "a request from another origin 'http://evil.example:8765'"),
        ("localhost:8765", "http://localhost:8766",
         "a request from another origin 'http://localhost:8766'"),
        ("localhost:8765", "http://" + "e" * 100 + ":8765",
         f"a request from another origin '{('http://' + 'e' * 100)[:80]}'"),
    ],
)  # fmt: skip
def test_foreign_hosts_and_origins_are_refused_with_their_reason(
    host: str, origin: str | None, reason: str
) -> None:
    run = Run()(scope(host=host, origin=origin))
    assert not run.reached and run.reason == reason


@pytest.mark.parametrize(
    ("host", "origin", "server"),
    [
        ("localhost:8765", "http://localhost:8765", ("127.0.0.1", PORT)),
        ("LOCALHOST:8765", "HTTP://LOCALHOST:8765", ("127.0.0.1", PORT)),  # names are caseless
        ("127.0.0.1:8765", None, ("127.0.0.1", PORT)),
        ("[::1]:8765", None, ("::1", PORT)),
        ("localhost.:8765", None, ("127.0.0.1", PORT)),  # the root's trailing dot
        ("localhost", "http://localhost", ("127.0.0.1", 80)),  # default ports
        ("localhost:443", "https://localhost", ("127.0.0.1", 443)),
    ],
)
def test_the_servers_own_names_and_origin_pass(
    host: str, origin: str | None, server: tuple[str, int]
) -> None:
    assert Run()(scope(host=host, origin=origin, server=server)).passed


def test_an_https_origin_defaults_to_443_not_80() -> None:
    run = Run()(scope(host="localhost:80", origin="https://localhost", server=("127.0.0.1", 80)))
    assert run.reason == "a request from another origin 'https://localhost'"


def test_a_server_bound_to_one_address_answers_to_that_address_only() -> None:
    addresses = {"server": ("192.168.1.5", PORT)}
    assert Run(bound="192.168.1.5")(scope(host=f"192.168.1.5:{PORT}", **addresses)).passed
    assert Run(bound="[fe80::1]")(scope(host=f"[fe80::1]:{PORT}", server=("fe80::1", PORT))).passed
    refused = Run(bound="192.168.1.5")(scope(host=f"localhost:{PORT}", **addresses))
    assert refused.reason == f"a request for a foreign Host 'localhost:{PORT}'"
    assert Run(bound="Robot.Example")(scope(host=f"robot.example:{PORT}", **addresses)).passed


@pytest.mark.parametrize("bound", ["0.0.0.0", "", "::"])
def test_a_wildcard_bind_answers_to_this_machine_s_names_and_address_literals(bound: str) -> None:
    name = socket.gethostname().lower()
    for host in ("localhost", name, f"{name}.local", "10.1.2.3", "[fd00::5]"):
        assert Run(bound=bound)(scope(host=f"{host}:{PORT}", server=("10.1.2.3", PORT))).passed
    refused = Run(bound=bound)(scope(host=f"rebound.example:{PORT}", server=("10.1.2.3", PORT)))
    assert refused.reason == f"a request for a foreign Host 'rebound.example:{PORT}'"
    assert Addresses(bound).wildcard and not Addresses("127.0.0.1").wildcard


def test_a_localhost_bind_also_answers_to_the_loopback_literals() -> None:
    addresses = Addresses("localhost")
    assert {"localhost", "127.0.0.1", "::1"} <= addresses.names
    assert Addresses("127.0.0.2").names >= {"127.0.0.2", "localhost", "127.0.0.1", "::1"}
    assert Addresses("192.168.1.5").names == {"192.168.1.5"}


def test_allowed_origins_pass_with_their_port_or_the_server_s() -> None:
    allowed = ["http://robot.lan:9000/", "Tools.Lan", "https://cockpit.lan"]
    run = Run(allowed=allowed)
    assert run(scope(origin="http://robot.lan:9000")).passed
    assert Run(allowed=allowed)(scope(origin=f"http://tools.lan:{PORT}")).passed
    assert Run(allowed=allowed)(scope(host=f"tools.lan:{PORT}")).passed
    assert not Run(allowed=allowed)(scope(origin="http://robot.lan:9001")).passed
    assert not Run(allowed=allowed)(scope(origin="http://tools.lan:9000")).passed
    assert parse_allowed(allowed) == [("robot.lan", 9000), ("tools.lan", None),
                                      ("cockpit.lan", None)]  # fmt: skip
    assert parse_allowed(["HTTPS://a.lan:5"]) == [("a.lan", 5)]


@pytest.mark.parametrize(
    "entry", ["ftp://a.lan", "user@a.lan", "a.lan/path", "a.lan?x=1", "", "a lan", "http://"]
)
def test_an_allowed_origin_that_is_no_host_is_refused_by_name(entry: str) -> None:
    with pytest.raises(ValueError) as caught:
        parse_allowed([entry])
    assert str(caught.value) == f"--allow-origin '{entry}' is not a host name, host:port or origin"


def test_with_a_token_http_needs_it_and_says_how_to_get_it() -> None:
    run = Run(token="sesame")(scope(query=b"token=wrong"))
    assert run.sent[0]["status"] == 401 and run.sent[1]["body"] == NEEDS_TOKEN
    assert run.reason == "a request without the right token"
    assert Run(token="sesame")(scope(query=b"token=sesame")).passed
    bearer = ((b"authorization", b"bearer sesame"),)
    assert Run(token="sesame")(scope(headers=bearer)).passed
    cookie = ((b"cookie", f"other=1; {TOKEN_COOKIE}=sesame".encode()),)
    assert Run(token="sesame")(scope(headers=cookie)).passed
    assert not Run(token="sesame")(scope()).passed


def test_a_wrong_token_is_closed_and_none_goes_on_to_its_first_message() -> None:
    run = Run(token="sesame")(scope("websocket", query=b"token=wrong"))
    assert run.sent == [{"type": "websocket.close", "code": 1008, "reason": ""}]
    assert run.reason == "a websocket with a wrong token"
    assert Run(token="sesame")(scope("websocket")).passed  # the app asks for it first
    cookie = ((b"cookie", f"{TOKEN_COOKIE}=wrong".encode()),)
    assert Run(token="sesame")(scope("websocket", headers=cookie)).passed  # never the cookie
    assert Run(token="sesame")(scope("websocket", query=b"token=sesame")).passed


def test_a_bad_host_is_refused_before_any_token_is_looked_at() -> None:
    run = Run(token="sesame")(scope(host="evil.example", query=b"token=sesame"))
    assert run.sent[0]["status"] == 403
    assert run.reason == "a request for a foreign Host 'evil.example'"


def test_token_checks() -> None:
    assert token_ok(None, None) and token_ok(None, "anything")
    assert token_ok("a", "a") and not token_ok("a", "b") and not token_ok("a", None)


@pytest.mark.parametrize(
    ("query", "headers", "token"),
    [
        (b"token=q", ((b"authorization", b"Bearer h"),), "q"),  # the query first
        (b"", ((b"authorization", b"Bearer  h "),), "h"),
        (b"", ((b"authorization", b"bearer h"),), "h"),
        (b"", ((b"authorization", b"Bearer "),), None),
        (b"", ((b"authorization", b"Basic h"),), None),
        (b"other=1", (), None),
        (b"token=%C3%A9", (), "\u00e9"),  # percent escapes are UTF-8
        (b"token=\xe9", (), "\u00e9"),  # raw bytes are read as Latin-1
    ],
)
def test_the_handshake_token_comes_from_the_query_or_a_bearer_header(
    query: bytes, headers: tuple[tuple[bytes, bytes], ...], token: str | None
) -> None:
    assert handshake_token({"query_string": query, "headers": list(headers)}) == token
    assert handshake_token({}) is None


@pytest.mark.parametrize(
    ("cookie", "token"),
    [
        (f"a=1;{TOKEN_COOKIE}=t", "t"),
        (f"a=1; {TOKEN_COOKIE}=t=x", "t=x"),
        (f"{TOKEN_COOKIE}=", None),
        (f"{TOKEN_COOKIE} t", None),
        (f"x{TOKEN_COOKIE}=t", None),
        (f"a=1 {TOKEN_COOKIE}=t", None),
    ],
)
def test_the_cookie_token_is_one_cookie_of_the_header(cookie: str, token: str | None) -> None:
    assert cookie_token({"headers": [(b"cookie", cookie.encode("latin-1"))]}) == token
    assert cookie_token({}) is None


def test_json_depth_is_counted_outside_strings_and_refused_past_the_limit() -> None:
    at_limit = "[" * MAX_JSON_DEPTH + "]" * MAX_JSON_DEPTH
    assert loads_limited(at_limit) is not None
    with pytest.raises(JsonRefused) as caught:
        loads_limited("[" * (MAX_JSON_DEPTH + 1) + "]" * (MAX_JSON_DEPTH + 1))
    assert str(caught.value) == f"JSON nested deeper than {MAX_JSON_DEPTH} levels"
    # closing brackets lower the depth again: many siblings are one level each
    assert loads_limited("[" + ",".join(["[]"] * (MAX_JSON_DEPTH + 4)) + "]")
    # three siblings at the deepest level allowed: each closes before the next opens
    siblings = "[" * (MAX_JSON_DEPTH - 1) + "[],[],[]" + "]" * (MAX_JSON_DEPTH - 1)
    assert loads_limited(siblings)
    quoted = '{"a": "' + "[" * 100 + '"}'
    assert loads_limited(quoted) == {"a": "[" * 100}  # brackets in strings do not count
    assert loads_limited('{"a": "\\"[[[[[[[[[[[[[[[[[[["}') == {"a": '"' + "[" * 19}
    with pytest.raises(JsonRefused) as caught:
        loads_limited("{nope")
    assert str(caught.value) == "a message must be JSON"
    assert loads_limited("[" * 3 + "]" * 3, max_depth=3) == [[[]]]
    with pytest.raises(JsonRefused):
        loads_limited("[" * 4 + "]" * 4, max_depth=3)


def test_refusals_log_the_first_then_one_line_an_interval_saying_how_many_were_quiet(
    caplog: pytest.LogCaptureFixture, monkeypatch: pytest.MonkeyPatch
) -> None:
    import cyborg.tools.dashboard.guard as guard

    clock = [1000.0]
    monkeypatch.setattr(guard.time, "monotonic", lambda: clock[0])
    refusals = RefusalLog(interval=10.0)
    with caplog.at_level(logging.WARNING, logger="cyborg.tools.dashboard"):
        refusals.refuse("a bad thing", "GET /")
        for _ in range(3):
            clock[0] += 1.0
            refusals.refuse("a bad thing")
        clock[0] += 7.0  # 10 s after the first report
        refusals.refuse("another", "POST /x")
        clock[0] += 10.0
        refusals.refuse("another")
    assert caplog.messages == [
        "dashboard refused a bad thing: GET /",
        "dashboard refused another: POST /x (3 more refused since the last report)",
        "dashboard refused another",
    ]
    assert dict(refusals.counts) == {"a bad thing": 4, "another": 2} and refusals.total == 6


def test_send_text_can_ask_to_close_the_connection() -> None:
    sent: list[dict[str, Any]] = []

    async def send(message: dict[str, Any]) -> None:
        sent.append(message)

    asyncio.run(send_text(send, 413, "too big: \u00e9", close=True))
    body = "too big: \u00e9".encode()
    assert sent == [
        {"type": "http.response.start", "status": 413, "headers": [
            (b"content-type", b"text/plain; charset=utf-8"),
            (b"connection", b"close"),
            (b"content-length", str(len(body)).encode()),
        ]},
        {"type": "http.response.body", "body": body},
    ]  # fmt: skip


def test_a_refusal_is_logged_with_the_request_it_refused(caplog: pytest.LogCaptureFixture) -> None:
    with caplog.at_level(logging.WARNING, logger="cyborg.tools.dashboard"):
        Run()(scope(host=None))
        Run()(scope("websocket", host="evil.example"))
    assert caplog.messages == [
        "dashboard refused a request without a Host header: POST /api/state",
        "dashboard refused a request for a foreign Host 'evil.example': websocket /api/state",
    ]


def test_a_foreign_host_without_a_token_is_a_403_not_a_401() -> None:
    run = Run(token="sesame")(scope(host="evil.example"))
    assert run.sent[0]["status"] == 403 and run.sent[1]["body"] == REFUSED
    assert run.reason == "a request for a foreign Host 'evil.example'"


def test_a_scope_without_headers_or_local_address_is_refused_not_a_crash() -> None:
    bare = {"type": "http", "method": "GET", "path": "/"}
    assert Run()(bare).reason == "a request without a Host header"
    assert Run()(scope(server=None)).reason == f"a request for a foreign Host 'localhost:{PORT}'"
    allowed = Run(allowed=["robot.lan:9000"])
    assert allowed(scope(host="robot.lan:9000", origin="http://robot.lan:9000", server=None)).passed


def test_json_depth_counts_down_at_each_close() -> None:
    with pytest.raises(JsonRefused) as caught:  # two top-level values: not JSON, not too deep
        loads_limited("[]" + "[" * MAX_JSON_DEPTH + "]" * MAX_JSON_DEPTH)
    assert str(caught.value) == "a message must be JSON"
    with pytest.raises(JsonRefused) as caught:  # one level deeper after a closed sibling
        loads_limited("[[]," + "[" * MAX_JSON_DEPTH + "]" * (MAX_JSON_DEPTH + 1))
    assert str(caught.value) == f"JSON nested deeper than {MAX_JSON_DEPTH} levels"


def test_an_allowed_origin_s_trailing_slash_goes_and_nothing_else() -> None:
    assert parse_allowed(["http://ROBOX/"]) == [("robox", None)]


def test_by_default_refusals_are_logged_once_every_ten_seconds(
    caplog: pytest.LogCaptureFixture, monkeypatch: pytest.MonkeyPatch
) -> None:
    import cyborg.tools.dashboard.guard as guard

    clock = [50.0]
    monkeypatch.setattr(guard.time, "monotonic", lambda: clock[0])
    refusals = RefusalLog()
    with caplog.at_level(logging.WARNING, logger="cyborg.tools.dashboard"):
        refusals.refuse("one")
        clock[0] += 9.99
        refusals.refuse("two")
        clock[0] += 0.01
        refusals.refuse("three")
    assert caplog.messages == [
        "dashboard refused one",
        "dashboard refused three (1 more refused since the last report)",
    ]
