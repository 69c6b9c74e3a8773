# The package on ROS 2, built by colcon (ament_cmake) in a workspace holding this repository: the interface
# package tutorial_controller_interfaces (its own project and package.xml, in interfaces/: colcon does not
# look inside a package's folder, so this package builds it), the Python package tutorial_controller, and
# the nodes' executables in lib/tutorial_controller, where `ros2 run tutorial_controller NAME` finds them.
find_package(ament_cmake REQUIRED)
find_package(ament_cmake_python REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

add_subdirectory(${PROJECT_SOURCE_DIR}/interfaces/tutorial_controller_interfaces)

ament_python_install_package(${PROJECT_NAME} PACKAGE_DIR ${PROJECT_SOURCE_DIR}/src/${PROJECT_NAME})

# executable -> the module whose main() it runs (each a two-line script under the build's interpreter)
set(ROS2_EXECUTABLES
  "servo_sim=tutorial_controller.ros2.servo.sim_node"
  "servo_server=tutorial_controller.ros2.servo.server"
  "servo_client=tutorial_controller.ros2.servo.client"
  "air2_sim=tutorial_controller.ros2.air2.sim_node"
  "air2_odometry=tutorial_controller.ros2.air2.odometry_node"
  "air2_server=tutorial_controller.ros2.air2.server"
  "air2_client=tutorial_controller.ros2.air2.client"
  "tutorial_launch=tutorial_controller.ros2.launch"
  "tutorial_ros2=tutorial_controller.ros2.shell.main")
foreach(entry ${ROS2_EXECUTABLES})
  string(REPLACE "=" ";" pair "${entry}")
  list(GET pair 0 EXECUTABLE)
  list(GET pair 1 MODULE)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/ros2_executable.in ${CMAKE_CURRENT_BINARY_DIR}/ros2_bin/${EXECUTABLE} @ONLY)
  install(PROGRAMS ${CMAKE_CURRENT_BINARY_DIR}/ros2_bin/${EXECUTABLE} DESTINATION lib/${PROJECT_NAME})
endforeach()

foreach(dir action config launch urdf)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION share/${PROJECT_NAME}/${dir})
endforeach()

# the interfaces' libraries on LD_LIBRARY_PATH when the workspace is sourced: colcon sources this package's
# hooks only, not those the interface project installs for itself
ament_environment_hooks("${ament_cmake_package_templates_ENVIRONMENT_HOOK_LIBRARY_PATH}")

ament_package()
