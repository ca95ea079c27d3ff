"""Records what the running system does: state changes, events the controller dropped (with
the reason), emotion changes, utterances, speech heard, motivator decisions and base poses;
for `cyborg replay` also the PAD as it drifts (`pad`), lines finished (`spoken`), the base's
goals (`goal`) and path states (`path_state`).

A node of its own (`cyborg_recorder`) that only listens. Each record is kept in
a list (the scenario checks read them) and handed to every listener as a plain
dict (the demo's live view and its JSON-lines log). Poses are sampled: one
record when the robot moved 0.25 m or turned 15 degrees since the last one,
at most one per second, so a 10 Hz pose topic does not flood the log; PAD
values likewise, one record when a value moved 0.01 since the last one, at
most one per second. Record kinds are only ever added, never renamed: logs
are read back (`cyborg replay`).
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from typing import Any

from cyborg.controller import topics
from cyborg.modules.speech import CUT_TOPIC, SPEAKING_TOPIC, SPOKEN_TOPIC
from cyborg.msgs.cyborg_controller import EmotionalState, Transition
from cyborg.msgs.geometry_msgs import Pose, PoseWithCovarianceStamped
from cyborg.msgs.std_msgs import String
from cyborg.node.api import MessageInfo, Node
from cyborg.node.names import base_name
from cyborg.scenarios.handle import EmotionRecord, PoseRecord, TransitionRecord, UtteranceRecord

DECISION_TOPIC = "/cyborg_motivator/decision"
POSE_TOPIC = "/rosarnl_node/amcl_pose"
GOAL_TOPIC = "/rosarnl_node/current_goal"
PATH_STATE_TOPIC = "/rosarnl_node/arnl_path_state"
PAD_STEP = 0.01
Listener = Callable[[dict[str, Any]], None]


def _append_bounded(records: list[Any], record: Any, limit: int) -> None:
    """Append, dropping the oldest tenth once `limit` is reached: a demo may run for days.

    (Listeners and the --log file see every record; only the in-memory copy is bounded.)"""
    records.append(record)
    if len(records) > limit:
        del records[: max(1, limit // 10)]


class Recorder:
    def __init__(
        self,
        node: Node,
        *,
        pose_distance: float = 0.25,
        pose_angle: float = math.radians(15),
        limit: int = 100_000,
        decision_limit: int = 2_000,
    ) -> None:
        self.node = node
        self.limit = limit
        self.decision_limit = decision_limit
        self.pose_distance = pose_distance
        self.pose_angle = pose_angle
        self.transitions: list[TransitionRecord] = []
        self.utterances: list[UtteranceRecord] = []
        self.emotions: list[EmotionRecord] = []
        self.poses: list[PoseRecord] = []
        self.decisions: list[dict[str, Any]] = []
        self.heard: list[str] = []
        self.cut: list[str] = []
        self.state = ""
        self.emotion = "neutral"
        self.pad: tuple[float, float, float] = (0.0, 0.0, 0.0)
        self.pose: tuple[float, float, float] | None = None
        self._pad_logged: tuple[float, tuple[float, float, float]] | None = None
        self._listeners: list[Listener] = []
        self._t0 = node.loop.time()
        node.subscribe(topics.TRANSITION, Transition, self._on_transition)
        node.subscribe(topics.DROPPED_EVENT, Transition, self._on_dropped, queue_size=1000)
        node.subscribe(topics.EMOTIONAL_STATE, EmotionalState, self._on_emotion, queue_size=1000)
        node.subscribe(SPEAKING_TOPIC, String, self._on_speaking)
        node.subscribe(CUT_TOPIC, String, self._on_cut)
        node.subscribe(SPOKEN_TOPIC, String, self._on_spoken)
        node.subscribe(GOAL_TOPIC, Pose, self._on_goal)
        node.subscribe(PATH_STATE_TOPIC, String, self._on_path_state)
        node.subscribe(topics.TEXT_FROM_SPEECH, String, self._on_heard)
        node.subscribe(DECISION_TOPIC, String, self._on_decision)
        node.subscribe(POSE_TOPIC, PoseWithCovarianceStamped, self._on_pose, queue_size=1000)

    def listen(self, listener: Listener) -> None:
        self._listeners.append(listener)

    def _time(self) -> str:
        return self.node.datetime().isoformat(timespec="seconds")

    def _emit(self, kind: str, **fields: Any) -> None:
        record = {"t": round(self.elapsed(), 3), "time": self._time(), "kind": kind}
        record.update(fields)
        for listener in self._listeners:
            try:
                listener(record)
            except Exception:
                self.node.log.exception("recorder listener failed")

    def start_clock(self) -> None:
        """Count record times (`t`) from now (loop time: setting the clock does not move it)."""
        self._t0 = self.node.loop.time()

    def elapsed(self) -> float:
        """Seconds since `start_clock` (the `t` of a record made now)."""
        return self.node.loop.time() - self._t0

    # -- inputs ----------------------------------------------------------------
    def _on_transition(self, msg: Transition, info: MessageInfo) -> None:
        source = "+".join(msg.from_states)
        target = "+".join(msg.to_states)
        record = TransitionRecord(
            msg.stamp, self._time(), msg.event, source, target, base_name(msg.sender)
        )
        _append_bounded(self.transitions, record, self.limit)
        self.state = target
        self._emit(
            "state",
            event=msg.event,
            from_state=source,
            to_state=target,
            sender=record.sender,
            note=msg.note,
        )

    def _on_dropped(self, msg: Transition, info: MessageInfo) -> None:
        self._emit(
            "dropped",
            event=msg.event,
            sender=base_name(msg.sender),
            state="+".join(msg.from_states),
            reason=msg.note,
        )

    def _on_emotion(self, msg: EmotionalState, info: MessageInfo) -> None:
        pad = (msg.current_pleasure, msg.current_arousal, msg.current_dominance)
        self.pad = pad
        label = msg.to_emotional_state
        if label != self.emotion or not self.emotions:
            previous, self.emotion = self.emotion, label
            _append_bounded(
                self.emotions,
                EmotionRecord(self.node.now(), self._time(), label, previous, pad),
                self.limit,
            )
            self._emit(
                "emotion",
                emotion=label,
                previous=previous,
                pad=[round(v, 3) for v in pad],
            )
            self._pad_logged = (self.node.now(), pad)
            return
        self._sample_pad(label, pad)

    def _sample_pad(self, label: str, pad: tuple[float, float, float]) -> None:
        if not all(math.isfinite(v) for v in pad):
            return
        now = self.node.now()
        if self._pad_logged is not None:
            stamp, last = self._pad_logged
            moved = max(abs(a - b) for a, b in zip(pad, last, strict=True))
            if now - stamp < 1.0 or moved < PAD_STEP:
                return
        self._pad_logged = (now, pad)
        self._emit("pad", emotion=label, pad=[round(v, 3) for v in pad])

    def _on_speaking(self, msg: String, info: MessageInfo) -> None:
        _append_bounded(
            self.utterances,
            UtteranceRecord(self.node.now(), self._time(), msg.data, self.state),
            self.limit,
        )
        self._emit("say", text=msg.data, state=self.state)

    def _on_spoken(self, msg: String, info: MessageInfo) -> None:
        self._emit("spoken", text=msg.data, state=self.state)

    def _on_goal(self, msg: Pose, info: MessageInfo) -> None:
        x, y, yaw = msg.position.x, msg.position.y, msg.orientation.yaw()
        if all(math.isfinite(v) for v in (x, y, yaw)):
            self._emit("goal", x=round(x, 3), y=round(y, 3), yaw=round(math.degrees(yaw), 1))

    def _on_path_state(self, msg: String, info: MessageInfo) -> None:
        self._emit("path_state", path_state=msg.data, sender=base_name(info.sender))

    def _on_cut(self, msg: String, info: MessageInfo) -> None:
        _append_bounded(self.cut, msg.data, self.limit)
        self._emit("cut", text=msg.data, state=self.state)

    def _on_heard(self, msg: String, info: MessageInfo) -> None:
        _append_bounded(self.heard, msg.data, self.limit)
        self._emit("heard", text=msg.data, state=self.state)

    def _on_decision(self, msg: String, info: MessageInfo) -> None:
        try:
            decision = json.loads(msg.data)
        except ValueError:
            return
        if not isinstance(decision, dict):
            return
        _append_bounded(self.decisions, decision, self.decision_limit)
        self._emit(
            "decision",
            state=decision.get("state"),
            chosen=decision.get("chosen"),
            reason=decision.get("reason"),
            emotion=decision.get("emotion"),
            stamp=decision.get("stamp"),
            pad=decision.get("pad"),
            candidates=decision.get("candidates"),
        )

    def _on_pose(self, msg: PoseWithCovarianceStamped, info: MessageInfo) -> None:
        pose = msg.pose.pose
        x, y = pose.position.x, pose.position.y
        yaw = pose.orientation.yaw()
        if not all(math.isfinite(v) for v in (x, y, yaw)):
            return
        self.pose = (x, y, yaw)
        now = self.node.now()
        if self.poses:
            last = self.poses[-1]
            turned = abs(math.remainder(yaw - last.yaw, math.tau))
            moved = math.hypot(x - last.x, y - last.y)
            if now - last.stamp < 1.0 or (moved < self.pose_distance and turned < self.pose_angle):
                return
        _append_bounded(self.poses, PoseRecord(now, self._time(), x, y, yaw), self.limit)
        self._emit("pose", x=round(x, 3), y=round(y, 3), yaw=round(math.degrees(yaw), 1))
