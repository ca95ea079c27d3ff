"""The rules that span states: names, targets, structure, resources, reachability.

Each check appends problems; the graph checks (reachability and the way back
to the initial state) run only on an otherwise sound structure, since a single
typo in a target would make every state behind it look unreachable.
"""

from __future__ import annotations

import re
from collections import deque
from collections.abc import Callable, Iterable
from pathlib import Path

from cyborg.behaviour.document import GRAPH_NAME_PATTERN, NAME_PATTERN
from cyborg.behaviour.problems import Problem, did_you_mean
from cyborg.behaviour.raw import RawBehaviour, RawState

_NAME = re.compile(NAME_PATTERN)
_GRAPH_NAME = re.compile(GRAPH_NAME_PATTERN)
_NAME_RULE = "names are lower-case letters, digits and '_', starting with a letter"


def check_all(raw: RawBehaviour) -> list[Problem]:
    """Every cross-state problem of `raw` (none: valid). The graph checks run only when the
    structure and shapes are sound, so one bad target does not flood the report."""
    problems: list[Problem] = []
    check_names(raw, problems)
    structure_ok = check_structure(raw, problems)
    structure_ok &= check_initial(raw, problems)
    structure_ok &= check_targets(raw, problems)
    check_aborted(raw, problems)
    check_parallel_resources(raw, problems)
    if structure_ok and raw.shape_ok:
        graph = StateGraph(raw)
        reached = graph.reachable()
        check_unreachable(raw, reached, problems)
        check_way_back(raw, graph, reached, problems)
    return problems


def suggest_name(name: str) -> str:
    """The hint for an invalid name: the naming rule, with a corrected spelling where one exists."""
    fixed = re.sub(r"[^a-z0-9_]+", "_", name.strip().lower()).strip("_")
    if fixed and not fixed[0].isalpha():
        fixed = f"s_{fixed}"
    return f"{_NAME_RULE}: did you mean '{fixed}'?" if _NAME.match(fixed) else _NAME_RULE


def check_names(raw: RawBehaviour, problems: list[Problem]) -> None:
    """Append a problem for each invalid state, event, action, resource or node name."""
    for state in raw.states.values():
        if not _NAME.match(state.name):
            problems.append(
                Problem(
                    state.file,
                    state.line(),
                    f"invalid state name '{state.name}'",
                    suggest_name(state.name),
                )
            )
        doc = state.doc
        if doc is None:
            continue
        for event in doc.transitions:
            if not _NAME.match(event):
                problems.append(
                    Problem(
                        state.file,
                        state.line("transitions", event),
                        f"invalid event name '{event}' in state '{state.name}'",
                        suggest_name(event),
                    )
                )
        if doc.action is not None and not _GRAPH_NAME.match(doc.action):
            problems.append(
                Problem(
                    state.file,
                    state.line("action"),
                    f"invalid action name '{doc.action}' in state '{state.name}'",
                    "an action server is a ROS graph name such as 'cyborg_music/music': "
                    "segments of letters, digits and '_' separated by '/'",
                )
            )
        check_resource_names(state.file, state.line, doc.resources, state.name, problems)


def check_resource_names(
    file: Path,
    line_of: Callable[..., int],
    resources: dict[str, list[str]],
    state: str,
    problems: list[Problem],
) -> None:
    """Resource and node names of a `resources:` mapping (`line_of(*path)` below it)."""
    for resource, nodes in resources.items():
        if not _NAME.match(resource):
            problems.append(
                Problem(
                    file,
                    line_of("resources", resource),
                    f"invalid resource name '{resource}' in state '{state}'",
                    suggest_name(resource),
                )
            )
        for index, node in enumerate(nodes):
            if not _GRAPH_NAME.match(node):
                line_path = ("resources", resource) + ((index,) if len(nodes) > 1 else ())
                problems.append(
                    Problem(
                        file,
                        line_of(*line_path),
                        f"invalid node name '{node}' for resource '{resource}' in state '{state}'",
                        "a node name is a ROS graph name such as 'cyborg_music'",
                    )
                )


