# ruff: noqa
# fmt: off
from ._EmotionalFeedback import *
from ._EmotionalState import *
from ._StateMachineAction import *
from ._StateMachineActionFeedback import *
from ._StateMachineActionGoal import *
from ._StateMachineActionResult import *
from ._StateMachineFeedback import *
from ._StateMachineGoal import *
from ._StateMachineResult import *
from ._SystemState import *
from ._Transition import *
