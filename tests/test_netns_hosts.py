"""tests/netns_hosts.py: two hosts joined by a veth pair, and nothing of them left after,
even when the test fails."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from tests.netns_hosts import ADDRESS_A, ADDRESS_B, two_hosts

SERVE = (
    "import socket,sys; s=socket.socket(); s.setsockopt(socket.SOL_SOCKET,socket.SO_REUSEADDR,1);"
    "s.bind((sys.argv[1],7700)); s.listen(); c,_=s.accept(); c.sendall(b'from B'); c.close()"
)
ASK = "import socket,sys; print(socket.create_connection((sys.argv[1],7700),10).recv(16).decode())"


def _links() -> str:
    return subprocess.run(["ip", "-br", "link"], capture_output=True, text=True).stdout


def test_the_hosts_reach_each_other_and_leave_nothing_behind_on_failure(tmp_path: Path) -> None:
    hosts = two_hosts(tmp_path, {"PATH": "/usr/bin:/bin:/usr/sbin:/sbin"})
    pair = next(hosts)
    a, b = pair.a, pair.b
    assert "veth_" not in _links()  # neither end is ever in this machine's namespace
    server = b.start([sys.executable, "-c", SERVE, ADDRESS_B], "serve.log")
    answer = ""
    for _ in range(50):  # until B listens
        run = a.run([sys.executable, "-c", ASK, ADDRESS_B], timeout=30)
        if run.returncode == 0:
            answer = run.stdout.strip()
            break
    assert answer == "from B"
    addresses = a.run(["ip", "-br", "addr"], timeout=30).stdout
    assert f"{ADDRESS_A}/30" in addresses and "veth_a" in addresses
    sleeper = b.start(["sleep", "600"], "sleep.log")
    netns = (a.netns, b.netns)
    holders = (a.holder, b.holder)
    with pytest.raises(RuntimeError):
        hosts.throw(RuntimeError("the test failed"))  # the fixture's teardown runs
    assert all(p.poll() is not None for p in (server, sleeper, *holders))
    assert not any(Path(ns).exists() for ns in netns)
    assert "veth_" not in _links()
