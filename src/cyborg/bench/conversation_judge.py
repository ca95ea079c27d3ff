"""Judging a labelled conversation from the records of its run (the demo's `--log` lines).

Everything is read from the records a visitor could look at afterwards: `heard`
(the visitor's line and when), `say` (the robot starts a sentence), `state`
(transitions), `pose` (the base, sampled) and the places database (where things
are). The rules, chosen where the issue is silent:

- A line is *answered* when the robot starts a sentence within `REPLY_S` (2 s
  simulated) after hearing it. The reply's *content* is everything the robot
  starts saying from then until the visitor's next line (at most `CONTENT_S`).
- A *direction* is right when the first direction word of the reply (ahead,
  left, right, behind) names the sector of the straight line to the place,
  relative to the robot's heading where it stood when it heard the question:
  ahead within 45 degrees, behind beyond 135, left or right between; within
  `BORDER_DEG` of a border both sectors count. A *distance* is right when a
  number of metres in the reply lies between 0.75 x the straight distance - 2 m
  and 1.25 x the route's length + 2 m (the route planned on the map).
- The *fallback* is recognised by its wording (`FALLBACK`): the robot's reply to
  a line it did not understand.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from cyborg.bench.conversation_set import Conversation, Line
from cyborg.errors import CyborgError
from cyborg.modules.self_talk import FALLBACK_WORDS, LINES
from cyborg.navigation.models import Location

REPLY_S = 2.0
"""Simulated seconds within which a line must get the start of a reply."""
CONTENT_S = 20.0
"""Seconds after a line whose sentences count as its reply (unless the visitor speaks)."""
BORDER_DEG = 20.0
"""Near a sector border (45 / 135 degrees) both neighbouring directions are accepted."""
ARRIVED_M = 1.5
NEVER_M = 3.0
STAY_M = 1.0
MOVING_S = 6.0
MOVING_M = 1.0
STATE_WITHIN_S = 5.0
QUESTION_STATES = frozenset({"joke", "weather", "selfie", "simon_says", "follower"})
"""The robot's own questions (the motivator's offers)."""
FALLBACK = re.compile(
    r"(did not|didn't) (get|understand|catch) that|not sure what you mean"
    r"|i do not understand|i don't understand|sorry, what",
    re.I,
)
"""The wording of the robot's older, long reply to a line it did not understand."""
SHORT_FALLBACK = re.compile(
    "|".join(
        "^" + re.escape(frame).replace("ABILITY", "[^.?!]+") + "$" for frame in LINES["fallback"]
    ),
    re.I,
)
"""The conversation's short fallback frames, each as a whole reply of at most
`FALLBACK_WORDS` words (longer, it is an answer that happens to start alike)."""
HOUR_WORDS = (
    "twelve", "one", "two", "three", "four", "five",
    "six", "seven", "eight", "nine", "ten", "eleven",
)  # fmt: skip
WEEKDAYS = ("monday", "tuesday", "wednesday", "thursday", "friday", "saturday", "sunday")
DIRECTIONS: tuple[tuple[str, re.Pattern[str]], ...] = (
    ("ahead", re.compile(r"\b(ahead|straight on|in front of (you|us|me)|forward)\b")),
    ("left", re.compile(r"\bleft\b")),
    ("right", re.compile(r"(?<!all )\bright\b(?! (now|away|here|there|then))")),
    ("behind", re.compile(r"\b(behind (you|us|me)|behind|turn around)\b")),
)
METRES = re.compile(r"(\d+(?:\.\d+)?)\s*(?:m|metres|meters|metre|meter)\b")
RouteLength = Callable[[tuple[float, float], tuple[float, float]], float | None]


@dataclass(frozen=True, slots=True)
class Check:
    """One expectation and whether the records meet it."""

    what: str
    passed: bool
    detail: str = ""


@dataclass
class TurnVerdict:
    """What one spoken line got."""

    text: str
    t: float
    replies: list[str]
    answered: bool
    fallback: bool
    checks: list[Check] = field(default_factory=list)
    direction_correct: bool | None = None
    """None: the line asked for no direction."""
    distance_correct: bool | None = None


@dataclass
class Verdict:
    """The judgement of one conversation."""

    id: str
    turns: list[TurnVerdict]
    outcome: list[Check]

    @property
    def checks(self) -> list[Check]:
        """Every expectation judged: the lines' in order, then the outcome's."""
        return [c for turn in self.turns for c in turn.checks] + self.outcome

    @property
    def passed(self) -> bool:
        """A conversation passes only when every expectation holds."""
        return all(c.passed for c in self.checks)

    def failures(self) -> list[str]:
        """The expectations that did not hold, each with what the records showed."""
        return [f"{c.what}: {c.detail}" for c in self.checks if not c.passed]


