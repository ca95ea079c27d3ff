"""The dashboard test's client, run inside the system's network namespace:
`dashboard_client.py WS_URL`. Reads the session secret as `cyborg console` does, then:

- connects until the snapshot shows the controller's live state (idle) and prints it;
- sends the event `music_play` through the websocket until a state item says music.

One "KEY value" line per observation; exits 0.
"""

from __future__ import annotations

import json
import sys
import time

import websockets.sync.client

from cyborg.tools.console.app import fetch_secret


def say(key: str, value: object) -> None:
    print(key, value, flush=True)


def main(url: str) -> None:
    deadline = time.monotonic() + 90
    snapshot: dict[str, object] = {}
    while time.monotonic() < deadline:
        try:
            headers = {"Authorization": f"Bearer {fetch_secret(url)}"}
            with websockets.sync.client.connect(url, additional_headers=headers) as ws:
                snapshot = json.loads(ws.recv(timeout=10))
                if snapshot["data"]["state"]["current"] == "idle":  # type: ignore[index]
                    break
        except (OSError, ValueError, TimeoutError):
            pass  # the dashboard is starting
        time.sleep(0.5)
    data = snapshot.get("data", {})
    say("TYPE", snapshot.get("type"))
    say("STATE", data.get("state", {}).get("current"))  # type: ignore[union-attr]
    say("GRAPH", bool(data.get("graph", {}).get("svg")))  # type: ignore[union-attr]
    headers = {"Authorization": f"Bearer {fetch_secret(url)}"}
    with websockets.sync.client.connect(url, additional_headers=headers) as ws:
        ws.recv(timeout=10)
        state, previous, next_send = "", "", 0.0
        deadline = time.monotonic() + 60
        while state != "music" and time.monotonic() < deadline:
            if time.monotonic() >= next_send:
                ws.send(json.dumps({"cmd": "event", "name": "music_play"}))
                next_send = time.monotonic() + 2.0
            try:
                message = json.loads(ws.recv(timeout=0.5))
            except TimeoutError:
                continue
            for kind, item in message.get("items", []):
                if kind == "state" and item["current"] != state:
                    state, previous = item["current"], item.get("previous")
        say("COMMANDED", f"{previous} -> {state}")


if __name__ == "__main__":
    main(sys.argv[1])
