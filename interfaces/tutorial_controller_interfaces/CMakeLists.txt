cmake_minimum_required(VERSION 3.16)
project(tutorial_controller_interfaces)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)

# One source of truth: the ROS 1 package's own action files, two folders up (the repository root),
# passed as "<base>:<path below it>" so that rosidl sees them in a folder named action/.
get_filename_component(ACTION_BASE "${CMAKE_CURRENT_SOURCE_DIR}/../.." REALPATH)
rosidl_generate_interfaces(${PROJECT_NAME}
  "${ACTION_BASE}:action/Tutorial.action"
  "${ACTION_BASE}:action/FuzzyControl.action"
  "${ACTION_BASE}:action/MotionControl.action"
)

ament_package()
