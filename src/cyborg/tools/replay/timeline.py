"""A recorded run as the dashboard would have shown it at any moment.

`Timeline.snapshot(index)` folds the records up to and including `index` into
the same snapshot the live bridge sends (`cyborg.tools.bridge.Bridge.snapshot`),
so the page draws a replay with the code that draws a live run. The cursor is
a record index, not only a time: the controller often makes two transitions
in the same millisecond (`navigation_moving --succeeded--> navigation_talking
--succeeded--> idle`), and stepping to the first must show its state.
"""

from __future__ import annotations

import bisect
import copy
import math
from collections import deque
from collections.abc import Sequence
from typing import Any

from cyborg.behaviour.change_request import change_log_line
from cyborg.behaviour.model import Behaviour
from cyborg.tools import graph_view
from cyborg.tools.bridge import empty_emotion, empty_state
from cyborg.tools.replay.log_file import LogRecords
from cyborg.tools.state_stats import StateStats, describe

OUTCOMES = frozenset({"succeeded", "aborted"})
LOG_SIZE = 300
PAD_SIZE = 2000
DECISIONS = 200
TRAIL_SIZE = 2000
CHECKPOINT_EVERY = 5_000
"""Records between two kept folds, at least: a seek anywhere folds at most this many
records (about 25 ms), never the whole log from its start."""
MAX_CHECKPOINTS = 48
"""Kept folds, at most (one is about 2 MB: its decisions, PAD history, trail and log):
a log of more than 240,000 records spaces them wider (a 512 MB log, some 3 million
records, folds up to 65,000 on a seek)."""


