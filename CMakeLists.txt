cmake_minimum_required(VERSION 3.10)
project(tutorial_controller)

# The same package on ROS 2 (package.xml's build type there is ament_cmake): cmake/ros2.cmake.
if("$ENV{ROS_VERSION}" STREQUAL "2")
  include(cmake/ros2.cmake)
  return()
endif()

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
# so their devel relays and installed shebangs name NODE_PYTHON_EXECUTABLE (tools/build.sh passes the venv's);
# catkin itself keeps running under Debian's interpreter.
set(NODE_PYTHON_EXECUTABLE "${PYTHON_EXECUTABLE}" CACHE FILEPATH "Interpreter that runs the package's nodes")
set(CATKIN_PYTHON_EXECUTABLE "${PYTHON_EXECUTABLE}")
set(PYTHON_EXECUTABLE "${NODE_PYTHON_EXECUTABLE}")
file(GLOB NODE_SCRIPTS RELATIVE ${PROJECT_SOURCE_DIR} scripts/*)
catkin_install_python(PROGRAMS ${NODE_SCRIPTS}
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
set(PYTHON_EXECUTABLE "${CATKIN_PYTHON_EXECUTABLE}")
# catkin_install_python leaves "#!/usr/bin/env python3" in the installed copies (it rewrites only a bare
# "env python", and then to a name, not a path): they would run whatever python3 comes first on PATH.
file(GLOB NODE_SCRIPT_NAMES RELATIVE ${PROJECT_SOURCE_DIR}/scripts ${PROJECT_SOURCE_DIR}/scripts/*)
configure_file(cmake/rewrite_shebangs.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/rewrite_shebangs.cmake @ONLY)
install(SCRIPT ${CMAKE_CURRENT_BINARY_DIR}/rewrite_shebangs.cmake)

# from their real paths: in the quick start's workspace the folders are links, which install() refuses
foreach(dir action cfg config launch urdf web)
  get_filename_component(real_dir ${PROJECT_SOURCE_DIR}/${dir} REALPATH)
  install(DIRECTORY ${real_dir}/ DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/${dir})
endforeach()

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # One scenario per .test file; all are registered so `catkin_make run_tests` runs them too.
  file(GLOB ROSTESTS RELATIVE ${PROJECT_SOURCE_DIR} test/rostest/*.test)
  foreach(T ${ROSTESTS})
    add_rostest(${T})
  endforeach()
  # The unit tests (pytest, no master) too, under the nodes' interpreter (PyBullet, scikit-fuzzy):
  # target run_tests_tutorial_controller_pytest_unit, results in test_results/tutorial_controller/.
  catkin_run_tests_target(pytest unit pytest-unit.xml
    COMMAND "${NODE_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/unit --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-unit.xml"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()
