<?xml version="1.0"?>
<package format="3">
  <name>tutorial_controller_interfaces</name>
  <version>0.1.0</version>
  <description>
    The ROS 2 interfaces of tutorial_controller: its Tutorial, FuzzyControl and MotionControl actions,
    generated from the same action/*.action files as the ROS 1 package (the repository's action/ folder).
  </description>
  <maintainer email="tutorial_controller@example.com">tutorial_controller developers</maintainer>
  <license>BSD</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <depend>action_msgs</depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
