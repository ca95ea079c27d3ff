"""The four scenarios of the thesis (its section 10.2) as scripts,
and the listening scenarios (a robot that is stopped, answers, acts).

Each has a start time, optional calendar entries, a script driving a
`ScenarioHandle`, the transition sequence it must contain (in order, other
transitions may come in between) and the checks of table 11.3 it shows.
"""

from __future__ import annotations

import datetime as dt
from collections.abc import Callable
from dataclasses import dataclass, field
from itertools import pairwise

from cyborg.modules.self_talk import FALLBACK_WORDS, GREETINGS
from cyborg.scenarios.checks import (
    Check,
    Step,
    acts_on_its_own,
    emotion_changes,
    robot_moved,
    said,
    state_always_defined,
    transition,
    wanders_by_motivator,
)
from cyborg.scenarios.conversation_scenarios import conversation_scenarios
from cyborg.scenarios.handle import ScenarioHandle
from cyborg.scenarios.steps import ask_the_way, say_in, transition_after, wait_for
from cyborg.scenarios.telling import WAY_CHECKS, WAY_EXPECTED, script_way
from cyborg.scenarios.trips import (
    ANSWER_WITHIN,
    WAITS_FOR,
    _distance_is_right,
    _kept_moving,
    _never_at_the_old_place,
    _no_stop_for_questions,
    _no_trip_after,
    _stays_where_it_stopped,
    _time_is_right,
    answered,
    arrived_at,
    script_change_of_mind,
    script_never_mind,
    script_on_the_way,
)

MORNING = dt.datetime(2026, 12, 14, 9, 0)

WANDER: list[Step] = [
    ("idle", "navigation_emotional", "navigation_planning"),
    ("navigation_planning", "navigation_start_wandering", "navigation_moving"),
    ("navigation_moving", "navigation_wandering_completed", "idle"),
]
SHOW_THE_WAY: list[Step] = [
    ("conversation", "navigation_information", "navigation_talking"),
    ("navigation_talking", "navigation_command", "navigation_planning"),
    ("navigation_planning", "navigation_start_moving", "navigation_moving"),
    ("navigation_moving", "succeeded", "navigation_talking"),
    ("navigation_talking", "succeeded", "idle"),
]
GO_SOMEWHERE: list[Step] = [
    ("navigation_planning", "navigation_start_moving", "navigation_moving"),
    ("navigation_moving", "succeeded", "navigation_talking"),
    ("navigation_talking", "succeeded", "idle"),
]
COMMON: list[Check] = [
    Check("the state is always well defined", state_always_defined),
    Check("the emotion changes", emotion_changes),
    Check("the robot acts on its own", acts_on_its_own),
]
QUESTIONS = ("joke_tell", "weather_tell", "selfie_take", "simon_says_play", "follower_follow")


@dataclass(frozen=True)
class Scenario:
    name: str
    title: str
    script: Callable[[ScenarioHandle], None]
    expected: list[Step]
    checks: list[Check]
    start: dt.datetime = MORNING
    calendar: list[tuple[str, str, str]] = field(default_factory=list)
    """(place, start, end) calendar events, ISO local times, repeating on weekdays."""
    places: list[tuple[str, float, float]] = field(default_factory=list)
    """(name, x m, y m) places added to the database as they are, unchecked (as
    `cyborg places add --force` keeps them)."""


def _greet(handle: ScenarioHandle, states: tuple[str, ...] = ("idle",)) -> bool:
    return say_in(handle, "Hello", states, "conversation_detected")


# -- A ------------------------------------------------------------------------
def script_a(handle: ScenarioHandle) -> None:
    if not wait_for(handle, "navigation_wandering_completed", "idle", 600):
        return
    if not wait_for(handle, "music_play", "music", 600):
        return
    if not wait_for(handle, "succeeded", "idle", 120):
        return
    if not _greet(handle):
        return
    if say_in(handle, "What do you think of el6?", ("conversation",), "navigation_feedback"):
        handle.wait_state("conversation", 30)
    ask_the_way(handle, ("the cafeteria", "el6"))
    if say_in(handle, "go to entrance 2", ("idle",), "navigation_command"):
        handle.wait_transition("succeeded", "idle", 400)


