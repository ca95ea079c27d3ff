"""Every module its own process, on any middleware (`cyborg ros up`, `cyborg ros2 up`).

`ProcessLauncher` is written once; what differs between middlewares (a master
to start, the environment of the children, how `use_sim_time` is set, the
command that runs one module, how to see that `/clock` runs) is a
`ProcessMiddleware` passed in (`cyborg.middleware.ros1.system.Ros1Middleware`, ...).

Optionally the simulated clock starts first, then every catalog module as its
own process (or, `compose`, in groups of nodes sharing a process: ROS 2 only),
in the embedded launcher's order (outputs first, the controller
last). Children get their own process group and die with the launcher (Linux
`PR_SET_PDEATHSIG`), so even a SIGKILL of the launcher leaves no orphans; on
SIGTERM/SIGINT the launcher stops them in reverse order (SIGTERM to each group,
SIGKILL after a grace period) and then whatever the middleware started.
"""

from __future__ import annotations

import asyncio
import contextlib
import ctypes
import logging
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable, Coroutine, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol, TypeVar

from cyborg.errors import CyborgError
from cyborg.home import home_dir
from cyborg.launch.catalog import MODULES
from cyborg.launch.plugins import parse_plugins
from cyborg.node.api import Node, Publisher

log = logging.getLogger("cyborg.launcher")
GRACE = 5.0
T = TypeVar("T")


def _die_with_parent() -> None:  # pragma: no cover - runs in the child before exec
    with contextlib.suppress(Exception):
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG


def spawn(argv: list[str], env: dict[str, str], *, quiet: bool = False) -> subprocess.Popen[bytes]:
    """A child in its own process group that dies with this process."""
    out = subprocess.DEVNULL if quiet else None
    return subprocess.Popen(
        argv,
        env=env,
        start_new_session=True,
        preexec_fn=_die_with_parent,
        stdout=out,
        stderr=out,
    )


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


def processes_in_namespace(holder: int) -> list[int]:
    """Every process in the network namespace of process `holder`, but the holder: a
    launcher killed before it stopped its children leaves them in sessions of their own,
    where only their namespace still knows them. Empty once the holder is gone."""
    try:
        ours = os.readlink(f"/proc/{holder}/ns/net")
    except OSError:
        return []
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit() or int(entry.name) == holder:
            continue
        with contextlib.suppress(OSError):
            if os.readlink(entry / "ns" / "net") == ours:
                found.append(int(entry.name))
    return found


class NodeProcess(Protocol):
    """One process's node on a middleware (RosProcess, Ros2Process)."""

    @property
    def node(self) -> Node: ...

    @property
    def loop(self) -> asyncio.AbstractEventLoop:
        """The loop the node runs on: a server of the process's own (the dashboard's) is
        started on it."""
        ...

    def run(self, coro: Coroutine[Any, Any, T]) -> T: ...

    def run_for(self, seconds: float) -> None: ...

    def run_until(
        self, predicate: Callable[[], bool], timeout: float, poll: float = ...
    ) -> bool: ...

    def run_forever(self) -> None: ...

    def shutdown(self) -> None: ...


class ProcessMiddleware(Protocol):
    """What the process launcher and the process scenarios need from a middleware."""

    label: str
    """For messages: 'ROS 1', 'ROS 2'."""
    python: str
    """The interpreter the children run with."""
    composes: bool
    """Whether one process can hold several nodes (ROS 2: yes; rospy: one node per process)."""

    @property
    def address(self) -> str:
        """Where the system runs, for the user (a master URI, a domain id)."""

    @property
    def run_info(self) -> dict[str, Any]:
        """How another process attaches to it (`cyborg.launch.run_file`'s system entry)."""

    def check(self) -> None:
        """Raise CyborgError (one line) when the middleware is not usable here."""

    def prepare(self, env: dict[str, str]) -> None:
        """Complete the children's environment (master URI, package paths...)."""

    def start_infrastructure(self, env: dict[str, str]) -> None:
        """Start what the nodes need before them (ROS 1: a master); CyborgError if it fails."""

    def stop_infrastructure(self) -> None: ...

    def set_sim_time(self, on: bool, env: dict[str, str]) -> None:
        """Tell every node to come (whether to follow `/clock`)."""

    def module_argv(self, module: str, node_args: Sequence[str]) -> list[str]:
        """The command that runs one module (catalog name or NODE=TARGET) as a node."""

    def clock_argv(self, speed: float, start: float) -> list[str]:
        """The command that runs the simulated clock publisher."""

    def clock_running(self) -> bool:
        """True once the clock publisher publishes `/clock`."""

    def ready_argv(
        self, node_names: Sequence[str], node_args: Sequence[str], since: float
    ) -> list[str] | None:
        """The command of a probe that prints one line once every state server of
        `node_names` is reachable (seconds since `since`, a monotonic time), or None."""

    def open_process(self, node_name: str, *, sim_time: bool | None, seed: int) -> NodeProcess:
        """This process as a node (CyborgError when that is impossible)."""

    def graph(self, process: NodeProcess) -> tuple[set[str], dict[str, int]]:
        """(fully qualified node names, subscriber count per topic) the middleware sees."""

    def publisher_ready(self, publisher: Publisher[Any], subscribers: int) -> bool:
        """True once `publisher` reaches every one of the `subscribers` known."""


