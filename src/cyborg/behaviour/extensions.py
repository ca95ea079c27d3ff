"""`extend:`: a file adds transitions and resources to states defined in other files.

This is how a module's fragment plugs itself in without edits elsewhere: the
navigation fragment says which events lead into navigation from `idle` and
`conversation`. Extensions are applied once every file has been read; the
added transitions then go through the same checks as written ones (targets,
reachability), reported at the extension's own line.
"""

from __future__ import annotations

import re

from cyborg.behaviour.checks import check_resource_names, suggest_name
from cyborg.behaviour.document import NAME_PATTERN
from cyborg.behaviour.groups import (
    apply_group_extension,
    check_groups,
    is_group_extension,
)
from cyborg.behaviour.problems import Problem, did_you_mean
from cyborg.behaviour.raw import RawBehaviour, RawExtension, RawState

_NAME = re.compile(NAME_PATTERN)


def apply_extensions(raw: RawBehaviour, problems: list[Problem]) -> None:
    """Merge every `extend:` entry into its state, or each state of its group; conflicts and
    misuse become problems. States named one by one first: their transitions win over a
    group's (see `groups`)."""
    check_groups(raw, problems)
    by_group = [e for e in raw.extensions if is_group_extension(raw, e)]
    for extension in raw.extensions:
        if is_group_extension(raw, extension):
            continue
        state = raw.states.get(extension.state)
        if state is None:
            raw.shape_ok = False  # a transition may be missing: the graph checks would mislead
            problems.append(
                Problem(
                    extension.file,
                    extension.line(),
                    f"'extend' names state '{extension.state}', which no file defines "
                    "(nor a group of that name)",
                    did_you_mean(extension.state, [*raw.states, *raw.groups])
                    or "extend a state of an included or including file, or a group",
                )
            )
            continue
        if state.file == extension.file:
            raw.shape_ok = False
            problems.append(
                Problem(
                    extension.file,
                    extension.line(),
                    f"state '{state.name}' is defined in this file (line {state.line()}): "
                    "'extend' is for states of other files",
                    "write these transitions and resources in the state itself",
                )
            )
            continue
        if not _add_transitions(state, extension, problems):
            raw.shape_ok = False  # the graph checks would report what follows from it
        _add_resources(state, extension, problems)
    for extension in by_group:
        apply_group_extension(raw, extension, problems)


def _add_transitions(state: RawState, extension: RawExtension, problems: list[Problem]) -> bool:
    """False when a transition could not be added (the graph is then incomplete)."""
    complete = True
    own = state.doc.transitions if state.doc is not None else {}
    for event, target in extension.doc.transitions.items():
        line = extension.line("transitions", event)
        if not _NAME.match(event):
            problems.append(
                Problem(
                    extension.file,
                    line,
                    f"invalid event name '{event}' in the extension of state '{state.name}'",
                    suggest_name(event),
                )
            )
            complete = False
            continue
        if event in own or event in state.added_transitions:
            first_file, first_line = state.transition_at(event)
            problems.append(
                Problem(
                    extension.file,
                    line,
                    f"state '{state.name}' already has a transition on '{event}' "
                    f"(at {first_file}:{first_line})",
                    "a state has one target per event: remove one of the two",
                )
            )
            complete = False
            continue
        state.added_transitions[event] = (target, extension.file, line)
    return complete


def _add_resources(state: RawState, extension: RawExtension, problems: list[Problem]) -> None:
    resources = extension.doc.resources
    if not resources:
        return
    if state.kind != "leaf":
        problems.append(
            Problem(
                extension.file,
                extension.line("resources"),
                f"'extend' gives resources to {state.kind} state '{state.name}'",
                "resources belong to leaf states: extend the leaf whose module uses them",
            )
        )
        return
    before = len(problems)
    check_resource_names(extension.file, extension.line, resources, state.name, problems)
    if len(problems) > before:
        return
    for resource, nodes in resources.items():
        added = [node.strip("/") for node in nodes]
        earlier = state.added_resources.get(resource)
        if earlier is not None:  # two fragments let their nodes use the same resource
            earlier[0].extend(node for node in added if node not in earlier[0])
        else:
            line = extension.line("resources", resource)
            state.added_resources[resource] = (added, extension.file, line)