def _hello_interrupts_music(handle: ScenarioHandle) -> bool:
    for _ in range(6):
        if not wait_for(handle, "music_play", "music", 900):
            return False
        handle.run_for(3.0)
        if handle.state != "music":
            continue
        seen = len(handle.transitions)
        handle.say("Hello")
        if handle.run_until(transition_after(handle, seen, from_state="music"), 3.0):
            return handle.state == "conversation"
    return False


# -- B ------------------------------------------------------------------------
def script_b(handle: ScenarioHandle) -> None:
    if not wait_for(handle, "navigation_wandering_completed", "idle", 600):
        return
    # music played to its end (over ROS the mood after the first wander may send the
    # robot to a place first: its arrival's succeeded is not the music's)
    if not wait_for(handle, "succeeded", "idle", 900, from_state="music"):
        return
    if not wait_for(handle, "navigation_start_wandering", "navigation_moving", 600):
        return
    if not _hello_interrupts_music(handle):
        return
    # over ROS a wander may end at el6 itself: then the visitor asks for el5
    ask_the_way(handle, ("el6", "el5"))


# -- C ------------------------------------------------------------------------
def script_c(handle: ScenarioHandle) -> None:
    # from the run's start: with every module its own process the scheduler's first check
    # (0.5 s after the clock starts) can come before this script does
    if not wait_for(handle, "navigation_scheduler", "navigation_planning", 30, since=0):
        return
    if not wait_for(handle, "succeeded", "idle", 400):
        return
    if not _greet(handle):
        return
    ask_the_way(handle, ("el6", "el5"))
    if wait_for(handle, "navigation_scheduler", "navigation_planning", 400):
        handle.wait_transition("succeeded", "idle", 400)


# -- D ------------------------------------------------------------------------
def script_d(handle: ScenarioHandle) -> None:
    if not _greet(handle):
        return
    handle.run_until(lambda: _question_count(handle) >= 6, 240)


def _question_count(handle: ScenarioHandle) -> int:
    return sum(1 for t in handle.transitions if t.event in QUESTIONS)


def _questions_take_turns(handle: ScenarioHandle) -> bool:
    asked = [t.event for t in handle.transitions if t.event in QUESTIONS]
    return len(set(asked)) >= 4 and all(a != b for a, b in pairwise(asked))


def _music_stopped_early(handle: ScenarioHandle) -> bool:
    started = None
    for t in handle.transitions:
        if t.to_state == "music":
            started = t.stamp
        elif t.from_state == "music" and t.event == "conversation_detected" and started:
            return t.stamp - started < 20.0
    return False


def _scheduled_twice(handle: ScenarioHandle) -> bool:
    return sum(1 for t in handle.transitions if t.event == "navigation_scheduler") >= 2


# -- listening ----------------------------------------------------------------
STOP_WITHIN = 0.5
"""Simulated seconds from "stop" to leaving navigation_moving."""
SETTLE = 2.0
"""Seconds the base may take to brake to a standstill after a stop."""


def script_stop(handle: ScenarioHandle) -> None:
    """A trip to the cafeteria; "stop" in the middle of it."""
    if not say_in(handle, "go to the cafeteria", ("idle",), "navigation_command"):
        return
    if not handle.wait_state("navigation_moving", 30):
        return
    handle.run_for(3.0)
    if handle.state != "navigation_moving":
        return
    handle.mark("stop")
    handle.say("stop")
    handle.run_until(lambda: handle.state != "navigation_moving", 5)
    handle.run_for(4 * SETTLE)
    handle.mark("end")


