<?xml version="1.0"?>
<package format="3">
  <!-- Only Nav2's NavigateToPose action, so that the simulated base speaks the goal
       interface a real Nav2 stack serves. action/NavigateToPose.action is Nav2's file
       unchanged: ros-navigation/navigation2, branch kilted at
       71a1d84f49dc48e226c96619188ee12054824ff3 (file last changed in
       cb394620d91a01ec3bff47986f0d436afa11cdc4; identical in tag 1.4.2), Apache-2.0. -->
  <name>nav2_msgs</name>
  <version>1.4.2</version>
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
