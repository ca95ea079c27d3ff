"""Valid behaviour files load into the right model; more rules checked on inline text."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from cyborg.behaviour.generate import generate_behaviour_text
from cyborg.behaviour.loader import (
    default_behaviour_path,
    load_behaviour,
    load_behaviour_text,
)
from cyborg.behaviour.model import Limits
from cyborg.behaviour.problems import BehaviourError, Problem

VALID = Path(__file__).parent.parent / "data" / "valid"

DEFAULT_STATES = {
    "idle", "music", "conversation", "joke", "weather", "selfie", "simon_says", "follower",
    "navigation_planning", "navigation_moving", "navigation_talking",
}  # fmt: skip


def load(text: str, filename: str = "inline.yaml") -> object:
    return load_behaviour_text(textwrap.dedent(text), filename)


def problems(text: str) -> list[Problem]:
    with pytest.raises(BehaviourError) as caught:
        load(text)
    return caught.value.problems


def test_default_behaviour_has_the_states_of_the_thesis() -> None:
    b = load_behaviour(default_behaviour_path())
    assert {s.name for s in b.leaves()} == DEFAULT_STATES
    assert b.initial == "idle"
    assert [f.name for f in b.files] == ["default.yaml", "navigation.yaml"]
    assert b.action_servers()["navigation_moving"] == "cyborg_navigation/moving"
    for leaf in b.leaves():
        assert "aborted" in b.transitions_of(leaf.name)
        assert leaf.description
    # the deliberate deviation: questions go back to the conversation
    for question in ("joke", "weather", "selfie", "simon_says", "follower"):
        assert b.transitions_of(question)["succeeded"] == "conversation"
    assert b.transitions_of("conversation")["succeeded"] == "idle"
    assert b.states["conversation"].resources["speaker"] == (
        "cyborg_conversation",
        "cyborg_navigation",
    )
    assert b.states["navigation_moving"].resources == {
        "base": ("cyborg_navigation",),
        "speaker": ("cyborg_navigation",),
    }
    # the digest's navigation edges
    assert b.transitions_of("navigation_moving")["aborted"] == "navigation_talking"
    assert b.transitions_of("navigation_planning")["aborted"] == "idle"  # inherited
    assert b.transitions_of("navigation_talking")["navigation_feedback_completed"] == (
        "conversation"
    )
    assert b.states["music"].limits.max_duration == 300


def test_compound_parallel_include_and_limits() -> None:
    b = load_behaviour(VALID / "hierarchy.yaml")
    nav, both, dancing = b.states["navigation"], b.states["both"], b.states["dancing"]
    assert (nav.kind, nav.initial, nav.children) == (
        "compound",
        "navigation_planning",
        ("navigation_planning", "navigation_moving"),
    )
    assert both.kind == "parallel" and both.children == ("music", "dancing")
    assert dancing.kind == "compound" and dancing.parent == "both"
    assert b.ancestors("dance_fast") == ("dancing", "both")
    assert b.initial_leaves("both") == ["music", "dance_slow"]
    assert b.initial_leaves("navigation") == ["navigation_planning"]
    # inherited transitions, innermost wins
    assert b.transitions_of("navigation_planning")["aborted"] == "idle"
    assert b.transitions_of("navigation_moving")["aborted"] == "navigation_planning"
    assert b.transitions_of("dance_fast")["stop"] == "idle"
    # names normalised, one node or a list
    assert b.states["idle"].action == "cyborg_idle/idle"
    assert b.states["navigation_planning"].resources == {"base": ("cyborg_navigation",)}
    assert b.states["navigation_moving"].resources["base"] == ("cyborg_navigation", "rosarnl_node")
    # defaults <- parent <- own
    assert b.states["idle"].limits == Limits(3.0, 1.5, None)
    assert b.states["navigation_planning"].limits == Limits(3.0, 1.5, 100.0)
    assert b.states["navigation_moving"].limits == Limits(3.0, 4.0, None)
    # sources and files
    assert b.files == (VALID / "hierarchy.yaml", VALID / "hierarchy_fragment.yaml")
    music = b.states["music"].source
    assert music is not None and music.file.name == "hierarchy_fragment.yaml"
    assert music.line == 7


def test_a_file_included_twice_is_read_once(tmp_path: Path) -> None:
    (tmp_path / "a.yaml").write_text("include: [c.yaml]\nstates: {}\n")
    (tmp_path / "b.yaml").write_text("include: [c.yaml]\nstates: {}\n")
    (tmp_path / "c.yaml").write_text("states:\n  music: {transitions: {succeeded: idle}}\n")
    root = tmp_path / "root.yaml"
    root.write_text(
        "initial: idle\ninclude: [a.yaml, b.yaml]\n"
        "states:\n  idle: {transitions: {music_play: music}}\n"
    )
    b = load_behaviour(root)
    assert [f.name for f in b.files] == ["root.yaml", "a.yaml", "c.yaml", "b.yaml"]


def test_leaf_without_action_just_waits_and_empty_state_is_a_leaf() -> None:
    b = load(
        """
        initial: idle
        states:
          idle:
            transitions: {wait: waiting}
          waiting:
            transitions: {done: idle}
        """
    )
    assert b.states["waiting"].action is None  # type: ignore[attr-defined]


def test_state_reachable_only_as_parallel_region_entry() -> None:
    # 'b' is never a target: it is entered as the default of a region
    load(
        """
        initial: idle
        states:
          idle: {transitions: {go: a}}
          p:
            parallel: true
            transitions: {stop: idle}
            states:
              a: {}
              b: {}
        """
    )


def test_parallel_exit_from_one_region_counts_for_the_others() -> None:
    # 'b' itself has no way back, but region 'a' can leave the parallel state
    load(
        """
        initial: idle
        states:
          idle: {transitions: {go: p}}
          p:
            parallel: true
            states:
              a: {transitions: {stop: idle}}
              b: {}
        """
    )


@pytest.mark.parametrize(
    ("text", "words"),
    [
        (
            """
            initial: idle
            defaults: {sever_timeout: 1}
            states: {idle: {}}
            """,
            ("unknown key 'sever_timeout' in 'defaults'", "did you mean 'server_timeout'?"),
        ),
        (
            """
            initial: idle
            states:
              idle: {transitions: {go: nav}}
              nav:
                action: cyborg_navigation/planning
                initial: a
                transitions: {aborted: idle}
                states: {a: {transitions: {x: idle}}}
            """,
            ("compound state 'nav' has 'action'", "only leaf states"),
        ),
        (
            """
            initial: idle
            states:
              idle: {initial: x}
            """,
            ("state 'idle' has an 'initial' but no child states",),
        ),
        (
            """
            initial: inner
            states:
              outer:
                initial: inner
                states: {inner: {}}
            """,
            ("initial state 'inner' is not a top-level state", "`initial: outer`"),
        ),
        (
            """
            initial: idle
            states:
              idle: {limits: {max_duration: .nan}}
            """,
            ("limit 'max_duration' in state 'idle' must be a finite number",),
        ),
        (
            """
            initial: idle
            states:
              idle: {limits: {server_timeout: true}}
            """,
            ("limit 'server_timeout'", "number of seconds", "boolean"),
        ),
        (
            """
            initial: idle
            states:
              idle: {resources: {speaker: [cyborg_idle, 5]}}
            """,
            ("resource 'speaker'", "the number 5"),
        ),
        (
            """
            initial: idle
            states:
              idle: {resources: {speaker: "not a node"}}
            """,
            ("invalid node name 'not a node'", "resource 'speaker'"),
        ),
        (
            """
            initial: idle
            states:
              idle: {parallel: yes please}
            """,
            ("'parallel' in state 'idle' must be true or false",),
        ),
        (
            """
            initial: idle
            include: other.yaml
            states: {idle: {}}
            """,
            ("'include' in the root file must be a list", "`include: [other.yaml]`"),
        ),
        (
            """
            - idle
            - music
            """,
            ("the file must be a mapping", "not a list"),
        ),
        (
            """
            initial: idle
            states:
              idle: {transitions: {go: p}}
              p:
                parallel: true
                initial: a
                states: {a: {transitions: {x: idle}}, b: {}}
            """,
            ("parallel state 'p' has an 'initial'",),
        ),
        (
            """
            initial: idle
            states:
              idle:
                transitions: {go: nav}
              nav:
                initial: a
                states:
                  a: {transitions: {x: idle}}
                  idle: {}
            """,
            ("duplicate state name 'idle'", "inline.yaml:4"),
        ),
    ],
)
def test_more_rules(text: str, words: tuple[str, ...]) -> None:
    found = problems(text)
    assert len(found) == 1, [str(p) for p in found]
    for word in words:
        assert word in str(found[0])


def test_problem_lines_point_at_the_key() -> None:
    found = problems(
        """\
        initial: idle
        states:
          idle:
            transitions:
              music_play: music
              joke_tell: jok
          music:
            transitions: {succeeded: idle}
        """
    )
    assert [(p.line, p.message) for p in found] == [
        (6, "unknown target 'jok' in state 'idle' (event 'joke_tell')")
    ]


def test_tabs_give_a_syntax_error_with_a_hint() -> None:
    found = problems("initial: idle\nstates:\n\tidle: {}\n")
    assert found[0].line == 3 and "YAML syntax error" in found[0].message


def test_missing_root_file() -> None:
    with pytest.raises(BehaviourError, match="behaviour file not found"):
        load_behaviour("/nonexistent/behaviour.yaml")


def test_generated_behaviour_is_valid_and_loads() -> None:
    """Its load time is measured by `cyborg bench` (behaviour_load), not asserted here."""
    text = generate_behaviour_text(1000, 10)
    b = load_behaviour_text(text, "generated.yaml")
    assert len(b.states) == 1000
    assert sum(len(s.transitions) for s in b.states.values()) == 10_000


def test_anchors_and_merge_keys_share_transitions() -> None:
    b = load(
        """\
        initial: idle
        x-common: &common {aborted: idle, conversation_detected: idle}
        states:
          idle:
            transitions: {<<: *common, music_play: music}
          music:
            action: cyborg_music/music
            transitions:
              <<: *common
              aborted: music
        """
    )
    assert b.states["music"].transitions == {  # type: ignore[attr-defined]
        "aborted": "music",  # explicit keys win
        "conversation_detected": "idle",
    }


def test_a_merged_typo_is_reported_at_the_merge_line() -> None:
    found = problems(
        """\
        initial: idle
        x-common: &common {aborted: idel}
        states:
          idle:
            transitions:
              <<: *common
        """
    )
    assert [(p.line, p.hint) for p in found] == [(6, "did you mean 'idle'?")]


def test_python_tags_are_refused_not_run() -> None:
    found = problems(
        """\
        initial: idle
        states:
          idle:
            action: !!python/name:os.system
        """
    )
    assert len(found) == 1 and found[0].line == 4 and "remove the '!!' tag" in found[0].hint


@pytest.mark.parametrize(
    ("include", "words"),
    [
        ('"a\\0b"', "not found"),  # a NUL in the name
        ('""', "is not a file"),  # the folder itself
        ("/dev/zero", "is not a file"),  # never read (it has no end)
    ],
)
def test_odd_includes_are_problems(include: str, words: str, tmp_path: Path) -> None:
    with pytest.raises(BehaviourError) as caught:
        load_behaviour_text(
            f"initial: idle\ninclude: [{include}]\nstates: {{idle: {{}}}}\n",
            tmp_path / "root.yaml",
        )
    (problem,) = caught.value.problems
    assert problem.line == 2 and words in problem.message


def test_a_folder_as_root_file(tmp_path: Path) -> None:
    with pytest.raises(BehaviourError, match="not a file"):
        load_behaviour(tmp_path)


def write(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.write_text(textwrap.dedent(text))
    return path


ROOT_WITH_TWO_PLUGINS = """\
    initial: idle
    include: [music.yaml, dance.yaml]
    states:
      idle:
        action: cyborg_idle/idle
        resources: {speaker: cyborg_idle}
        transitions: {aborted: idle}
    """


def test_fragments_plug_themselves_in_with_extend(tmp_path: Path) -> None:
    root = write(tmp_path, "root.yaml", ROOT_WITH_TWO_PLUGINS)
    write(
        tmp_path,
        "music.yaml",
        """\
        extend:
          idle:
            transitions: {music_play: music}
            resources: {speaker: /cyborg_music}
        states:
          music: {action: cyborg_music/music, transitions: {succeeded: idle, aborted: idle}}
        """,
    )
    write(
        tmp_path,
        "dance.yaml",
        """\
        extend:
          idle:
            transitions: {dance: dancing}
            resources: {speaker: [cyborg_dance, cyborg_music]}
        states:
          dancing: {action: cyborg_dance/dance, transitions: {succeeded: idle, aborted: idle}}
        """,
    )
    b = load_behaviour(root)
    idle = b.states["idle"]
    assert idle.transitions == {"aborted": "idle", "music_play": "music", "dance": "dancing"}
    assert idle.resources == {"speaker": ("cyborg_idle", "cyborg_music", "cyborg_dance")}
    assert idle.source.file == root  # the state stays where it was defined


def test_an_extension_counts_for_reachability(tmp_path: Path) -> None:
    """Without the extension `music` is unreachable; with it the behaviour is valid."""
    root = write(tmp_path, "root.yaml", ROOT_WITH_TWO_PLUGINS.replace(", dance.yaml", ""))
    plugin = """\
        {extend}
        states:
          music: {{action: cyborg_music/music, transitions: {{succeeded: idle, aborted: idle}}}}
        """
    write(tmp_path, "music.yaml", plugin.format(extend="extend: {idle: {transitions: {m: music}}}"))
    assert load_behaviour(root).transitions_of("idle")["m"] == "music"
    write(tmp_path, "music.yaml", plugin.format(extend=""))
    with pytest.raises(BehaviourError, match="'music' is unreachable"):
        load_behaviour(root)


@pytest.mark.parametrize(
    ("extension", "line", "words"),
    [
        ("idle: {transitions: {Music: music}}", 2, "invalid event name 'Music'"),
        ("idle: {transitions: {music_play: 3}}", 2, "must be a state name, not the number 3"),
        ("idle: {resources: {speaker: 'no such'}}", 2, "invalid node name 'no such'"),
        ("idle: {}", 2, "must be a mapping with 'transitions' or 'resources'"),
        ("idle: [music]", 2, "not a list"),
        ("top: {resources: {speaker: cyborg_music}}", 2, "resources belong to leaf states"),
    ],
)
def test_extension_mistakes(tmp_path: Path, extension: str, line: int, words: str) -> None:
    root = write(
        tmp_path,
        "root.yaml",
        """\
        initial: top
        include: [plugin.yaml]
        states:
          top:
            initial: idle
            transitions: {aborted: top}
            states:
              idle: {action: cyborg_idle/idle, transitions: {music_play: music}}
              music: {action: cyborg_music/music, transitions: {succeeded: idle}}
        """,
    )
    plugin = write(tmp_path, "plugin.yaml", f"extend:\n  {extension}\n")
    with pytest.raises(BehaviourError) as caught:
        load_behaviour(root)
    found = [p for p in caught.value.problems if words in str(p)]
    assert found, [str(p) for p in caught.value.problems]
    assert (found[0].file, found[0].line) == (plugin, line)


def test_a_resource_shared_through_an_extension_is_reported_there(tmp_path: Path) -> None:
    root = write(
        tmp_path,
        "root.yaml",
        """\
        initial: idle
        include: [plugin.yaml]
        states:
          idle: {action: cyborg_idle/idle, transitions: {both: both, aborted: idle}}
          both:
            parallel: true
            transitions: {aborted: idle}
            states:
              music: {action: cyborg_music/music, resources: {speaker: cyborg_music}}
              dance: {action: cyborg_dance/dance}
        """,
    )
    plugin = write(tmp_path, "plugin.yaml", "extend:\n  dance:\n    resources: {speaker: d}\n")
    with pytest.raises(BehaviourError) as caught:
        load_behaviour(root)
    (problem,) = caught.value.problems
    assert "share resource 'speaker'" in problem.message
    assert (problem.file, problem.line) == (plugin, 3)


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("initial: a\nstates:\n  a: &x [*x]\n", "refers to the value it is in"),
        ("initial: a\nstates:\n  a: " + "[" * 200 + "]" * 200 + "\n", "nested too deeply"),
        (
            "x-a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n"
            + "".join(
                f"x-{chr(98 + i)}: &{chr(98 + i)} [{', '.join(['*' + chr(97 + i)] * 10)}]\n"
                for i in range(6)
            )
            + "initial: a\nstates: {a: {}}\n",
            "expands to more than 1,000,000 values",
        ),
    ],
)
def test_recursive_deep_or_exploding_yaml_is_one_problem(text: str, words: str) -> None:
    """No RecursionError, no memory blow-up: one problem, with the line."""
    found = problems(text)
    assert len(found) == 1 and words in found[0].message, [str(p) for p in found]


def test_the_original_controllers_succeded_is_the_success_outcome() -> None:
    behaviour = load(
        """
        version: 1
        initial: a
        states:
          a: {action: x/a, transitions: {succeded: b, aborted: a}}
          b: {action: x/b, transitions: {aborted: a}}
        """
    )
    assert behaviour.states["a"].transitions == {"succeeded": "b", "aborted": "a"}  # type: ignore[attr-defined]


def test_two_spellings_of_an_outcome_to_different_states_are_one_problem() -> None:
    found = problems(
        """
        version: 1
        initial: a
        states:
          a: {action: x/a, transitions: {succeded: b, succeeded: a, aborted: a}}
          b: {action: x/b, transitions: {aborted: a}}
        """
    )
    assert [p.message for p in found] == [
        "transitions of state 'a': `succeded` and `succeeded` are both the outcome "
        "`succeeded` but lead to 'b' and 'a': keep one of them"
    ]
