"""Write a behaviour back as one self-contained YAML file (includes inlined, limits explicit).

Loading the text again gives the same model (apart from source lines and the
warnings about the original files): used by
the round-trip tests and by tools that generate behaviours.
"""

from __future__ import annotations

from typing import Any

import yaml

from cyborg.behaviour.model import Behaviour, StateSpec


def behaviour_to_text(behaviour: Behaviour) -> str:
    """Self-contained YAML that `load_behaviour_text` reads back as the same model: what a
    live change sends and what tools write."""
    document: dict[str, Any] = {
        "version": 1,
        "initial": behaviour.initial,
    }
    if behaviour.groups:  # their transitions are already in the states; kept for fragments
        document["groups"] = {name: list(states) for name, states in behaviour.groups.items()}
    document["states"] = {s.name: _state(behaviour, s) for s in behaviour.top_level()}
    return yaml.safe_dump(document, sort_keys=False, default_flow_style=False)


def _state(behaviour: Behaviour, state: StateSpec) -> dict[str, Any]:
    out: dict[str, Any] = {}
    if state.description:
        out["description"] = state.description
    if state.action:
        out["action"] = state.action
    if state.resources:
        out["resources"] = {resource: list(nodes) for resource, nodes in state.resources.items()}
    if state.transitions:
        out["transitions"] = dict(state.transitions)
    out["limits"] = {
        "server_timeout": state.limits.server_timeout,
        "preempt_timeout": state.limits.preempt_timeout,
        "max_duration": state.limits.max_duration,
    }
    if state.kind == "parallel":
        out["parallel"] = True
    if state.initial:
        out["initial"] = state.initial
    if state.children:
        out["states"] = {c: _state(behaviour, behaviour.states[c]) for c in state.children}
    return out
