<?xml version="1.0"?>
<package format="3">
  <name>tutorial_controller</name>
  <version>0.1.0</version>
  <description>
    Python port, for ROS 1, of the chapter "Control of Mobile Robots Using ActionLib": the PID and fuzzy
    servo controllers as preemptible ActionLib servers, a PyBullet servo simulator standing in for V-REP,
    and the AIR-2 climbing-robot case study with scheduled fuzzy controllers.
  </description>
  <maintainer email="tutorial_controller@example.com">tutorial_controller developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <build_depend>dynamic_reconfigure</build_depend>
  <build_depend>roslaunch</build_depend>
  <depend>actionlib_msgs</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>

  <exec_depend>message_runtime</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>dynamic_reconfigure</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rostopic</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- PyBullet, scikit-fuzzy and matplotlib come from PyPI: see requirements.txt and tools/setup.sh -->

  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>fuzzylite</test_depend>
</package>
