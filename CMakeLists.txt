cmake_minimum_required(VERSION 3.10)
project(tutorial_controller)

find_package(catkin REQUIRED COMPONENTS
  actionlib_msgs
  dynamic_reconfigure
  geometry_msgs
  message_generation
  nav_msgs
  roslaunch
  sensor_msgs
  std_msgs
)

catkin_python_setup()

add_action_files(
  DIRECTORY action
  FILES Tutorial.action FuzzyControl.action MotionControl.action
)

generate_messages(
  DEPENDENCIES actionlib_msgs std_msgs
)

generate_dynamic_reconfigure_options(
  cfg/Pid.cfg
)

catkin_package(
  CATKIN_DEPENDS actionlib_msgs dynamic_reconfigure geometry_msgs message_runtime nav_msgs sensor_msgs std_msgs
)

roslaunch_add_file_check(launch)

# Every file in scripts/ is a node or a command. The nodes need the PyPI packages of the project's venv,
# so their relays and installed shebangs name NODE_PYTHON_EXECUTABLE (tools/build.sh passes the venv's);
# catkin itself keeps running under Debian's interpreter.
set(NODE_PYTHON_EXECUTABLE "${PYTHON_EXECUTABLE}" CACHE FILEPATH "Interpreter that runs the package's nodes")
set(CATKIN_PYTHON_EXECUTABLE "${PYTHON_EXECUTABLE}")
set(PYTHON_EXECUTABLE "${NODE_PYTHON_EXECUTABLE}")
file(GLOB NODE_SCRIPTS RELATIVE ${PROJECT_SOURCE_DIR} scripts/*)
catkin_install_python(PROGRAMS ${NODE_SCRIPTS}
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
set(PYTHON_EXECUTABLE "${CATKIN_PYTHON_EXECUTABLE}")

install(DIRECTORY action cfg config launch urdf
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # One scenario per .test file; all are registered so `catkin_make run_tests` runs them too.
  file(GLOB ROSTESTS RELATIVE ${PROJECT_SOURCE_DIR} test/rostest/*.test)
  foreach(T ${ROSTESTS})
    add_rostest(${T})
  endforeach()
endif()