def is_fallback(text: str) -> bool:
    """Whether `text` is the robot's reply to a line it did not understand."""
    if FALLBACK.search(text) is not None:
        return True
    return len(text.split()) <= FALLBACK_WORDS and SHORT_FALLBACK.match(text.strip()) is not None


def place_pattern(place: Location) -> re.Pattern[str]:
    """The place's name or an alias as whole words ('el6' also as 'el 6', any case)."""
    names = sorted({place.name, *place.aliases}, key=len, reverse=True)
    parts = [
        r"\s*".join(re.escape(ch) for ch in name.lower() if not ch.isspace()) for name in names
    ]
    return re.compile(r"\b(" + "|".join(parts) + r")\b")


def sector(bearing_deg: float) -> set[str]:
    """The direction words a bearing (degrees, counter-clockwise from ahead) accepts."""
    b = math.remainder(bearing_deg, 360.0)
    accepted = set()
    for name, low, high in (
        ("ahead", -45.0, 45.0),
        ("left", 45.0, 135.0),
        ("right", -135.0, -45.0),
    ):
        if low - BORDER_DEG <= b <= high + BORDER_DEG:
            accepted.add(name)
    if abs(b) >= 135.0 - BORDER_DEG:
        accepted.add("behind")
    return accepted


def first_direction(text: str) -> str | None:
    """The first direction word of `text`, or None."""
    lowered = text.lower()
    found = [(m.start(), name) for name, rx in DIRECTIONS if (m := rx.search(lowered))]
    return min(found)[1] if found else None


