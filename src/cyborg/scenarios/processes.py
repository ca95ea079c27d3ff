"""The thesis's scenarios with every module its own process, on any middleware.

`ProcessScenarioHandle` implements `cyborg.scenarios.handle.ScenarioHandle` on
a `ProcessLauncher` (the simulated clock process, `use_sim_time` for every
node): this process is the node `cyborg_scenario`, which records with the same
`Recorder` the embedded launcher uses and talks like a user
(`/text_from_speech`, `register_event`, ...). The clock is held at the
scenario's start time until every node is up and connected, then runs at
`speed` simulated seconds per second, so slow process start-up costs no
simulated time. The middleware (`cyborg.middleware.ros1.system.Ros1Middleware`, ...) is a
parameter; nothing here knows which one runs.

Limits: `set_time` jumps `/clock` for every node (periodic timers catch up on
the ticks they skipped); a run is not repeatable tick for tick, since the
processes are scheduled by the operating system.
"""

from __future__ import annotations

import asyncio
import datetime as dt
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from cyborg import names
from cyborg.errors import CyborgError
from cyborg.launch.catalog import MODULES
from cyborg.launch.processes import ProcessLauncher, ProcessMiddleware
from cyborg.launch.recorder import Recorder
from cyborg.msgs.cyborg_controller import EmotionalFeedback
from cyborg.msgs.std_msgs import Float64, String
from cyborg.names import CLOCK_SET_SPEED, CLOCK_SET_TIME
from cyborg.scenarios.handle import ScenarioHandle

DEFAULT_SPEED = 10.0
STARTUP_TIMEOUT = 90.0
"""Wall seconds every node gets to come up."""


