"""The bridge node: everything an operator tool shows, and the commands it may send.

Written on the node API, so it runs the same on the embedded middleware and on
ROS. It follows the controller (state changes and transitions), the emotion
system (keeping a PAD history), the motivator's decisions, what the robot says
and hears, and the base (pose, route, trail); it holds the behaviour graph.
Viewers read `snapshot()` once and then get every change as a list of
`(kind, data)` items through `add_listener`.
"""

from __future__ import annotations

import json
import logging
import math
import time
import uuid
from collections import deque
from collections.abc import Callable
from typing import Any

from cyborg import names
from cyborg.behaviour.change_request import change_log_line
from cyborg.behaviour.model import Behaviour
from cyborg.middleware.sim_loop import SimTimeLoop
from cyborg.msgs.cyborg_controller import (
    EmotionalFeedback,
    EmotionalState,
    SystemState,
    Transition,
)
from cyborg.msgs.geometry_msgs import Pose, PoseStamped, PoseWithCovarianceStamped
from cyborg.msgs.std_msgs import Bool, Empty, EmptyRequest, Float64, Header, String
from cyborg.names import (
    BASE_GOAL,
    BASE_PATH_STATE,
    BASE_POSE,
    CLOCK_SET_SPEED,
    CUT,
    DECISION,
    GO_TO,
    SPOKEN,
)
from cyborg.navigation.base_interface import ROSARNL
from cyborg.navigation.understanding import COMMAND as NAVIGATION_COMMAND
from cyborg.node.actions import ClientGoal
from cyborg.node.api import ActionClient, MessageInfo, Node, Publisher, ServiceError
from cyborg.node.names import base_name
from cyborg.tools import graph_view
from cyborg.tools.clock_control import ClockControl
from cyborg.tools.commands import (
    BaseGoal,
    ChangeBehaviour,
    Command,
    CommandError,
    GoToPlace,
    SendEvent,
    SendSpeech,
    SetEmotion,
    SetPad,
    SteerClock,
    StopBase,
    SwitchEmotions,
    parse_command,
)
from cyborg.tools.route import RouteProvider, RouteTracker
from cyborg.tools.state_stats import StateStats, describe

OUTCOMES = frozenset({"succeeded", "aborted"})
TRAIL_STEP_M = 0.15
"""A trail point is kept each time the robot has moved this far."""
CLOCK_EVERY_S = 0.25
"""Real seconds between two clock updates to viewers (the simulated clock on screen)."""

Item = tuple[str, Any]
Listener = Callable[[list[Item]], None]


def empty_state() -> dict[str, Any]:
    """The page's state before the first transition (the live bridge and replay)."""
    return {"previous": "", "event": "", "current": "", "active": [], "valid": []}


def empty_emotion() -> dict[str, Any]:
    """The page's emotion before the first emotional state."""
    return {"previous": "", "current": "", "pad": [0.0, 0.0, 0.0]}


