"""Every name on the wire, written once: topics, services, actions and parameters.

Modules, tools and adapters import these rather than spelling a name again, so a rename
is one line, and what a topic is (latched or not) is known wherever it is used: the ROS 2
adapter takes its durability from `LATCHED`. A test scans the sources for a wire name
spelled outside this file.

Names a module makes from its own node name (a state's action server, `/NODE/source`)
are not here: they follow the node, not a shared convention.
"""

# -- the controller --------------------------------------------------------------------
REGISTER_EVENT = "/cyborg_controller/register_event"
"""Events for the statechart (std_msgs/String): every module's way to ask for a transition."""
STATE_CHANGE = "/cyborg_controller/state_change"
"""The state entered (SystemState), latched: what a late joiner needs first."""
TRANSITION = "/cyborg_controller/transition"
"""Each transition taken (Transition), latched."""
DROPPED_EVENT = "/cyborg_controller/dropped_event"
"""Every event the controller drops, as a Transition with to_states empty and the reason
in note."""
STATE_RESOURCES = "/state_resources"
"""The service a gatekeeper asks for the active states' resources (the thesis's name)."""
STATE_RESOURCES_TOPIC = "/cyborg_controller/state_resources"
"""The same list as `/state_resources`, as JSON on a latched topic, one message per state
entered, published before the state change: over ROS 2 each carries when it was sent, so a
gatekeeper knows which list was in force when a message was sent."""
BEHAVIOUR = "/cyborg_controller/behaviour"
"""The behaviour the controller runs, latched, as JSON {"revision", "text"} (self-contained
YAML): republished after every live change so tools and the motivator follow it."""
CHANGE_BEHAVIOUR = "/cyborg_controller/change_behaviour"
"""Requests to change the running behaviour, JSON (`cyborg.behaviour.change_request`)."""
BEHAVIOUR_CHANGED = "/cyborg_controller/behaviour_changed"
"""The answer to each request, JSON with the request's id: applied or refused, and why;
latched, so a client that subscribed late still reads the answer to its request."""

# -- the emotion system ----------------------------------------------------------------
EMOTIONAL_FEEDBACK = "/cyborg_controller/emotional_feedback"
"""Appraisals from the modules (EmotionalFeedback): what moves the robot's mood."""
EMOTIONAL_STATE = "/cyborg_controller/emotional_state"
"""The robot's emotion (EmotionalState), latched."""
GET_EMOTIONAL_STATE = "/cyborg_controller/get_emotional_state"
"""The service that answers the current emotion."""
SET_EMOTIONAL_STATE = "/cyborg_controller/set_emotional_state"
"""An operator's emotion by name (std_msgs/String)."""
SET_EMOTIONAL_VALUES = "/cyborg_controller/set_emotional_values"
"""An operator's PAD values (EmotionalFeedback as absolute values)."""
EMOTIONAL_CONTROLLER = "/cyborg_controller/emotional_controller"
"""Turns the emotion system on and off (std_msgs/Bool)."""
EMOTIONAL_CONTROLLER_ORIGINAL = "/cyborg_controller/emotional_controler"
"""The original controller's spelling of EMOTIONAL_CONTROLLER (sic), kept as an alias."""
EMOTIONAL_CONTROLLER_STATUS = "/cyborg_controller/emotional_controller_status"
"""Whether the emotion system is on (std_msgs/Bool), latched."""

# -- speech ------------------------------------------------------------------------------
TEXT_FROM_SPEECH = "/text_from_speech"
"""What a user said (std_msgs/String), from speech recognition or the console."""
TEXT_TO_SPEECH = "/cyborg_text_to_speech/text_to_speech"
"""Where modules send text (the speaker gatekeeper's input)."""
SPEAK = "/cyborg_text_to_speech/speak"
"""What the speaker gatekeeper let through (the TTS node's input)."""
SPOKEN = "/cyborg_text_to_speech/spoken"
"""Each utterance once it has been spoken completely."""
SPEAKING = "/cyborg_text_to_speech/speaking"
"""Each utterance when it starts."""
CUT = "/cyborg_text_to_speech/cut"
"""Each utterance that was cut off or dropped (its owner was preempted)."""
BARGE_IN = "/cyborg_text_to_speech/barge_in"
"""A user started speaking over the robot: the utterance being spoken stops (barge-in)."""
HEARD = "/cyborg_speech_recognition/heard"
"""Each utterance as JSON (transcript, confidence, event, place), for tools."""