def _stop_leaves_moving_in_time(handle: ScenarioHandle) -> bool:
    said = handle.marked("stop")
    if said is None:
        return False
    # the trip that was under way when the user said "stop" (stamps come from the
    # controller's clock, which may run a few ms apart from the script's over ROS)
    records = handle.transitions
    entered = [i for i, t in enumerate(records) if t.to_state == "navigation_moving"]
    entered = [i for i in entered if records[i].stamp <= said]
    if not entered:
        return False
    left = [t for t in records[entered[-1] + 1 :] if t.from_state == "navigation_moving"]
    return bool(left) and left[0].event == "stop" and left[0].stamp - said <= STOP_WITHIN


def _pose_stops_changing(handle: ScenarioHandle) -> bool:
    said, end = handle.marked("stop"), handle.marked("end")
    if said is None or end is None:
        return False
    moving_before = any(said - 3.5 <= p.stamp < said for p in handle.poses)
    after = [p for p in handle.poses if p.stamp > said + SETTLE]
    return moving_before and not after


LEFT_ALONE = 40.0
"""Seconds after 'bye' in which no question may come."""


def script_listen(handle: ScenarioHandle) -> None:
    """A conversation in which everything said gets an answer, and 'bye' ends it."""
    if not _greet(handle):
        return
    handle.run_for(4.0)
    if not handle.wait_state("conversation", 60):
        return
    since = len(handle.utterances)
    handle.mark("unknown")
    handle.say("purple monkey dishwasher")
    if not handle.run_until(lambda: len(handle.utterances) > since, 10):
        return
    if not say_in(handle, "tell me a joke", ("conversation",), "joke_tell", react=5.0):
        return
    if not handle.wait_state("conversation", 60):
        return
    handle.run_for(2.0)
    since = len(handle.utterances)
    handle.say("thank you, bye")
    handle.mark("bye")
    if not handle.wait_said("goodbye", 30, since=since):
        return
    handle.wait_state("idle", 30)
    handle.run_for(LEFT_ALONE)
    handle.mark("end")


def _joke_is_told(handle: ScenarioHandle) -> bool:
    told = [u for u in handle.utterances if u.state == "joke"]
    return bool(told) and not any(u.text.rstrip().endswith("?") for u in told)


def _unknown_answered_briefly(handle: ScenarioHandle) -> bool:
    """The reply to 'purple monkey dishwasher' is short and names one thing it can do."""
    asked = handle.marked("unknown")
    reply = next((u for u in handle.utterances if asked is not None and u.stamp >= asked), None)
    return (
        reply is not None
        and len(reply.text.split()) <= FALLBACK_WORDS
        and any(f"{verb} {ability}" in reply.text for verb in ("can", "could") for ability in (
            "tell you a joke", "play some music", "tell you where a place is"))
    )  # fmt: skip


def _no_question_after_bye(handle: ScenarioHandle) -> bool:
    bye, end = handle.marked("bye"), handle.marked("end")
    if bye is None or end is None:
        return False
    after = [t for t in handle.transitions if t.stamp > bye]
    ended = any(t.from_state == "conversation" and t.to_state == "idle" for t in after)
    asked = [t for t in after if t.event in QUESTIONS or t.to_state == "conversation"]
    return ended and not asked


def script_selfie(handle: ScenarioHandle) -> None:
    """The robot offers a selfie (as the motivator would) and the user says yes."""
    if not _greet(handle):
        return
    handle.run_for(3.0)
    if not handle.wait_state("conversation", 60):
        return
    since = len(handle.utterances)
    handle.send_event("selfie_take")
    if not handle.wait_said("selfie with me", 10, since=since):
        return
    handle.run_for(2.5)  # the question is said
    handle.say("yes, sure")
    handle.wait_transition("succeeded", "conversation", 30)


def _said_after(first: str, then: str) -> Callable[[ScenarioHandle], bool]:
    def check(handle: ScenarioHandle) -> bool:
        texts = [u.text.lower() for u in handle.utterances]
        at = next((i for i, t in enumerate(texts) if first in t), None)
        return at is not None and any(then in t for t in texts[at + 1 :])

    return check


