"""The robot's own `cyborg_controller` types (the thesis's interfaces) and the project's
additions."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from cyborg.msgs.base import ActionSpec, Message, ServiceSpec


@dataclass(frozen=True, slots=True)
class SystemState(Message):
    _type: ClassVar[str] = "cyborg_controller/SystemState"
    _slot_types: ClassVar[tuple[str, ...]] = ("string", "string", "string")
    event: str = ""
    from_system_state: str = ""
    to_system_state: str = ""


@dataclass(frozen=True, slots=True)
class EmotionalFeedback(Message):
    _type: ClassVar[str] = "cyborg_controller/EmotionalFeedback"
    _slot_types: ClassVar[tuple[str, ...]] = ("float32", "float32", "float32")
    delta_pleasure: float = 0.0
    delta_arousal: float = 0.0
    delta_dominance: float = 0.0


@dataclass(frozen=True, slots=True)
class EmotionalState(Message):
    _type: ClassVar[str] = "cyborg_controller/EmotionalState"
    _slot_types: ClassVar[tuple[str, ...]] = ("string", "string", "float32", "float32", "float32")
    from_emotional_state: str = ""
    to_emotional_state: str = ""
    current_pleasure: float = 0.0
    current_arousal: float = 0.0
    current_dominance: float = 0.0


@dataclass(frozen=True, slots=True)
class EmotionalStateServiceRequest(Message):
    _type: ClassVar[str] = "cyborg_controller/EmotionalStateServiceRequest"
    _slot_types: ClassVar[tuple[str, ...]] = ("string",)
    nothing: str = ""


@dataclass(frozen=True, slots=True)
class EmotionalStateServiceResponse(Message):
    _type: ClassVar[str] = "cyborg_controller/EmotionalStateServiceResponse"
    _slot_types: ClassVar[tuple[str, ...]] = ("string", "float32", "float32", "float32")
    emotional_state: str = ""
    current_pleasure: float = 0.0
    current_arousal: float = 0.0
    current_dominance: float = 0.0


class EmotionalStateService(ServiceSpec):
    _type = "cyborg_controller/EmotionalStateService"
    Request = EmotionalStateServiceRequest
    Response = EmotionalStateServiceResponse


@dataclass(frozen=True, slots=True)
class StateMachineGoal(Message):
    _type: ClassVar[str] = "cyborg_controller/StateMachineGoal"
    _slot_types: ClassVar[tuple[str, ...]] = ("string", "string", "string", "string")
    previous_state: str = ""
    event: str = ""
    current_state: str = ""
    order: str = "EXECUTE"


@dataclass(frozen=True, slots=True)
class StateMachineResult(Message):
    _type: ClassVar[str] = "cyborg_controller/StateMachineResult"
    _slot_types: ClassVar[tuple[str, ...]] = ("string", "string")
    status: str = ""
    message: str = ""


@dataclass(frozen=True, slots=True)
class StateMachineFeedback(Message):
    _type: ClassVar[str] = "cyborg_controller/StateMachineFeedback"
    _slot_types: ClassVar[tuple[str, ...]] = ("string", "string")
    status: str = ""
    message: str = ""


class StateMachineAction(ActionSpec):
    _type = "cyborg_controller/StateMachineAction"
    Goal = StateMachineGoal
    Result = StateMachineResult
    Feedback = StateMachineFeedback


@dataclass(frozen=True, slots=True)
class Transition(Message):
    """The project's addition: every transition with its reason and timings.

    `from_states`/`to_states` are the active leaf states (one per parallel
    region) before and after; `sender` is the node that sent the event (the
    controller itself for `succeeded`/`aborted` outcomes); the durations are
    in seconds on the controller's clock.
    """

    _type: ClassVar[str] = "cyborg_controller/Transition"
    _slot_types: ClassVar[tuple[str, ...]] = (
        "string",
        "string",
        "string[]",
        "string[]",
        "float64",
        "float64",
        "float64",
        "string",
    )
    event: str = ""
    sender: str = ""
    from_states: tuple[str, ...] = ()
    to_states: tuple[str, ...] = ()
    stamp: float = 0.0
    queued_for: float = 0.0
    preempt_duration: float = 0.0
    note: str = ""
