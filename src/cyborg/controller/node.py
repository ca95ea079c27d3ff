"""The controller node: runs a behaviour, starting and preempting modules' actions.

The thesis's controller, event-driven: on entering a state it writes
`/state_resources`, publishes `state_change`, sends the module's goal
(previous_state, event, current_state, EXECUTE) and waits for an outcome or a
valid event; a valid event cancels the running goal and waits (bounded) for
PREEMPTED before the next state is entered. Events are handled one at a time
from a FIFO, so events that arrive during a transition keep their order and are
judged against the state that is active when their turn comes. Every
transition is also published on `/cyborg_controller/transition` with its reason
and timings, and every dropped event on `/cyborg_controller/dropped_event` (a
Transition with no target states and the reason in `note`), so whoever sent it
can tell its user why nothing happened. At start, a state whose action server
does not answer within its `server_timeout` is named in a warning.
"""

from __future__ import annotations

import asyncio
import json
import logging
import re
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field

from cyborg import names
from cyborg.behaviour.change_request import (
    UNDO,
    BadRequest,
    ChangeRequest,
    ChangeResult,
    parse_request,
)
from cyborg.behaviour.diff import diff_behaviours
from cyborg.behaviour.dump import behaviour_to_text
from cyborg.behaviour.loader import load_behaviour_text
from cyborg.behaviour.model import OUTCOME_EVENTS, Behaviour
from cyborg.behaviour.problems import BehaviourError
from cyborg.controller.engine import StatechartEngine, Step
from cyborg.controller.runner import LeafRunner, Outcome, state_machine_client
from cyborg.controller.swap import SwapRefused, entry_configuration, kept_configuration
from cyborg.msgs.cyborg_controller import StateMachineGoal, SystemState, Transition
from cyborg.msgs.std_msgs import String
from cyborg.node.api import ActionClient, MessageInfo, Node
from cyborg.node.names import base_name
from cyborg.node.ratelimit import RateLimitedLog

EVENT_NAME = re.compile(r"^[a-z][a-z0-9_]{0,127}$")
SPIN_LIMIT = 1000
"""Transitions at one instant of the clock before the controller lets time pass."""
SPIN_PAUSE = 0.001
"""How long it then waits (seconds of the node's clock)."""
UNDO_DEPTH = 20
"""Live changes remembered for undo."""


@dataclass(slots=True)
class _Pending:
    event: str
    sender: str
    received_at: float
    outcome: Outcome | None = None
    change: ChangeRequest | None = None


@dataclass(slots=True)
class ControllerStats:
    transitions: int = 0
    dropped_invalid: int = 0
    dropped_malformed: int = 0
    abandoned_modules: int = 0
    max_queue: int = 0
    dropped_by_reason: dict[str, int] = field(default_factory=dict)


def state_resources(resources: dict[str, list[str]]) -> dict[str, str | list[str]]:
    """What `/state_resources` holds: the node's name where one node holds a resource (what
    the robot's original controller wrote, `{"trollface": "cyborg_conversation"}`, which a
    gatekeeper written for the robot compares as a string), the list where several do (a
    parallel state, or a state sharing its resource with a region)."""
    return {r: nodes[0] if len(nodes) == 1 else list(nodes) for r, nodes in resources.items()}


def join_states(names: tuple[str, ...]) -> str:
    """How SystemState names a configuration: the leaf, or leaves joined by '+'."""
    return "+".join(names)


