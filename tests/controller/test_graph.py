"""`behaviour_to_dot` draws states, clusters and transitions; `render` writes the formats."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

from cyborg.behaviour.loader import default_behaviour_path, load_behaviour
from cyborg.cli.main import main
from cyborg.controller.graph import LAST_TRANSITION_COLOR, behaviour_to_dot, render
from cyborg.errors import CyborgError, NotAvailableError

HIERARCHY = Path(__file__).parent.parent / "data" / "valid" / "hierarchy.yaml"
needs_dot = pytest.mark.skipif(shutil.which("dot") is None, reason="needs graphviz (dot)")


def edges(dot: str) -> list[str]:
    return [line.strip() for line in dot.splitlines() if "->" in line]


def labels(edge: str) -> list[str]:
    """The events an edge line is labelled with: one, or each line of a merged edge's
    HTML label (`<a<br/><font color="...">b</font>>`)."""
    match = re.search(r"label=(<.*>|\"[^\"]*\"|\S+?)(?=[ \]])", edge)
    if match is None:
        return []
    text = match.group(1)
    if text.startswith("<"):
        return [re.sub(r"<[^>]+>", "", line) for line in text[1:-1].split("<br/>")]
    return [text.strip('"')]


def node_line(dot: str, state: str) -> str:
    return next(line for line in dot.splitlines() if line.strip().startswith(f"{state} ["))


def cluster_attributes(dot: str, state: str) -> str:
    """The attribute line right after the cluster's opening line."""
    return dot.split(f"subgraph cluster_{state} {{\n", 1)[1].split("\n", 1)[0]


def test_clusters_nodes_and_labels() -> None:
    dot = behaviour_to_dot(load_behaviour(HIERARCHY))
    assert "subgraph cluster_navigation {" in dot
    assert "subgraph cluster_both {" in dot
    assert "subgraph cluster_dancing {" in dot
    assert 'label="both (parallel)"' in dot
    # the region inside the parallel state is dashed, the plain compound is not
    assert "dashed" in cluster_attributes(dot, "dancing")
    assert "dashed" not in cluster_attributes(dot, "navigation")
    assert "bold" in cluster_attributes(dot, "both")
    music = node_line(dot, "music")
    assert "dashed" in music and "speaker: cyborg_music" in music
    assert "[cyborg_music/music]" in music
    # every transition is an edge labelled by its event
    labelled = edges(dot)
    assert any(e.startswith("navigation_planning -> navigation_moving") and
               "label=navigation_start_moving" in e for e in labelled)  # fmt: skip


def test_parent_transitions_start_at_the_cluster_and_compound_targets_end_at_it() -> None:
    dot = behaviour_to_dot(load_behaviour(HIERARCHY))
    stop = [e for e in edges(dot) if "stop" in labels(e)]
    assert any("ltail=cluster_navigation" in e for e in stop)
    assert any("ltail=cluster_both" in e for e in stop)
    go = next(e for e in edges(dot) if "label=go" in e)
    assert go.startswith("idle -> navigation_planning") and "lhead=cluster_navigation" in go


def test_active_states_and_last_transition_are_highlighted() -> None:
    b = load_behaviour(default_behaviour_path())
    dot = behaviour_to_dot(
        b,
        active={"navigation", "navigation_planning"},
        last_transition=("idle", "music_play", "music"),
    )
    planning = node_line(dot, "navigation_planning")
    idle = node_line(dot, "idle")
    assert "filled" in planning and "filled" not in idle
    red = [e for e in edges(dot) if LAST_TRANSITION_COLOR in e]
    assert len(red) == 1 and red[0].startswith("idle -> music")


def test_inherited_last_transition_highlights_the_parent_edge() -> None:
    b = load_behaviour(default_behaviour_path())
    dot = behaviour_to_dot(b, last_transition=("navigation_planning", "aborted", "idle"))
    (red,) = [e for e in edges(dot) if LAST_TRANSITION_COLOR in e]
    assert "ltail=cluster_navigation" in red


def test_render_dot_text(tmp_path: Path) -> None:
    dot = behaviour_to_dot(load_behaviour(HIERARCHY))
    out = render(dot, tmp_path / "b.dot")
    assert out.read_text() == dot


@needs_dot
def test_render_svg_and_png(tmp_path: Path) -> None:
    dot = behaviour_to_dot(load_behaviour(default_behaviour_path()))
    svg = render(dot, tmp_path / "b.svg").read_text()
    assert svg.lstrip().startswith("<?xml") and "<svg" in svg
    assert re.search(r">navigation_talking<", svg)
    assert render(dot, tmp_path / "b.png").read_bytes().startswith(b"\x89PNG")


def test_unknown_format_is_a_user_error(tmp_path: Path) -> None:
    with pytest.raises(CyborgError, match=r"unknown format '\.jpg'"):
        render("digraph {}", tmp_path / "b.jpg")


@pytest.mark.parametrize(
    ("name", "words"),
    [
        ("folder.dot", "it is a folder"),
        ("noext", "no format suffix"),
        ("missing_dir/b.dot", "cannot write"),
    ],
)
def test_bad_output_paths_are_user_errors(tmp_path: Path, name: str, words: str) -> None:
    (tmp_path / "folder.dot").mkdir()
    with pytest.raises(CyborgError, match=words):
        render("digraph {}", tmp_path / name)


def test_missing_dot_program_says_to_install_graphviz(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("PATH", str(tmp_path))  # no `dot` on this PATH
    with pytest.raises(NotAvailableError, match="apt-get install graphviz"):
        render("digraph {}", tmp_path / "b.svg")


@needs_dot
def test_cyborg_graph_command(tmp_path: Path) -> None:
    out = tmp_path / "default.svg"
    assert main(["graph", "-o", str(out)]) == 0
    assert "<svg" in out.read_text()
    assert main(["graph", str(HIERARCHY), "-o", str(tmp_path / "h.dot")]) == 0
    assert "cluster_both" in (tmp_path / "h.dot").read_text()
    assert main(["graph", str(HIERARCHY.parent.parent / "broken" / "empty.yaml"), "-o",
                 str(tmp_path / "x.svg")]) == 1  # fmt: skip


def test_parallel_transitions_are_one_edge_listing_every_event() -> None:
    """The default behaviour's conversation -> navigation_talking transitions (and every
    other parallel set) are one edge whose label lists each event: no knot of arrows."""
    b = load_behaviour(default_behaviour_path())
    dot = behaviour_to_dot(b, compact=True)
    lines = edges(dot)
    ends = [e.split(" [", 1)[0] + (" ltail" if "ltail=" in e else "") for e in lines]
    assert len(ends) == len(set(ends)), "two edges between the same two nodes"
    (talk,) = [e for e in lines if e.startswith("conversation -> navigation_talking")]
    wanted = [
        event
        for event, target in b.states["conversation"].transitions.items()
        if target == "navigation_talking"
    ]
    assert len(wanted) >= 3 and labels(talk) == wanted
    # every transition's event is still written on some edge
    shown = {event for e in lines for event in labels(e)}
    assert b.events() <= shown


def test_a_merged_edge_is_red_when_any_of_its_events_was_the_last() -> None:
    b = load_behaviour(default_behaviour_path())
    last = ("conversation", "navigation_feedback", "navigation_talking")
    dot = behaviour_to_dot(b, last_transition=last)
    (red,) = [e for e in edges(dot) if LAST_TRANSITION_COLOR in e]
    assert red.startswith("conversation -> navigation_talking")
    assert f'<font color="{LAST_TRANSITION_COLOR}">navigation_feedback</font>' in red
    assert "navigation_information" in labels(red)
