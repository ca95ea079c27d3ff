"""The navigation module's node: it listens, detects events and serves the three states.

Speech text: in `idle` or `conversation` a command gives `navigation_command`;
in `conversation` a question about a place gives `navigation_information` or
`navigation_feedback` (a question heard in `idle` is kept for a moment: the
conversation module usually takes the same text as its cue, and the question
is passed on once the state is `conversation`; one heard while the robot is
busy, asking its own question or playing music, is kept until the next state
and passed on if that is `conversation`). While the talking state waits
for a yes/no, text goes to it. A question about a place it does not know gets
a polite answer in conversation and no event; "what time is it?" and "what day
is it?" are answered from the node's clock, in conversation (kept like a place
question when heard in idle). On the way (`navigation_moving`) text goes first
to `OnTheWay`: a new destination, "never mind", and questions about the trip.
"""

from __future__ import annotations

import logging
import math
from dataclasses import replace
from typing import Any

from cyborg.errors import CyborgError
from cyborg.modules.self_talk import Situation
from cyborg.modules.stop import STOP_EVENT, is_stop
from cyborg.modules.understanding import default_understander
from cyborg.motivator.courtesy import ARRIVAL
from cyborg.msgs.cyborg_controller import (
    EmotionalFeedback,
    EmotionalState,
    StateMachineAction,
    SystemState,
)
from cyborg.msgs.geometry_msgs import PoseWithCovarianceStamped
from cyborg.msgs.nav_msgs import OccupancyGrid
from cyborg.msgs.std_msgs import String
from cyborg.names import (
    EMOTIONAL_FEEDBACK,
    EMOTIONAL_STATE,
    GO_TO,
    REGISTER_EVENT,
    STATE_CHANGE,
    TEXT_FROM_SPEECH,
    TEXT_TO_SPEECH,
)
from cyborg.navigation.base_interface import ROSARNL, BaseInterface, base_interface
from cyborg.navigation.clock import tell
from cyborg.navigation.context import NavigationContext
from cyborg.navigation.database import NavigationDatabase
from cyborg.navigation.directions import NOT_LANDMARKS, WHERE, Way, find_way, where
from cyborg.navigation.map_topic import route_check_from_message
from cyborg.navigation.models import HELP_DESK, Location, Sentence
from cyborg.navigation.moving import MovingServer
from cyborg.navigation.on_the_way import OnTheWay, RouteLeft, route_left
from cyborg.navigation.planning import PlanningServer
from cyborg.navigation.reach import RouteCheck
from cyborg.navigation.scheduler import EVENT as SCHEDULER_EVENT
from cyborg.navigation.scheduler import EVENTS as SCHEDULER_EVENTS
from cyborg.navigation.scheduler import Scheduler
from cyborg.navigation.speech import choose, fill
from cyborg.navigation.talking import TalkingServer
from cyborg.navigation.trip_chat import reply_on_the_way
from cyborg.navigation.trip_talk import HOW_FAR, HOW_LONG, hear_trip_talk
from cyborg.navigation.understanding import (
    CLOCK_INTENTS,
    COMMAND,
    FAVOURITE,
    FEEDBACK,
    INFORMATION,
    TIME,
    WHERE_WE_ARE,
    Understanding,
    changed_mind,
    normalise,
    understand,
)
from cyborg.node.api import MessageInfo, Node

NODE_NAME = "cyborg_navigation"
LISTEN_STATES = frozenset({"idle", "conversation", "music"})
"""States in which a place command is sent at once (music: a user's command ends it)."""
OWN_ANSWERS = (*CLOCK_INTENTS, FAVOURITE, WHERE_WE_ARE)
"""Questions navigation answers at once, by itself, without a place named: the clock and
its favourite place."""
ANSWERED = (INFORMATION, FEEDBACK, COMMAND, *OWN_ANSWERS)
"""What the module answers in a conversation (kept for it when heard elsewhere)."""

