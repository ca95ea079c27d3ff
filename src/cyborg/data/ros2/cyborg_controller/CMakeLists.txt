# The cyborg_controller interfaces as an ament package, for a robot's colcon workspace:
#   ln -s "$(python -c 'import cyborg.middleware.ros2.env as e; print(e.interfaces_dir())')/cyborg_controller" ~/ros2_ws/src/
#   cd ~/ros2_ws && colcon build --packages-select cyborg_controller
# These definition files are the ones `cyborg ros2 setup` builds into its own env; a test
# builds this package through CMake (configure, build, install, as colcon does) and checks
# that the list below is exactly the files on disk.
cmake_minimum_required(VERSION 3.8)
project(cyborg_controller)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(action_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/EmotionalFeedback.msg"
  "msg/EmotionalState.msg"
  "msg/SystemState.msg"
  "msg/Transition.msg"
  "srv/EmotionalStateService.srv"
  "action/StateMachine.action"
  DEPENDENCIES action_msgs
)

# `ros2 launch cyborg_controller cyborg.launch.py`: the modules `cyborg ros2 up` starts
install(DIRECTORY launch DESTINATION share/${PROJECT_NAME})

ament_export_dependencies(rosidl_default_runtime)
ament_package()
