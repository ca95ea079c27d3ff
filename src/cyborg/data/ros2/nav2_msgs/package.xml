<?xml version="1.0"?>
<package format="3">
  <!-- Only Nav2's NavigateToPose action, the interface a real Nav2 stack serves (and that
       the simulated base speaks on ROS 2). action/NavigateToPose.action is Nav2's Jazzy
       file unchanged: ros-navigation/navigation2, branch jazzy at
       f4108e5b1c2bce804a1aa0c7be6673a8eb4a1501 (file last changed in
       acea1ef231385002edfdb68480aba466d0073fef; identical in tag 1.3.13), Apache-2.0.
       It is built for Kilted too: Kilted's file (branch kilted at 71a1d84f) only adds the
       result constants UNKNOWN=9000, FAILED_TO_LOAD_BEHAVIOR_TREE=9001, TF_ERROR=9002 and
       TIMEOUT=9003, which are not on the wire: both give the same type hashes
       (tests/ros2/test_interfaces.py), so either distribution's Nav2 takes the goal. -->
  <name>nav2_msgs</name>
  <version>1.3.13</version>
  <description>Nav2's NavigateToPose action definition (only that interface).</description>
  <maintainer email="cyborg@example.org">cyborg</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <depend>geometry_msgs</depend>
  <depend>builtin_interfaces</depend>
  <depend>action_msgs</depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>
</package>