class Bridge:
    """Run on a node of its own (e.g. `cyborg_dashboard`); see the module docstring."""

    def __init__(
        self,
        node: Node,
        *,
        behaviour: Behaviour | None = None,
        behaviour_error: str = "",
        geometry: dict[str, Any] | None = None,
        emotions: dict[str, tuple[float, float, float]] | None = None,
        route_provider: RouteProvider | None = None,
        arnl_map: Any = None,
        history: int = 2000,
        log_size: int = 300,
        trail_size: int = 2000,
    ) -> None:
        self.node = node
        self.behaviour = behaviour
        self.emotions = dict(emotions or {})
        self.geometry = geometry
        self._listeners: list[Listener] = []
        self.ack_listener: Callable[[dict[str, Any], float], None] | None = None
        """Called with a page's `ack` message and its arrival time (the latency benchmark)."""
        self.state, self.emotion = empty_state(), empty_emotion()
        self.last: tuple[str, str, str] | None = None
        self.emotions_enabled: bool | None = None
        self.pad_history: deque[list[Any]] = deque(maxlen=history)
        self.transitions: deque[dict[str, Any]] = deque(maxlen=log_size)
        self.decisions: deque[dict[str, Any]] = deque(maxlen=200)
        self.utterances: deque[dict[str, Any]] = deque(maxlen=log_size)
        self.log: deque[dict[str, Any]] = deque(maxlen=log_size)
        self.last_choice: dict[str, Any] | None = None
        """The newest decision that chose something: shown pinned above the stream."""
        self._utterance_ids = 0
        self.stats = StateStats(behaviour)
        self.states_info = describe(behaviour) if behaviour is not None else {}
        self.clock = ClockControl(node.loop, self._speed_publisher(node))
        self._clock_sent = 0.0
        self.pose: dict[str, float] | None = None
        self.goal: dict[str, float] | None = None
        self.path_state = ""
        self.route: list[list[float]] = []
        self.trail: deque[list[float]] = deque(maxlen=trail_size)
        self._routes = RouteTracker(route_provider, arnl_map)
        self.graph: dict[str, Any] = self._draw(behaviour, behaviour_error)
        self._pubs: dict[str, Publisher[Any]] = {
            "event": node.publisher(names.REGISTER_EVENT, String),
            "speech": node.publisher(names.TEXT_FROM_SPEECH, String),
            "emotion": node.publisher(names.SET_EMOTIONAL_STATE, String),
            "pad": node.publisher(names.SET_EMOTIONAL_VALUES, EmotionalFeedback),
            "switch": node.publisher(names.EMOTIONAL_CONTROLLER, String),
            "go": node.publisher(GO_TO, String),
        }
        self.base = ROSARNL
        """The base the map's direct goals and its stop button drive (the names: one place)."""
        self._base_client: ActionClient | None = None
        self._base_goal: ClientGoal[Any, Any, Any] | None = None
        self.base_goal: dict[str, Any] | None = None
        """The operator's direct goal and how it stands (the page shows it under the map)."""
        self._subs = [
            node.subscribe(names.STATE_CHANGE, SystemState, self._on_state_change),
            node.subscribe(names.TRANSITION, Transition, self._on_transition),
            node.subscribe(names.DROPPED_EVENT, Transition, self._on_dropped, queue_size=1000),
            node.subscribe(names.REGISTER_EVENT, String, self._on_event),
            node.subscribe(names.TEXT_FROM_SPEECH, String, self._on_heard),
            node.subscribe(names.EMOTIONAL_STATE, EmotionalState, self._on_emotion),
            node.subscribe(names.EMOTIONAL_CONTROLLER_STATUS, Bool, self._on_switch_status),
            node.subscribe(DECISION, String, self._on_decision),
            node.subscribe(names.TEXT_TO_SPEECH, String, self._on_say),
            node.subscribe(SPOKEN, String, self._on_spoken),
            node.subscribe(CUT, String, self._on_cut),
            node.subscribe(BASE_POSE, PoseWithCovarianceStamped, self._on_pose),
            node.subscribe(BASE_GOAL, Pose, self._on_goal),
            node.subscribe(BASE_PATH_STATE, String, self._on_path_state),
            node.subscribe(names.BEHAVIOUR, String, self._on_behaviour),
            node.subscribe(names.BEHAVIOUR_CHANGED, String, self._on_behaviour_changed),
        ]
        self._clock_timer = node.every(1.0, self._tick)

    @staticmethod
    def _draw(behaviour: Behaviour | None, error: str = "") -> dict[str, Any]:
        """The page's graph of `behaviour`: its SVG, or why there is none."""
        graph: dict[str, Any] = {"svg": "", "error": error}
        if behaviour is not None and not error:
            try:
                graph["svg"] = graph_view.render_svg(
                    graph_view.behaviour_to_dot(behaviour, compact=True)
                )
            except graph_view.GraphUnavailable as exc:
                graph["error"] = str(exc)
        return graph

    def _on_behaviour(self, msg: String, _info: MessageInfo) -> None:
        """A live change: draw, describe and judge by the behaviour the controller now runs
        (revision 0 is the one it started with, which this bridge was given)."""
        from cyborg.behaviour.change_request import running_behaviour
        from cyborg.behaviour.problems import BehaviourError

        try:
            behaviour = running_behaviour(msg.data)
        except (ValueError, KeyError, BehaviourError) as exc:
            self.node.log.warning("ignored an unreadable behaviour from the controller: %s", exc)
            return
        if behaviour is None:
            return
        self.behaviour = behaviour
        self.stats.behaviour = behaviour
        self.states_info = describe(behaviour)
        self.graph = self._draw(behaviour)
        self.state = {**self.state, "valid": self._valid_events(self.state.get("active", []))}
        self._emit(
            ("behaviour", {"graph": self.graph, "states": self.states_info}),
            ("state", self.state),
            ("highlight", self._highlight()),
        )

    def _on_behaviour_changed(self, msg: String, info: MessageInfo) -> None:
        try:
            answer = json.loads(msg.data)
            applied, lines = bool(answer["applied"]), [str(x) for x in answer.get("lines") or []]
            sender = "/" + base_name(str(answer.get("sender") or info.sender))
        except (ValueError, KeyError, TypeError, AttributeError):
            return
        text, level = change_log_line(
            str(answer.get("op") or ""), applied, answer.get("revision"),
            str(answer.get("reason") or ""), lines,
        )  # fmt: skip
        self._emit(self._log("behaviour", text, sender, level))

    @staticmethod
    def _speed_publisher(node: Node) -> Callable[[float], None] | None:
        """On ROS simulated time: a way to tell the clock process its speed."""
        if not isinstance(node.loop, SimTimeLoop):
            return None
        publisher = node.publisher(CLOCK_SET_SPEED, Float64)
        return lambda speed: publisher.publish(Float64(speed))

    # -- viewers -------------------------------------------------------------
    def add_listener(self, listener: Listener) -> None:
        self._listeners.append(listener)

    def remove_listener(self, listener: Listener) -> None:
        if listener in self._listeners:
            self._listeners.remove(listener)

    def now(self) -> float:
        return self.node.now()

    def snapshot(self) -> dict[str, Any]:
        """Everything, JSON-ready: what a viewer needs when it (re)connects."""
        return {
            "now": self.node.now(),
            "clock": self.clock.status(self.node.now()),
            "states": self.states_info,
            "state_stats": self.stats.snapshot(),
            "last_choice": self.last_choice,
            "state": self.state,
            "highlight": self._highlight(),
            "graph": self.graph,
            "emotion": self.emotion,
            "emotions_enabled": self.emotions_enabled,
            "emotion_names": ["neutral", *self.emotions],
            "events": sorted(self.behaviour.events() - OUTCOMES) if self.behaviour else [],
            "emotion_table": {k: list(v) for k, v in self.emotions.items()},
            "pad_history": list(self.pad_history),
            "transitions": list(self.transitions),
            "decisions": list(self.decisions),
            "utterances": list(self.utterances),
            "log": list(self.log),
            "map": self.geometry,
            "pose": self.pose,
            "goal": self.goal,
            "path_state": self.path_state,
            "route": self.route,
            "trail": list(self.trail),
            "base_goal": self.base_goal,
        }

    def download_svg(self) -> str:
        """The current graph with its highlights, as an SVG document."""
        if self.behaviour is None:
            raise graph_view.GraphUnavailable(self.graph["error"] or "no behaviour loaded")
        return graph_view.download_svg(self.behaviour, self.state["active"], self.last)

    def view_svg(self, collapsed: list[str]) -> str:
        if self.behaviour is None:
            raise graph_view.GraphUnavailable(self.graph["error"] or "no behaviour loaded")
        return graph_view.view_svg(self.behaviour, collapsed)

    def _emit(self, *items: Item) -> None:
        batch = list(items)
        for listener in list(self._listeners):
            try:
                listener(batch)
            except Exception:
                self.node.log.exception("bridge listener failed")

    def _log(self, kind: str, text: str, node: str = "", level: str = "info") -> Item:
        """A log line; `node` (who sent it) and `level` are what the page filters on."""
        entry = {"t": self.node.now(), "kind": kind, "text": text, "node": node, "level": level}
        self.log.append(entry)
        return ("log", entry)

    def _highlight(self) -> dict[str, Any]:
        if self.behaviour is None:
            return {"nodes": [], "clusters": [], "edge": None}
        return graph_view.highlight(self.behaviour, self.state["active"], self.last)

    # -- commands ------------------------------------------------------------
    def command(self, data: Any) -> str:
        """Check and carry out one JSON command; returns what was done, raises CommandError."""
        names = tuple(["neutral", *self.emotions]) if self.emotions else ()
        cmd = parse_command(data, names)
        if isinstance(cmd, SteerClock):
            try:
                done = self._steer(cmd)
            except ValueError as exc:
                raise CommandError(str(exc)) from None
            self.node.log.info("operator: %s", done)
            self._emit(self._log("command", done, self.node.name), self._clock_item())
            return done
        done = self._execute(cmd)
        if isinstance(cmd, ChangeBehaviour) and cmd.action == "check":
            return done  # a question, not a command: nothing to log
        self.node.log.info("operator: %s", done)
        self._emit(self._log("command", done, self.node.name))
        return done

    def _change_behaviour(self, cmd: ChangeBehaviour) -> str:
        """Check a fragment against the running behaviour (problems with the fragment's
        name and line), or send the change or an undo to the controller; its answer comes
        back on behaviour_changed and into the log."""
        from cyborg.behaviour.change_request import APPLY, ChangeRequest
        from cyborg.behaviour.diff import diff_behaviours
        from cyborg.behaviour.dump import behaviour_to_text
        from cyborg.behaviour.problems import BehaviourError
        from cyborg.tools.behaviour_change import undo_request, with_fragment

        if cmd.action == "undo":
            request = undo_request()
        elif cmd.action == "remove":
            request = self._removal(cmd.state, cmd.event)
        else:
            if self.behaviour is None:
                raise CommandError("no running behaviour is known here to add the fragment to")
            try:
                new = with_fragment(self.behaviour, cmd.text, cmd.name)
            except BehaviourError as exc:
                raise CommandError(
                    f"{cmd.name} is not valid here; nothing changed:\n{exc}"
                ) from None
            lines = diff_behaviours(self.behaviour, new).lines()
            summary = "\n".join(lines) or "no change to states or transitions"
            if cmd.action == "check":
                return f"{cmd.name} is valid here; applying it would change:\n{summary}"
            text = behaviour_to_text(new)
            request = ChangeRequest(uuid.uuid4().hex, APPLY, text, cmd.name, cmd.go_to)
        self.node.spawn(self._send_change(request), name="dashboard:behaviour-change")
        what = f"apply {cmd.name}"
        if cmd.action != "apply":
            what = (
                "undo the last change"
                if cmd.action == "undo"
                else f"remove {cmd.state} --{cmd.event}-->"
            )
        return f"asked the controller to {what}"

    def _removal(self, state: str, event: str) -> Any:
        """A request for the running behaviour without `state`'s transition `event`, checked
        here first (removing `aborted` from a module's state, say, is refused with why)."""
        import dataclasses

        from cyborg.behaviour.change_request import APPLY, ChangeRequest
        from cyborg.behaviour.dump import behaviour_to_text
        from cyborg.behaviour.loader import load_behaviour_text
        from cyborg.behaviour.problems import BehaviourError

        spec = self.behaviour.states.get(state) if self.behaviour is not None else None
        if self.behaviour is None or spec is None or event not in spec.transitions:
            raise CommandError(f"{state} has no transition {event} of its own to remove")
        kept = {e: t for e, t in spec.transitions.items() if e != event}
        states = {**self.behaviour.states, state: dataclasses.replace(spec, transitions=kept)}
        text = behaviour_to_text(dataclasses.replace(self.behaviour, states=states))
        name = f"the running behaviour without {state} --{event}-->"
        try:
            load_behaviour_text(text, "behaviour.yaml")
        except BehaviourError as exc:
            raise CommandError(f"{name} is not valid; nothing changed:\n{exc}") from None
        return ChangeRequest(uuid.uuid4().hex, APPLY, text, name)

    async def _send_change(self, request: Any) -> None:
        from cyborg.tools.behaviour_change import NoAnswer, send_change

        try:
            await send_change(self.node, request)  # the answer is logged as it arrives
        except NoAnswer as exc:
            self._emit(self._log("behaviour", f"behaviour change: {exc}", self.node.name, "error"))

    def _steer(self, cmd: SteerClock) -> str:
        if cmd.action == "pause":
            return self.clock.pause()
        if cmd.action == "resume":
            return self.clock.resume()
        if cmd.action == "step":
            assert cmd.value is not None
            return self.clock.step(cmd.value)
        return self.clock.set_speed(cmd.value)

    def _clock_item(self) -> Item:
        self._clock_sent = time.monotonic()
        return ("clock", self.clock.status(self.node.now()))

    def _tick(self) -> None:
        """The simulated clock for viewers, at most every CLOCK_EVERY_S real seconds."""
        if self._listeners and time.monotonic() - self._clock_sent >= CLOCK_EVERY_S:
            self._emit(self._clock_item())

    def _execute(self, cmd: Command) -> str:
        if isinstance(cmd, ChangeBehaviour):
            return self._change_behaviour(cmd)
        if isinstance(cmd, SendEvent):
            self._pubs["event"].publish(String(cmd.name))
            return f"sent event {cmd.name}"
        if isinstance(cmd, SendSpeech):
            self._pubs["speech"].publish(String(cmd.text))
            return f"sent speech text {cmd.text!r}"
        if isinstance(cmd, SetEmotion):
            self._pubs["emotion"].publish(String(cmd.name))
            return f"set emotion {cmd.name}"
        if isinstance(cmd, SetPad):
            self._pubs["pad"].publish(EmotionalFeedback(cmd.pleasure, cmd.arousal, cmd.dominance))
            return f"set PAD ({cmd.pleasure:+.2f}, {cmd.arousal:+.2f}, {cmd.dominance:+.2f})"
        if isinstance(cmd, GoToPlace):
            return self._go_to(cmd.place)
        if isinstance(cmd, BaseGoal):
            return self._drive_base(cmd.x, cmd.y)
        if isinstance(cmd, StopBase):
            return self._stop_base()
        assert isinstance(cmd, SwitchEmotions)
        self._pubs["switch"].publish(String("on" if cmd.on else "off"))
        return f"switched emotions {'on' if cmd.on else 'off'}"

    # -- the map as a control --------------------------------------------------
    def _place_names(self) -> list[str]:
        goals = (self.geometry or {}).get("goals") or []
        return [str(g.get("name")) for g in goals if g.get("name")]

    def _go_to(self, place: str) -> str:
        """Through the controller: the navigation module gets the place and sends
        `navigation_command`; refused here when the map has no such place or the
        behaviour would not take the command in the current state."""
        names = self._place_names()
        if names and place not in names:
            raise CommandError(f"no place '{place[:40]}' on the map; known: {', '.join(names)}")
        valid = self.state["valid"]
        if self.behaviour is not None and self.state["current"] and NAVIGATION_COMMAND not in valid:
            raise CommandError(
                f"{NAVIGATION_COMMAND} is not taken in {self.state['current']}: stop first, "
                "or send a direct base goal"
            )
        self._pubs["go"].publish(String(place))
        return f"asked navigation to go to {place} ({NAVIGATION_COMMAND})"

    def _drive_base(self, x: float, y: float) -> str:
        """Past the controller: a goal straight to the base's action server (a trip the
        navigation module runs is replaced, and its state aborts)."""
        bounds = (self.geometry or {}).get("bounds")
        if bounds is not None:
            x0, y0, x1, y1 = bounds
            if not (x0 <= x <= x1 and y0 <= y <= y1):
                raise CommandError(
                    f"({x:.2f}, {y:.2f}) is outside the map ({x0:g}..{x1:g} x {y0:g}..{y1:g} m)"
                )
        if self._base_client is None:
            self._base_client = self.node.action_client(
                self.base.move_action, self.base.action_type
            )
        if not self._base_client.server_available:
            raise CommandError(self.base.absent())
        target = PoseStamped(
            Header(stamp=self.node.now(), frame_id="map"), Pose.from_xy_yaw(x, y, 0.0)
        )
        previous = self._base_goal
        self._base_goal = self._base_client.send_goal(
            self.base.goal(target), on_status=self._on_base_status
        )
        if previous is not None and not previous.done:
            previous.cancel()
        self.base_goal = {"x": x, "y": y, "status": "sent", "text": ""}
        self._emit(("base_goal", self.base_goal))
        return f"sent the base to ({x:.2f}, {y:.2f})"

    def _on_base_status(self, handle: ClientGoal[Any, Any, Any]) -> None:
        if handle is not self._base_goal or self.base_goal is None:
            return
        status = handle.status.name.lower()
        self.base_goal = {**self.base_goal, "status": status, "text": handle.status_text}
        items: list[Item] = [("base_goal", self.base_goal)]
        if handle.done:
            x, y = self.base_goal["x"], self.base_goal["y"]
            text = f"base goal ({x:.2f}, {y:.2f}): {status}"
            if handle.status_text:
                text += f" ({handle.status_text[:120]})"
            items.append(self._log("base", text, self.node.name))
        self._emit(*items)

    def _stop_base(self) -> str:
        """The base stops: its stop service (the simulated Pioneer's, ARNL's), and the
        operator's own goal cancelled; with no stop service, every goal is cancelled."""
        if self._base_goal is not None and not self._base_goal.done:
            self._base_goal.cancel()
        service = self.base.stop_service
        if service is None:
            if self._base_client is None:
                self._base_client = self.node.action_client(
                    self.base.move_action, self.base.action_type
                )
            self._base_client.cancel_all()
            return f"cancelled every goal of {self.base.label}"
        self.node.spawn(self._call_stop(service), name="dashboard:stop-base")
        return f"stopping {self.base.label} ({service})"

    async def _call_stop(self, service: str) -> None:
        try:
            await self.node.call(service, Empty, EmptyRequest(), 5.0)
        except ServiceError as exc:
            self.node.log.warning("could not stop the base: %s", exc)
            self._emit(
                self._log("base", f"could not stop the base: {exc}", self.node.name, "error")
            )

    # -- controller ----------------------------------------------------------
    def _on_state_change(self, msg: SystemState, _info: MessageInfo) -> None:
        current = msg.to_system_state
        self.state = {
            **self.state,
            "previous": msg.from_system_state,
            "event": msg.event,
            "current": current,
        }
        if not self.state["active"] or "+" not in current:
            # until the Transition arrives (or without one, e.g. an old controller)
            leaves = [s for s in current.split("+") if s]
            if self.behaviour is None or all(s in self.behaviour.states for s in leaves):
                self.state["active"] = leaves
        self.state["valid"] = self._valid_events(self.state["active"])
        self._emit(("state", self.state), ("highlight", self._highlight()))

    def _on_transition(self, msg: Transition, info: MessageInfo) -> None:
        if self.behaviour is not None:
            self.last = graph_view.last_transition(self.behaviour, msg.from_states, msg.event)
        self.state = {
            **self.state,
            "active": list(msg.to_states),
            "valid": self._valid_events(msg.to_states),
        }
        entry = {
            "t": msg.stamp,
            "event": msg.event,
            "sender": msg.sender,
            "from": list(msg.from_states),
            "to": list(msg.to_states),
            "queued_for": msg.queued_for,
            "preempt": msg.preempt_duration,
            "note": msg.note,
        }
        self.transitions.append(entry)
        text = (
            f"{'+'.join(msg.from_states) or '(start)'} --{msg.event or 'start'}--> "
            f"{'+'.join(msg.to_states)}  ({msg.sender})"
        )
        if msg.event == "aborted" and msg.note:
            text += f": {msg.note}"
        level = "warning" if msg.event == "aborted" else "info"
        changed = self.stats.on_transition(msg.stamp, msg.event, msg.from_states, msg.to_states)
        self._emit(
            ("state", self.state),
            ("highlight", self._highlight()),
            ("transition", entry),
            ("state_stats", changed),
            self._log("transition", text, msg.sender, level),
        )

    def _valid_events(self, leaves: Any) -> list[str]:
        """Events the controller would take now (what the page offers as buttons)."""
        if self.behaviour is None:
            return []
        valid: set[str] = set()
        for leaf in leaves:
            if leaf in self.behaviour.states:
                valid.update(self.behaviour.transitions_of(leaf))
        return sorted(valid - OUTCOMES)

    def _on_dropped(self, msg: Transition, info: MessageInfo) -> None:
        """The controller dropped an event: the reason, in the log every viewer shows, and a
        `drop` item saying whether this bridge sent it (the reply to that command)."""
        text = f"dropped: {msg.note[:200]}  (from {msg.sender})"
        own = msg.sender.lstrip("/") == self.node.name.lstrip("/")
        drop = {"event": msg.event, "reason": msg.note[:200], "sender": msg.sender, "own": own}
        self._emit(self._log("dropped", text, msg.sender, "warning"), ("drop", drop))

    def _on_event(self, msg: String, info: MessageInfo) -> None:
        self._emit(self._log("event", f"{msg.data[:80]}  from {info.sender}", info.sender))

    # -- emotion -------------------------------------------------------------
    def _on_emotion(self, msg: EmotionalState, _info: MessageInfo) -> None:
        pad = [msg.current_pleasure, msg.current_arousal, msg.current_dominance]
        if not all(math.isfinite(v) for v in pad):
            self.node.log.warning("ignored an emotional state with a non-finite PAD: %s", pad)
            return
        self.emotion = {
            "previous": msg.from_emotional_state,
            "current": msg.to_emotional_state,
            "pad": pad,
        }
        sample = [self.node.now(), *pad, msg.to_emotional_state]
        self.pad_history.append(sample)
        items: list[Item] = [("emotion", self.emotion), ("pad", sample)]
        if msg.from_emotional_state != msg.to_emotional_state:
            items.append(
                self._log(
                    "emotion",
                    f"{msg.from_emotional_state or '?'} -> {msg.to_emotional_state}",
                    _info.sender,
                )
            )
        self._emit(*items)

    def _on_switch_status(self, msg: Bool, _info: MessageInfo) -> None:
        self.emotions_enabled = msg.data
        self._emit(("emotions_enabled", msg.data))

    # -- motivator -----------------------------------------------------------
    def _on_decision(self, msg: String, info: MessageInfo) -> None:
        try:
            decision = json.loads(msg.data)
        except ValueError:
            self.node.log.warning("ignored a decision from %s that is not JSON", info.sender)
            return
        if not isinstance(decision, dict):
            self.node.log.warning("ignored a decision from %s that is not an object", info.sender)
            return
        self.decisions.append(decision)
        if decision.get("chosen"):
            self.last_choice = decision
        self._emit(("decision", decision))

    # -- speech --------------------------------------------------------------
    def _utterance(self, kind: str, text: str, status: str) -> None:
        self._utterance_ids += 1
        entry = {
            "t": self.node.now(),
            "kind": kind,
            "text": text,
            "id": self._utterance_ids,
            "status": status,
        }
        self.utterances.append(entry)
        self._emit(("utterance", entry))

    def _settle(self, text: str, status: str) -> None:
        """A line the robot was told to say has been spoken or cut off: the same entry
        changes its label (`utterance_status`), so nothing is shown twice."""
        for entry in reversed(self.utterances):
            if entry["kind"] == "say" and entry["status"] == "said" and entry["text"] == text:
                entry["status"] = status
                self._emit(("utterance_status", {"id": entry["id"], "status": status}))
                return
        self._utterance("spoken" if status == "spoken" else "say", text, status)

    def _on_say(self, msg: String, _info: MessageInfo) -> None:
        self._utterance("say", msg.data, "said")

    def _on_spoken(self, msg: String, _info: MessageInfo) -> None:
        self._settle(msg.data, "spoken")

    def _on_cut(self, msg: String, _info: MessageInfo) -> None:
        self._settle(msg.data, "cut off")

    def _on_heard(self, msg: String, _info: MessageInfo) -> None:
        self._utterance("heard", msg.data, "heard")

    # -- base ----------------------------------------------------------------
    def _on_pose(self, msg: PoseWithCovarianceStamped, _info: MessageInfo) -> None:
        pose = msg.pose.pose
        x, y, yaw = pose.position.x, pose.position.y, pose.orientation.yaw()
        if not all(math.isfinite(v) for v in (x, y, yaw)):
            return
        self.pose = {"x": x, "y": y, "yaw": yaw}
        items: list[Item] = [("pose", self.pose)]
        if not self.trail or math.dist(self.trail[-1], (x, y)) >= TRAIL_STEP_M:
            point = [round(x, 3), round(y, 3)]
            self.trail.append(point)
            items.append(("trail", point))
        route = [[round(a, 3), round(b, 3)] for a, b in self._routes.route((x, y))]
        if route != self.route:
            self.route = route
            items.append(("route", route))
        self._emit(*items)

    def _on_goal(self, msg: Pose, _info: MessageInfo) -> None:
        self.goal = {"x": msg.position.x, "y": msg.position.y, "yaw": msg.orientation.yaw()}
        here = None if self.pose is None else (self.pose["x"], self.pose["y"])
        self._routes.on_goal(here, (self.goal["x"], self.goal["y"]))
        self._emit(("goal", self.goal))

    def _on_path_state(self, msg: String, _info: MessageInfo) -> None:
        self.path_state = msg.data
        self._routes.on_path_state(msg.data)
        self._emit(("path_state", msg.data), self._log("base", msg.data, _info.sender))

    def close(self) -> None:
        self._clock_timer.cancel()
        for sub in self._subs:
            sub.close()
        for pub in self._pubs.values():
            pub.close()
        if self._base_client is not None:
            self._base_client.close()
        self._listeners.clear()


def quiet_loggers() -> None:
    """uvicorn's access log would print a line per request into the operator's terminal."""
    logging.getLogger("uvicorn.access").setLevel(logging.WARNING)