# -- the motivator and navigation --------------------------------------------------------
DECISION = "/cyborg_motivator/decision"
"""The motivator's decisions (JSON): the last chosen one answers 'why?'."""
WANDERING = "/cyborg_navigation/wandering"
"""Parameter, true while the robot wanders: it is only passing time, so a user may
interrupt it (the conversation module reads this before it reports
`conversation_detected`)."""
GO_TO = "/cyborg_navigation/go_to"
"""std_msgs/String: an operator's direct goal, the name of a place in the navigation
database."""
TALKING_STATE = "navigation_talking"
"""The default behaviour's state in which navigation talks about a place and offers to
show the way; the conversation keeps what the visitor says there that is not navigation's
(a request, a question) and answers it once it is back."""
FEEDBACK_COMPLETED = "navigation_feedback_completed"
"""The event navigation sends when it has told about a place or its offer has ended:
the default behaviour goes back to the conversation on it."""

# -- the base (the simulated Pioneer LX behind the rosarnl_node interface) ----------------
BASE_NAMESPACE = "/rosarnl_node"
"""Everything the base offers lives under this (the node should be named `rosarnl_node`)."""
BASE_MOVE = f"{BASE_NAMESPACE}/move_base"
"""The base's goal action (MoveBase; NavigateToPose on ROS 2)."""
BASE_POSE = f"{BASE_NAMESPACE}/amcl_pose"
"""Where the base thinks it is (PoseWithCovarianceStamped)."""
BASE_GOAL = f"{BASE_NAMESPACE}/current_goal"
"""The goal the base is driving to (Pose), latched."""
BASE_PATH_STATE = f"{BASE_NAMESPACE}/arnl_path_state"
"""How the trip goes (std_msgs/String: PLANNING_PATH, MOVING_TO_GOAL, REACHED_GOAL...), latched."""
BASE_BATTERY = f"{BASE_NAMESPACE}/battery_status"
"""The battery's charge (std_msgs/Float64), latched."""
BASE_GOALNAME = f"{BASE_NAMESPACE}/goalname"
"""A goal by the name of a place on the base's own map (std_msgs/String)."""
BASE_WANDER = f"{BASE_NAMESPACE}/wander"
"""The service that sets the base wandering."""
BASE_STOP = f"{BASE_NAMESPACE}/stop"
"""The service that stops the base."""
MAP = "/map"
"""The occupancy grid the base drives on (OccupancyGrid), latched."""
NAV2_NAVIGATE_TO_POSE = "/navigate_to_pose"
"""Where Nav2's bt_navigator serves NavigateToPose (its default name, no namespace)."""

# -- time and parameters -----------------------------------------------------------------
CLOCK = "/clock"
"""The simulated clock (rosgraph_msgs/Clock)."""
CLOCK_SET_TIME = "/cyborg_clock/set_time"
"""Moves the simulated clock to a time (std_msgs/Float64, seconds since the epoch)."""
CLOCK_SET_SPEED = "/cyborg_clock/set_speed"
"""Sets how fast the simulated clock runs (std_msgs/Float64, simulated per wall second)."""
PARAMETERS = "/cyborg/parameters"
"""The parameter stream on ROS 2 (the node API's shared parameters, latched per writer)."""

LATCHED = frozenset(
    {
        STATE_CHANGE,
        STATE_RESOURCES_TOPIC,
        TRANSITION,
        BEHAVIOUR,
        BEHAVIOUR_CHANGED,
        EMOTIONAL_STATE,
        EMOTIONAL_CONTROLLER_STATUS,
        BASE_GOAL,
        BASE_PATH_STATE,
        BASE_BATTERY,
        MAP,
    }
)
"""Topics whose publishers latch. On ROS 2 both sides of these are transient-local (a
transient-local reader does not hear a volatile writer), so a subscriber need not say
`latched=True` for them; a plugin's own latched topic is told with that flag."""