def check_structure(raw: RawBehaviour, problems: list[Problem]) -> bool:
    """Compound and parallel states are well formed; actions and resources only on leaves."""
    ok = True
    for state in raw.states.values():
        doc = state.doc
        if doc is None:
            continue
        name, kind = state.name, state.kind
        if kind == "parallel":
            if len(state.children) < 2:
                ok = False
                problems.append(
                    Problem(
                        state.file,
                        state.line("parallel"),
                        f"parallel state '{name}' has {len(state.children)} region(s), "
                        "needs at least 2",
                        "add regions under 'states', or remove `parallel: true`",
                    )
                )
            if doc.initial is not None:
                ok = False
                problems.append(
                    Problem(
                        state.file,
                        state.line("initial"),
                        f"parallel state '{name}' has an 'initial'",
                        "all regions of a parallel state are entered: remove 'initial'",
                    )
                )
        elif kind == "compound":
            if not state.children:
                ok = False
                problems.append(
                    Problem(
                        state.file,
                        state.line("states"),
                        f"state '{name}' has an empty 'states'",
                        "add child states or remove 'states'",
                    )
                )
            elif doc.initial is None:
                ok = False
                problems.append(
                    Problem(
                        state.file,
                        state.line(),
                        f"compound state '{name}' has no 'initial'",
                        f"add `initial: {state.children[0]}` (one of its children: "
                        + ", ".join(state.children)
                        + ")",
                    )
                )
            elif doc.initial not in state.children:
                ok = False
                hint = did_you_mean(doc.initial, state.children) or (
                    "its children are " + ", ".join(state.children)
                )
                problems.append(
                    Problem(
                        state.file,
                        state.line("initial"),
                        f"initial '{doc.initial}' of compound state '{name}' is not one of "
                        "its children",
                        hint,
                    )
                )
        elif doc.initial is not None:
            ok = False
            problems.append(
                Problem(
                    state.file,
                    state.line("initial"),
                    f"state '{name}' has an 'initial' but no child states",
                    "'initial' names the first child of a compound state: add 'states' or "
                    "remove 'initial'",
                )
            )
        if kind != "leaf":
            for key in ("action", "resources"):
                if getattr(doc, key):
                    problems.append(
                        Problem(
                            state.file,
                            state.line(key),
                            f"{kind} state '{name}' has '{key}'",
                            f"only leaf states have '{key}': move it into a child state",
                        )
                    )
    return ok


def check_initial(raw: RawBehaviour, problems: list[Problem]) -> bool:
    """Whether `initial` names a top-level state; False (reported here or already) if not."""
    initial = raw.initial
    if initial is None:
        return False  # missing 'initial' was reported with the root file's shape
    state = raw.states.get(initial)
    top = [s.name for s in raw.states.values() if s.parent is None]
    if state is None:
        hint = did_you_mean(initial, top) or (
            "the top-level states are " + ", ".join(top) if top else "the behaviour has no states"
        )
        problems.append(
            Problem(raw.root, raw.initial_line, f"unknown initial state '{initial}'", hint)
        )
        return False
    if state.parent is not None:
        problems.append(
            Problem(
                raw.root,
                raw.initial_line,
                f"initial state '{initial}' is not a top-level state (it is inside "
                f"'{state.parent}')",
                f"name a top-level state, e.g. `initial: {_outermost(raw, initial)}` with "
                f"`initial: {initial}` inside it",
            )
        )
        return False
    return True


def _outermost(raw: RawBehaviour, name: str) -> str:
    while (parent := raw.states[name].parent) is not None:
        name = parent
    return name


def check_targets(raw: RawBehaviour, problems: list[Problem]) -> bool:
    """Whether every transition target is a known state; each unknown one is reported."""
    ok = True
    for state in raw.states.values():
        for event, target in state.transitions.items():
            if target not in raw.states:
                ok = False
                problems.append(
                    Problem(
                        *state.transition_at(event),
                        f"unknown target '{target}' in state '{state.name}' (event '{event}')",
                        did_you_mean(target, raw.states),
                    )
                )
    return ok


def inherited_transitions(raw: RawBehaviour, name: str) -> dict[str, str]:
    """Own transitions and the ancestors' (innermost wins)."""
    merged: dict[str, str] = {}
    current: str | None = name
    while current is not None:
        state = raw.states[current]
        for event, target in state.transitions.items():
            merged.setdefault(event, target)
        current = state.parent
    return merged


def check_aborted(raw: RawBehaviour, problems: list[Problem]) -> None:
    """Report leaves with an action but no `aborted` transition of their own or inherited."""
    back = raw.initial if raw.initial in raw.states else "idle"
    for state in raw.states.values():
        if state.doc is None or not state.doc.action or state.kind != "leaf":
            continue
        if "aborted" not in inherited_transitions(raw, state.name):
            problems.append(
                Problem(
                    state.file,
                    state.line(),
                    f"state '{state.name}' has an action but no 'aborted' transition "
                    "(its own or a parent's)",
                    f"add `aborted: {back}` to its transitions: a module can always fail",
                )
            )


def check_parallel_resources(raw: RawBehaviour, problems: list[Problem]) -> None:
    """Report a resource given to states in two regions of one parallel state."""
    for state in raw.states.values():
        if state.kind != "parallel":
            continue
        owner: dict[str, tuple[str, RawState]] = {}
        for region in state.children:
            for leaf in _subtree(raw, region):
                if leaf.doc is None:
                    continue
                for resource in leaf.resources:
                    first = owner.get(resource)
                    if first is None:
                        owner[resource] = (region, leaf)
                    elif first[0] != region:
                        problems.append(
                            Problem(
                                *leaf.resource_at(resource),
                                f"parallel regions '{first[0]}' and '{region}' of state "
                                f"'{state.name}' share resource '{resource}' (states "
                                f"'{first[1].name}' and '{leaf.name}')",
                                f"regions run at the same time: give '{resource}' to one "
                                "region only",
                            )
                        )


def _subtree(raw: RawBehaviour, name: str) -> Iterable[RawState]:
    state = raw.states[name]
    yield state
    for child in state.children:
        yield from _subtree(raw, child)


