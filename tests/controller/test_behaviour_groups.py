"""`groups:` and `extend:` of a group: a fragment's event valid in a whole set of states."""

from __future__ import annotations

from pathlib import Path

import pytest

from cyborg.behaviour.loader import default_behaviour_path, load_behaviour
from cyborg.behaviour.problems import BehaviourError

REPO = Path(__file__).resolve().parents[2]
ROOT = """\
initial: idle
include: [wave.yaml]
groups:
  free: [idle, music, away]
  leaves: [idle, music]
states:
  idle:
    action: cyborg_idle/idle
    transitions: {music_play: music, go: away, aborted: idle}
  music:
    action: cyborg_music/music
    resources: {speaker: cyborg_music}
    transitions: {succeeded: idle, aborted: idle}
  away:
    initial: away_walking
    transitions: {aborted: idle}
    states:
      away_walking: {action: cyborg_away/walk, transitions: {succeeded: idle}}
"""
FRAGMENT = """\
extend:
  free:
    transitions: {wave: waving}
states:
  waving:
    action: cyborg_waver/wave
    transitions: {succeeded: idle, aborted: idle}
"""


def write(folder: Path, root: str = ROOT, fragment: str = FRAGMENT) -> Path:
    (folder / "wave.yaml").write_text(fragment)
    path = folder / "root.yaml"
    path.write_text(root)
    return path


def test_a_group_extension_reaches_every_state_of_the_group(tmp_path: Path) -> None:
    behaviour = load_behaviour(write(tmp_path))
    assert behaviour.transitions_of("idle")["wave"] == "waving"
    assert behaviour.transitions_of("music")["wave"] == "waving"
    # a compound member: the statechart's hierarchy carries it into its children
    assert behaviour.states["away"].transitions["wave"] == "waving"
    assert behaviour.transitions_of("away_walking")["wave"] == "waving"
    assert "wave" not in behaviour.states["waving"].transitions
    assert not behaviour.warnings


def test_a_states_own_transition_wins_over_the_groups_with_a_warning(tmp_path: Path) -> None:
    root = ROOT.replace(
        "{succeeded: idle, aborted: idle}\n  away",
        "{succeeded: idle, aborted: idle, wave: idle}\n  away",
    )
    behaviour = load_behaviour(write(tmp_path, root))
    assert behaviour.states["music"].transitions["wave"] == "idle"  # its own
    assert behaviour.states["idle"].transitions["wave"] == "waving"
    (warning,) = behaviour.warnings
    assert (warning.file, warning.line) == (tmp_path / "wave.yaml", 3)
    assert "state 'music' keeps its own 'wave: idle'" in warning.message
    assert "root.yaml:13" in warning.message


def test_an_explicit_extension_of_a_member_wins_over_the_group(tmp_path: Path) -> None:
    fragment = FRAGMENT.replace("extend:\n", "extend:\n  idle:\n    transitions: {wave: resting}\n")
    fragment += "  resting:\n    action: cyborg_waver/rest\n    transitions: {aborted: idle}\n"
    behaviour = load_behaviour(write(tmp_path, fragment=fragment))
    assert behaviour.states["idle"].transitions["wave"] == "resting"
    assert behaviour.states["music"].transitions["wave"] == "waving"
    assert [(w.line, "state 'idle' keeps its own" in w.message) for w in behaviour.warnings] == [
        (5, True)
    ]


def test_a_group_written_in_two_files_is_the_union(tmp_path: Path) -> None:
    root = ROOT.replace("free: [idle, music, away]", "free: [idle]")
    behaviour = load_behaviour(write(tmp_path, root, FRAGMENT + "groups:\n  free: [music]\n"))
    assert behaviour.states["music"].transitions["wave"] == "waving"
    assert "wave" not in behaviour.states["away"].transitions


def test_a_group_extension_gives_resources_to_each_leaf(tmp_path: Path) -> None:
    fragment = FRAGMENT.replace(
        "extend:\n", "extend:\n  leaves:\n    resources: {lamp: cyborg_waver}\n"
    )
    behaviour = load_behaviour(write(tmp_path, fragment=fragment))
    assert behaviour.states["idle"].resources == {"lamp": ("cyborg_waver",)}
    assert behaviour.states["music"].resources == {
        "speaker": ("cyborg_music",),
        "lamp": ("cyborg_waver",),
    }


def test_group_resources_on_a_compound_member_are_refused_at_their_line(tmp_path: Path) -> None:
    fragment = FRAGMENT.replace("{wave: waving}\n", "{wave: waving}\n    resources: {lamp: x}\n")
    with pytest.raises(BehaviourError) as caught:
        load_behaviour(write(tmp_path, fragment=fragment))
    (problem,) = caught.value.problems
    assert (problem.file, problem.line) == (tmp_path / "wave.yaml", 4)
    assert "group 'free' gives resources to compound state 'away'" in problem.message


@pytest.mark.parametrize(
    "fragment",
    [
        REPO / "examples" / "plain_rospy_module" / "greeter.yaml",
        REPO / "examples" / "plain_rclpy_module" / "greeter.yaml",
        REPO / "examples" / "node_api_module" / "waver.yaml",
    ],
)
def test_the_examples_reach_their_state_wherever_the_robot_is_free_to_talk(
    fragment: Path,
) -> None:
    behaviour = load_behaviour(default_behaviour_path(), [fragment])
    (new,) = (s for s in behaviour.states.values() if s.source and s.source.file == fragment)
    sources = {
        leaf.name
        for leaf in behaviour.leaves()
        if new.name in behaviour.transitions_of(leaf.name).values() and leaf.name != new.name
    }
    assert {"idle", "music", "conversation", "navigation_moving"} <= sources
    assert not sources & {"navigation_planning", "navigation_talking", "joke"}
    assert not behaviour.warnings


def test_the_default_behaviour_defines_the_documented_groups() -> None:
    groups = load_behaviour(default_behaviour_path()).groups
    # navigation.yaml adds wandering's state to the group default.yaml starts
    assert groups["free_to_talk"] == ("idle", "music", "conversation", "navigation_moving")
    assert set(groups["not_navigating"]) == {
        "idle", "music", "conversation", "joke", "weather", "selfie", "simon_says", "follower",
    }  # fmt: skip


def test_a_behaviour_written_back_keeps_its_groups_and_merged_transitions(tmp_path: Path) -> None:
    from cyborg.behaviour.dump import behaviour_to_text
    from cyborg.behaviour.loader import load_behaviour_text

    fragment = REPO / "examples" / "plain_rospy_module" / "greeter.yaml"
    first = load_behaviour(default_behaviour_path(), [fragment])
    second = load_behaviour_text(behaviour_to_text(first), tmp_path / "one.yaml")
    assert second.groups == first.groups
    assert second.states["music"].transitions == first.states["music"].transitions
    assert second.states["music"].transitions["greeter_greet"] == "greeter"
