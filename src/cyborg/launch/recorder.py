"""Records what the running system does: state changes, events the controller dropped (with
the reason), emotion changes, utterances, speech heard, motivator decisions and base poses;
for `cyborg replay` also the PAD as it drifts (`pad`), lines finished (`spoken`), the base's
goals (`goal`), path states (`path_state`), whether emotions are switched on
(`emotions_enabled`, each time the emotion module reports it: the replay shows it)
and every live behaviour change, applied or refused, with what it changed
(`behaviour_change`).

A node of its own (`cyborg_recorder`) that only listens. Each record is kept in
a list (the scenario checks read them) and handed to every listener as a plain
dict (the demo's live view and its JSON-lines log). Poses are sampled: one
record when the robot moved 0.25 m or turned 15 degrees since the last one,
at most one per second (one held back by that is recorded when the second is
up), so a 10 Hz pose topic does not flood the log; PAD
values likewise, one record when a value moved 0.01 since the last one, at
most one per second. Record kinds are only ever added, never renamed: logs
are read back (`cyborg replay`).

The in-memory lists are bounded so that a robot (or a simulation) running for days
keeps a flat memory: a record older than `keep_s` (an hour of loop time) is
dropped, ten per cent of the window at a time, and so are the oldest tenth of a list
past `limit` (100,000) records; decisions keep the last `decision_limit` (1,000).
Listeners (the demo's live view, its `--log` file, the dashboard) see every record.
"""

from __future__ import annotations

import json
import math
from collections import deque
from collections.abc import Callable
from typing import Any

from cyborg import names
from cyborg.msgs.cyborg_controller import EmotionalState, Transition
from cyborg.msgs.geometry_msgs import Pose, PoseWithCovarianceStamped
from cyborg.msgs.std_msgs import Bool, String
from cyborg.names import BASE_GOAL, BASE_PATH_STATE, BASE_POSE, CUT, DECISION, SPEAKING, SPOKEN
from cyborg.node.api import MessageInfo, Node
from cyborg.node.names import base_name
from cyborg.scenarios.handle import EmotionRecord, PoseRecord, TransitionRecord, UtteranceRecord

PAD_STEP = 0.01
Listener = Callable[[dict[str, Any]], None]


KEEP_S = 3600.0
"""Seconds of loop time the in-memory records cover."""