class Judge:
    """Judges conversations against one map's places (and optionally its routes)."""

    def __init__(self, places: Sequence[Location], route_length: RouteLength | None = None) -> None:
        self.places = {p.name: p for p in places}
        self.route_length = route_length

    def place(self, name: str) -> Location:
        """The place a label names; a label naming no place is the label's mistake."""
        found = self.places.get(name)
        if found is None:
            raise CyborgError(f"a conversation expects {name!r}, not in the places database")
        return found

    def judge(self, conversation: Conversation, records: Sequence[dict[str, Any]]) -> Verdict:
        """The verdict on `records` (a run of `conversation.script`)."""
        heard = [r for r in records if r.get("kind") == "heard"]
        times = [float(r["t"]) for r in heard]
        turns: list[TurnVerdict] = []
        position = 0
        for line in conversation.spoken:
            # the visitor's line, in order (other speech on the topic is not the visitor's)
            found = next(
                (i for i in range(position, len(heard)) if heard[i].get("text") == line.text),
                None,
            )
            if found is None:
                check = Check(f'"{line.text}" heard', False, "never heard")
                turns.append(TurnVerdict(line.text, math.inf, [], False, False, [check]))
                continue
            position = found + 1
            t = times[found]
            following = times[found + 1] if found + 1 < len(heard) else math.inf
            turns.append(self._turn(line, t, min(following, t + CONTENT_S), records))
        return Verdict(conversation.id, turns, self._outcome(conversation.outcome, records))

    # -- one line ---------------------------------------------------------------
    def _turn(
        self, line: Line, t: float, until: float, records: Sequence[dict[str, Any]]
    ) -> TurnVerdict:
        end = max(until, t + REPLY_S + 1e-9)
        says = [
            r
            for r in records
            if r.get("kind") == "say" and t <= float(r["t"]) < end and not _own_offer(records, r, t)
        ]
        first = [r for r in says if float(r["t"]) <= t + REPLY_S]
        replies = [str(r["text"]) for r in says]
        answered = bool(first)
        fallback = answered and is_fallback(str(first[0]["text"]))
        turn = TurnVerdict(line.text, t, replies, answered, fallback)
        quote = f'"{line.text}"'
        turn.checks.append(
            Check(
                f"{quote} answered within {REPLY_S:g} s", answered, "; ".join(replies) or "silence"
            )
        )
        expect = line.expect
        if answered and expect.get("fallback") != "ok":
            turn.checks.append(
                Check(
                    f"{quote} not the fallback",
                    answered and not fallback,
                    replies[0] if replies else "",
                )
            )
        text = " ".join(replies).lower()
        if "names" in expect:
            pattern = place_pattern(self.place(expect["names"]))
            turn.checks.append(
                Check(f"{quote} names {expect['names']}", bool(pattern.search(text)), text)
            )
        if "direction" in expect:
            self._direction(turn, expect["direction"], t, text, records)
        if expect.get("says_time"):
            clock = _clock_at(records, t)
            turn.checks.append(
                Check(f"{quote} tells the time {clock}", _says_time(text, clock), text)
            )
        if expect.get("says_day"):
            day = _weekday_at(records, t)
            turn.checks.append(Check(f"{quote} tells the day {day}", day in text, text))
        if "mentions" in expect:
            words = [str(w).lower() for w in expect["mentions"]]
            hit = any(re.search(r"\b" + re.escape(w) + r"\b", text) for w in words)
            turn.checks.append(Check(f"{quote} mentions one of {words}", hit, text))
        if answered and "max_words" in expect:  # a silence has failed already
            count = len(first[0]["text"].split()) if first else 0
            turn.checks.append(
                Check(
                    f"{quote} reply at most {expect['max_words']} words",
                    0 < count <= int(expect["max_words"]),
                    f"{count} words",
                )
            )
        if "state" in expect:
            within = float(expect.get("within", STATE_WITHIN_S))
            entered = [
                r
                for r in _states(records)
                if t <= float(r["t"]) <= t + within
                and expect["state"] in str(r["to_state"]).split("+")
            ]
            turn.checks.append(
                Check(f"{quote} leads to {expect['state']} within {within:g} s", bool(entered))
            )
        if expect.get("keeps_moving"):
            before, after = _pose_at(records, t), _pose_at(records, t + MOVING_S)
            moved = math.dist(before[:2], after[:2]) if before and after else 0.0
            turn.checks.append(
                Check(
                    f"{quote} the robot keeps moving",
                    moved >= MOVING_M,
                    f"{moved:.1f} m in {MOVING_S:g} s",
                )
            )
        if "no_question_for" in expect:
            span = float(expect["no_question_for"])
            asked = [
                r
                for r in _states(records)
                if t < float(r["t"]) <= t + span
                and set(str(r["to_state"]).split("+")) & QUESTION_STATES
            ]
            turn.checks.append(
                Check(
                    f"{quote} no question for {span:g} s",
                    not asked,
                    ", ".join(f"{r['to_state']} at +{float(r['t']) - t:.1f} s" for r in asked),
                )
            )
        return turn

    def _direction(
        self, turn: TurnVerdict, name: str, t: float, text: str, records: Sequence[dict[str, Any]]
    ) -> None:
        place = self.place(name)
        pose = _pose_at(records, t)
        quote = f'"{turn.text}"'
        if pose is None:
            turn.checks.append(Check(f"{quote} direction of {name}", False, "no pose recorded"))
            turn.direction_correct = turn.distance_correct = False
            return
        x, y, yaw = pose
        bearing = math.degrees(math.atan2(place.y - y, place.x - x)) - yaw
        accepted = sector(bearing)
        said = first_direction(text)
        turn.direction_correct = said in accepted
        turn.checks.append(
            Check(
                f"{quote} direction of {name}",
                turn.direction_correct,
                f"said {said or 'none'}, the map says {'/'.join(sorted(accepted))}"
                f" ({math.remainder(bearing, 360):.0f} deg)",
            )
        )
        straight = math.dist((x, y), (place.x, place.y))
        route = self.route_length((x, y), (place.x, place.y)) if self.route_length else None
        longest = route if route is not None else straight * 1.5
        low, high = 0.75 * straight - 2.0, 1.25 * max(longest, straight) + 2.0
        numbers = [float(m.group(1)) for m in METRES.finditer(text)]
        turn.distance_correct = bool(numbers) and low <= numbers[0] <= high
        turn.checks.append(
            Check(
                f"{quote} distance to {name}",
                turn.distance_correct,
                f"said {f'{numbers[0]:g} m' if numbers else 'no distance'},"
                f" the map says {low:.0f}-{high:.0f} m",
            )
        )

    # -- the whole conversation ---------------------------------------------------
    def _outcome(self, outcome: dict[str, Any], records: Sequence[dict[str, Any]]) -> list[Check]:
        poses = [r for r in records if r.get("kind") == "pose"]
        checks: list[Check] = []

        def closest(name: str) -> float:
            place = self.place(name)
            return min(
                (math.dist((p["x"], p["y"]), (place.x, place.y)) for p in poses), default=math.inf
            )

        if "reaches" in outcome:
            d = closest(outcome["reaches"])
            checks.append(
                Check(f"reaches {outcome['reaches']}", d <= ARRIVED_M, f"closest {d:.1f} m")
            )
        if "never_reaches" in outcome:
            d = closest(outcome["never_reaches"])
            checks.append(
                Check(
                    f"never reaches {outcome['never_reaches']}", d > NEVER_M, f"closest {d:.1f} m"
                )
            )
        if "ends_at" in outcome:
            place = self.place(outcome["ends_at"])
            d = (
                math.dist((poses[-1]["x"], poses[-1]["y"]), (place.x, place.y))
                if poses
                else math.inf
            )
            checks.append(
                Check(f"ends at {outcome['ends_at']}", d <= ARRIVED_M, f"last pose {d:.1f} m away")
            )
        if "stays_after_arrival" in outcome:
            span = float(outcome["stays_after_arrival"])
            arrivals = [
                r
                for r in _states(records)
                if r["from_state"] == "navigation_moving" and r["event"] == "succeeded"
            ]
            if not arrivals:
                checks.append(Check(f"stays {span:g} s after arriving", False, "never arrived"))
            else:
                start = float(arrivals[0]["t"])
                here = _pose_at(records, start)
                later = [p for p in poses if start < float(p["t"]) <= start + span]
                drift = (
                    max((math.dist(here[:2], (p["x"], p["y"])) for p in later), default=0.0)
                    if here
                    else 0.0
                )
                checks.append(
                    Check(
                        f"stays {span:g} s after arriving", drift < STAY_M, f"moved {drift:.1f} m"
                    )
                )
        entered = {s for r in _states(records) for s in str(r["to_state"]).split("+")}
        if "visits" in outcome:
            checks.append(Check(f"visits {outcome['visits']}", outcome["visits"] in entered))
        if "never_visits" in outcome:
            checks.append(
                Check(
                    f"never visits {outcome['never_visits']}",
                    outcome["never_visits"] not in entered,
                )
            )
        return checks


