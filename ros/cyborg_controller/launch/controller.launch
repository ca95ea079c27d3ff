<?xml version="1.0"?>
<!-- The launch file the robot's workspace knows: `roslaunch cyborg_controller controller.launch`
     (the thesis's name for it) starts the same system as cyborg.launch, with the same
     arguments. Needs the overlay on ROS_PACKAGE_PATH: eval "$(cyborg ros env)". -->
<launch>
  <arg name="sim_time" default="false"/>
  <arg name="speed" default="1.0"/>
  <arg name="behaviour" default=""/>
  <arg name="seed" default="0"/>
  <arg name="profile" default="default"/>
  <include file="$(find cyborg_controller)/launch/cyborg.launch">
    <arg name="sim_time" value="$(arg sim_time)"/>
    <arg name="speed" value="$(arg speed)"/>
    <arg name="behaviour" value="$(arg behaviour)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="profile" value="$(arg profile)"/>
  </include>
</launch>
