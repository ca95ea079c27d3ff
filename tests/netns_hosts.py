"""Two simulated machines for the tests: two network namespaces joined by a veth pair.

Each host is a network namespace held by a `sleep` started with `unshare -n`; the veth
pair is made inside host A with its peer end moved into host B, so nothing of it ever
exists in this machine's own namespace, and the addresses (10.213.0.1/30 on A,
10.213.0.2/30 on B) are routable only between the two. Nothing else is configured: no
default route and no multicast route (Fast DDS sends its discovery multicast out of each
interface by itself; see docs/ros2-machines.md), as on two plain machines on one LAN.

`two_hosts(tmp_path)` is the body of a fixture: it yields a `Hosts` and, whatever the test
did, stops every process it started in either host, then the holders; with them the
namespaces and the veth pair are gone (a namespace dies with its last process, a veth
with its namespace). Needs root (CI runs as root), `unshare`, `nsenter` and `ip`;
missing any of them is a skip, a failure with CI=true.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import subprocess
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from cyborg.launch.processes import processes_in_namespace

SUBNET_PREFIX = 30
ADDRESS_A = "10.213.0.1"
ADDRESS_B = "10.213.0.2"


def missing_reason() -> str | None:
    for tool in ("unshare", "nsenter", "ip"):
        if shutil.which(tool) is None:
            return f"{tool} not found (apt-get install util-linux iproute2): no namespaces"
    if os.geteuid() != 0:
        return "not root: cannot make network namespaces and a veth pair"
    return None


def require_namespaces() -> None:
    reason = missing_reason()
    if reason is not None:
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(f"CI=true but {reason}", pytrace=False)
        pytest.skip(reason)


@dataclass
class Host:
    """One simulated machine: a network namespace with `lo` and one veth end, up."""

    name: str
    address: str
    home: Path
    env: dict[str, str]
    holder: subprocess.Popen[str]
    procs: list[subprocess.Popen[str]] = field(default_factory=list)

    @property
    def netns(self) -> str:
        return f"/proc/{self.holder.pid}/ns/net"

    def enter(self, argv: Sequence[str]) -> list[str]:
        return ["nsenter", f"--net={self.netns}", "--", *argv]

    def start(
        self, argv: Sequence[str], log: str, env: dict[str, str] | None = None
    ) -> subprocess.Popen[str]:
        """Start `argv` on this host (its own process group); output to `log` in home."""
        out = (self.home / log).open("w")
        proc = subprocess.Popen(
            self.enter(argv),
            env=self.env if env is None else env,
            stdout=out,
            stderr=subprocess.STDOUT,
            text=True,
            start_new_session=True,
        )
        self.procs.append(proc)
        return proc

    def run(
        self, argv: Sequence[str], timeout: float, env: dict[str, str] | None = None
    ) -> subprocess.CompletedProcess[str]:
        """Run `argv` on this host to its end; output captured."""
        proc = subprocess.Popen(
            self.enter(argv),
            env=self.env if env is None else env,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            start_new_session=True,
        )
        self.procs.append(proc)
        try:
            out, err = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            stop(proc)
            out, err = proc.communicate()
            raise AssertionError(f"{argv} timed out after {timeout} s:\n{err[-3000:]}") from None
        return subprocess.CompletedProcess(list(argv), proc.returncode, out, err)

    def output(self, log: str) -> str:
        path = self.home / log
        return path.read_text(errors="replace") if path.exists() else ""

    def members(self) -> list[str]:
        """Command lines of the processes in this host's namespace, but its holder."""
        return [cmdline for _, cmdline in self._member_pids()]

    def _member_pids(self) -> list[tuple[int, str]]:
        found = []
        for pid in processes_in_namespace(self.holder.pid):
            with contextlib.suppress(OSError):
                cmdline = Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ")
                found.append((pid, cmdline.decode()))
        return found

    def close(self) -> None:
        for proc in reversed(self.procs):
            stop(proc)
        # a launcher killed before it stopped its children (`ros2 up` on a loaded machine)
        # leaves them in their own sessions: the namespace still knows them
        for pid, _ in self._member_pids():
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGKILL)
        stop(self.holder)


