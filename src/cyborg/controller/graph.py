"""Draw a behaviour as a graphviz graph (`cyborg graph`, and monitors that show the live state).

Compound and parallel states are clusters (parallel regions dashed), a
transition is an edge labelled by its event, a parent's transitions are
drawn from the parent's cluster (they apply to every child), a leaf's label
shows its action server and resources. The `graphviz` package builds the dot
text (quoting handled); rendering to .svg/.png runs graphviz's `dot` program.
"""

from __future__ import annotations

from collections.abc import Set
from html import escape
from pathlib import Path

import graphviz

from cyborg.behaviour.model import Behaviour, StateSpec
from cyborg.errors import CyborgError, NotAvailableError

ACTIVE_FILL = "#ffd54f"
ACTIVE_CLUSTER_FILL = "#fff3c4"
LAST_TRANSITION_COLOR = "#d32f2f"
RENDERED_FORMATS = ("svg", "png", "pdf")


def behaviour_to_dot(
    behaviour: Behaviour,
    active: Set[str] = frozenset(),
    last_transition: tuple[str, str, str] | None = None,
    *,
    compact: bool = False,
    collapsed: Set[str] = frozenset(),
) -> str:
    """The dot text of `behaviour`; `active` states are highlighted, and the edge of
    `last_transition` (source state, event, target state) drawn in red.

    `compact` (the dashboard's view) labels a leaf with its name only, packs the layout and
    writes edge labels larger, so the whole graph stays readable on one screen: the page
    shows a state's action server and resources when it is clicked. `collapsed` compound
    or parallel states are drawn as one node (named by the state): edges from and to
    their children end at it, edges inside it are left out.

    Transitions between the same two nodes (and the same cluster ends) are drawn as one
    edge whose label lists every event, one per line in its own colour: five parallel
    arrows between `conversation` and `navigation_talking` were a knot nobody could read,
    and each line is still its own `<text>` in the SVG, so a viewer can mark the one that
    fired."""
    return _DotBuilder(behaviour, active, last_transition, compact, collapsed).build()


def cluster_name(state: str) -> str:
    return f"cluster_{state}"