def script_wander_end(handle: ScenarioHandle) -> None:
    """'Hello' said at the very moment the robot's wandering ends."""
    if not wait_for(handle, "navigation_start_wandering", "navigation_moving", 120):
        return
    if not wait_for(handle, "navigation_wandering_completed", None, 600):
        return
    handle.mark("hello")
    handle.say("Hello")
    handle.run_until(lambda: _greeted_after_wandering(handle), 10)


def _greeted_after_wandering(handle: ScenarioHandle) -> bool:
    said_at = handle.marked("hello")
    return said_at is not None and any(
        u.stamp >= said_at - 0.1 and u.text in GREETINGS for u in handle.utterances
    )


def script_music_command(handle: ScenarioHandle) -> None:
    """A command said while the robot plays music is carried out."""
    if not wait_for(handle, "music_play", "music", 900):
        return
    handle.run_for(2.0)
    if handle.state != "music":
        return
    handle.say("take me to the cafeteria")
    handle.wait_transition("succeeded", "idle", 300)


OUTSIDE = ("roof garden", 25.0, 15.0)
"""A place outside the default map's walls: known, but no route leads there."""


def script_unreachable(handle: ScenarioHandle) -> None:
    """A user asks for a place the robot cannot get to: in a conversation (a question,
    then a command) and from idle (a command); each time it says so and stays."""
    if not _greet(handle):
        return
    handle.run_for(3.0)
    for text, event in (
        ("Where is the roof garden?", "navigation_information"),
        ("Take me to the roof garden", "navigation_command"),
    ):
        since, seen = len(handle.utterances), len(handle.transitions)
        if not say_in(handle, text, ("conversation",), event):
            return
        if not handle.wait_said("cannot get there", 15, since=since):
            return
        back = transition_after(handle, seen, event="navigation_feedback_completed")
        if not handle.run_until(back, 15):
            return
        handle.run_for(2.0)
    if not say_in(handle, "thank you, bye", ("conversation",), "succeeded", react=30.0):
        return
    since = len(handle.utterances)
    if say_in(handle, "go to the roof garden", ("idle",), "navigation_command"):
        handle.wait_said("cannot get there", 15, since=since)
        handle.wait_state("idle", 15)
    handle.run_for(5.0)


def _never_moved_to(handle: ScenarioHandle) -> bool:
    return not any(t.to_state == "navigation_moving" for t in handle.transitions)


def _never_offered(handle: ScenarioHandle) -> bool:
    texts = [u.text.lower() for u in handle.utterances]
    return not any("show you" in t or "at once" in t or "stuck" in t for t in texts)


