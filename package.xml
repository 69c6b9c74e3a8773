<?xml version="1.0"?>
<package format="3">
  <name>tutorial_controller</name>
  <version>0.1.0</version>
  <description>
    Python port, for ROS 1 and ROS 2, of the chapter "Control of Mobile Robots Using ActionLib": the PID and
    fuzzy servo controllers as preemptible action servers, a PyBullet servo simulator standing in for V-REP,
    and the AIR-2 climbing-robot case study with scheduled fuzzy controllers. One manifest for both: catkin
    builds it on ROS 1, ament_cmake on ROS 2 (ROS_VERSION=2; CMakeLists.txt, cmake/ros2.cmake).
  </description>
  <maintainer email="tutorial_controller@example.com">tutorial_controller developers</maintainer>
  <license>BSD</license>

  <!-- ROS 1 (catkin; ROS_VERSION unset or 1) -->
  <buildtool_depend condition="$ROS_VERSION != 2">catkin</buildtool_depend>
  <build_depend condition="$ROS_VERSION != 2">message_generation</build_depend>
  <build_depend condition="$ROS_VERSION != 2">dynamic_reconfigure</build_depend>
  <build_depend condition="$ROS_VERSION != 2">roslaunch</build_depend>
  <depend condition="$ROS_VERSION != 2">actionlib_msgs</depend>
  <exec_depend condition="$ROS_VERSION != 2">message_runtime</exec_depend>
  <exec_depend condition="$ROS_VERSION != 2">rospy</exec_depend>
  <exec_depend condition="$ROS_VERSION != 2">actionlib</exec_depend>
  <exec_depend condition="$ROS_VERSION != 2">dynamic_reconfigure</exec_depend>
  <exec_depend condition="$ROS_VERSION != 2">robot_state_publisher</exec_depend>
  <exec_depend condition="$ROS_VERSION != 2">rostopic</exec_depend>
  <exec_depend condition="$ROS_VERSION != 2">rosbag</exec_depend>
  <exec_depend condition="$ROS_VERSION != 2">tf2_msgs</exec_depend>
  <!-- ROS 2 (ament_cmake; ROS_VERSION=2): the interfaces are built by this package too (cmake/ros2.cmake) -->
  <buildtool_depend condition="$ROS_VERSION == 2">ament_cmake</buildtool_depend>
  <buildtool_depend condition="$ROS_VERSION == 2">ament_cmake_python</buildtool_depend>
  <buildtool_depend condition="$ROS_VERSION == 2">rosidl_default_generators</buildtool_depend>
  <depend condition="$ROS_VERSION == 2">action_msgs</depend>
  <exec_depend condition="$ROS_VERSION == 2">rclpy</exec_depend>
  <exec_depend condition="$ROS_VERSION == 2">rosidl_default_runtime</exec_depend>
  <!-- both -->
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- PyBullet, scikit-fuzzy and matplotlib come from PyPI: see requirements.txt and tools/setup.sh -->

  <test_depend condition="$ROS_VERSION != 2">rostest</test_depend>
  <test_depend condition="$ROS_VERSION != 2">rosunit</test_depend>
  <test_depend>fuzzylite</test_depend>

  <export>
    <build_type condition="$ROS_VERSION == 2">ament_cmake</build_type>
  </export>
</package>