class StateGraph:
    """Which states each transition enters, for the reachability checks.

    A leaf fires its own and its ancestors' transitions; entering a target
    enters its ancestors, the default children of compound states (their
    initial child) and of parallel states (every region), and the default
    children of the other regions of any parallel ancestor.
    """

    def __init__(self, raw: RawBehaviour) -> None:
        self.raw = raw
        self._entry: dict[str, frozenset[str]] = {}

    def default_entry(self, name: str) -> list[str]:
        """`name`, then the states entered with it by default: initial children, all regions."""
        state = self.raw.states[name]
        out = [name]
        if state.kind == "compound" and state.doc is not None and state.doc.initial:
            out.extend(self.default_entry(state.doc.initial))
        elif state.kind == "parallel":
            for child in state.children:
                out.extend(self.default_entry(child))
        return out

    def entry(self, name: str) -> frozenset[str]:
        """Every state active after a transition to `name`: its default entry, its ancestors and
        the default entry of the other regions of parallel ancestors (cached)."""
        cached = self._entry.get(name)
        if cached is not None:
            return cached
        states = self.raw.states
        entered = set(self.default_entry(name))
        on_path = name
        parent = states[name].parent
        while parent is not None:
            entered.add(parent)
            if states[parent].kind == "parallel":
                for region in states[parent].children:
                    if region != on_path:
                        entered.update(self.default_entry(region))
            on_path, parent = parent, states[parent].parent
        result = self._entry[name] = frozenset(entered)
        return result

    def leaf_targets(self, leaf: str) -> Iterable[str]:
        """Targets of every transition that can fire in `leaf`, its own and inherited."""
        return inherited_transitions(self.raw, leaf).values()

    def reachable(self) -> set[str]:
        """States active at some point after the start; needs a valid `initial` (check_initial)."""
        assert self.raw.initial is not None
        reached = set(self.entry(self.raw.initial))
        queue = deque(n for n in reached if self.raw.states[n].kind == "leaf")
        while queue:
            for target in self.leaf_targets(queue.popleft()):
                for name in self.entry(target):
                    if name not in reached:
                        reached.add(name)
                        if self.raw.states[name].kind == "leaf":
                            queue.append(name)
        return reached

    def returning_leaves(self) -> set[str]:
        """Leaves from which some sequence of events makes the initial state active again.

        Leaves inside one parallel state count as one: another region's exit
        brings them back too (an over-approximation that never rejects a good file).
        """
        raw = self.raw
        assert raw.initial is not None
        leaves = [s.name for s in raw.states.values() if s.kind == "leaf"]
        back: dict[str, list[str]] = {leaf: [] for leaf in leaves}
        groups: dict[str, list[str]] = {}
        for leaf in leaves:
            for target in set(self.leaf_targets(leaf)):
                for name in self.entry(target):
                    if name in back:
                        back[name].append(leaf)
            group = self._outer_parallel(leaf)
            if group is not None:
                groups.setdefault(group, []).append(leaf)
        for members in groups.values():
            for leaf in members:
                back[leaf].extend(members)
        home = {n for n in self.entry(raw.initial) if n in back} | {
            s.name for s in _subtree(raw, raw.initial) if s.kind == "leaf"
        }
        done = set(home)
        queue = deque(home)
        while queue:
            for source in back[queue.popleft()]:
                if source not in done:
                    done.add(source)
                    queue.append(source)
        return done

    def _outer_parallel(self, name: str) -> str | None:
        found = None
        parent = self.raw.states[name].parent
        while parent is not None:
            if self.raw.states[parent].kind == "parallel":
                found = parent
            parent = self.raw.states[parent].parent
        return found


def check_unreachable(raw: RawBehaviour, reached: set[str], problems: list[Problem]) -> None:
    """Report states never reached; one inside an unreachable state is covered by its parent."""
    for state in raw.states.values():
        if state.name in reached:
            continue
        if state.parent is not None and state.parent not in reached:
            continue  # reported with its parent
        sources = [s.name for s in raw.states.values() if state.name in s.transitions.values()]
        hint = (
            "only unreachable states lead to it (" + ", ".join(sources) + ")"
            if sources
            else "no transition leads to it"
        )
        problems.append(
            Problem(
                state.file,
                state.line(),
                f"state '{state.name}' is unreachable from the initial state '{raw.initial}'",
                f"{hint}: add a transition to it, or remove it",
            )
        )


def check_way_back(
    raw: RawBehaviour, graph: StateGraph, reached: set[str], problems: list[Problem]
) -> None:
    """Report reached leaves from which the initial state can never become active again."""
    returning = graph.returning_leaves()
    for state in raw.states.values():
        if state.kind != "leaf" or state.name in returning or state.name not in reached:
            continue
        problems.append(
            Problem(
                state.file,
                state.line(),
                f"the initial state '{raw.initial}' can never be reached again from state "
                f"'{state.name}'",
                f"add a transition that leads back, e.g. `succeeded: {raw.initial}` or "
                f"`aborted: {raw.initial}`",
            )
        )