SCENARIOS: dict[str, Scenario] = {
    "A": Scenario(
        "A",
        "a user interacts: wander, music, a conversation about places, a command",
        script_a,
        [
            *WANDER,
            ("idle", "music_play", "music"),
            ("music", "succeeded", "idle"),
            ("idle", "conversation_detected", "conversation"),
            ("conversation", "navigation_feedback", "navigation_talking"),
            ("navigation_talking", "navigation_feedback_completed", "conversation"),
            *SHOW_THE_WAY,
            ("idle", "navigation_command", "navigation_planning"),
            *GO_SOMEWHERE,
        ],
        [
            *COMMON,
            Check("the robot wanders because of motivator events", wanders_by_motivator),
            Check("the map is visible: the robot moves on it", robot_moved),
            Check("it gives directions", said("metres away")),
            Check("it shows known locations", said("this is the cafeteria")),
            Check(
                "it obeys commands", transition("idle", "navigation_command", "navigation_planning")
            ),
        ],
    ),
    "B": Scenario(
        "B",
        "the robot alone: wandering and music; a user interrupts the music",
        script_b,
        [
            *WANDER,
            ("idle", "music_play", "music"),
            ("music", "succeeded", "idle"),
            ("idle", "navigation_emotional", "navigation_planning"),
            ("navigation_planning", "navigation_start_wandering", "navigation_moving"),
            ("idle", "music_play", "music"),
            ("music", "conversation_detected", "conversation"),
            *SHOW_THE_WAY,
        ],
        [
            *COMMON,
            Check("the robot wanders because of motivator events", wanders_by_motivator),
            Check("a user interrupts music (preemption)", _music_stopped_early),
            Check("it shows known locations", said("this is el6")),
        ],
    ),
    "C": Scenario(
        "C",
        "a schedule: the robot keeps its appointment at the cafeteria",
        script_c,
        [
            ("idle", "navigation_scheduler", "navigation_planning"),
            *GO_SOMEWHERE,
            ("idle", "conversation_detected", "conversation"),
            *SHOW_THE_WAY,
            ("idle", "navigation_scheduler", "navigation_planning"),
            *GO_SOMEWHERE,
        ],
        [
            *COMMON[:2],
            Check("it keeps a schedule", _scheduled_twice),
            Check("it acts on its emotion: an opinion of the cafeteria", said("cafeteria")),
            Check("it shows known locations", said("this is el6")),
            Check("the motivator moves it around", robot_moved),
        ],
        start=dt.datetime(2026, 12, 14, 15, 29),
        calendar=[("cafeteria", "2026-12-14T15:00", "2026-12-14T15:59")],
    ),
    "D": Scenario(
        "D",
        "a conversation: the motivator keeps it going with questions",
        script_d,
        [
            ("idle", "conversation_detected", "conversation"),
            *[("conversation", "*", "*"), ("*", "succeeded", "conversation")] * 4,
        ],
        [
            *COMMON,
            Check("it does not ask the same question twice in a row", _questions_take_turns),
        ],
    ),
    "STOP": Scenario(
        "STOP",
        "a stop in the middle of a trip: the base stops, the robot says so and listens",
        script_stop,
        [
            ("idle", "navigation_command", "navigation_planning"),
            ("navigation_planning", "navigation_start_moving", "navigation_moving"),
            ("navigation_moving", "stop", "conversation"),
        ],
        [
            Check(
                f"it leaves navigation_moving within {STOP_WITHIN:g} s of 'stop'",
                _stop_leaves_moving_in_time,
            ),
            Check("the pose stops changing", _pose_stops_changing),
            Check("it says that it stopped", said("i have stopped")),
        ],
    ),
    "LISTEN": Scenario(
        "LISTEN",
        "a conversation that answers everything: an unknown sentence, a joke asked for, bye",
        script_listen,
        [
            ("idle", "conversation_detected", "conversation"),
            ("conversation", "joke_tell", "joke"),
            ("joke", "succeeded", "conversation"),
            ("conversation", "succeeded", "idle"),
        ],
        [
            Check(
                "an unknown sentence gets a short answer naming something it can do",
                _unknown_answered_briefly,
            ),
            Check("'tell me a joke' tells a joke, not a question", _joke_is_told),
            Check("'bye' is answered politely", said("goodbye")),
            Check(
                f"after 'bye' the conversation ends and no question comes for {LEFT_ALONE:g} s",
                _no_question_after_bye,
            ),
        ],
    ),
    "SELFIE": Scenario(
        "SELFIE",
        "the robot offers a selfie, the user says yes, the robot counts down",
        script_selfie,
        [
            ("idle", "conversation_detected", "conversation"),
            ("conversation", "selfie_take", "selfie"),
            ("selfie", "succeeded", "conversation"),
        ],
        [
            Check("it counts down after the yes", _said_after("selfie with me", "three")),
            Check("it takes the picture", said("click")),
        ],
    ),
    "WANDER_END": Scenario(
        "WANDER_END",
        "a greeting said at the moment wandering ends starts a conversation",
        script_wander_end,
        [
            ("navigation_moving", "navigation_wandering_completed", "idle"),
            ("idle", "conversation_detected", "conversation"),
        ],
        [Check("the robot greets back", _greeted_after_wandering)],
    ),
    "MUSIC_CMD": Scenario(
        "MUSIC_CMD",
        "a command said during music is carried out",
        script_music_command,
        [
            ("music", "navigation_command", "navigation_planning"),
            ("navigation_planning", "navigation_start_moving", "navigation_moving"),
            ("navigation_moving", "succeeded", "navigation_talking"),
        ],
        [Check("it shows the place", said("cafeteria"))],
    ),
    "UNREACHABLE": Scenario(
        "UNREACHABLE",
        "a user asks for a place the robot cannot get to: it says so and makes no trip",
        script_unreachable,
        [
            ("idle", "conversation_detected", "conversation"),
            ("conversation", "navigation_information", "navigation_talking"),
            ("navigation_talking", "navigation_feedback_completed", "conversation"),
            ("conversation", "navigation_command", "navigation_talking"),
            ("navigation_talking", "navigation_feedback_completed", "conversation"),
            ("idle", "navigation_command", "navigation_planning"),
            ("navigation_planning", "aborted", "idle"),
        ],
        [
            Check("it says it knows the place but cannot get there", said("cannot get there")),
            Check("it makes no trip (never in navigation_moving)", _never_moved_to),
            Check("it neither offers nor confirms a trip", _never_offered),
        ],
        places=[OUTSIDE],
    ),
    "WAY": Scenario(
        "WAY",
        "a visitor asks the time, where el6 is, how to get upstairs, then corrects a command",
        script_way,
        WAY_EXPECTED,
        [*COMMON[:2], *WAY_CHECKS],  # the visitor leads throughout: the motivator keeps out,
    ),
    "CHANGE_OF_MIND": Scenario(
        "CHANGE_OF_MIND",
        "on the way to the cafeteria the visitor wants el6 instead: it says so and goes there",
        script_change_of_mind,
        [
            ("idle", "navigation_command", "navigation_planning"),
            ("navigation_planning", "navigation_start_moving", "navigation_moving"),
            ("navigation_moving", "navigation_command", "navigation_planning"),
            ("navigation_planning", "navigation_start_moving", "navigation_moving"),
            ("navigation_moving", "succeeded", "navigation_talking"),
        ],
        [
            Check(
                f"it answers the change within {ANSWER_WITHIN:g} s, naming el6",
                answered("change", "el6", "instead"),
            ),
            Check("it arrives at el6", arrived_at("el6", "change")),
            Check("the base keeps moving from the change to the arrival", _kept_moving),
            Check("it never gets to the cafeteria", _never_at_the_old_place),
        ],
    ),
    "NEVER_MIND": Scenario(
        "NEVER_MIND",
        "on the way to the elevator the visitor says never mind: it stops politely and waits",
        script_never_mind,
        [
            ("idle", "navigation_command", "navigation_planning"),
            ("navigation_planning", "navigation_start_moving", "navigation_moving"),
            ("navigation_moving", "navigation_cancel", "conversation"),
        ],
        [
            Check(f"it answers within {ANSWER_WITHIN:g} s", answered("never mind", "here")),
            Check(
                f"it stops and stays there for {WAITS_FOR:g} s, short of the elevator",
                _stays_where_it_stopped,
            ),
            Check("it starts no other trip meanwhile", _no_trip_after("never mind")),
        ],
    ),
    "ON_THE_WAY": Scenario(
        "ON_THE_WAY",
        "questions on the way to el6 (how long, how far, where to) answered without stopping",
        script_on_the_way,
        [
            ("idle", "navigation_command", "navigation_planning"),
            ("navigation_planning", "navigation_start_moving", "navigation_moving"),
            ("navigation_moving", "succeeded", "navigation_talking"),
        ],
        [
            Check(f"'how long' is answered within {ANSWER_WITHIN:g} s", answered("how long")),
            Check(f"'how far' is answered within {ANSWER_WITHIN:g} s", answered("how far")),
            Check("'where are we going' names el6", answered("where to", "el6")),
            Check("the time it names is the time the rest of the trip takes", _time_is_right),
            Check("the distance it names is the distance it then drives", _distance_is_right),
            Check("it never leaves navigation_moving before arriving", _no_stop_for_questions),
        ],
    ),
}

SCENARIOS.update(conversation_scenarios())  # in a file of their own
