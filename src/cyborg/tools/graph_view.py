"""The behaviour graph for live viewers: one SVG, plus what to highlight in it.

Graphviz runs once per behaviour (about 0.1 s): the page gets that SVG and
highlights the active states and the last transition itself, by the `<title>`
graphviz gives every node (`state`), cluster (`cluster_state`) and edge
(`tail->head`). A state change therefore costs no graphviz run, which keeps
the page's update latency in milliseconds. The downloadable SVG is rendered
with the highlights baked in by `cyborg.controller.graph.behaviour_to_dot`.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import graphviz

from cyborg.behaviour.model import Behaviour
from cyborg.controller.graph import behaviour_to_dot, cluster_name
from cyborg.errors import NotAvailableError


class GraphUnavailable(NotAvailableError):
    """The graph cannot be drawn (graphviz missing or failing); the message says why."""


def render_svg(dot: str) -> str:
    try:
        data = graphviz.Source(dot).pipe(format="svg")
    except graphviz.ExecutableNotFound as exc:
        raise GraphUnavailable(
            "drawing the graph needs graphviz's `dot` program (apt-get install graphviz)"
        ) from exc
    except graphviz.CalledProcessError as exc:
        detail = (exc.stderr or b"").decode(errors="replace").strip()
        raise GraphUnavailable(f"graphviz failed: {detail}") from exc
    return data.decode("utf-8")


def defining_state(behaviour: Behaviour, leaf: str, event: str) -> str | None:
    """The state (the leaf or one of its ancestors) whose transition `event` fires in `leaf`."""
    if leaf not in behaviour.states:
        return None
    for state in (leaf, *behaviour.ancestors(leaf)):
        if event in behaviour.states[state].transitions:
            return state
    return None


def last_transition(
    behaviour: Behaviour, from_leaves: Iterable[str], event: str
) -> tuple[str, str, str] | None:
    """(source state, event, target state) of the transition `event` took from `from_leaves`."""
    if not event:
        return None
    for leaf in from_leaves:
        definer = defining_state(behaviour, leaf, event)
        if definer is not None:
            return (leaf, event, behaviour.states[definer].transitions[event])
    return None


def highlight(
    behaviour: Behaviour, active: Iterable[str], last: tuple[str, str, str] | None
) -> dict[str, Any]:
    """What the page marks: active leaves, active clusters and the last edge (SVG titles)."""
    leaves = [s for s in active if s in behaviour.states]
    clusters: list[str] = []
    for leaf in leaves:
        for parent in behaviour.ancestors(leaf):
            name = cluster_name(parent)
            if name not in clusters:
                clusters.append(name)
    edge = None
    if last is not None:
        source, event, target = last
        definer = defining_state(behaviour, source, event)
        if definer is not None and target in behaviour.states:
            spec = behaviour.states[definer]
            tail = definer if spec.kind == "leaf" else behaviour.initial_leaves(definer)[0]
            head = behaviour.initial_leaves(target)[0]
            edge = {"title": f"{tail}->{head}", "label": event}
    return {"nodes": leaves, "clusters": clusters, "edge": edge}


def active_states(behaviour: Behaviour, leaves: Iterable[str]) -> set[str]:
    """The leaves and all their ancestors (what `behaviour_to_dot` fills)."""
    out: set[str] = set()
    for leaf in leaves:
        if leaf in behaviour.states:
            out.add(leaf)
            out.update(behaviour.ancestors(leaf))
    return out


def collapsible(behaviour: Behaviour) -> set[str]:
    """States that can be drawn as one node: the compound and parallel ones."""
    return {name for name, spec in behaviour.states.items() if spec.kind != "leaf"}


def view_svg(behaviour: Behaviour, collapsed: Iterable[str]) -> str:
    """The page's graph with `collapsed` states drawn as one node each (ValueError for a
    name that is not a compound or parallel state)."""
    wanted = frozenset(collapsed)
    unknown = sorted(wanted - collapsible(behaviour))
    if unknown:
        raise ValueError(f"not a compound or parallel state: {', '.join(unknown)[:200]}")
    cached = _views.get((id(behaviour), wanted))
    if cached is None:
        cached = render_svg(behaviour_to_dot(behaviour, compact=True, collapsed=wanted))
        if len(_views) > 64:
            _views.clear()
        _views[(id(behaviour), wanted)] = cached
    return cached


_views: dict[tuple[int, frozenset[str]], str] = {}


def download_svg(
    behaviour: Behaviour, leaves: Iterable[str], last: tuple[str, str, str] | None
) -> str:
    """The graph with `leaves` active and `last` highlighted, rendered once per such state
    (the dashboard's download: a page asking again and again gets the same rendering)."""
    key = (id(behaviour), tuple(sorted(leaves)), last)
    cached = _downloads.get(key)
    if cached is None:
        cached = render_svg(behaviour_to_dot(behaviour, active_states(behaviour, key[1]), last))
        if len(_downloads) > 64:
            _downloads.clear()
        _downloads[key] = cached
    return cached


_downloads: dict[tuple[int, tuple[str, ...], tuple[str, str, str] | None], str] = {}