TRIP_STATES = frozenset({"navigation_planning", "navigation_moving"})
"""States a change of destination passes through: the old goal may keep the base
moving only in these."""
STAY_MARGIN = 0.05
"""Seconds after the stay's end at which the schedule is checked: past it, whatever the
clock's rounding."""
TRIP_ENDS = frozenset({"idle", "conversation"})
REFERRAL_WINDOW = 60.0
"""Seconds after the robot spoke of a place in which 'where is it?' / 'how do I get
there?' is about that place (a visitor asks it of the last place they heard of)."""
REFERRING = frozenset({"it", "that", "there"})
"""The words that refer to that place; without one ('where are we?') nothing is referred to."""
"""Where a trip ends (arrived, or 'never mind'): a request kept on the way is sent there."""


class _Outputs:
    def __init__(self, node: Node) -> None:
        self.log = node.log
        self._events = node.publisher(REGISTER_EVENT, String)
        self._speech = node.publisher(TEXT_TO_SPEECH, String)
        self._feedback = node.publisher(EMOTIONAL_FEEDBACK, EmotionalFeedback)

    def emit(self, event: str) -> None:
        self.log.info("event %s", event)
        self._events.publish(String(event))

    def say(self, text: str) -> None:
        self.log.info("say %r", text)
        self._speech.publish(String(text))

    def feedback(self, pleasure: float, arousal: float, dominance: float) -> None:
        self._feedback.publish(EmotionalFeedback(pleasure, arousal, dominance))