def _own_offer(records: Sequence[dict[str, Any]], say: dict[str, Any], t: float) -> bool:
    """Whether `say` is a question the motivator chose after the line heard at `t`: the
    robot's own initiative, not a reply to the visitor."""
    if str(say.get("state")) not in QUESTION_STATES:
        return False
    entered = [r for r in _states(records) if float(r["t"]) <= float(say["t"])]
    last = entered[-1] if entered else None
    return last is not None and float(last["t"]) > t and last.get("sender") == "cyborg_motivator"


def _states(records: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    return [r for r in records if r.get("kind") == "state"]


def _pose_at(records: Sequence[dict[str, Any]], t: float) -> tuple[float, float, float] | None:
    """The base's pose at `t` (the last sample before it, else the first one), yaw in degrees."""
    poses = [r for r in records if r.get("kind") == "pose"]
    before = [p for p in poses if float(p["t"]) <= t]
    chosen = before[-1] if before else (poses[0] if poses else None)
    return (
        None if chosen is None else (float(chosen["x"]), float(chosen["y"]), float(chosen["yaw"]))
    )


def _record_at(records: Sequence[dict[str, Any]], t: float) -> dict[str, Any] | None:
    later = [r for r in records if float(r.get("t", 0)) >= t and r.get("time")]
    return later[0] if later else None


def _clock_at(records: Sequence[dict[str, Any]], t: float) -> str:
    record = _record_at(records, t)
    return str(record["time"])[11:16] if record else ""


def _weekday_at(records: Sequence[dict[str, Any]], t: float) -> str:
    import datetime as dt

    record = _record_at(records, t)
    if record is None:
        return ""
    return WEEKDAYS[dt.datetime.fromisoformat(str(record["time"])).weekday()]


def _says_time(text: str, clock: str) -> bool:
    """Whether `text` tells the clock time `clock` ('09:00'), to the minute, give or take one."""
    if not clock:
        return False
    hour, minute = int(clock[:2]), int(clock[3:])
    for m in re.finditer(r"\b(\d{1,2})[:.](\d{2})\b", text):
        h, mi = int(m.group(1)) % 12, int(m.group(2))
        if h == hour % 12 and abs(mi - minute) <= 1:
            return True
    whole = rf"\b({hour % 12 or 12}|{HOUR_WORDS[hour % 12]})( o'?clock| ?[ap]\.?m\b)"
    return minute <= 1 and re.search(whole, text) is not None