class ControllerNode:
    """Drives `behaviour` on `node`. Call `start()`; the controller then runs by itself."""

    def __init__(self, node: Node, behaviour: Behaviour, *, queue_limit: int = 10_000) -> None:
        self.node = node
        self.behaviour = behaviour
        self.engine = StatechartEngine(behaviour)
        self.stats = ControllerStats()
        self._queue: deque[_Pending] = deque()
        self._queue_limit = queue_limit
        self._wakeup = asyncio.Event()
        self._runners: dict[str, LeafRunner] = {}
        self._clients: dict[str, ActionClient] = {}
        self._rl = RateLimitedLog(node.log)
        self._listeners: list[Callable[[Transition], None]] = []
        self._active_listeners: list[Callable[[LeafRunner], None]] = []
        self.history: deque[Transition] = deque(maxlen=1000)
        self._state_pub = node.publisher(names.STATE_CHANGE, SystemState, latch=True)
        self._resources_pub = node.publisher(names.STATE_RESOURCES_TOPIC, String, latch=True)
        self._resources_written: dict[str, str | list[str]] | None = None
        """The `/state_resources` parameter as last written: a transition between states
        with the same resources writes it no more (an XML-RPC call on ROS 1, a parameter
        change and two publications on ROS 2, on the way to the next goal)."""
        self._transition_pub = node.publisher(names.TRANSITION, Transition, latch=True)
        self._dropped_pub = node.publisher(names.DROPPED_EVENT, Transition)
        self._sub = node.subscribe(
            names.REGISTER_EVENT, String, self._on_event, queue_size=queue_limit
        )
        self._behaviour_pub = node.publisher(names.BEHAVIOUR, String, latch=True)
        self._changed_pub = node.publisher(names.BEHAVIOUR_CHANGED, String, latch=True)
        self._change_sub = node.subscribe(names.CHANGE_BEHAVIOUR, String, self._on_change)
        self._undo: list[Behaviour] = []
        self.revision = 0
        """How many live changes (undo included) the running behaviour is from the start."""
        self.changes: deque[ChangeResult] = deque(maxlen=100)
        """The last answers to change requests, in order (in-process tools and tests)."""
        self._task: asyncio.Task[None] | None = None
        self._current: tuple[str, ...] = ()
        self._transitioning = False
        self._instant = float("nan")
        self._at_instant = 0
        """Transitions made since the clock last moved (a cycle of instant modules)."""
        self.ready = asyncio.Event()

    # -- public ----------------------------------------------------------------
    def start(self) -> asyncio.Task[None]:
        if self._task is None:
            self._task = self.node.spawn(self._main(), name="controller")
        return self._task

    def on_transition(self, callback: Callable[[Transition], None]) -> None:
        """Call `callback(transition)` in-process after each transition (tests, tools)."""
        self._listeners.append(callback)

    def on_goal_active(self, callback: Callable[[LeafRunner], None]) -> None:
        self._active_listeners.append(callback)

    def active_leaves(self) -> tuple[str, ...]:
        """The leaves of the last entered configuration (during a preemption: the old one)."""
        return self._current

    @property
    def in_transition(self) -> bool:
        """True while exited modules are being preempted."""
        return self._transitioning

    def current_resources(self) -> dict[str, list[str]]:
        """Resource -> the nodes allowed to use it now (always lists; see `state_resources`)."""
        return self._resources(self.active_leaves())

    def post(self, event: str, sender: str = "") -> None:
        """Queue an event as if it arrived on register_event (in-process callers)."""
        self._enqueue(_Pending(event, sender or self.node.name, self.node.now()))

    @property
    def queue_length(self) -> int:
        return len(self._queue)

    # -- input -----------------------------------------------------------------
    def _on_event(self, msg: String, info: MessageInfo) -> None:
        event = msg.data
        if not EVENT_NAME.match(event):
            self.stats.dropped_malformed += 1
            self._rl.log(
                logging.WARNING,
                "malformed",
                "dropped malformed event %.60r (%d chars) from %s",
                event,
                len(event),
                info.sender,
            )
            self._publish_drop(event[:60], info.sender, f"{event[:60]!r} is not an event name")
            return
        if event in OUTCOME_EVENTS:
            self.stats.dropped_malformed += 1
            self._rl.log(
                logging.WARNING,
                "reserved",
                "dropped event %r from %s: outcomes are raised by the controller only",
                event,
                info.sender,
            )
            self._publish_drop(event, info.sender, f"{event} is raised by the controller only")
            return
        self._enqueue(_Pending(event, info.sender, self.node.now()))

    def _on_change(self, msg: String, info: MessageInfo) -> None:
        try:
            request = parse_request(msg.data)
        except BadRequest as exc:
            self._rl.log(logging.WARNING, "bad-change", "refused a behaviour change from %s: %s",
                         info.sender, exc)  # fmt: skip
            ident = _request_id(msg.data)
            self._answer(ChangeResult(ident, "", False, f"malformed request: {exc}"), info.sender)
            return
        self._enqueue(_Pending("", info.sender, self.node.now(), change=request))

    def request_change(self, request: ChangeRequest, sender: str = "") -> None:
        """Queue a live change as if it arrived on change_behaviour (in-process callers)."""
        self._enqueue(_Pending("", sender or self.node.name, self.node.now(), change=request))

    def _post_outcome(self, outcome: Outcome) -> None:
        self._enqueue(_Pending(outcome.event, self.node.name, self.node.now(), outcome=outcome))

    def _enqueue(self, pending: _Pending) -> None:
        if len(self._queue) >= self._queue_limit and pending.outcome is None:
            self.stats.dropped_malformed += 1
            self._rl.log(logging.WARNING, "overflow", "event queue full: dropped %r", pending.event)
            self._publish_drop(
                pending.event, pending.sender, "the controller's event queue is full"
            )
            return
        self._queue.append(pending)
        self.stats.max_queue = max(self.stats.max_queue, len(self._queue))
        self._wakeup.set()

    # -- the loop --------------------------------------------------------------
    def _cancel_leftover_goals(self) -> None:
        """Connect to every module now (no set-up cost on a state's first entry), and stop
        whatever a predecessor of this controller left running."""
        clients = [self._client(a) for a in sorted(set(self.behaviour.action_servers().values()))]
        for client in clients:
            try:
                client.cancel_all()
            except NotImplementedError:
                return

    def _publish_drop(self, event: str, sender: str, reason: str) -> None:
        self._dropped_pub.publish(
            Transition(
                event=event,
                sender=sender,
                from_states=self._current,
                to_states=(),
                stamp=self.node.now(),
                note=reason,
            )
        )

    async def _check_servers(self, only: set[str] | None = None) -> None:
        """Warn, once at start (and for the states a live change adds), about every state
        whose module's action server is not there: entering such a state would abort after
        its server_timeout, and without this warning nobody would know why until it
        happened."""
        by_action: dict[str, list[str]] = {}
        for state, action in sorted(self.behaviour.action_servers().items()):
            if only is None or state in only:
                by_action.setdefault(action, []).append(state)

        async def check(action: str, states: list[str]) -> None:
            client = self._client(action)
            timeout = max(self.behaviour.states[s].limits.server_timeout for s in states)
            if client.server_available or await client.wait_for_server(timeout):
                return
            for state in states:
                self.node.log.warning(
                    "state %s: its action server %s is not reachable (waited %g s); "
                    "entering %s will abort (is its module running, or its --plugin given?)",
                    state,
                    client.name,
                    timeout,
                    state,
                )

        await asyncio.gather(*(check(a, s) for a, s in by_action.items()))

    async def _main(self) -> None:
        self._cancel_leftover_goals()
        self.node.spawn(self._check_servers(), name="controller:check-servers")
        await asyncio.sleep(0)
        self._publish_behaviour()
        leaves = self.engine.start()
        self._enter(Step("", (), leaves, (), leaves), previous=(), pending=None, preempt=0.0)
        self.ready.set()
        while True:
            while not self._queue:
                self._wakeup.clear()
                await self._wakeup.wait()
            pending = self._queue.popleft()
            try:
                await self._process(pending)
            except asyncio.CancelledError:
                raise
            except Exception:
                self.node.log.exception("failed to process event %r", pending.event)
            if self._at_instant >= SPIN_LIMIT:
                await self._let_time_pass()

    async def _let_time_pass(self) -> None:
        """Modules that finish at once, in a cycle, would keep the controller busy forever:
        simulated time would stand still and a real CPU would spin. So after SPIN_LIMIT
        transitions without the clock moving, it pauses briefly (and says so)."""
        self._rl.log(
            logging.WARNING,
            "spin",
            "%d transitions without time passing (last: %s): a flood of events, or modules "
            "that finish at once in a cycle; pausing %.0f ms",
            self._at_instant,
            join_states(self._current),
            SPIN_PAUSE * 1000,
        )
        self._at_instant = 0
        await self.node.sleep(SPIN_PAUSE)

    async def _process(self, pending: _Pending) -> None:
        if pending.change is not None:
            await self._change(pending.change, pending.sender)
            return
        outcome = pending.outcome
        origin = None
        if outcome is not None:
            runner = self._runners.get(outcome.leaf)
            if runner is None or runner.token != outcome.token:
                return  # from a module that was already preempted
            origin = outcome.leaf
        before = self.engine.active_leaves()
        step = self.engine.fire(pending.event, origin=origin)
        if step is None:
            self.stats.dropped_invalid += 1
            key = f"invalid:{pending.event}"
            self.stats.dropped_by_reason[key] = self.stats.dropped_by_reason.get(key, 0) + 1
            self._rl.log(
                logging.INFO,
                key,
                "dropped event %r from %s: not valid in %s",
                pending.event,
                pending.sender,
                join_states(before),
            )
            if outcome is None:
                reason = f"{pending.event} is not valid in {join_states(before) or '(no state)'}"
                if pending.event not in self.behaviour.events():
                    reason += ": no state of the behaviour has it"
                self._publish_drop(pending.event, pending.sender, reason)
            else:
                # an outcome with no transition: the module is done, nothing runs it now
                self._runners.pop(outcome.leaf, None)
            return
        self._transitioning = True
        try:
            preempt = await self._exit(step, origin)
        finally:
            self._transitioning = False
        self._enter(step, previous=before, pending=pending, preempt=preempt)

    async def _exit(self, step: Step, origin: str | None) -> float:
        start = self.node.now()
        stops = []
        for leaf in step.exited_leaves:
            runner = self._runners.pop(leaf, None)
            if runner is not None and leaf != origin:
                stops.append(runner.stop())
            elif runner is not None:
                runner.stopping = True
        if stops:
            results = await asyncio.gather(*stops)
            self.stats.abandoned_modules += sum(1 for _, confirmed in results if not confirmed)
        return self.node.now() - start

    def _enter(
        self, step: Step, previous: tuple[str, ...], pending: _Pending | None, preempt: float
    ) -> None:
        node = self.node
        now_leaves = self._current = self.engine.active_leaves()
        event = pending.event if pending else ""
        resources = state_resources(self._resources(now_leaves))
        if resources != self._resources_written:
            node.set_param(names.STATE_RESOURCES, resources)
            self._resources_written = resources
        self._resources_pub.publish(String(json.dumps(resources)))
        from_name = join_states(step.exited_leaves)
        to_name = join_states(step.entered_leaves)
        self._state_pub.publish(SystemState(event, from_name, to_name))
        transition = Transition(
            event=event,
            sender=pending.sender if pending else node.name,
            from_states=previous,
            to_states=now_leaves,
            stamp=node.now(),
            queued_for=(node.now() - pending.received_at) if pending else 0.0,
            preempt_duration=preempt,
            note=pending.outcome.note if pending and pending.outcome else "",
        )
        self.history.append(transition)
        if pending is not None:
            self.stats.transitions += 1
        if transition.stamp == self._instant:
            self._at_instant += 1
        else:
            self._instant, self._at_instant = transition.stamp, 0
        self._transition_pub.publish(transition)
        node.log.info(
            "%s --%s--> %s (from %s)", from_name or "(start)", event, to_name, transition.sender
        )
        for leaf in step.entered_leaves:
            spec = self.behaviour.states[leaf]
            client = self._client(spec.action) if spec.action else None
            runner = LeafRunner(node, spec, client, self._post_outcome, self._goal_active)
            self._runners[leaf] = runner
            runner.start(
                StateMachineGoal(
                    previous_state=from_name, event=event, current_state=leaf, order="EXECUTE"
                )
            )
        for listener in self._listeners:
            try:
                listener(transition)
            except Exception:
                node.log.exception("transition listener failed")

    def _goal_active(self, runner: LeafRunner) -> None:
        for listener in self._active_listeners:
            listener(runner)

    def _client(self, action: str) -> ActionClient:
        client = self._clients.get(action)
        if client is None:
            client = self._clients[action] = state_machine_client(self.node, action)
        return client

    def _resources(self, leaves: tuple[str, ...]) -> dict[str, list[str]]:
        merged: dict[str, list[str]] = {}
        for leaf in leaves:
            for state in (leaf, *self.behaviour.ancestors(leaf)):
                for resource, nodes in self.behaviour.states[state].resources.items():
                    bucket = merged.setdefault(resource, [])
                    bucket.extend(base_name(n) for n in nodes if base_name(n) not in bucket)
        return merged

    # -- live changes ------------------------------------------------------------
    def _publish_behaviour(self) -> None:
        text = behaviour_to_text(self.behaviour)
        self._behaviour_pub.publish(String(json.dumps({"revision": self.revision, "text": text})))

    def _answer(self, result: ChangeResult, sender: str) -> None:
        self.changes.append(result)
        self._changed_pub.publish(String(result.to_json()))

    async def _change(self, request: ChangeRequest, sender: str) -> None:
        """Swap the behaviour between two transitions (never during a preemption: this runs
        from the event queue), keeping the active states and their goals when the new one
        has them, else entering `request.go_to`, else refusing with the reason."""
        old, leaves = self.behaviour, self._current
        stamp = self.node.now()

        def refuse(reason: str, problems: list[str] | None = None) -> None:
            self.node.log.warning("behaviour change from %s refused: %s", sender, reason)
            result = ChangeResult(request.id, request.op, False, reason, problems or [],
                                  active=list(leaves), revision=self.revision, stamp=stamp,
                                  sender=sender)  # fmt: skip
            self._answer(result, sender)

        if request.op == UNDO:
            if not self._undo:
                refuse("nothing to undo: the behaviour is the one the controller started with")
                return
            new = self._undo[-1]
        else:
            try:
                new = load_behaviour_text(request.text, request.name)
            except BehaviourError as exc:
                problems = [str(p) for p in exc.problems]
                refuse(f"the new behaviour has {len(problems)} problem(s); nothing changed",
                       problems)  # fmt: skip
                return
        go_to = None
        try:
            states = kept_configuration(old, new, leaves)
        except SwapRefused as exc:
            if request.go_to is None:
                refuse(f"{exc}; name a state to go to instead to change anyway")
                return
            try:
                states = entry_configuration(new, request.go_to)
            except SwapRefused as missing:
                refuse(str(missing))
                return
            go_to = request.go_to
        engine = StatechartEngine(new)
        if go_to is None:
            engine.start_at(states)
            self.behaviour, self.engine = new, engine
            resources = state_resources(self._resources(leaves))
            if resources != self._resources_written:
                self.node.set_param(names.STATE_RESOURCES, resources)
                self._resources_written = resources
                self._resources_pub.publish(String(json.dumps(resources)))
        else:
            out = Step("", leaves, (), leaves, ())
            self._transitioning = True
            try:
                preempt = await self._exit(out, None)
            finally:
                self._transitioning = False
            engine.start_at(states)
            self.behaviour, self.engine = new, engine
            entered = engine.active_leaves()
            self._enter(Step("", leaves, tuple(states), leaves, entered), previous=leaves,
                        pending=_Pending("", sender, stamp), preempt=preempt)  # fmt: skip
        if request.op == UNDO:
            self._undo.pop()
        else:
            self._undo = [*self._undo[-(UNDO_DEPTH - 1) :], old]
        self.revision += 1
        diff = diff_behaviours(old, new)
        self._publish_behaviour()
        self.node.log.info("behaviour changed by %s (revision %d)%s", sender, self.revision,
                           "".join(f"\n  {line}" for line in diff.lines()))  # fmt: skip
        self._answer(
            ChangeResult(
                request.id,
                request.op,
                True,
                f"entered {go_to}" if go_to else "",
                changes=diff.as_dict(),
                lines=diff.lines(),
                active=list(self._current),
                revision=self.revision,
                stamp=stamp,
                sender=sender,
            ),
            sender,
        )
        if diff.added_states:
            self.node.spawn(self._check_servers(set(diff.added_states)),
                            name="controller:check-new-servers")  # fmt: skip

    def shutdown(self) -> None:
        for runner in self._runners.values():
            runner.stopping = True
            if runner.goal is not None:
                runner.goal.cancel()
        self._runners.clear()
        if self._task is not None:
            self._task.cancel()


def _request_id(text: str) -> str:
    """The id of a request that could not be read, when it has one (so its sender hears)."""
    try:
        data = json.loads(text)
    except ValueError:
        return ""
    ident = data.get("id") if isinstance(data, dict) else None
    return ident[:200] if isinstance(ident, str) else ""