@dataclass
class Child:
    name: str
    proc: subprocess.Popen[bytes]


@dataclass
class ProcessLauncher:
    middleware: ProcessMiddleware
    sim_time: bool = False
    speed: float = 1.0
    start_time: float | None = None
    modules: Sequence[str] | None = None
    node_args: Sequence[str] = ()
    """Extra arguments for every module's node (--behaviour, --add, --map, --seed)."""
    plugins: Sequence[str] = ()
    """A user's modules, `NODE=TARGET` (see cyborg.launch.plugins), each its own node."""
    compose: str | None = None
    """`--compose` groups (cyborg.launch.composition): the catalog's modules as nodes in
    few processes; None: one process per module. A user's module keeps its own process."""
    home: Path | None = None
    """CYBORG_HOME of the nodes (default: this process's home folder)."""
    report_ready: bool = False
    """Also start the middleware's readiness probe (`ros2 up`: the line 'ready in N s')."""
    children: list[Child] = field(default_factory=list)
    probe: subprocess.Popen[bytes] | None = None
    node_names: list[str] = field(default_factory=list)
    """The nodes the children run (one per module, composed or not)."""

    def __post_init__(self) -> None:
        if not self.speed >= 0:
            raise CyborgError(f"clock speed must not be negative, got {self.speed}")
        self.middleware.check()
        # a mistake in a plugin is found here, before anything starts
        self._plugin_specs = dict(zip(parse_plugins(self.plugins), self.plugins, strict=True))
        self.groups = self._groups()  # a wrong --compose too
        self.env = dict(os.environ)
        if self.home is not None:
            self.env["CYBORG_HOME"] = str(self.home)
        self.middleware.prepare(self.env)

    @property
    def address(self) -> str:
        return self.middleware.address

    def _spawn(self, name: str, argv: list[str]) -> Child:
        child = Child(name, spawn(argv, self.env))
        self.children.append(child)
        return child

    def start(self) -> None:
        started = time.monotonic()
        self.middleware.start_infrastructure(self.env)
        self.middleware.set_sim_time(bool(self.sim_time), self.env)
        if self.sim_time:
            start = time.time() if self.start_time is None else self.start_time
            self._spawn("clock", self.middleware.clock_argv(self.speed, start))
            self._wait_clock()
        self._reset_motivator()
        plugins = self._plugin_specs
        # here, not at the top: a module process imports this file, not the embedded system
        from cyborg.launch.embedded import ordered_modules, with_plugins

        specs = ordered_modules(self.modules) if self.groups is None else []
        for spec in with_plugins(specs, plugins):  # composed: a user's module first, alone
            argv = self.middleware.module_argv(plugins.get(spec, spec.name), self.node_args)
            self._spawn(spec.name, argv)
            self.node_names.append(spec.node_name)
        for group in self.groups or ():  # the controller's group last, as its process
            argv = self.middleware.module_argv(",".join(group), self.node_args)
            self._spawn("+".join(group), argv)
            self.node_names += [MODULES[name].node_name for name in group]
        argv_ready = self.middleware.ready_argv(self.node_names, self.node_args, started)
        if self.report_ready and argv_ready is not None:
            self.probe = spawn(argv_ready, self.env)

    def _groups(self) -> list[list[str]] | None:
        """The processes `compose` asks for (module names each), or None."""
        if self.compose is None:
            return None
        if not self.middleware.composes:
            raise CyborgError(
                f"{self.middleware.label} runs one node per process: --compose is for ROS 2"
            )
        from cyborg.launch.composition import parse_groups
        from cyborg.launch.embedded import ordered_modules

        groups = parse_groups(self.compose, [s.name for s in ordered_modules(self.modules)])
        return sorted(groups, key=lambda g: "controller" in g)  # its first goals find servers

    def _wait_clock(self, timeout: float = 30.0) -> None:
        """Modules start only once /clock runs: a node whose first tick came late would
        begin at time 0 and its timers would then race to catch up."""
        deadline = time.monotonic() + timeout
        while not self.middleware.clock_running():
            if self.dead() or time.monotonic() > deadline:
                self.stop()
                raise CyborgError("the simulated clock did not start")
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
                        print(self._exit_line(child), file=sys.stderr)
                time.sleep(0.1)
        finally:
            for sig, handler in previous.items():
                signal.signal(sig, handler)

    def _exit_line(self, child: Child) -> str:
        """What the user is told when a child ends: the modules a composed process took."""
        code = child.proc.returncode
        if self.groups is None or child.name not in {"+".join(g) for g in self.groups}:
            return f"cyborg: module {child.name} exited ({code})"
        gone = child.name.replace("+", ", ")
        return f"cyborg: process {child.name} exited ({code}); its modules are gone: {gone}"

    def stop(self) -> None:
        if self.probe is not None:
            stop_group(self.probe)
            self.probe = None
        for child in reversed(self.children):
            with contextlib.suppress(ProcessLookupError):
                if child.proc.poll() is None:
                    os.killpg(child.proc.pid, signal.SIGTERM)
        for child in reversed(self.children):
            stop_group(child.proc)
        self.children.clear()
        self.middleware.stop_infrastructure()

    def __enter__(self) -> ProcessLauncher:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()
