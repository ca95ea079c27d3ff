"""`groups:`: named sets of states that a fragment's `extend:` can name instead of each state.

A module's event is useful from wherever the robot is free to take it (idle, a
conversation, wandering, music), not from idle alone; a fragment that had to
name each of those states would break whenever the behaviour gained or lost
one. The behaviour names such sets once (`free_to_talk: [idle, music, ...]`), a
fragment extends the set, and each member gets the transition.

Precedence, where a member already has a transition on the event: the member's
own (written in it, or added by an `extend:` naming the state itself) wins, as
a child's transition wins over its parent's; the group's is not added there and
the behaviour carries a warning. Two groups that give one state the same event
must agree on the target, or it is a conflict (a person decides).
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from cyborg.behaviour.checks import check_resource_names, suggest_name
from cyborg.behaviour.document import NAME_PATTERN
from cyborg.behaviour.problems import Problem, did_you_mean
from cyborg.behaviour.raw import RawBehaviour, RawExtension, RawState

_NAME = re.compile(NAME_PATTERN)


def is_group_extension(raw: RawBehaviour, extension: RawExtension) -> bool:
    """Whether an `extend:` entry names a group (a state of that name takes precedence)."""
    return extension.state in raw.groups and extension.state not in raw.states


def check_groups(raw: RawBehaviour, problems: list[Problem]) -> None:
    """Names of groups and of their members; a problem makes the graph incomplete."""
    for name, parts in raw.groups.items():
        first = parts[0]
        if not _NAME.match(name):
            raw.shape_ok = False
            problems.append(
                Problem(
                    first.file, first.line(), f"invalid group name '{name}'", suggest_name(name)
                )
            )
        state = raw.states.get(name)
        if state is not None:
            raw.shape_ok = False
            problems.append(
                Problem(
                    first.file,
                    first.line(),
                    f"group '{name}' has the name of a state (at {state.file}:{state.line()})",
                    "`extend:` could not tell them apart: rename the group",
                )
            )
        for part in parts:
            if not part.members:
                problems.append(
                    Problem(
                        part.file,
                        part.line(),
                        f"group '{name}' is empty",
                        f"list its states, e.g. `{name}: [idle]`, or remove it",
                    )
                )
            for index, member in enumerate(part.members):
                if member not in raw.states:
                    raw.shape_ok = False
                    problems.append(
                        Problem(
                            part.file,
                            part.line(index),
                            f"group '{name}' names state '{member}', which no file defines",
                            did_you_mean(member, raw.states)
                            or "list states of this file or of an included or including one",
                        )
                    )


def members(raw: RawBehaviour, group: str) -> list[str]:
    """The known states of a group, in the order first listed, each once."""
    seen: dict[str, None] = {}
    for part in raw.groups[group]:
        for member in part.members:
            if member in raw.states:
                seen.setdefault(member, None)
    return list(seen)


def apply_group_extension(
    raw: RawBehaviour, extension: RawExtension, problems: list[Problem]
) -> None:
    """Add a group extension's transitions and resources to every member of the group."""
    group = extension.state
    states = [raw.states[name] for name in members(raw, group)]
    for event, target in extension.doc.transitions.items():
        line = extension.line("transitions", event)
        if not _NAME.match(event):
            raw.shape_ok = False
            problems.append(
                Problem(
                    extension.file,
                    line,
                    f"invalid event name '{event}' in the extension of group '{group}'",
                    suggest_name(event),
                )
            )
            continue
        if target not in raw.states:  # once here, not once per member
            raw.shape_ok = False
            problems.append(
                Problem(
                    extension.file,
                    line,
                    f"unknown target '{target}' in group '{group}' (event '{event}')",
                    did_you_mean(target, raw.states),
                )
            )
            continue
        for state in states:
            _add_transition(raw, state, extension, event, target, line, problems)
    _add_resources(states, extension, problems)


def _add_transition(
    raw: RawBehaviour,
    state: RawState,
    extension: RawExtension,
    event: str,
    target: str,
    line: int,
    problems: list[Problem],
) -> None:
    group = extension.state
    existing = state.transitions.get(event)
    if existing is None:
        state.added_transitions[event] = (target, extension.file, line)
        state.group_of[event] = group
        return
    first_file, first_line = state.transition_at(event)
    other = state.group_of.get(event)
    if other is None:  # the state's own transition wins
        if existing != target:
            raw.warnings.append(
                Problem(
                    extension.file,
                    line,
                    f"state '{state.name}' keeps its own '{event}: {existing}' "
                    f"(at {first_file}:{first_line}); group '{group}' leads to '{target}' "
                    "from its other states",
                    f"extend '{state.name}' by name, or remove it from the group, "
                    "if that is not meant",
                )
            )
        return
    if existing != target:
        raw.shape_ok = False
        problems.append(
            Problem(
                extension.file,
                line,
                f"group '{group}' gives state '{state.name}' '{event}: {target}', but group "
                f"'{other}' gives it '{event}: {existing}' (at {first_file}:{first_line})",
                "a state has one target per event: extend one of the states by name, "
                "or make the groups agree",
            )
        )


def _add_resources(
    states: Iterable[RawState], extension: RawExtension, problems: list[Problem]
) -> None:
    resources = extension.doc.resources
    if not resources:
        return
    group = extension.state
    before = len(problems)
    check_resource_names(extension.file, extension.line, resources, f"group {group}", problems)
    if len(problems) > before:
        return
    for state in states:
        if state.kind != "leaf":
            problems.append(
                Problem(
                    extension.file,
                    extension.line("resources"),
                    f"'extend' of group '{group}' gives resources to {state.kind} state "
                    f"'{state.name}'",
                    "resources belong to leaf states: list leaves in the group, or extend "
                    "the leaf whose module uses them",
                )
            )
            continue
        for resource, nodes in resources.items():
            added = [node.strip("/") for node in nodes]
            earlier = state.added_resources.get(resource)
            if earlier is not None:
                earlier[0].extend(node for node in added if node not in earlier[0])
            else:
                state.added_resources[resource] = (
                    added,
                    extension.file,
                    extension.line("resources", resource),
                )
