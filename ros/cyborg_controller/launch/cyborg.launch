<?xml version="1.0"?>
<!-- The cyborg system, every module its own node (what `cyborg ros up` starts).
     Needs the overlay on ROS_PACKAGE_PATH: eval "$(cyborg ros env)"; then
       roslaunch cyborg_controller cyborg.launch [sim_time:=true] [behaviour:=/path/file.yaml] [profile:=thesis]
     Leave a module out by commenting its line; a robot module written with plain
     rospy is added as one more <node> (see docs/ros.md). -->
<launch>
  <arg name="sim_time" default="false"/>
  <arg name="speed" default="1.0" doc="simulated seconds per second (sim_time only)"/>
  <arg name="behaviour" default="" doc="behaviour file (empty: the built-in default)"/>
  <arg name="seed" default="0"/>
  <arg name="profile" default="default" doc="default, or thesis (the original controller's names)"/>
  <arg name="node_args" value="--seed $(arg seed) --profile $(arg profile)" unless="$(eval behaviour != '')"/>
  <arg name="node_args" value="--seed $(arg seed) --profile $(arg profile) --behaviour $(arg behaviour)" if="$(eval behaviour != '')"/>
  <param name="use_sim_time" value="$(arg sim_time)"/>
  <node if="$(arg sim_time)" pkg="cyborg_controller" type="cyborg_clock" name="cyborg_clock"
        args="--speed $(arg speed)"/>
  <node pkg="cyborg_controller" type="cyborg_node" name="cyborg_emotion" args="emotion $(arg node_args)"/>
  <node pkg="cyborg_controller" type="cyborg_node" name="cyborg_text_to_speech" args="text_to_speech $(arg node_args)"/>
  <node pkg="cyborg_controller" type="cyborg_node" name="cyborg_gatekeeper_speaker" args="gatekeeper_speaker $(arg node_args)"/>
  <node pkg="cyborg_controller" type="cyborg_node" name="rosarnl_node" args="base $(arg node_args)"/>
  <node pkg="cyborg_controller" type="cyborg_node" name="cyborg_navigation" args="navigation $(arg node_args)"/>
  <node pkg="cyborg_controller" type="cyborg_node" name="cyborg_idle" args="idle $(arg node_args)"/>
  <node pkg="cyborg_controller" type="cyborg_node" name="cyborg_music" args="music $(arg node_args)"/>
  <node pkg="cyborg_controller" type="cyborg_node" name="cyborg_conversation" args="conversation $(arg node_args)"/>
  <node pkg="cyborg_controller" type="cyborg_node" name="cyborg_joke" args="joke $(arg node_args)"/>
  <node pkg="cyborg_controller" type="cyborg_node" name="cyborg_weather" args="weather $(arg node_args)"/>
  <node pkg="cyborg_controller" type="cyborg_node" name="cyborg_selfie" args="selfie $(arg node_args)"/>
  <node pkg="cyborg_controller" type="cyborg_node" name="cyborg_simon_says" args="simon_says $(arg node_args)"/>
  <node pkg="cyborg_controller" type="cyborg_node" name="cyborg_follower" args="follower $(arg node_args)"/>
  <node pkg="cyborg_controller" type="cyborg_node" name="cyborg_motivator" args="motivator $(arg node_args)"/>
  <node pkg="cyborg_controller" type="cyborg_node" name="cyborg_controller" args="controller $(arg node_args)"/>
</launch>