@dataclass
class Hosts:
    a: Host
    b: Host


def holder(ready: Path) -> subprocess.Popen[str]:
    proc = subprocess.Popen(
        ["unshare", "-n", "sh", "-c", 'ip link set lo up && touch "$0" && exec sleep 3600',
         str(ready)],
        start_new_session=True,
        text=True,
    )  # fmt: skip
    deadline = time.monotonic() + 10.0
    while not ready.exists():
        if proc.poll() is not None or time.monotonic() > deadline:
            stop(proc)
            raise AssertionError("a network namespace did not come up")
        time.sleep(0.02)
    return proc


def _ip(host_netns: str, *args: str) -> None:
    run = subprocess.run(
        ["nsenter", f"--net={host_netns}", "--", "ip", *args],
        capture_output=True,
        text=True,
        timeout=30,
        check=False,
    )
    if run.returncode != 0:
        raise AssertionError(f"ip {' '.join(args)}: {run.stderr.strip()}")


def _wait_until_configured(host_netns: str, dev: str, timeout: float = 10.0) -> None:
    """Wait until no address of `dev` is tentative (IPv6 duplicate address detection, about
    1.3 s after the link comes up). A DDS participant made before that never uses the
    link: Fast DDS lists the interfaces once, and this one leaves it out (a process started
    at once on a host made a moment ago was never discovered from the other host)."""
    deadline = time.monotonic() + timeout
    while True:
        run = subprocess.run(
            ["nsenter", f"--net={host_netns}", "--", "ip", "-o", "addr", "show", "dev", dev],
            capture_output=True,
            text=True,
            timeout=30,
            check=False,
        )
        if run.returncode == 0 and "tentative" not in run.stdout:
            return
        if time.monotonic() > deadline:
            raise AssertionError(f"{dev} not configured after {timeout} s: {run.stdout.strip()}")
        time.sleep(0.05)


def two_hosts(tmp_path: Path, env: dict[str, str]) -> Iterator[Hosts]:
    """Body of a fixture: hosts A and B (homes tmp_path/a and tmp_path/b), joined by a
    veth pair; every process, both namespaces and the veth removed after."""
    require_namespaces()
    made: list[Host] = []
    try:
        for name, address in (("a", ADDRESS_A), ("b", ADDRESS_B)):
            home = tmp_path / name
            home.mkdir()
            host_env = dict(env, CYBORG_HOME=str(home), ROS_LOG_DIR=str(home / "ros_log"))
            made.append(Host(name, address, home, host_env, holder(home / "netns.ready")))
        a, b = made
        # made inside A, its peer end moved straight into B: never in this machine's namespace
        _ip(a.netns, "link", "add", "veth_a", "type", "veth", "peer", "name", "veth_b",
            "netns", str(b.holder.pid))  # fmt: skip
        for host, dev in ((a, "veth_a"), (b, "veth_b")):
            _ip(host.netns, "addr", "add", f"{host.address}/{SUBNET_PREFIX}", "dev", dev)
            _ip(host.netns, "link", "set", dev, "multicast", "on", "up")
        for host, dev in ((a, "veth_a"), (b, "veth_b")):
            _wait_until_configured(host.netns, dev)
        yield Hosts(a, b)
    finally:
        for host in reversed(made):
            host.close()


def stop(proc: subprocess.Popen[str], grace: float = 5.0) -> None:
    """SIGTERM the process group of `proc`, SIGKILL after `grace`; nothing of it is left."""
    if proc.poll() is None:
        try:
            os.killpg(proc.pid, signal.SIGTERM)
            proc.wait(timeout=grace)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=grace)
        except ProcessLookupError:
            pass
    deadline = time.monotonic() + grace
    while _group_alive(proc.pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    if _group_alive(proc.pid):
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass


def _group_alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True
