"""`cyborg ros up`: the whole system as separate ROS nodes, one process each.

Starts a master when none answers at the URI (`rosmaster --core`), optionally
the simulated clock, then every catalog module as `cyborg ros node NAME`, in
the embedded launcher's order (outputs first, the controller last). Children
get their own process group and die with the launcher (Linux
`PR_SET_PDEATHSIG`), so even a SIGKILL of the launcher leaves no orphans; on
SIGTERM/SIGINT the launcher stops them in reverse order (SIGTERM to each group,
SIGKILL after a grace period) and then the master it started.
"""

from __future__ import annotations

import contextlib
import ctypes
import logging
import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any
from urllib.parse import urlparse

from cyborg.errors import CyborgError
from cyborg.home import home_dir
from cyborg.launch.embedded import ordered_modules, with_plugins
from cyborg.launch.plugins import parse_plugins
from cyborg.middleware.ros.node import master_online, ros_installed
from cyborg.middleware.ros.overlay import build_overlay, package_path

log = logging.getLogger("cyborg.ros.launcher")
DEFAULT_MASTER = "http://localhost:11311"
GRACE = 5.0


def _die_with_parent() -> None:  # pragma: no cover - runs in the child before exec
    with contextlib.suppress(Exception):
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG


def stop_group(proc: subprocess.Popen[bytes], grace: float = GRACE) -> None:
    """SIGTERM `proc`'s process group; SIGKILL it if it is still there after `grace`."""
    if proc.poll() is not None:
        return
    with contextlib.suppress(ProcessLookupError):
        os.killpg(proc.pid, signal.SIGTERM)
    try:
        proc.wait(timeout=grace)
    except subprocess.TimeoutExpired:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=grace)


@dataclass
class Child:
    name: str
    proc: subprocess.Popen[bytes]


@dataclass
class RosLauncher:
    master_uri: str | None = None
    sim_time: bool = False
    speed: float = 1.0
    start_time: float | None = None
    modules: Sequence[str] | None = None
    node_args: Sequence[str] = ()
    """Extra arguments for every `cyborg ros node` (--behaviour, --add, --map, --seed)."""
    plugins: Sequence[str] = ()
    """A user's modules, `NODE=TARGET` (see cyborg.launch.plugins), each its own node."""
    home: Path | None = None
    """CYBORG_HOME of the nodes (default: this process's home folder)."""
    python: str = sys.executable
    children: list[Child] = field(default_factory=list)
    master: subprocess.Popen[bytes] | None = None

    def __post_init__(self) -> None:
        if not self.speed >= 0:
            raise CyborgError(f"clock speed must not be negative, got {self.speed}")
        if not ros_installed():
            raise CyborgError("ROS 1 is not installed here; see docs/ros.md for apt-get install")
        # a mistake in a plugin is found here, before anything starts
        self._plugin_specs = dict(zip(parse_plugins(self.plugins), self.plugins, strict=True))
        self.uri = self.master_uri or os.environ.get("ROS_MASTER_URI") or DEFAULT_MASTER
        self.env = dict(os.environ)
        self.env["ROS_MASTER_URI"] = self.uri
        if self.home is not None:
            self.env["CYBORG_HOME"] = str(self.home)
        self.env["ROS_PACKAGE_PATH"] = package_path(build_overlay(overlay_dir()))

    def _spawn(self, name: str, argv: list[str]) -> Child:
        proc = subprocess.Popen(
            argv, env=self.env, start_new_session=True, preexec_fn=_die_with_parent
        )
        child = Child(name, proc)
        self.children.append(child)
        return child

    def start_master(self, timeout: float = 10.0) -> None:
        if master_online(self.uri):
            log.info("using the master at %s", self.uri)
            return
        parsed = urlparse(self.uri)
        if parsed.hostname not in ("localhost", "127.0.0.1", os.uname().nodename):
            raise CyborgError(
                f"no ROS master answers at {self.uri} (not this machine: start it there)"
            )
        self.master = subprocess.Popen(
            ["rosmaster", "--core", "-p", str(parsed.port or 11311)],
            env=self.env,
            start_new_session=True,
            preexec_fn=_die_with_parent,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        deadline = time.monotonic() + timeout
        while not master_online(self.uri):
            if self.master.poll() is not None or time.monotonic() > deadline:
                self.stop()
                raise CyborgError(f"rosmaster did not start at {self.uri}")
            time.sleep(0.05)
        log.info("started a master at %s", self.uri)

    def start(self) -> None:
        self.start_master()
        import rosgraph

        master = rosgraph.Master("/cyborg_launcher", master_uri=self.uri)
        master.setParam("/use_sim_time", bool(self.sim_time))
        if self.sim_time:
            start = time.time() if self.start_time is None else self.start_time
            self._spawn(
                "clock",
                [self.python, "-m", "cyborg.cli.main", "ros", "clock",
                 "--speed", str(self.speed), "--start", str(start)],
            )  # fmt: skip
            self._wait_clock(master)
        self._reset_motivator()
        plugins = self._plugin_specs
        for spec in with_plugins(ordered_modules(self.modules), plugins):
            self._spawn(
                spec.name,
                [self.python, "-m", "cyborg.cli.main", "ros", "node", plugins.get(spec, spec.name),
                 "--master", self.uri, *self.node_args],
            )  # fmt: skip

    def _wait_clock(self, master: Any, timeout: float = 30.0) -> None:
        """Modules start only once /clock runs: a node whose first tick came late would
        begin at time 0 and its timers would then race to catch up."""
        deadline = time.monotonic() + timeout
        while True:
            publishers = dict(master.getSystemState()[0])
            if "/cyborg_clock" in publishers.get("/clock", []):
                return
            if self.dead() or time.monotonic() > deadline:
                self.stop()
                raise CyborgError("the simulated clock (cyborg ros clock) did not start")
            time.sleep(0.05)

    def _reset_motivator(self) -> None:
        """As the embedded launcher: forget saturations of an earlier run."""
        if self.modules is not None and "motivator" not in self.modules:
            return
        from cyborg.motivator.store import MotivatorStore

        with MotivatorStore((self.home or home_dir()) / "motivator.db") as store:
            store.reset(saturations_only=True)

    def dead(self) -> list[Child]:
        return [c for c in self.children if c.proc.poll() is not None]

    def wait(self, stop_when: Iterable[int] = (signal.SIGTERM, signal.SIGINT)) -> None:
        """Block until one of `stop_when` arrives, reporting children that die."""
        stopping = False

        def on_signal(signum: int, _frame: object) -> None:
            nonlocal stopping
            stopping = True

        previous = {sig: signal.signal(sig, on_signal) for sig in stop_when}
        reported: set[str] = set()
        try:
            while not stopping:
                for child in self.dead():
                    if child.name not in reported:
                        reported.add(child.name)
                        print(
                            f"cyborg: module {child.name} exited ({child.proc.returncode})",
                            file=sys.stderr,
                        )
                time.sleep(0.1)
        finally:
            for sig, handler in previous.items():
                signal.signal(sig, handler)

    def stop(self) -> None:
        for child in reversed(self.children):
            with contextlib.suppress(ProcessLookupError):
                if child.proc.poll() is None:
                    os.killpg(child.proc.pid, signal.SIGTERM)
        for child in reversed(self.children):
            stop_group(child.proc)
        self.children.clear()
        if self.master is not None:
            stop_group(self.master)
            self.master = None

    def __enter__(self) -> RosLauncher:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()


def overlay_dir() -> Path:
    """Where `ros up` and `ros env` keep the ROS package overlay."""
    return home_dir() / "ros_overlay"
