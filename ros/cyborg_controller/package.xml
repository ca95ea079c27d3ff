<?xml version="1.0"?>
<package format="2">
  <name>cyborg_controller</name>
  <version>0.1.0</version>
  <description>
    The NTNU Cyborg behaviour controller: its message, service and action types
    (wire-compatible with the robot's cyborg_controller package) and a launch file
    starting every module as its own node. The Python code lives in the cyborg
    project; this folder is what ROS tools (rosmsg, rossrv, roslaunch) find through
    ROS_PACKAGE_PATH.
  </description>
  <maintainer email="cyborg@example.org">cyborg</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>actionlib_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>actionlib</exec_depend>
</package>
