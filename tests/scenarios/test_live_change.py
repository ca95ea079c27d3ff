"""Changing the behaviour of a running robot (embedded, simulated time).

The waver module runs from the start, but its state is not in the behaviour: the
operator adds it live (the default behaviour with waver.yaml) while the robot is in a
conversation. The conversation's goal carries on through the change, the next "can you
wave?" takes the new transition, and undo takes it away again. A fragment with an error
changes nothing and names its file and line; a behaviour without the active state is
refused with the reason, unless the operator names a state to go to.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from cyborg.behaviour.change_request import ChangeRequest, ChangeResult
from cyborg.behaviour.loader import default_behaviour_path
from cyborg.behaviour.problems import BehaviourError
from cyborg.launch.config import SystemConfig
from cyborg.launch.embedded import EmbeddedLauncher
from cyborg.launch.plugins import parse_plugin
from cyborg.tools.behaviour_change import apply_request, send_change, undo_request

WAVER = Path(__file__).resolve().parents[2] / "examples" / "node_api_module"


@pytest.fixture
def launcher(tmp_path: Path) -> Iterator[EmbeddedLauncher]:
    plugin = parse_plugin(f"cyborg_waver={WAVER / 'waver.py'}:start")
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0), plugins=[plugin]) as running:
        running.run_for(1.0)
        running.say("Hello")
        assert running.run_until(lambda: running.recorder.state == "conversation", 5.0)
        running.run_for(1.0)
        yield running


def _send(launcher: EmbeddedLauncher, request: ChangeRequest) -> ChangeResult:
    node = launcher.system.node("cyborg_operator")
    try:
        return launcher.system.run(send_change(node, request))
    finally:
        node.shutdown()


def _conversation_goal(launcher: EmbeddedLauncher) -> object:
    runner = launcher.modules["controller"]._runners["conversation"]
    return runner.goal


def test_a_state_added_live_takes_the_next_matching_event(launcher: EmbeddedLauncher) -> None:
    recorder = launcher.recorder
    controller = launcher.modules["controller"]
    goal = _conversation_goal(launcher)
    seen = len(recorder.transitions)
    result = _send(launcher, apply_request(default_behaviour_path(), [WAVER / "waver.yaml"]))
    assert result.applied, result.reason
    assert "+ state waving" in result.lines
    assert "+ conversation --waver_wave--> waving" in result.lines
    assert result.active == ["conversation"]
    # the swap interrupted nothing: no transition, the same goal still running
    assert len(recorder.transitions) == seen
    assert _conversation_goal(launcher) is goal
    assert controller.revision == 1
    launcher.run_for(0.5)
    motivator = launcher.modules["motivator"].behaviour
    assert motivator is not None and "waving" in motivator.states  # it follows the change
    launcher.say("Can you wave?")
    assert launcher.run_until(lambda: recorder.state == "waving", 10.0), recorder.transitions[seen:]
    assert launcher.run_until(lambda: recorder.state == "conversation", 30.0)

    undone = _send(launcher, undo_request())
    assert undone.applied, undone.reason
    assert "- state waving" in undone.lines
    seen = len(recorder.transitions)
    launcher.say("Can you wave?")
    launcher.run_for(5.0)
    assert "waving" not in [t.to_state for t in recorder.transitions[seen:]]
    assert controller.revision == 2
    # both changes are in the record (the demo's --log, the dashboard, replay)
    changes = recorder.behaviour_changes
    assert [(c["op"], c["applied"]) for c in changes] == [("apply", True), ("undo", True)]
    assert "+ state waving" in changes[0]["changes"]
    assert changes[0]["sender"] == "cyborg_operator"


def test_the_speaker_gatekeeper_follows_a_change_of_the_active_states_resources(
    launcher: EmbeddedLauncher, tmp_path: Path
) -> None:
    from cyborg.msgs.std_msgs import String
    from cyborg.names import SPEAK, TEXT_TO_SPEECH

    grant = tmp_path / "grant.yaml"
    grant.write_text(
        "version: 1\nextend:\n  conversation:\n    resources: {speaker: cyborg_tester}\n"
    )
    tester = launcher.system.node("cyborg_tester")
    spoken: list[str] = []
    tester.subscribe(SPEAK, String, lambda m, _i: spoken.append(m.data))
    say = tester.publisher(TEXT_TO_SPEECH, String)
    say.publish(String("before the change"))
    launcher.run_for(1.0)
    assert "before the change" not in spoken  # the conversation's speaker is not ours
    result = _send(launcher, apply_request(default_behaviour_path(), [grant]))
    assert result.applied and "~ state conversation" in result.lines, result
    say.publish(String("after the change"))
    launcher.run_for(1.0)
    assert "after the change" in spoken  # no state change in between: the change did it
    assert launcher.recorder.state == "conversation"


def test_a_change_is_in_the_log_and_its_replay(launcher: EmbeddedLauncher, tmp_path: Path) -> None:
    import json

    from cyborg.tools.replay.server import load_replay

    records: list[dict[str, object]] = []
    launcher.recorder.listen(records.append)  # what the demo's --log writes, line by line
    _send(launcher, apply_request(default_behaviour_path(), [WAVER / "waver.yaml"]))
    _send(launcher, ChangeRequest("bad", "apply", "version: 1\nstates: {}\n", "empty.yaml"))
    launcher.run_for(1.0)
    log = tmp_path / "run.jsonl"
    log.write_text("".join(json.dumps(r) + "\n" for r in records))
    timeline = load_replay(log).timeline
    texts = [e["text"] for e in timeline.snapshot(len(timeline.records) - 1)["log"]]
    applied = [t for t in texts if t.startswith("behaviour apply (revision 1)")]
    assert applied and "+ state waving" in applied[0], texts
    assert any(t.startswith("behaviour change refused: the new behaviour has") for t in texts)


def test_a_fragment_with_an_error_changes_nothing_and_names_its_line(
    launcher: EmbeddedLauncher, tmp_path: Path
) -> None:
    broken = tmp_path / "broken.yaml"
    broken.write_text(
        "version: 1\nstates:\n  waving:\n    action: cyborg_waver/wave\n"
        "    transitions: {succeeded: nowhere}\n"
    )
    with pytest.raises(BehaviourError) as caught:
        apply_request(default_behaviour_path(), [broken])
    assert f"{broken}:5" in str(caught.value)
    # the same text sent by anyone else: the controller checks it again
    request = ChangeRequest("x1", "apply", broken.read_text(), str(broken))
    result = _send(launcher, request)
    assert not result.applied
    assert any(p.startswith(f"{broken}:") for p in result.problems), result.problems
    controller = launcher.modules["controller"]
    assert controller.revision == 0
    assert "waving" not in controller.behaviour.states


def test_a_behaviour_without_the_active_state_is_refused_unless_told_where_to_go(
    launcher: EmbeddedLauncher, tmp_path: Path
) -> None:
    small = tmp_path / "small.yaml"
    small.write_text(
        "version: 1\ninitial: idle\nstates:\n"
        "  idle:\n    action: cyborg_idle/idle\n"
        "    transitions: {conversation_detected: chat, aborted: idle}\n"
        "  chat:\n    action: cyborg_conversation/conversation\n"
        "    transitions: {succeeded: idle, aborted: idle}\n"
    )
    recorder = launcher.recorder
    seen = len(recorder.transitions)
    refused = _send(launcher, apply_request(small))
    assert not refused.applied
    assert "the active state conversation is not in the new behaviour" in refused.reason
    assert len(recorder.transitions) == seen
    went = _send(launcher, apply_request(small, go_to="idle"))
    assert went.applied, went.reason
    assert went.active == ["idle"]
    assert launcher.run_until(lambda: recorder.state == "idle", 5.0)


def test_a_malformed_request_is_answered_and_survived(launcher: EmbeddedLauncher) -> None:
    from cyborg import names
    from cyborg.msgs.std_msgs import String

    node = launcher.system.node("cyborg_prankster")
    answers: list[str] = []
    node.subscribe(names.BEHAVIOUR_CHANGED, String, lambda m, _i: answers.append(m.data))
    pub = node.publisher(names.CHANGE_BEHAVIOUR, String)
    for text in ("not json", '{"id": "a", "op": "explode"}', '{"id": "b", "op": "apply"}'):
        pub.publish(String(text))
    launcher.run_for(1.0)
    results = [ChangeResult.from_json(a) for a in answers]
    assert [r.applied for r in results] == [False, False, False]
    assert [r.id for r in results] == ["", "a", "b"]
    assert launcher.recorder.state == "conversation"
