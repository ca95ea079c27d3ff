"""The behaviour file format as pydantic models: types, allowed keys, the JSON Schema.

These models check the shape of one mapping at a time (a file's top level, one
state, a limits block); `states` is validated state by state by the loader, so
that a type error in one state does not hide the problems of the others. The
rules that span states (names, targets, reachability, resources) are in
`checks`.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, WithJsonSchema, field_validator
from pydantic.config import JsonDict

from cyborg.behaviour.model import OUTCOME_SPELLINGS, Limits

NAME_PATTERN = r"^[a-z][a-z0-9_]*$"
"""State and event names (and resource names)."""
GRAPH_NAME_PATTERN = r"^/?[A-Za-z][A-Za-z0-9_]*(/[A-Za-z][A-Za-z0-9_]*)*$"
"""A ROS graph name (action servers, nodes), with or without the leading '/'."""

_STATE_REF = {"x-cyborg-state": True}
"""Marker `schema` replaces by a reference to the State definition (pydantic resolves real refs)."""

Seconds = Annotated[float, Field(strict=True, allow_inf_nan=False)]


def _one_or_many(value: Any) -> Any:
    return [value] if isinstance(value, str) else value


NodeNames = Annotated[
    list[str],
    BeforeValidator(_one_or_many),
    WithJsonSchema(
        {
            "anyOf": [
                {"type": "string", "pattern": GRAPH_NAME_PATTERN},
                {"type": "array", "items": {"type": "string", "pattern": GRAPH_NAME_PATTERN}},
            ],
            "description": "The node, or nodes, allowed to use this resource in this state.",
        }
    ),
]

StatesMapping = Annotated[
    dict[str, Any],
    WithJsonSchema(
        {
            "type": "object",
            "propertyNames": {"pattern": NAME_PATTERN},
            "additionalProperties": _STATE_REF,
            "description": "State name -> state. Names are unique across all files.",
        }
    ),
]

_EXTENSION_REF = {"x-cyborg-extension": True}
"""Marker `schema` replaces by a reference to the Extension definition."""

ExtensionsMapping = Annotated[
    dict[str, Any],
    WithJsonSchema(
        {
            "type": "object",
            "propertyNames": {"pattern": NAME_PATTERN},
            "additionalProperties": _EXTENSION_REF,
            "description": "State defined in another file -> what this file adds to it.",
        }
    ),
]
"""Validated entry by entry by the loader, like `states`, for precise messages."""

GroupsMapping = Annotated[
    dict[str, list[str]],
    WithJsonSchema(
        {
            "type": "object",
            "propertyNames": {"pattern": NAME_PATTERN},
            "additionalProperties": {
                "type": "array",
                "items": {"type": "string", "pattern": NAME_PATTERN},
            },
            "description": "Group name -> the states in it. `extend:` may name a group: what "
            "it adds goes to every state of the group. A group written in several files is "
            "the union of their lists.",
        }
    ),
]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)


class LimitsDoc(_Strict):
    """Bounds on waiting, in seconds."""

    model_config = ConfigDict(extra="forbid", strict=True, title="Limits")

    # Only the fields written count (the loader uses `model_fields_set`), so that
    # a state's limits override its parent's field by field; the defaults shown
    # here are those of a behaviour without `defaults`.
    server_timeout: Annotated[Seconds, Field(gt=0)] = Field(
        Limits().server_timeout,
        description="Wait this long for the action server, then the outcome is `aborted`.",
    )
    preempt_timeout: Annotated[Seconds, Field(ge=0)] = Field(
        Limits().preempt_timeout,
        description="A module must confirm a cancel within this time or is abandoned.",
    )
    max_duration: Annotated[Seconds, Field(gt=0)] | None = Field(
        None, description="Longest time in the state (null: no bound); then `aborted`."
    )


def _outcome_spellings(transitions: dict[str, str]) -> dict[str, str]:
    """The original controller's `succeded` is the outcome `succeeded` (thesis profile)."""
    out: dict[str, str] = {}
    written: dict[str, str] = {}
    for event, target in transitions.items():
        outcome = OUTCOME_SPELLINGS.get(event, event)
        if outcome in out and out[outcome] != target:
            raise ValueError(
                f"`{written[outcome]}` and `{event}` are both the outcome `{outcome}` but lead "
                f"to {out[outcome]!r} and {target!r}: keep one of them"
            )
        out[outcome], written[outcome] = target, event
    return out