class NavigationModule:
    """Wires the database, the parser, the scheduler and the three action servers to a node."""

    def __init__(
        self,
        node: Node,
        db: NavigationDatabase,
        *,
        scheduler: Scheduler | None = None,
        check_period: float = 5.0,
        handover_timeout: float = 10.0,
        answer_timeout: float = 30.0,
        idle_question_window: float = 3.0,
        busy_question_window: float = 20.0,
        feedback_period: float = 5.0,
        planning_action: str = "planning",
        scheduler_event: str = SCHEDULER_EVENT,
        route_check: RouteCheck | None = None,
        base: BaseInterface = ROSARNL,
    ) -> None:
        self.node = node
        self.db = db
        self.log: logging.Logger = node.log
        self.ctx = NavigationContext()
        self.out = _Outputs(node)
        self.route_check = route_check
        """Plans on the robot's map before any promise (None: every place is taken as
        reachable, and a trip that fails says so on the way)."""
        self.scheduler = scheduler or Scheduler()
        self.idle_question_window = idle_question_window
        self.scheduler_event = scheduler_event
        """The event it sends when a calendar event is due (the thesis profile: the original's
        `navigation_schedualer`)."""
        self.busy_question_window = busy_question_window
        self._held_question: tuple[float, Understanding, float] | None = None
        """A place question heard when the robot could not answer: when, what, how long kept."""

        self.talking = TalkingServer(
            self.ctx,
            self.out,
            self.sentences,
            self.find_place,
            node.random,
            node.sleep,
            unreachable=self.unreachable,
            way=self.way_to,
            clock=node.now,
            answer_timeout=answer_timeout,
            handover_timeout=handover_timeout,
        )
        self.planning = PlanningServer(
            self.ctx,
            self.out,
            self.places,
            node.random,
            node.sleep,
            handover_timeout,
            unreachable=self.unreachable,
            say=self.talking.say,
            clock=node.now,
        )
        self.base = base
        self.moving = MovingServer(
            node,
            self.ctx,
            self.out,
            self.places,
            base=base,
            handover_timeout=handover_timeout,
            feedback_period=feedback_period,
        )
        self.on_the_way = OnTheWay(
            self.ctx,
            self.out,
            self.sentences,
            self.find_place,
            node.random,
            halt=self.moving.halt,
            unreachable=self.unreachable,
            route=self.route_left,
        )
        prefix = node.name.rstrip("/")
        self._servers = [
            node.action_server(
                f"{prefix}/{planning_action}", StateMachineAction, self.planning.execute
            ),
            node.action_server(f"{prefix}/moving", StateMachineAction, self.moving.execute),
            node.action_server(f"{prefix}/talking", StateMachineAction, self.talking.execute),
        ]
        node.subscribe(TEXT_FROM_SPEECH, String, self._on_text)
        node.subscribe(GO_TO, String, self._on_go_to)
        node.subscribe(REGISTER_EVENT, String, self._on_event)
        node.subscribe(EMOTIONAL_STATE, EmotionalState, self._on_emotion)
        node.subscribe(STATE_CHANGE, SystemState, self._on_state)
        node.subscribe(base.pose_topic, PoseWithCovarianceStamped, self._on_pose)
        if base.map_topic is not None:
            node.subscribe(base.map_topic, OccupancyGrid, self._on_map)
        self.timer = node.every(check_period, self.check_schedule, delay=0.5)

    # -- data ----------------------------------------------------------------
    def places(self) -> list[Location]:
        return self.db.locations()

    def sentences(self) -> list[Sentence]:
        return self.db.sentences()

    def find_place(self, name: str) -> Location | None:
        return self.db.location(name)

    def unreachable(self, place: Location) -> str | None:
        """Why the robot cannot get to `place` from where it is now, or None."""
        if self.route_check is None:
            return None
        why = self.route_check.problem(self.ctx.position, place.x, place.y)
        if why is not None:
            self.log.info("no route to %s: %s", place.name, why)
        return why

    def way_to(self, place: Location) -> Way | None:
        """The way to `place` from where the robot is now (None: it does not know where it
        is, having neither a map nor a pose)."""
        check = self.route_check
        here = self.ctx.position or (check.start if check is not None else None)
        if here is None:
            return None
        heading = self.ctx.heading
        if heading is None:
            heading = check.start_heading if check is not None else 0.0
        route = check.route(here, place.x, place.y) if check is not None else None
        try:
            places = self.places()
        except CyborgError:
            places = []
        return find_way(place, here, heading, places, route)

    def route_left(self, place: Location) -> RouteLeft:
        """What is left of a trip from where the robot is now to `place`: as Nav2 reports
        it on the way, else planned on the map."""
        progress = self.moving.progress
        if progress is not None and hasattr(progress, "distance_remaining"):
            return RouteLeft(
                float(progress.distance_remaining),
                planned=True,
                eta=float(progress.estimated_time_remaining) or None,
            )
        return route_left(self.route_check, self.ctx.position, place)

    # -- inputs --------------------------------------------------------------
    def _on_emotion(self, msg: EmotionalState, info: MessageInfo) -> None:
        if msg.to_emotional_state:
            self.ctx.emotion = msg.to_emotional_state
        self.ctx.pad = (msg.current_pleasure, msg.current_arousal, msg.current_dominance)

    def _on_pose(self, msg: PoseWithCovarianceStamped, info: MessageInfo) -> None:
        position = msg.pose.pose.position
        self.ctx.position = (position.x, position.y)
        self.ctx.heading = msg.pose.pose.orientation.yaw()

    def _on_map(self, msg: OccupancyGrid, info: MessageInfo) -> None:
        try:
            self.route_check = route_check_from_message(msg)
        except CyborgError as exc:
            self.log.warning("map on %s not used: %s", self.base.map_topic, exc)
            return
        self.log.info("planning on the map from %s", self.base.map_topic)

    def _on_state(self, msg: SystemState, info: MessageInfo) -> None:
        unchanged = msg.to_system_state == self.ctx.state
        self.ctx.state = msg.to_system_state
        if msg.to_system_state not in TRIP_STATES:
            self.moving.stop_coasting()
        if msg.event in SCHEDULER_EVENTS:
            self.scheduler.taken()
        if (msg.from_system_state, msg.to_system_state) == ARRIVAL:
            self.scheduler.arrived(self.node.now())
            # the first moment the stay allows, before the robot's own ideas (the motivator
            # decides at its period after the same stay): an appointment comes first
            self.node.call_later(self.scheduler.stay + STAY_MARGIN, self.check_schedule)
        if (msg.from_system_state, msg.to_system_state) == ("conversation", "idle"):
            self.ctx.visitor_at = None  # the conversation said its own goodbye as it ended
        kept = self.ctx.kept_request
        if (
            kept is not None
            and msg.from_system_state.startswith("navigation")
            and msg.to_system_state in TRIP_ENDS
        ):
            self.ctx.kept_request = None  # the trip is over: what the visitor asked for now
            self.log.info("the trip is over: %s, asked for on the way", kept)
            self.out.emit(kept)
        if unchanged:  # e.g. the start's `-> idle` after the first line, heard in idle
            return  # a question held for the coming conversation stays held
        pending, self._held_question = self._held_question, None
        if (
            pending is not None
            and msg.to_system_state == "conversation"
            and self.node.now() - pending[0] <= pending[2]
        ):
            self._act(pending[1], "conversation")

    def _on_event(self, msg: String, info: MessageInfo) -> None:
        if msg.data == STOP_EVENT:
            self.ctx.kept_request = None  # "stop" ends what was promised too
            self.moving.halt()

    def _on_text(self, msg: String, info: MessageInfo) -> None:
        self.ctx.visitor_at = self.node.now()  # someone is there: a goodbye if it leaves
        if is_stop(msg.data):
            self.log.info("heard a stop: the base stops")
            self.ctx.kept_request = None
            self.moving.halt()
            return
        try:
            places = self.places()
        except CyborgError as exc:
            self.log.error("cannot read the places: %s", exc)
            return
        if self.ctx.awaiting_answer:
            if self._distance_asked(msg.data):
                return  # answered: the offer still waits for its yes or no
            answer = understand(msg.data, places, expecting_answer=True)
            meant = changed_mind(msg.data, places) if answer.event is None else None
            if meant is not None:  # 'no, I mean el5': asked about el5 instead
                answer = replace(answer, event=INFORMATION, place=meant, intent=INFORMATION)
            if answer.answer is None and answer.event is None:
                asked = default_understander().parse(msg.data).intent
                if asked is not None and not asked.startswith("navigation"):
                    # 'tell me a joke', 'who are you?': the visitor moved on, and the
                    # offer ends at once (talking.moved_on); the conversation takes the line
                    answer = replace(answer, intent=asked)
            self.ctx.answers.put_nowait(answer)
            return
        wandering = self.ctx.state == "navigation_moving" and self.ctx.wander
        heard = self._referred(msg.data, understand(msg.data, places))
        heard = self._read_with_the_robots_parser(msg.data, heard)
        if self.ctx.state == "navigation_moving" and not wandering and heard.intent in OWN_ANSWERS:
            self._tell(heard.intent)  # on the way
            return
        if self.ctx.state == "navigation_moving":
            # 'no, I meant el6', 'change of plan, I need the lift': another destination
            mind = heard.intent in (None, INFORMATION)
            changed_to = changed_mind(msg.data, places) if mind else None
            if self.on_the_way.hear(msg.data, heard, changed_to):
                return
            if not wandering and self._chat_on_the_way(msg.data):
                return
        if self.ctx.state not in LISTEN_STATES and not wandering:
            if heard.intent in ANSWERED and not self.ctx.state.startswith(
                "navigation"
            ):  # busy (a question of its own): answered when the conversation resumes
                self._held_question = (self.node.now(), heard, self.busy_question_window)
            return
        self.log.debug("heard %r: %s", msg.data, heard)
        # while wandering the robot listens as in idle: it is only passing time
        self._act(heard, "idle" if wandering else self.ctx.state)

    def _referred(self, text: str, heard: Understanding) -> Understanding:
        """'Where is it?', 'how do I get there?' in a conversation, soon after the robot
        spoke of a place ('My favourite place here is the cafeteria.'): a question about
        that place. Without this it named no place, and the robot's parser took the bare
        'where' for another question (its favourite place, where we are)."""
        spoken = self.ctx.spoken_of
        if (
            spoken is None
            or self.ctx.state != "conversation"
            or heard.intent != INFORMATION
            or heard.place is not None
            or heard.place_text is not None
            or self.node.now() - spoken[0] > REFERRAL_WINDOW
            or not REFERRING & set(normalise(text))
        ):
            return heard
        return replace(heard, event=INFORMATION, place=spoken[1].name, reason="spoken of")

    def _spoke_of(self, place: Location) -> None:
        self.ctx.spoken_of = (self.node.now(), place)

    @staticmethod
    def _read_with_the_robots_parser(text: str, heard: Understanding) -> Understanding:
        """`heard` (the place parser's reading) as the robot's one parser corrects it when
        no known place was named: 'what time is it' and 'which place do you like best' are
        navigation's own questions; 'where do you live' is the conversation's, not a
        question about a place called 'live' (navigation then leaves it alone)."""
        if heard.place is not None:
            return heard
        asked = default_understander().parse(text).intent
        if asked in OWN_ANSWERS:
            return replace(heard, intent=asked, event=None)
        if asked is not None and heard.intent is not None and not asked.startswith("navigation"):
            return Understanding(None, None, heard.answer)
        return heard

    def _chat_on_the_way(self, text: str) -> bool:
        """Small talk on a trip ('what is your name?', 'tell me a joke'), answered walking
        (`cyborg.navigation.trip_chat`); False when the robot has nothing to say to it."""
        ctx = self.ctx
        mood = Situation(ctx.state, pad=ctx.pad, emotion=ctx.emotion)
        reply = reply_on_the_way(default_understander().parse(text), mood, self.node.random)
        if reply is None:
            return False
        if reply.request is not None:
            ctx.kept_request = reply.request
        if reply.purpose is not None:
            self.on_the_way.say(reply.purpose, ctx.target)
        else:
            self.out.say(reply.text)
        return True

    def _on_go_to(self, msg: String, info: MessageInfo) -> None:
        """An operator's "go there" (the dashboard's map): taken as a spoken command to
        the place would be: at once in idle, conversation and music (and while wandering),
        as a change of destination on a trip; elsewhere logged and left."""
        place = self.find_place(msg.data)
        if place is None:
            self.log.warning("go to %r from %s: no such place", msg.data[:80], info.sender)
            return
        moving = self.ctx.state == "navigation_moving"
        if moving and self.on_the_way.new_destination(place):
            return
        if self.ctx.state not in LISTEN_STATES and not moving:
            self.log.warning(
                "go to %s from %s ignored in %s", place.name, info.sender, self.ctx.state
            )
            return
        self.log.info("go to %s (from %s)", place.name, info.sender)
        self.ctx.commanded = place
        self.ctx.show_way = False
        self.out.emit(COMMAND)

    def _distance_asked(self, text: str) -> bool:
        """'How far is that?' asked while the robot waits for a yes to its offer to lead:
        the distance and time to the place offered, from the route from here, said
        at once (the visitor weighs the offer by it); False for anything else."""
        topic = self.ctx.topic
        if topic is None or hear_trip_talk(text) not in (HOW_FAR, HOW_LONG):
            return False
        self.on_the_way.say("trip_how_far", topic, self.route_left(topic))
        return True

    def _act(self, heard: Understanding, state: str) -> None:
        intent = heard.intent
        if intent is None:
            return
        place = self.find_place(heard.place) if heard.place is not None else None
        if intent == COMMAND and place is not None:
            self.ctx.commanded = place
            self.ctx.show_way = heard.show_way
            self.out.emit(COMMAND)
            return
        if state in ("idle", "music") and intent in ANSWERED:
            # the conversation module takes this text as its cue: pass it on there
            if intent != COMMAND:
                self._held_question = (self.node.now(), heard, self.idle_question_window)
            return
        if state != "conversation":
            return
        if intent in OWN_ANSWERS:
            self._tell(intent)
            return
        if place is None and intent == FEEDBACK:  # 'do you like your job?'
            self._say("no_opinion", None)
            return
        if place is not None and intent in (INFORMATION, FEEDBACK):
            self.ctx.topic = place
            self._spoke_of(place)
            self.ctx.asked_hours = heard.hours and intent == INFORMATION
            self.out.emit(intent)
        elif place is None and intent in (INFORMATION, COMMAND):
            desk = self.find_place(HELP_DESK)
            if desk is None:  # a map without one: say so, and the conversation goes on
                self._say("unknown_place", heard.place_text)
                return
            self.ctx.topic, self.ctx.asked_unknown = desk, True  # where to ask instead
            self.out.emit(INFORMATION)

    def _say(self, purpose: str, place: str | None, way: Way | None = None) -> None:
        """Say a sentence of `purpose` about `place`; WHERE told from `way` when given."""
        try:
            sentences: list[Sentence] = self.sentences()
        except CyborgError:
            sentences = []
        text = fill(choose(sentences, purpose, self.ctx.emotion, self.node.random), place)
        if way is not None:
            text = text.replace(WHERE, where(way))
        if text:
            self.out.say(text)

    def _tell(self, intent: str) -> None:
        """Answer one of navigation's own questions (`OWN_ANSWERS`)."""
        if intent == FAVOURITE:
            self._tell_favourite()
        elif intent == WHERE_WE_ARE:
            self._tell_where_we_are()
        else:
            self._tell_clock("time" if intent == TIME else "date")

    def _tell_favourite(self) -> None:
        """'What is your favourite place?': the pleasantest place on its map (the same
        pleasantness that cheers it up when it passes there)."""
        try:
            places = self.places()
        except CyborgError as exc:
            self.log.error("cannot read the places: %s", exc)
            places = []
        if not places:
            self._say("no_opinion", None)
            return
        best = max(places, key=lambda p: (p.pleasantness, p.name))
        self._say("favourite", best.name)
        self._spoke_of(best)

    def _tell_where_we_are(self) -> None:
        """'Where am I?': the place the robot stands at, else the nearest one it knows and
        which way that lies (straight, from its pose: a visitor asking wants bearings, not
        a route). The robot's own dock is no place to a visitor."""
        try:
            places = [p for p in self.places() if p.name not in NOT_LANDMARKS]
        except CyborgError as exc:
            self.log.error("cannot read the places: %s", exc)
            places = []
        here = self.ctx.position
        if here is None and self.route_check is not None:
            here = self.route_check.start
        if here is None or not places:
            self._say("lost", None)
            return
        origin = here
        nearest = min(places, key=lambda p: (math.dist(origin, (p.x, p.y)), p.name))
        way = find_way(nearest, here, self.ctx.heading or 0.0, (), None)
        if way.here:
            self._say("here", nearest.name)
        else:
            self._say("nearest", nearest.name, way)
            self._spoke_of(nearest)

    def _tell_clock(self, purpose: str) -> None:
        """Say the time or the day from the node's clock (simulated in the embedded system)."""
        try:
            sentences: list[Sentence] = self.sentences()
        except CyborgError:
            sentences = []
        chosen = choose(sentences, purpose, self.ctx.emotion, self.node.random)
        self.out.say(tell(chosen, self.node.datetime()))

    # -- schedule ------------------------------------------------------------
    def check_schedule(self) -> None:
        try:
            events = self.db.calendar_events()
            places = self.places() if events else []
        except CyborgError as exc:
            self.log.error("schedule check skipped: %s", exc)
            return
        # an appointment ends a wander: wandering is passing time, the calendar is an
        # obligation (a robot that went wandering after its stay kept its appointment only
        # when the wander happened to end); a trip someone asked for is kept
        wandering = self.ctx.wandering
        state = "idle" if wandering else self.ctx.state
        due = self.scheduler.check(
            self.node.datetime(), self.node.now(), self.ctx.position, state, events, places
        )
        if due is not None:
            self.log.info(
                "scheduled at %s (%s): %s", due.place.name, due.occurrence.start, due.reason
            )
            self.ctx.scheduled = due.place
            if wandering:
                self.moving.end_wander(then=self.scheduler_event)
            else:
                self.out.emit(self.scheduler_event)

    def close(self) -> None:
        self.timer.cancel()
        for server in self._servers:
            server.close()


def start(
    node: Node,
    db_path: Any = None,
    *,
    db_timeout: float = 2.0,
    map_path: Any = None,
    map_options: dict[str, Any] | None = None,
    base: str = ROSARNL.name,
    **options: Any,
) -> NavigationModule:
    """The navigation module on `node` with the database at `db_path` (default: CYBORG_HOME).

    `db_timeout` bounds how long one query waits for a lock held by another program.
    `map_path` is the map the robot drives on (with the base's `resolution` and
    `inflation` in `map_options`): places without a route on it are not promised.
    `base` names the base it drives (`base_interface.BASES`): with `nav2` the map is the
    one Nav2's map_server publishes and `map_path` is not used."""
    interface = base_interface(base)
    check = None
    if map_path is not None and interface.map_topic is None:
        check = RouteCheck.from_map_file(map_path, **(map_options or {}))
    return NavigationModule(
        node,
        NavigationDatabase(db_path, timeout=db_timeout),
        route_check=check,
        base=interface,
        **options,
    )