def _append_bounded(records: list[Any], record: Any, limit: int) -> None:
    """Append, dropping the oldest tenth once `limit` is reached: a demo may run for days.

    (Listeners and the --log file see every record; only the in-memory copy is bounded.)"""
    records.append(record)
    if len(records) > limit:
        del records[: max(1, limit // 10)]


class _Window:
    """When each record of one list was made (loop time), to drop those past `keep_s`.

    The lists are edited in place only (scenario handles share them); a list emptied
    from outside (the soak's flush) is noticed by its length."""

    def __init__(self, keep_s: float) -> None:
        self.keep_s = keep_s
        self.times: deque[float] = deque()

    def append(self, records: list[Any], record: Any, limit: int, now: float) -> None:
        times = self.times
        _append_bounded(records, record, limit)
        times.append(now)
        while len(times) > len(records):  # cut by the count limit, or emptied from outside
            times.popleft()
        if now - times[0] > self.keep_s * 1.1:
            cutoff = now - self.keep_s
            old = 0
            while old < len(times) and times[old] < cutoff:
                old += 1
            del records[:old]
            for _ in range(old):
                times.popleft()


class Recorder:
    def __init__(
        self,
        node: Node,
        *,
        pose_distance: float = 0.25,
        pose_angle: float = math.radians(15),
        limit: int = 100_000,
        decision_limit: int = 1_000,
        keep_s: float = KEEP_S,
    ) -> None:
        self.node = node
        self.limit = limit
        self.keep_s = keep_s
        self._windows: dict[str, _Window] = {}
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
        self.behaviour_changes: list[dict[str, Any]] = []
        """Every answer to a live behaviour change, applied or refused (`behaviour_change`)."""
        self.state = ""
        self.emotion = "neutral"
        self.pad: tuple[float, float, float] = (0.0, 0.0, 0.0)
        self.pose: tuple[float, float, float] | None = None
        self._pose_due = False
        """A pose held back by the once-a-second limit waits for a call_later."""
        self._pad_logged: tuple[float, tuple[float, float, float]] | None = None
        self._listeners: list[Listener] = []
        self._t0 = node.loop.time()
        node.subscribe(names.TRANSITION, Transition, self._on_transition)
        node.subscribe(names.DROPPED_EVENT, Transition, self._on_dropped, queue_size=1000)
        node.subscribe(names.EMOTIONAL_STATE, EmotionalState, self._on_emotion, queue_size=1000)
        node.subscribe(SPEAKING, String, self._on_speaking)
        node.subscribe(CUT, String, self._on_cut)
        node.subscribe(SPOKEN, String, self._on_spoken)
        node.subscribe(BASE_GOAL, Pose, self._on_goal)
        node.subscribe(BASE_PATH_STATE, String, self._on_path_state)
        node.subscribe(names.TEXT_FROM_SPEECH, String, self._on_heard)
        node.subscribe(DECISION, String, self._on_decision)
        node.subscribe(BASE_POSE, PoseWithCovarianceStamped, self._on_pose, queue_size=1000)
        node.subscribe(names.BEHAVIOUR_CHANGED, String, self._on_behaviour_changed)
        node.subscribe(names.EMOTIONAL_CONTROLLER_STATUS, Bool, self._on_emotions_enabled)

    def _keep(self, name: str, record: Any, limit: int | None = None) -> None:
        """Append `record` to the list `name`, within the count and time bounds."""
        window = self._windows.get(name)
        if window is None:
            window = self._windows[name] = _Window(self.keep_s)
        window.append(getattr(self, name), record, limit or self.limit, self.node.loop.time())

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
        self._keep("transitions", record)
        self.state = target
        self._emit(
            "state",
            event=msg.event,
            from_state=source,
            to_state=target,
            sender=record.sender,
            note=msg.note,
        )

    def _on_behaviour_changed(self, msg: String, info: MessageInfo) -> None:
        try:
            answer = json.loads(msg.data)
        except ValueError:
            return
        if not isinstance(answer, dict):
            return
        fields = {
            "applied": bool(answer.get("applied")),
            "op": str(answer.get("op", "")),
            "sender": base_name(str(answer.get("sender", ""))),
            "reason": str(answer.get("reason", "")),
            "changes": [str(line) for line in answer.get("lines") or []],
            "problems": [str(p) for p in answer.get("problems") or []],
            "revision": answer.get("revision", 0),
            "active": "+".join(str(s) for s in answer.get("active") or []),
        }
        self._keep("behaviour_changes", fields, 1000)
        self._emit("behaviour_change", **fields)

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
            self._keep(
                "emotions", EmotionRecord(self.node.now(), self._time(), label, previous, pad)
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
        self._keep(
            "utterances", UtteranceRecord(self.node.now(), self._time(), msg.data, self.state)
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

    def _on_emotions_enabled(self, msg: Bool, info: MessageInfo) -> None:
        self._emit("emotions_enabled", on=bool(msg.data))

    def _on_cut(self, msg: String, info: MessageInfo) -> None:
        self._keep("cut", msg.data)
        self._emit("cut", text=msg.data, state=self.state)

    def _on_heard(self, msg: String, info: MessageInfo) -> None:
        self._keep("heard", msg.data)
        self._emit("heard", text=msg.data, state=self.state)

    def _on_decision(self, msg: String, info: MessageInfo) -> None:
        try:
            decision = json.loads(msg.data)
        except ValueError:
            return
        if not isinstance(decision, dict):
            return
        self._keep("decisions", decision, self.decision_limit)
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
        self._sample_pose()

    def _second_up(self) -> None:
        self._pose_due = False
        self._sample_pose()

    def _sample_pose(self) -> None:
        """Record the latest pose if it moved or turned enough since the last record; one
        that came within a second of it is recorded when the second is up. The base
        publishes a resting pose once (then every 10 s), so a pose held back here is
        not followed by another one soon, as at 10 Hz."""
        if self.pose is None:
            return
        x, y, yaw = self.pose
        now = self.node.now()
        if self.poses:
            last = self.poses[-1]
            turned = abs(math.remainder(yaw - last.yaw, math.tau))
            moved = math.hypot(x - last.x, y - last.y)
            if moved < self.pose_distance and turned < self.pose_angle:
                return
            if now - last.stamp < 1.0:
                if not self._pose_due:
                    self._pose_due = True
                    self.node.call_later(last.stamp + 1.0 - now, self._second_up)
                return
        self._keep("poses", PoseRecord(now, self._time(), x, y, yaw))
        self._emit("pose", x=round(x, 3), y=round(y, 3), yaw=round(math.degrees(yaw), 1))