class _DotBuilder:
    def __init__(
        self,
        behaviour: Behaviour,
        active: Set[str],
        last_transition: tuple[str, str, str] | None,
        compact: bool = False,
        collapsed: Set[str] = frozenset(),
    ) -> None:
        self.b = behaviour
        self.collapsed = {c for c in collapsed if c in behaviour.states}
        self._drawn: set[tuple[str, str, str]] = set()
        self._groups: dict[tuple[str, str, str, str], list[tuple[str, dict[str, str]]]] = {}
        """Edges by (tail, head, ltail, lhead), in drawing order: each group is one edge."""
        self.active = active
        self.last = last_transition
        self.compact = compact
        graph_attr = {"compound": "true", "rankdir": "LR", "fontname": "Helvetica"}
        if compact:
            graph_attr.update(nodesep="0.05", ranksep="0.2")
        self.graph = graphviz.Digraph(
            "behaviour",
            graph_attr=graph_attr,
            node_attr={"shape": "box", "style": "rounded", "fontname": "Helvetica"},
            edge_attr={"fontname": "Helvetica", "fontsize": "12" if compact else "10"},
        )

    def build(self) -> str:
        self.graph.node("__start", label="", shape="point", width="0.15")
        for state in self.b.top_level():
            self._add_state(self.graph, state)
        self._edge("__start", self.b.initial, "", {})
        for state in self.b.states.values():
            for event, target in state.transitions.items():
                self._transition(state, event, target)
        for (tail, head, ltail, lhead), members in self._groups.items():
            ends = {k: v for k, v in (("ltail", ltail), ("lhead", lhead)) if v}
            label, attrs = _merged(members)
            self.graph.edge(tail, head, label=label, **attrs, **ends)
        return self.graph.source

    # -- states ------------------------------------------------------------

    def _shown(self, name: str) -> str:
        """The node that stands for `name`: its outermost collapsed ancestor, or itself."""
        shown = name
        for parent in self.b.ancestors(name):
            if parent in self.collapsed:
                shown = parent
        return shown

    def _is_node(self, name: str) -> bool:
        """Drawn as a node: a leaf, or a collapsed state (not hidden in a collapsed one)."""
        return self._shown(name) == name and (
            self.b.states[name].kind == "leaf" or name in self.collapsed
        )

    def _add_state(self, graph: graphviz.Digraph, state: StateSpec) -> None:
        in_parallel = state.parent is not None and self.b.states[state.parent].kind == "parallel"
        if state.kind != "leaf" and state.name in self.collapsed:
            inside = sum(1 for s in self.b.states if state.name in self.b.ancestors(s))
            attrs = {"tooltip": state.description or state.name, "peripheries": "2"}
            style = "rounded,bold"
            if state.name in self.active:
                attrs.update(fillcolor=ACTIVE_CLUSTER_FILL)
                style += ",filled"
            graph.node(state.name, label=f"{state.name} (+{inside})", style=style, **attrs)
            return
        if state.kind == "leaf":
            attrs = {"tooltip": state.description or state.name}
            style = "rounded,dashed" if in_parallel else "rounded"
            if state.name in self.active:
                attrs.update(fillcolor=ACTIVE_FILL, penwidth="2")
                style += ",filled"
            label = state.name if self.compact else self._leaf_label(state)
            graph.node(state.name, label=label, style=style, **attrs)
            return
        with graph.subgraph(name=cluster_name(state.name)) as cluster:
            styles = ["rounded"]
            if in_parallel:
                styles.append("dashed")
            if state.kind == "parallel":
                styles.append("bold")
            attrs = {"tooltip": state.description or state.name}
            if state.name in self.active:
                styles.append("filled")
                attrs["fillcolor"] = ACTIVE_CLUSTER_FILL
            cluster.attr(
                label=state.name + (" (parallel)" if state.kind == "parallel" else ""),
                style=",".join(styles),
                **attrs,
            )
            if state.kind == "compound" and state.initial is not None:
                marker = f"__initial_{state.name}"
                cluster.node(marker, label="", shape="point", width="0.1")
                self._edge(marker, state.initial, "", {})
            for child in state.children:
                self._add_state(cluster, self.b.states[child])

    @staticmethod
    def _leaf_label(state: StateSpec) -> str:
        lines = [state.name]
        if state.action:
            lines.append(f"[{state.action}]")
        lines.extend(
            f"{resource}: {', '.join(nodes)}" for resource, nodes in state.resources.items()
        )
        return "\\n".join(lines)

    # -- edges -------------------------------------------------------------

    def _entry_leaf(self, name: str) -> str:
        """The node an edge into `name` points at: its first default leaf (or the collapsed
        state that hides it)."""
        return self._shown(self.b.initial_leaves(name)[0])

    def _inside(self, node: str, state: str) -> bool:
        return node == state or state in self.b.ancestors(node)

    def _edge(self, tail: str, head_state: str, label: str, attrs: dict[str, str]) -> None:
        head = self._entry_leaf(head_state)
        if (
            self.b.states[head_state].kind != "leaf"
            and not self._is_node(head_state)
            and self._shown(head_state) == head_state
            and not self._inside(tail, head_state)
        ):
            attrs = {**attrs, "lhead": cluster_name(head_state)}
        if tail == head and tail in self.collapsed:
            return  # a transition inside a collapsed state
        if (tail, head, label) in self._drawn:
            return  # several hidden children's edges become one
        self._drawn.add((tail, head, label))
        style = {k: v for k, v in attrs.items() if k not in ("ltail", "lhead")}
        key = (tail, head, attrs.get("ltail", ""), attrs.get("lhead", ""))
        self._groups.setdefault(key, []).append((label, style))

    def _transition(self, state: StateSpec, event: str, target: str) -> None:
        attrs: dict[str, str] = {}
        if state.kind == "leaf" or self._shown(state.name) != state.name:
            tail = self._shown(state.name)
        elif state.name in self.collapsed:
            tail = state.name
        else:
            tail = self._entry_leaf(state.name)
            head = self._entry_leaf(target)
            if not self._inside(head, state.name) and tail != state.name:
                attrs["ltail"] = cluster_name(state.name)
        if event == "aborted":
            attrs.update(color="gray50", fontcolor="gray40", style="dashed")
        elif event == "succeeded":
            attrs.update(color="darkgreen", fontcolor="darkgreen")
        if self._is_last(state.name, event, target):
            attrs.update(color=LAST_TRANSITION_COLOR, fontcolor=LAST_TRANSITION_COLOR)
            attrs.update(penwidth="2.5", style="bold")
        self._edge(tail, target, event, attrs)

    def _is_last(self, defined_in: str, event: str, target: str) -> bool:
        """Whether the last transition taken is this edge (possibly inherited from a parent)."""
        if self.last is None:
            return False
        source, last_event, last_target = self.last
        if last_event != event or last_target != target or source not in self.b.states:
            return False
        for state in (source, *self.b.ancestors(source)):
            if event in self.b.states[state].transitions:
                return state == defined_in
        return False