class Timeline:
    def __init__(
        self,
        records: Sequence[dict[str, Any]],
        *,
        epoch: float,
        behaviour: Behaviour | None,
        graph: dict[str, Any],
        geometry: dict[str, Any] | None,
        emotions: dict[str, tuple[float, float, float]],
    ) -> None:
        times, states = [], []
        for i, record in enumerate(records):  # one pass: a LogRecords parses as it goes
            times.append(float(record["t"]))
            if record["kind"] == "state":
                states.append(i)
        order = sorted(range(len(times)), key=times.__getitem__)  # stable: file order kept
        if order != list(range(len(times))):
            records = _reordered(records, order)
            place = {old: new for new, old in enumerate(order)}
            states = sorted(place[i] for i in states)
            times = [times[i] for i in order]
        self.records = records
        self.times = times
        self.epoch = epoch
        self.behaviour = behaviour
        self.graph = graph
        self.geometry = geometry
        self.emotions = emotions
        self.transitions = states
        self._marks = [[self.times[i], i] for i in self.transitions]
        """The slider's transition marks: made once (a long log has tens of thousands)."""
        self._fold: _Fold | None = None
        self._folded = -1
        """The fold kept between snapshots: playing forward folds only the new records."""
        self.checkpoint_every = max(CHECKPOINT_EVERY, -(-len(times) // MAX_CHECKPOINTS))
        """Records between two kept folds: the most a seek folds."""
        self._checkpoints = self._fold_checkpoints()
        """`_checkpoints[k]`: the fold after the first (k + 1) * checkpoint_every records."""

    def _fold_checkpoints(self) -> list[_Fold]:
        """Fold the whole log once, at load, keeping a copy every `checkpoint_every`
        records: the page's seeks then never hold the server's loop for a long fold."""
        kept: list[_Fold] = []
        fold = _Fold(self)
        for i, record in enumerate(self.records):
            if i and i % self.checkpoint_every == 0:
                kept.append(fold.copy())
            fold.apply(record)
        return kept

    @property
    def start(self) -> float:
        return self.times[0]

    @property
    def end(self) -> float:
        return self.times[-1]

    def index_at(self, t: float) -> int:
        """The last record at or before `t` (-1 before the first)."""
        return bisect.bisect_right(self.times, t) - 1

    def first_index(self, kind: str, **fields: Any) -> int | None:
        for i, record in enumerate(self.records):
            if record["kind"] == kind and all(record.get(k) == v for k, v in fields.items()):
                return i
        return None

    def snapshot(self, index: int, t: float | None = None) -> dict[str, Any]:
        """What the page shows after record `index` (at time `t`, by default that record's)."""
        index = max(-1, min(index, len(self.records) - 1))
        if t is None:
            t = self.times[index] if index >= 0 else self.start
        if self._fold is None or not 0 <= index - self._folded <= self.checkpoint_every:
            self._fold, self._folded = self._nearest_fold(index)
        fold = self._fold
        for record in self.records[self._folded + 1 : index + 1]:
            fold.apply(record)
        self._folded = index
        now = self.epoch + t
        return fold.snapshot(now) | {
            "now": now,
            "clock": {"now": now, "controllable": False, "paused": False, "speed": 1.0},
            "replay": {
                "start": self.start,
                "end": self.end,
                "t": t,
                "index": index,
                "epoch": self.epoch,
                "transitions": self._marks,
            },
        }

    def _nearest_fold(self, index: int) -> tuple[_Fold, int]:
        """A fresh copy of the last kept fold at or before `index`, and its last record."""
        every = self.checkpoint_every
        k = min((index + 1) // every, len(self._checkpoints))
        if k == 0:
            return _Fold(self), -1
        return self._checkpoints[k - 1].copy(), k * every - 1


def _reordered(records: Sequence[dict[str, Any]], order: list[int]) -> Sequence[dict[str, Any]]:
    if isinstance(records, LogRecords):
        return records.reordered(order)  # still lines
    return [records[i] for i in order]


class _Fold:
    """The state of the page, built record by record."""

    def __init__(self, timeline: Timeline) -> None:
        self.tl = timeline
        self.b = timeline.behaviour
        self.state, self.emotion = empty_state(), empty_emotion()
        self.last: tuple[str, str, str] | None = None
        self.pad_history: deque[list[Any]] = deque(maxlen=PAD_SIZE)
        self.transitions: deque[dict[str, Any]] = deque(maxlen=LOG_SIZE)
        self.decisions: deque[dict[str, Any]] = deque(maxlen=DECISIONS)
        self.last_choice: dict[str, Any] | None = None
        self.utterances: deque[dict[str, Any]] = deque(maxlen=LOG_SIZE)
        self.log: deque[dict[str, Any]] = deque(maxlen=LOG_SIZE)
        self.pose: dict[str, float] | None = None
        self.goal: dict[str, float] | None = None
        self.path_state = ""
        self.emotions_enabled: bool | None = None
        """As recorded (`emotions_enabled` records); None in a log from before they were."""
        self.trail: deque[list[float]] = deque(maxlen=TRAIL_SIZE)
        self.stats = StateStats(self.b)
        self._ids = 0

    def copy(self) -> _Fold:
        """An independent copy; the timeline, its behaviour and tables stay shared."""
        shared = {id(self.tl): self.tl, id(self.b): self.b}
        return copy.deepcopy(self, shared)

    def apply(self, r: dict[str, Any]) -> None:
        handler = getattr(self, "_on_" + r["kind"], None)
        if handler is not None:
            handler(r, self.tl.epoch + float(r["t"]))

    def _log(self, t: float, kind: str, text: str, node: str = "", level: str = "info") -> None:
        self.log.append({"t": t, "kind": kind, "text": text, "node": node, "level": level})

    def _on_state(self, r: dict[str, Any], t: float) -> None:
        before = [s for s in str(r.get("from_state") or "").split("+") if s]
        after = [s for s in str(r.get("to_state") or "").split("+") if s]
        event = str(r.get("event") or "")
        sender = str(r.get("sender") or "")
        node = "/" + sender if sender and not sender.startswith("/") else sender
        if self.b is not None:
            self.last = graph_view.last_transition(self.b, before, event)
        self.state = {
            "previous": "+".join(before),
            "event": event,
            "current": "+".join(after),
            "active": after,
            "valid": self._valid(after),
        }
        self.stats.on_transition(t, event, before, after)
        entry = {"t": t, "event": event, "sender": node, "from": before, "to": after}
        self.transitions.append(entry)
        source = "+".join(before) or "(start)"
        text = f"{source} --{event or 'start'}--> {'+'.join(after)}  ({node})"
        note = r.get("note")
        if event == "aborted" and note:
            text += f": {note}"
        self._log(t, "transition", text, node, "warning" if event == "aborted" else "info")

    def _valid(self, leaves: list[str]) -> list[str]:
        if self.b is None:
            return []
        valid: set[str] = set()
        for leaf in leaves:
            if leaf in self.b.states:
                valid.update(self.b.transitions_of(leaf))
        return sorted(valid - OUTCOMES)

    def _on_behaviour_change(self, r: dict[str, Any], t: float) -> None:
        listed = r.get("changes")
        text, level = change_log_line(
            str(r.get("op") or ""), bool(r.get("applied")), r.get("revision"),
            str(r.get("reason") or ""), listed if isinstance(listed, list) else [],
        )  # fmt: skip
        self._log(t, "behaviour", text, "/" + str(r.get("sender") or ""), level)

    def _on_emotions_enabled(self, r: dict[str, Any], t: float) -> None:
        on = r.get("on")
        if isinstance(on, bool):
            self.emotions_enabled = on

    def _on_dropped(self, r: dict[str, Any], t: float) -> None:
        sender = "/" + str(r.get("sender") or "")
        text = f"dropped: {str(r.get('reason') or '')[:200]}  (from {sender})"
        self._log(t, "dropped", text, sender, "warning")

    def _pad(self, r: dict[str, Any], t: float) -> list[float] | None:
        pad = r.get("pad")
        if not isinstance(pad, list) or len(pad) != 3:
            return None
        try:
            values = [float(v) for v in pad]
        except (TypeError, ValueError):
            return None
        if not all(math.isfinite(v) for v in values):
            return None
        label = str(r.get("emotion") or "")
        self.emotion = {**self.emotion, "current": label, "pad": values}
        self.pad_history.append([t, *values, label])
        return values

    def _on_emotion(self, r: dict[str, Any], t: float) -> None:
        if self._pad(r, t) is None:
            return
        previous = str(r.get("previous") or "")
        self.emotion["previous"] = previous
        if previous != r.get("emotion"):
            self._log(t, "emotion", f"{previous or '?'} -> {r.get('emotion')}")

    def _on_pad(self, r: dict[str, Any], t: float) -> None:
        self._pad(r, t)

    def _on_decision(self, r: dict[str, Any], t: float) -> None:
        decision = {k: v for k, v in r.items() if k not in ("t", "time", "kind")}
        decision.setdefault("stamp", t)
        if decision.get("stamp") is None:
            decision["stamp"] = t
        self.decisions.append(decision)
        if decision.get("chosen"):
            self.last_choice = decision

    def _utterance(self, t: float, kind: str, text: str, status: str) -> None:
        self._ids += 1
        self.utterances.append(
            {"t": t, "kind": kind, "text": text, "id": self._ids, "status": status}
        )

    def _settle(self, t: float, text: str, status: str) -> None:
        for entry in reversed(self.utterances):
            if entry["kind"] == "say" and entry["status"] == "said" and entry["text"] == text:
                entry["status"] = status
                return
        self._utterance(t, "spoken" if status == "spoken" else "say", text, status)

    def _on_say(self, r: dict[str, Any], t: float) -> None:
        self._utterance(t, "say", str(r.get("text") or ""), "said")

    def _on_spoken(self, r: dict[str, Any], t: float) -> None:
        self._settle(t, str(r.get("text") or ""), "spoken")

    def _on_cut(self, r: dict[str, Any], t: float) -> None:
        self._settle(t, str(r.get("text") or ""), "cut off")

    def _on_heard(self, r: dict[str, Any], t: float) -> None:
        self._utterance(t, "heard", str(r.get("text") or ""), "heard")

    def _on_pose(self, r: dict[str, Any], t: float) -> None:
        try:
            x, y = float(r["x"]), float(r["y"])
            yaw = math.radians(float(r.get("yaw") or 0.0))  # the recorder writes degrees
        except (KeyError, TypeError, ValueError):
            return
        if not all(math.isfinite(v) for v in (x, y, yaw)):
            return
        self.pose = {"x": x, "y": y, "yaw": yaw}
        self.trail.append([round(x, 3), round(y, 3)])

    def _on_goal(self, r: dict[str, Any], t: float) -> None:
        try:
            self.goal = {
                "x": float(r["x"]),
                "y": float(r["y"]),
                "yaw": math.radians(float(r.get("yaw") or 0.0)),
            }
        except (KeyError, TypeError, ValueError):
            return

    def _on_path_state(self, r: dict[str, Any], t: float) -> None:
        self.path_state = str(r.get("path_state") or "")
        if self.path_state in ("REACHED_GOAL", "FAILED_MOVE", "ABORTED_PATHPLAN"):
            self.goal = None
        sender = "/" + str(r.get("sender") or "")
        self._log(t, "base", self.path_state, sender)

    def snapshot(self, now: float) -> dict[str, Any]:
        b = self.b
        highlight = (
            graph_view.highlight(b, self.state["active"], self.last)
            if b is not None
            else {"nodes": [], "clusters": [], "edge": None}
        )
        return {
            "state": self.state,
            "highlight": highlight,
            "graph": self.tl.graph,
            "states": describe(b) if b is not None else {},
            "state_stats": self.stats.snapshot(),
            "last_choice": self.last_choice,
            "emotion": self.emotion,
            "emotions_enabled": self.emotions_enabled,
            "emotion_names": ["neutral", *self.tl.emotions],
            "events": sorted(b.events() - OUTCOMES) if b is not None else [],
            "emotion_table": {k: list(v) for k, v in self.tl.emotions.items()},
            "pad_history": list(self.pad_history),
            "transitions": list(self.transitions),
            "decisions": list(self.decisions),
            "utterances": list(self.utterances),
            "log": list(self.log),
            "map": self.tl.geometry,
            "pose": self.pose,
            "goal": self.goal,
            "path_state": self.path_state,
            "route": [],
            "trail": list(self.trail),
        }
