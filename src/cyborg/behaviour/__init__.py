"""Behaviour files: the declarative statechart a controller runs.

`model` holds the resolved, validated behaviour the controller consumes;
`loader` reads YAML (with includes) and validates it, reporting every problem
with its file and line; `schema` exports a JSON Schema of the format.
"""

from cyborg.behaviour.model import Behaviour, Limits, SourceRef, StateSpec

__all__ = ["Behaviour", "Limits", "SourceRef", "StateSpec"]