def _merged(members: list[tuple[str, dict[str, str]]]) -> tuple[str, dict[str, str]]:
    """One edge for parallel transitions: the label and the edge's own attributes.

    A single transition keeps its plain label. Several get an HTML label, one event per
    line in that event's colour; the edge is red if the last transition is among them, else
    styled as its members when they all agree, else plain."""
    if len(members) == 1:
        return members[0]
    lines = []
    for label, attrs in members:
        text = escape(label)
        colour = attrs.get("fontcolor")
        lines.append(f'<font color="{colour}">{text}</font>' if colour else text)
    last = next((a for _, a in members if a.get("color") == LAST_TRANSITION_COLOR), None)
    if last is not None:
        attrs = {k: v for k, v in last.items() if k != "fontcolor"}
    elif all(a == members[0][1] for _, a in members):
        attrs = {k: v for k, v in members[0][1].items() if k != "fontcolor"}
    else:
        attrs = {}
    return "<" + "<br/>".join(lines) + ">", attrs


def render(dot: str, out_path: str | Path) -> Path:
    """Write `dot` to `out_path`: as text for .dot/.gv, else rendered by graphviz's `dot`."""
    out = Path(out_path)
    if out.is_dir():
        raise CyborgError(f"cannot draw to '{out}': it is a folder; give a file such as b.svg")
    suffix = out.suffix.lower().lstrip(".")
    if not suffix:
        raise CyborgError(
            f"cannot draw '{out}': no format suffix; use a name ending .svg, .png, .pdf or .dot"
        )
    if suffix in ("dot", "gv"):
        _write(out, dot.encode("utf-8"))
        return out
    if suffix not in RENDERED_FORMATS:
        raise CyborgError(
            f"cannot draw '{out}': unknown format '.{suffix}'; use .svg, .png, .pdf or .dot"
        )
    try:
        data = graphviz.Source(dot).pipe(format=suffix)
    except graphviz.ExecutableNotFound as exc:
        raise NotAvailableError(
            "drawing .svg/.png needs graphviz's `dot` program: install graphviz "
            "(Debian/Ubuntu: `apt-get install graphviz`), or write a .dot file"
        ) from exc
    except graphviz.CalledProcessError as exc:
        detail = (exc.stderr or b"").decode(errors="replace").strip()
        raise CyborgError(f"graphviz failed to draw '{out}': {detail}") from exc
    _write(out, data)
    return out


def _write(out: Path, data: bytes) -> None:
    try:
        out.write_bytes(data)
    except OSError as exc:
        raise CyborgError(f"cannot write '{out}': {exc.strerror or exc}") from exc
