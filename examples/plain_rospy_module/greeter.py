#!/usr/bin/env python3
"""A cyborg module written only with rospy and actionlib, as in the thesis's listings.

It is a behaviour module like the robot's own: an actionlib SimpleActionServer
on `cyborg_controller/StateMachineAction` (`/cyborg_greeter/greet`), events
on `/cyborg_controller/register_event`, emotional feedback on
`/cyborg_controller/emotional_feedback`, and it follows
`/cyborg_controller/emotional_state`. It knows nothing of the cyborg project
except the message types. To plug it in, run it and add its state to the
behaviour file (see greeter.yaml and README.md).

Behaviour: when someone says a greeting on `/text_from_speech` it sends the
event `greeter_greet`; when the controller enters the `greeter` state it
greets (on the text-to-speech topic) in the tone of the current emotion, gives
a little positive feedback, waits `~duration` seconds and succeeds, unless it
is preempted first.
"""

import threading

import actionlib
import rospy
from std_msgs.msg import String

from cyborg_controller.msg import (
    EmotionalFeedback,
    EmotionalState,
    StateMachineAction,
    StateMachineFeedback,
    StateMachineResult,
)

GREETINGS = ("good morning", "good evening", "greetings")
LINES = {
    "angry": "What do you want?",
    "bored": "Oh. Hello, I suppose.",
    "elated": "Hello! What a wonderful day to meet you!",
}
DEFAULT_LINE = "Hello, nice to meet you."


class GreeterModule:
    def __init__(self):
        self.emotion = "neutral"
        self.duration = rospy.get_param("~duration", 1.0)
        self.event_pub = rospy.Publisher("/cyborg_controller/register_event", String, queue_size=10)
        self.feedback_pub = rospy.Publisher(
            "/cyborg_controller/emotional_feedback", EmotionalFeedback, queue_size=10
        )
        self.speech_pub = rospy.Publisher(
            "/cyborg_text_to_speech/text_to_speech", String, queue_size=10
        )
        rospy.Subscriber(
            "/cyborg_controller/emotional_state", EmotionalState, self.emotion_callback
        )
        rospy.Subscriber("/text_from_speech", String, self.text_callback)
        self.preempted = threading.Event()
        self.server = actionlib.SimpleActionServer(
            rospy.get_name() + "/greet",
            StateMachineAction,
            execute_cb=self.execute_callback,
            auto_start=False,
        )
        self.server.register_preempt_callback(self.preempted.set)
        self.server.start()
        rospy.loginfo("greeter ready")

    def emotion_callback(self, msg):
        self.emotion = msg.to_emotional_state

    def text_callback(self, msg):
        if any(word in msg.data.lower() for word in GREETINGS):
            self.event_pub.publish(String("greeter_greet"))

    def execute_callback(self, goal):
        self.preempted.clear()
        line = LINES.get(self.emotion, DEFAULT_LINE)
        self.speech_pub.publish(String(line))
        self.feedback_pub.publish(EmotionalFeedback(0.05, 0.02, 0.0))
        self.server.publish_feedback(StateMachineFeedback("greeting", line))
        if self.preempted.wait(self.duration) or self.server.is_preempt_requested():
            self.server.set_preempted(StateMachineResult("preempted", line))
            return
        self.server.set_succeeded(StateMachineResult("succeeded", line))


if __name__ == "__main__":
    rospy.init_node("cyborg_greeter")
    GreeterModule()
    rospy.spin()
