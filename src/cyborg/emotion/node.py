"""The emotion system as a node: feedback in, the emotional state out.

Topics and services (absolute names, the robot's own):

- in  `/cyborg_controller/emotional_feedback` (EmotionalFeedback, deltas)
- out `/cyborg_controller/emotional_state` (EmotionalState, latched, on every update)
- service `/cyborg_controller/get_emotional_state` (EmotionalStateService)
- in  `/cyborg_controller/set_emotional_state` (String: an emotion name; PAD := its prototype)
- in  `/cyborg_controller/set_emotional_values` (EmotionalFeedback read as absolute PAD)
- in  `/cyborg_controller/emotional_controller` (String "on"/"off"), and the same on
  `/cyborg_controller/emotional_controler` (sic), the original controller's spelling
- out `/cyborg_controller/emotional_controller_status` (Bool, latched)

While switched off, feedback is ignored (and logged); an operator may still set
the emotion by name or by values.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass

from cyborg.emotion import model
from cyborg.emotion.model import PAD, EmotionInputError
from cyborg.emotion.table import EmotionConfig, default_config
from cyborg.msgs.cyborg_controller import (
    EmotionalFeedback,
    EmotionalState,
    EmotionalStateService,
    EmotionalStateServiceRequest,
    EmotionalStateServiceResponse,
)
from cyborg.msgs.std_msgs import Bool, String
from cyborg.names import (
    EMOTIONAL_CONTROLLER,
    EMOTIONAL_CONTROLLER_ORIGINAL,
    EMOTIONAL_CONTROLLER_STATUS,
    EMOTIONAL_FEEDBACK,
    EMOTIONAL_STATE,
    GET_EMOTIONAL_STATE,
    SET_EMOTIONAL_STATE,
    SET_EMOTIONAL_VALUES,
)
from cyborg.node.api import MessageInfo, Node, Subscription, Timer


@dataclass(frozen=True, slots=True)
class Sample:
    """One point of the PAD history: node time, the values and their label, and why."""

    stamp: float
    pad: PAD
    emotion: str
    cause: str
    """'feedback', 'decay', 'set_emotion', 'set_values' or 'start'."""


class EmotionSystem:
    """Keeps the robot's emotion on `node` and tells everyone about every change."""

    def __init__(self, node: Node, config: EmotionConfig | None = None, *, enabled: bool = True):
        self.node = node
        self.config = config or default_config()
        self._pad = PAD()
        self._emotion = model.NEUTRAL
        self._enabled = enabled
        self.history: deque[Sample] = deque(maxlen=self.config.history_size)
        self.rejected = 0
        """Feedback and set requests refused (NaN, absurd, unknown name)."""
        self.ignored = 0
        """Feedback received while switched off."""

        self._state_pub = node.publisher(EMOTIONAL_STATE, EmotionalState, latch=True)
        self._status_pub = node.publisher(EMOTIONAL_CONTROLLER_STATUS, Bool, latch=True)
        self._subs: list[Subscription] = [
            node.subscribe(EMOTIONAL_FEEDBACK, EmotionalFeedback, self._on_feedback),
            node.subscribe(SET_EMOTIONAL_STATE, String, self._on_set_state),
            node.subscribe(SET_EMOTIONAL_VALUES, EmotionalFeedback, self._on_set_values),
            node.subscribe(EMOTIONAL_CONTROLLER, String, self._on_switch),
            node.subscribe(EMOTIONAL_CONTROLLER_ORIGINAL, String, self._on_switch),
        ]
        self._service = node.serve(GET_EMOTIONAL_STATE, EmotionalStateService, self._on_get_state)
        self._timer: Timer | None = None
        if self.config.time_decay_period is not None:
            self._timer = node.every(self.config.time_decay_period, self._on_decay_tick)
        self._status_pub.publish(Bool(self._enabled))
        self._commit(PAD(), "start")

    # -- reading ---------------------------------------------------------------
    @property
    def pad(self) -> PAD:
        return self._pad

    @property
    def emotion(self) -> str:
        return self._emotion

    @property
    def enabled(self) -> bool:
        return self._enabled

    # -- the Python API (the topics call these) --------------------------------
    def apply_feedback(self, delta: Sequence[float], sender: str = "") -> bool:
        """Apply one feedback; False (and a log line) when it is refused or ignored."""
        if not self._enabled:
            self.ignored += 1
            self.node.log.info(
                "emotion system is off: feedback %s from %s ignored", tuple(delta), sender or "?"
            )
            return False
        try:
            checked = model.check_delta(delta, self.config.max_delta)
        except EmotionInputError as exc:
            self.rejected += 1
            self.node.log.warning("feedback from %s refused: %s", sender or "?", exc)
            return False
        self._commit(model.update(self._pad, checked, self.config.decay_rate), "feedback")
        return True

    def set_emotion(self, name: str) -> bool:
        """Set the PAD to a named emotion's prototype; False when the name is unknown."""
        key = name.strip().lower()
        try:
            pad = self.config.prototype(key)
        except KeyError:
            self.rejected += 1
            self.node.log.warning(
                "unknown emotion %r (known: %s)", name, ", ".join(self.config.names())
            )
            return False
        self._commit(pad, "set_emotion")
        return True

    def set_values(self, values: Sequence[float]) -> bool:
        """Set absolute PAD values; False when one is not a number in [-1, 1]."""
        try:
            pad = model.check_absolute(values)
        except EmotionInputError as exc:
            self.rejected += 1
            self.node.log.warning("emotional values refused: %s", exc)
            return False
        self._commit(pad, "set_values")
        return True

    def set_enabled(self, enabled: bool) -> None:
        if enabled != self._enabled:
            self.node.log.info("emotion system switched %s", "on" if enabled else "off")
        self._enabled = enabled
        self._status_pub.publish(Bool(enabled))

    def close(self) -> None:
        if self._timer is not None:
            self._timer.cancel()
        for sub in self._subs:
            sub.close()
        self._service.close()
        self._state_pub.close()
        self._status_pub.close()

    # -- internals -------------------------------------------------------------
    def _commit(self, pad: PAD, cause: str) -> None:
        previous = self._emotion
        self._pad = pad
        self._emotion = model.classify(pad, self.config.emotions)
        self.history.append(Sample(self.node.now(), pad, self._emotion, cause))
        if previous != self._emotion:
            self.node.log.info(
                "emotion %s -> %s %s", previous, self._emotion, tuple(round(v, 3) for v in pad)
            )
        self._state_pub.publish(
            EmotionalState(previous, self._emotion, pad.pleasure, pad.arousal, pad.dominance)
        )

    def _on_feedback(self, msg: EmotionalFeedback, info: MessageInfo) -> None:
        self.apply_feedback(
            (msg.delta_pleasure, msg.delta_arousal, msg.delta_dominance), info.sender
        )

    def _on_set_state(self, msg: String, info: MessageInfo) -> None:
        self.set_emotion(msg.data)

    def _on_set_values(self, msg: EmotionalFeedback, info: MessageInfo) -> None:
        self.set_values((msg.delta_pleasure, msg.delta_arousal, msg.delta_dominance))

    def _on_switch(self, msg: String, info: MessageInfo) -> None:
        word = msg.data.strip().lower()
        if word in ("on", "true", "1"):
            self.set_enabled(True)
        elif word in ("off", "false", "0"):
            self.set_enabled(False)
        else:
            self.node.log.warning("emotional_controller takes 'on' or 'off', not %r", msg.data)

    def _on_decay_tick(self) -> None:
        if not self._enabled:
            return
        decayed = model.update(self._pad, PAD(), self.config.decay_rate)
        if decayed != self._pad:  # at (or numerically near) the origin nothing moves any more
            self._commit(decayed, "decay")

    def _on_get_state(self, request: EmotionalStateServiceRequest) -> EmotionalStateServiceResponse:
        pad = self._pad
        return EmotionalStateServiceResponse(
            self._emotion, pad.pleasure, pad.arousal, pad.dominance
        )
