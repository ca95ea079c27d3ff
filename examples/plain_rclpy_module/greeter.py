#!/usr/bin/env python3
"""A cyborg module written only with rclpy, the ROS 2 way: no import of the cyborg project.

A behaviour module like the robot's own, on ROS 2: an `rclpy.action` server on
`cyborg_controller/action/StateMachine` (`/cyborg_greeter/greet`), events on
`/cyborg_controller/register_event`, emotional feedback on
`/cyborg_controller/emotional_feedback`, speech on the speaker gatekeeper's
input `/cyborg_text_to_speech/text_to_speech`, and it follows
`/cyborg_controller/emotional_state` (transient-local: the last value arrives at once).
It knows nothing of cyborg except the interface package. Plug it in with
`greeter.yaml` (see README.md).

When someone says a greeting on `/text_from_speech` it sends `greeter_greet`;
when the controller enters `greeter` it greets in the tone of the current emotion,
gives a little positive feedback, waits the parameter `duration` seconds and
succeeds, unless the goal is canceled first (the controller cancels it when a
valid event leaves the state): then it ends the goal as canceled at once.
"""

import threading
import time

import rclpy
from cyborg_controller.action import StateMachine
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

from cyborg_controller.msg import EmotionalFeedback, EmotionalState

GREETINGS = ("good morning", "good evening", "greetings")
LINES = {
    "angry": "What do you want?",
    "bored": "Oh. Hello, I suppose.",
    "elated": "Hello! What a wonderful day to meet you!",
}
DEFAULT_LINE = "Hello, nice to meet you."
LATCHED = QoSProfile(
    depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL
)


class GreeterModule(Node):
    def __init__(self):
        super().__init__("cyborg_greeter")
        self.duration = self.declare_parameter("duration", 1.0).value
        self.emotion = "neutral"
        self.busy = threading.Lock()
        self.event_pub = self.create_publisher(String, "/cyborg_controller/register_event", 10)
        self.feedback_pub = self.create_publisher(
            EmotionalFeedback, "/cyborg_controller/emotional_feedback", 10
        )
        self.speech_pub = self.create_publisher(String, "/cyborg_text_to_speech/text_to_speech", 10)
        self.create_subscription(
            EmotionalState, "/cyborg_controller/emotional_state", self.on_emotion, LATCHED
        )
        self.create_subscription(String, "/text_from_speech", self.on_text, 10)
        self.server = ActionServer(
            self,
            StateMachine,
            "~/greet",
            execute_callback=self.execute,
            goal_callback=lambda goal: GoalResponse.ACCEPT,
            cancel_callback=lambda goal_handle: CancelResponse.ACCEPT,
            callback_group=ReentrantCallbackGroup(),
        )
        self.get_logger().info("greeter ready")

    def wait_for_readers(self, publisher, topic, timeout=2.0):
        """A ROS 2 topic is not latched: a message sent before a reader has matched this
        publisher is lost to it. Just after start-up, wait (briefly) until every reader
        the graph already shows (the speaker's gatekeeper) has matched."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if publisher.get_subscription_count() >= self.count_subscribers(topic):
                return
            time.sleep(0.01)

    def on_emotion(self, msg):
        self.emotion = msg.to_emotional_state

    def on_text(self, msg):
        if any(word in msg.data.lower() for word in GREETINGS):
            self.event_pub.publish(String(data="greeter_greet"))

    def execute(self, goal_handle):
        line = LINES.get(self.emotion, DEFAULT_LINE)
        self.wait_for_readers(self.speech_pub, "/cyborg_text_to_speech/text_to_speech")
        self.speech_pub.publish(String(data=line))
        self.feedback_pub.publish(
            EmotionalFeedback(delta_pleasure=0.05, delta_arousal=0.02, delta_dominance=0.0)
        )
        goal_handle.publish_feedback(StateMachine.Feedback(status="greeting", message=line))
        deadline = time.monotonic() + self.duration
        while time.monotonic() < deadline:
            if goal_handle.is_cancel_requested:
                goal_handle.canceled()
                print("CANCELED", flush=True)
                return StateMachine.Result(status="preempted", message=line)
            time.sleep(0.01)
        goal_handle.succeed()
        return StateMachine.Result(status="succeeded", message=line)


def main():
    rclpy.init()
    node = GreeterModule()
    executor = MultiThreadedExecutor()
    executor.add_node(node)
    print("READY", flush=True)
    try:
        executor.spin()
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
