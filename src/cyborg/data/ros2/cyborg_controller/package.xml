<?xml version="1.0"?>
<package format="3">
  <name>cyborg_controller</name>
  <version>0.1.0</version>
  <description>
    The cyborg behaviour controller's ROS 2 interfaces: the same fields as the robot's
    ROS 1 cyborg_controller types (StateMachine action, SystemState, EmotionalState,
    EmotionalFeedback, Transition, EmotionalStateService), named the ROS 2 way
    (cyborg_controller/action/StateMachine). `cyborg ros2 setup` builds them into its own
    env; in a robot's colcon workspace `colcon build` builds them with CMakeLists.txt,
    with launch/cyborg.launch.py for `ros2 launch`.
  </description>
  <maintainer email="cyborg@example.org">cyborg</maintainer>
  <license>MIT</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <depend>action_msgs</depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
