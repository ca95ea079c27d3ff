# catkin build of the cyborg_controller types, for the robot's own workspace:
#   cd ~/catkin_ws/src && ln -s /path/to/cyborg/ros/cyborg_controller . && cd .. && catkin_make
# Its types are wire-compatible with the robot's cyborg_controller package (same md5sums).
# The StateMachineAction*.msg files in msg/ are what add_action_files generates from
# action/StateMachine.action; they are committed only so that ROS tools find them without
# a build (`cyborg ros env`), and are therefore not listed in add_message_files.
cmake_minimum_required(VERSION 3.7)
project(cyborg_controller)

find_package(catkin REQUIRED COMPONENTS
  message_generation
  std_msgs
  actionlib_msgs
)

add_message_files(
  DIRECTORY msg
  FILES
  EmotionalFeedback.msg
  EmotionalState.msg
  SystemState.msg
  Transition.msg
)

add_service_files(
  DIRECTORY srv
  FILES
  EmotionalStateService.srv
)

add_action_files(
  DIRECTORY action
  FILES
  StateMachine.action
)

generate_messages(
  DEPENDENCIES
  std_msgs
  actionlib_msgs
)

catkin_package(
  CATKIN_DEPENDS
  message_runtime
  std_msgs
  actionlib_msgs
  rospy
  actionlib
)

install(DIRECTORY launch
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)
