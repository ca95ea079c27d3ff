"""A stand-in for Nav2 as a navigation client meets it, written as a plain rclpy node (no
cyborg): `nav2_standin.py`.

It speaks Nav2's interface exactly (nav2_msgs of Jazzy, Nav2's own names and QoS):
- the `/navigate_to_pose` action (nav2_msgs/action/NavigateToPose), as bt_navigator serves
  it: while a goal runs it publishes Nav2's feedback (current_pose, navigation_time,
  estimated_time_remaining 125 s, number_of_recoveries, distance_remaining 42 m) every
  0.2 s, until the test tells it on `/nav2_standin/finish` to `succeed` or `abort` (an
  abort carries error code 105 and "Failed to create a plan", as a planner failure does);
  a cancel is accepted (the goal ends CANCELED);
- the map on `/map` (nav_msgs/OccupancyGrid), reliable and transient local as map_server
  publishes it: 0.25 m cells over x -30..45 m, y -10..25 m, free except a block of
  occupied cells around (36, 11) m (the default places' elevator);
- the robot's pose on `/amcl_pose` (PoseWithCovarianceStamped, transient local as AMCL).

Each goal it gets is printed and published on `/nav2_standin/goal` ("x y frame") so the
test can see what it was asked.
"""

from __future__ import annotations

import threading
import time

import rclpy
from builtin_interfaces.msg import Duration
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav2_msgs.action import NavigateToPose
from nav_msgs.msg import OccupancyGrid
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

RESOLUTION = 0.25
ORIGIN = (-30.0, -10.0)
SIZE = (75.0, 35.0)
BLOCK = ((33.0, 8.0), (39.0, 14.0))
DISTANCE_LEFT = 42.0
SECONDS_LEFT = 125
ERROR_CODE = 105
ERROR_MSG = "Failed to create a plan"

LATCHED = QoSProfile(
    depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL
)


def occupancy_grid(node: Node) -> OccupancyGrid:
    """The stand-in's map, as map_server would publish it."""
    grid = OccupancyGrid()
    grid.header.frame_id = "map"
    grid.header.stamp = node.get_clock().now().to_msg()
    grid.info.resolution = RESOLUTION
    grid.info.width = cols = int(SIZE[0] / RESOLUTION)
    grid.info.height = rows = int(SIZE[1] / RESOLUTION)
    grid.info.origin.position.x, grid.info.origin.position.y = ORIGIN
    grid.info.origin.orientation.w = 1.0
    cells = [0] * (rows * cols)
    (x0, y0), (x1, y1) = BLOCK
    for row in range(rows):
        y = ORIGIN[1] + (row + 0.5) * RESOLUTION
        for col in range(cols):
            x = ORIGIN[0] + (col + 0.5) * RESOLUTION
            if x0 <= x <= x1 and y0 <= y <= y1:
                cells[row * cols + col] = 100
    grid.data = cells
    return grid


class Nav2StandIn(Node):
    """bt_navigator's action, map_server's map and AMCL's pose, under Nav2's names."""

    def __init__(self) -> None:
        super().__init__("bt_navigator")
        self.finish: str | None = None
        self.lock = threading.Lock()
        group = ReentrantCallbackGroup()
        self.map_pub = self.create_publisher(OccupancyGrid, "/map", LATCHED)
        self.map_pub.publish(occupancy_grid(self))
        self.pose_pub = self.create_publisher(PoseWithCovarianceStamped, "/amcl_pose", LATCHED)
        self.goal_pub = self.create_publisher(String, "/nav2_standin/goal", 10)
        self.create_subscription(String, "/nav2_standin/finish", self.on_finish, 10)
        self.create_timer(0.5, self.publish_pose)
        self.server = ActionServer(
            self,
            NavigateToPose,
            "/navigate_to_pose",
            execute_callback=self.execute,
            goal_callback=lambda _goal: GoalResponse.ACCEPT,
            cancel_callback=lambda _goal: CancelResponse.ACCEPT,
            callback_group=group,
        )

    def publish_pose(self) -> None:
        pose = PoseWithCovarianceStamped()
        pose.header.frame_id = "map"
        pose.header.stamp = self.get_clock().now().to_msg()
        pose.pose.pose.orientation.w = 1.0
        self.pose_pub.publish(pose)

    def on_finish(self, msg: String) -> None:
        with self.lock:
            self.finish = msg.data

    def execute(self, goal_handle):  # type: ignore[no-untyped-def]
        target = goal_handle.request.pose
        told = f"{target.pose.position.x:g} {target.pose.position.y:g} {target.header.frame_id}"
        print("GOAL", told, flush=True)
        began = time.monotonic()
        with self.lock:
            self.finish = None
        while rclpy.ok():
            if goal_handle.is_cancel_requested:
                goal_handle.canceled()
                print("CANCELED", flush=True)
                return NavigateToPose.Result()
            with self.lock:
                finish = self.finish
            if finish is not None:
                break
            feedback = NavigateToPose.Feedback()
            feedback.current_pose.header.frame_id = "map"
            feedback.current_pose.pose.orientation.w = 1.0
            feedback.navigation_time = Duration(sec=int(time.monotonic() - began))
            feedback.estimated_time_remaining = Duration(sec=SECONDS_LEFT)
            feedback.number_of_recoveries = 0
            feedback.distance_remaining = DISTANCE_LEFT
            goal_handle.publish_feedback(feedback)
            self.goal_pub.publish(String(data=told))
            time.sleep(0.2)
        result = NavigateToPose.Result()
        if finish == "abort":
            result.error_code = ERROR_CODE
            result.error_msg = ERROR_MSG
            goal_handle.abort()
            print("ABORTED", flush=True)
        else:
            goal_handle.succeed()
            print("SUCCEEDED", flush=True)
        return result


def main() -> None:
    rclpy.init()
    node = Nav2StandIn()
    executor = MultiThreadedExecutor(num_threads=4)
    executor.add_node(node)
    print("READY", flush=True)
    try:
        executor.spin()
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass


if __name__ == "__main__":
    main()