class ProcessScenarioHandle(ScenarioHandle):
    def __init__(self, launcher: ProcessLauncher, speed: float = DEFAULT_SPEED) -> None:
        self.launcher = launcher
        self.middleware = launcher.middleware
        self.speed = speed
        self.process = self.middleware.open_process("cyborg_scenario", sim_time=True, seed=0)
        node = self.process.node
        self.recorder = Recorder(node)
        self.recorder.start_clock()
        self.transitions = self.recorder.transitions
        self.utterances = self.recorder.utterances
        self.emotions = self.recorder.emotions
        self.poses = self.recorder.poses
        self._text = node.publisher(names.TEXT_FROM_SPEECH, String)
        self._event = node.publisher(names.REGISTER_EVENT, String)
        self._set_emotion = node.publisher(names.SET_EMOTIONAL_STATE, String)
        self._set_values = node.publisher(names.SET_EMOTIONAL_VALUES, EmotionalFeedback)
        self._clock_time = node.publisher(CLOCK_SET_TIME, Float64)
        self._clock_speed = node.publisher(CLOCK_SET_SPEED, Float64)
        self._servers: list[Any] | None = None

    def start(self, modules: list[str], timeout: float = STARTUP_TIMEOUT) -> None:
        """Wait (wall time) until every module's node and our publishers are connected,
        then let the clock run."""
        wanted = {f"/{MODULES[name].node_name}" for name in modules}
        deadline = time.monotonic() + timeout
        ours = (self._text, self._event, self._set_emotion, self._clock_speed)
        while True:
            nodes, listeners = self.middleware.graph(self.process)
            # every subscriber the middleware knows of is connected to our publishers
            connected = all(
                self.middleware.publisher_ready(pub, listeners.get(pub.topic, 0)) for pub in ours
            )
            if wanted <= nodes and connected and self._servers_up(wanted):
                break
            dead = [c.name for c in self.launcher.dead()]
            if dead:
                raise CyborgError(f"module(s) {', '.join(dead)} exited during start-up")
            if time.monotonic() > deadline:
                missing = ", ".join(sorted(wanted - nodes)) or "connections"
                raise CyborgError(f"the system did not come up within {timeout:.0f} s: {missing}")
            time.sleep(0.1)
        time.sleep(1.0)  # subscriptions between the nodes settle (wall time: the clock is held)
        self._start_clock()

    def _servers_up(self, nodes: set[str]) -> bool:
        """Every action server of the behaviour's states that one of `nodes` serves is
        reachable: a node shows in the graph before its module has made its servers (the
        navigation module loads its map first), and the controller gives a server 5 s."""
        if self._servers is None:
            from cyborg.behaviour.loader import default_behaviour_path, load_behaviour
            from cyborg.msgs.cyborg_controller import StateMachineAction

            node = self.process.node
            states = load_behaviour(default_behaviour_path()).states.values()
            actions = {node.resolve(s.action) for s in states if s.action}
            self._servers = [
                node.action_client(a, StateMachineAction)
                for a in sorted(actions)
                if "/" + a.strip("/").split("/")[0] in nodes
            ]
        self.process.run(asyncio.sleep(0))  # what the clients heard (ROS 1: status) reaches them
        return all(client.server_available for client in self._servers)

    def _start_clock(self, attempts: int = 3, wait: float = 5.0) -> None:
        """Set the clock's speed and see it run: the one message could be lost to a
        subscription not matched yet (ROS 2), so it is sent again until /clock moves."""
        held_at = self.process.node.now()
        for _ in range(attempts):
            self._clock_speed.publish(Float64(self.speed))
            deadline = time.monotonic() + wait  # wall time: the node clock is held
            while time.monotonic() < deadline:
                if self.process.node.now() > held_at:  # /clock moves it, loop or not
                    return
                time.sleep(0.01)
        raise CyborgError(f"the simulated clock did not start within {attempts * wait:.0f} s")

    # -- ScenarioHandle ----------------------------------------------------------
    def say(self, text: str) -> None:
        self._text.publish(String(text))

    def send_event(self, name: str) -> None:
        self._event.publish(String(name))

    def set_time(self, when: dt.datetime) -> None:
        self._clock_time.publish(Float64(when.timestamp()))

    def set_emotion(self, name: str) -> None:
        self._set_emotion.publish(String(name))

    def run_for(self, seconds: float) -> None:
        self.process.run_for(seconds)

    def run_until(self, predicate: Callable[[], bool], timeout: float) -> bool:
        return self.process.run_until(predicate, timeout, poll=0.05)

    @property
    def state(self) -> str:
        return self.recorder.state

    @property
    def emotion(self) -> str:
        return self.recorder.emotion

    def now(self) -> float:
        return self.process.node.now()

    def close(self) -> None:
        self.process.shutdown()


def run_scenario_processes(
    name: str,
    middleware: ProcessMiddleware,
    seed: int = 0,
    speed: float = DEFAULT_SPEED,
    record: Callable[[dict[str, Any]], None] | None = None,
    compose: str | None = None,
) -> Any:
    """Run scenario `name` with every module in its own process (or, `compose`, in the
    groups `cyborg.launch.composition` makes); a ScenarioResult."""
    from cyborg.launch.embedded import ordered_modules
    from cyborg.scenarios.runner import keep_for_trace, play, prepare_home, scenario

    spec = scenario(name)
    if not speed > 0:
        raise CyborgError(f"speed must be positive, got {speed}")
    started = time.perf_counter()
    modules = [s.name for s in ordered_modules()]
    with tempfile.TemporaryDirectory(prefix="cyborg-process-scenario-") as tmp:
        home = Path(tmp)
        prepare_home(home, spec)
        start = (spec.start or dt.datetime.now()).timestamp()
        launcher = ProcessLauncher(
            middleware,
            sim_time=True,
            speed=0.0,  # held until every node is up
            start_time=start,
            node_args=["--seed", str(seed)],
            home=home,
            compose=compose,
        )
        trace: list[dict[str, Any]] = []
        try:
            launcher.start()
            handle = ProcessScenarioHandle(launcher, speed)
            try:
                handle.recorder.listen(keep_for_trace(trace))
                if record is not None:  # the same records as an embedded run's --log
                    handle.recorder.listen(record)
                handle.start(modules)
                return play(spec, handle, seed, started, trace)
            finally:
                handle.close()
        finally:
            launcher.stop()
