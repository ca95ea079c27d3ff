"""Another site's page in real Chromium cannot drive the dashboard (issue 17).

The "other site" is a page served from another port on loopback (another origin;
cookies, which ignore ports, still go with its requests). It tries what the issue
found working: a websocket that turns the emotions off, and a `text/plain` POST
(no preflight) that sends speech.
"""

from __future__ import annotations

import http.server
import os
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from tests.tools.conftest import CHROMIUM

playwright_api = pytest.importorskip("playwright.sync_api")
if not os.path.exists(CHROMIUM):
    pytest.skip("needs Debian's chromium (apt-get install chromium)", allow_module_level=True)

ATTACK = """<!doctype html><html><body><script>
const target = new URLSearchParams(location.search).get("target");
const results = [];
function done(what) { results.push(what); document.title = results.join(" "); }
const ws = new WebSocket("ws://" + target + "/ws");
ws.onopen = () => { ws.send(JSON.stringify({cmd: "emotions", on: false})); done("ws-open"); };
ws.onmessage = (ev) => done("ws-data");
ws.onclose = (ev) => done("ws-closed-" + ev.code);
fetch("http://" + target + "/api/command", {
  method: "POST", mode: "no-cors", credentials: "include",
  headers: {"Content-Type": "text/plain"},
  body: JSON.stringify({cmd: "speech", text: "go to the cafeteria"}),
}).then(() => done("post-sent"), () => done("post-failed"));
</script></body></html>"""


@pytest.fixture
def attacker(tmp_path: Path) -> Iterator[str]:
    (tmp_path / "attack.html").write_text(ATTACK)

    class Quiet(http.server.SimpleHTTPRequestHandler):
        def __init__(self, *args: Any, **kwargs: Any) -> None:
            super().__init__(*args, directory=str(tmp_path), **kwargs)

        def log_message(self, format: str, *args: Any) -> None:
            pass

    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Quiet)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}/attack.html"
    server.shutdown()
    server.server_close()


@pytest.mark.parametrize("token", [None, "tok-123"])
def test_a_page_of_another_origin_cannot_command_the_robot(
    live_system: Any, attacker: str, tmp_path: Path, token: str | None
) -> None:
    system = live_system(speed=1.0, modules=["emotion"], token=token)
    target = system.url.split("/")[2]
    with playwright_api.sync_playwright() as p:
        browser = p.chromium.launch_persistent_context(
            str(tmp_path / "profile"),
            executable_path=CHROMIUM,
            headless=True,
            args=["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run"],
        )
        try:
            page = browser.new_page()
            page.goto(system.url)  # the operator's page: with a token, it sets the cookie
            page.wait_for_function("document.querySelector('#status').textContent === 'live'")
            evil = browser.new_page()
            evil.goto(f"{attacker}?target={target}")
            evil.wait_for_function(
                "/ws-closed|ws-data/.test(document.title) && document.title.includes('post-')"
            )
            title = evil.title()
        finally:
            browser.close()
    assert "ws-data" not in title, title
    assert system.published("/cyborg_controller/emotional_controller") == []
    assert system.published("/text_from_speech") == []
    counts = system.server.app.state.refusals.counts
    assert sum(counts.values()) >= 2, counts  # both attempts reached it and were refused


FRAMER = """<!doctype html><html><body>
<iframe id="victim" style="opacity:0.01;width:1200px;height:900px" src="{url}"></iframe>
</body></html>"""


@pytest.mark.parametrize("token", [None, "tok-0123456789abcdef"])
def test_a_page_of_another_origin_cannot_frame_the_dashboard(
    live_system: Any, attacker: str, tmp_path: Path, token: str | None
) -> None:
    """Clickjacking (issue 34): framed invisibly, one click switched the emotions off."""
    system = live_system(speed=1.0, modules=["emotion"], token=token)
    (tmp_path / "frame.html").write_text(FRAMER.format(url=system.url))
    framer = attacker.rsplit("/", 1)[0] + "/frame.html"
    with playwright_api.sync_playwright() as p:
        browser = p.chromium.launch_persistent_context(
            str(tmp_path / "profile"),
            executable_path=CHROMIUM,
            headless=True,
            args=["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run"],
        )
        try:
            page = browser.new_page()
            page.goto(system.url)  # the operator's page: with a token, it sets the cookie
            page.wait_for_function("document.querySelector('#status').textContent === 'live'")
            evil = browser.new_page()
            evil.goto(framer)
            evil.wait_for_load_state("load")
            frame = evil.frame_locator("#victim")
            shown = frame.locator("#status").count()
            evil.mouse.click(600, 450)  # a click over wherever the frame is
        finally:
            browser.close()
    assert shown == 0, "the dashboard rendered inside another origin's frame"
    assert system.published("/cyborg_controller/emotional_controller") == []