class StateDoc(_Strict):
    """One state: a leaf (optionally with an action), a compound or a parallel state."""

    model_config = ConfigDict(extra="forbid", strict=True, title="State")

    action: str | None = Field(
        None,
        description="Action server of the module run in this state (leaf states only).",
        json_schema_extra={"pattern": GRAPH_NAME_PATTERN},
    )
    description: str = Field("", description="What the robot does in this state.")
    transitions: dict[str, str] = Field(
        default_factory=dict,
        description="Event -> target state. A parent's transitions apply to its children.",
        json_schema_extra={"propertyNames": {"pattern": NAME_PATTERN}},
    )
    resources: dict[str, NodeNames] = Field(
        default_factory=dict,
        description="Resource -> node or nodes allowed to use it (leaf states only).",
        json_schema_extra={"propertyNames": {"pattern": NAME_PATTERN}},
    )
    limits: LimitsDoc | None = Field(
        None, description="Overrides of the defaults for this state (and its children)."
    )
    initial: str | None = Field(None, description="The child entered first (compound states).")
    parallel: bool = Field(False, description="Children are regions that are all active.")
    states: StatesMapping | None = Field(None, description="Children: makes this state compound.")

    _spellings = field_validator("transitions")(_outcome_spellings)


class ExtensionDoc(_Strict):
    """What a file adds to a state defined in another file (`extend:`)."""

    model_config = ConfigDict(extra="forbid", strict=True, title="Extension")

    transitions: dict[str, str] = Field(
        default_factory=dict,
        description="Event -> target state, added to the state's own (an event it has is a "
        "conflict).",
        json_schema_extra={"propertyNames": {"pattern": NAME_PATTERN}},
    )
    resources: dict[str, NodeNames] = Field(
        default_factory=dict,
        description="Resource -> node or nodes, added to those the state allows (leaf states).",
        json_schema_extra={"propertyNames": {"pattern": NAME_PATTERN}},
    )

    _spellings = field_validator("transitions")(_outcome_spellings)


EXTENSION_PREFIX = "x-"
"""Top-level keys starting with this are ignored: a place for YAML anchors (`x-common: &c`)."""
_EXTENSIONS: JsonDict = {"patternProperties": {f"^{EXTENSION_PREFIX}": {}}}


class FragmentDoc(_Strict):
    """An included file: states (and further includes), no initial state."""

    model_config = ConfigDict(
        extra="forbid", strict=True, title="Behaviour fragment", json_schema_extra=_EXTENSIONS
    )

    version: Literal[1] | None = Field(None, description="Format version; only 1 exists.")
    include: list[str] = Field(
        default_factory=list, description="More files, relative to this one."
    )
    states: StatesMapping = Field(default_factory=dict)
    extend: ExtensionsMapping = Field(
        default_factory=dict,
        description="State defined in another file, or a group -> transitions and resources "
        "added to it (to each state of a group): how a module's fragment plugs itself in.",
        json_schema_extra={"propertyNames": {"pattern": NAME_PATTERN}},
    )
    groups: GroupsMapping = Field(
        default_factory=dict,
        description="Named sets of states (`free_to_talk: [idle, conversation]`) that a "
        "fragment's `extend:` can name instead of each state.",
    )


class RootDoc(FragmentDoc):
    """The behaviour file the controller is started with."""

    model_config = ConfigDict(
        extra="forbid", strict=True, title="Cyborg behaviour", json_schema_extra=_EXTENSIONS
    )

    initial: str = Field(description="The top-level state the robot starts in.")
    defaults: LimitsDoc | None = Field(None, description="Limits for every state.")


ROOT_KEYS = tuple(RootDoc.model_fields)
FRAGMENT_KEYS = tuple(FragmentDoc.model_fields)
STATE_KEYS = tuple(StateDoc.model_fields)
EXTENSION_KEYS = tuple(ExtensionDoc.model_fields)
LIMIT_KEYS = tuple(LimitsDoc.model_fields)
