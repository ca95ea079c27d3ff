"""The recorder samples poses (0.25 m or 15 degrees, at most one a second) without losing
the last one: a resting base publishes its final pose once, then only every 10 s."""

from __future__ import annotations

from cyborg.launch.recorder import Recorder
from cyborg.middleware.embedded.system import EmbeddedSystem
from cyborg.msgs.geometry_msgs import Pose, PoseWithCovariance, PoseWithCovarianceStamped
from cyborg.msgs.std_msgs import Header
from cyborg.names import BASE_POSE


def pose(x: float) -> PoseWithCovarianceStamped:
    return PoseWithCovarianceStamped(
        Header(0, 0.0, "map"), PoseWithCovariance(Pose.from_xy_yaw(x, 0.0, 0.0), (0.0,) * 36)
    )


def test_a_pose_within_a_second_of_the_last_record_is_recorded_when_the_second_is_up() -> None:
    with EmbeddedSystem(seed=0) as system:
        recorder = Recorder(system.node("cyborg_recorder"))
        base = system.node("rosarnl_node").publisher(BASE_POSE, PoseWithCovarianceStamped)
        base.publish(pose(0.0))
        system.run_for(0.4)
        base.publish(pose(0.5))  # moved enough, but 0.4 s after the first record
        system.run_for(0.4)
        base.publish(pose(1.0))  # the last pose: the robot stands still from here
        system.run_for(5.0)
        records = recorder.poses
        assert [r.x for r in records] == [0.0, 1.0]
        assert records[1].stamp - records[0].stamp == 1.0


def test_a_pose_that_did_not_move_enough_is_not_recorded_later_either() -> None:
    with EmbeddedSystem(seed=0) as system:
        recorder = Recorder(system.node("cyborg_recorder"))
        base = system.node("rosarnl_node").publisher(BASE_POSE, PoseWithCovarianceStamped)
        base.publish(pose(0.0))
        system.run_for(0.4)
        base.publish(pose(0.1))
        system.run_for(5.0)
        assert [r.x for r in recorder.poses] == [0.0]
