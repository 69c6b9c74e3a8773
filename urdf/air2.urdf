<?xml version="1.0"?>
<!-- AIR-2 stand-in: a body and four steerable magnetic wheel modules in a cross (front, rear, left, right).
     No public specification of AIR-2 exists; the values are chosen and explained in docs/air2_sim.md and
     config/air2.yaml: 10 kg in all (7 kg body with probes and batteries, 4 x 0.35 kg servo modules,
     4 x 0.4 kg magnetic wheels), steering axes at 0.18 m from the centre, wheels of radius 0.05 m.
     base_link sits at the body's centre at axle height; x forward, y left, z out of the tank surface.
     Wheel collision shapes are spheres of the wheel's radius: a point contact directly under the steering
     axis, stable on the huge tank sphere (a cylinder's edge contacts jitter); the visuals are cylinders. -->
<robot name="air2">
  <material name="body_grey"><color rgba="0.55 0.57 0.6 1"/></material>
  <material name="servo_blue"><color rgba="0.15 0.3 0.7 1"/></material>
  <material name="wheel_black"><color rgba="0.08 0.08 0.08 1"/></material>

  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="7.0"/>
      <inertia ixx="0.0357" ixy="0" ixz="0" iyy="0.0357" iyz="0" izz="0.0672"/>
    </inertial>
    <visual>
      <geometry><box size="0.24 0.24 0.06"/></geometry>
      <material name="body_grey"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><box size="0.40 0.04 0.02"/></geometry>
      <material name="body_grey"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><box size="0.04 0.40 0.02"/></geometry>
      <material name="body_grey"/>
    </visual>
    <collision>
      <geometry><box size="0.24 0.24 0.06"/></geometry>
    </collision>
  </link>

  <!-- front module: servo (steering about z) and brushless motor (wheel about the steered y axis) -->
  <joint name="front_steer_joint" type="revolute">
    <parent link="base_link"/>
    <child link="front_steer_link"/>
    <origin xyz="0.18 0.0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="1.5708" effort="5.0" velocity="3.0"/>
  </joint>
  <link name="front_steer_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.000292" ixy="0" ixz="0" iyy="0.000292" iyz="0" izz="0.00021"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.065" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.03"/></geometry>
      <material name="servo_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0.022 0.03" rpy="0 0 0"/>
      <geometry><box size="0.02 0.006 0.05"/></geometry>
      <material name="servo_blue"/>
    </visual>
    <visual>
      <origin xyz="0 -0.022 0.03" rpy="0 0 0"/>
      <geometry><box size="0.02 0.006 0.05"/></geometry>
      <material name="servo_blue"/>
    </visual>
  </link>
  <joint name="front_wheel_joint" type="continuous">
    <parent link="front_steer_link"/>
    <child link="front_wheel_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="3.0" velocity="4.0"/>
  </joint>
  <link name="front_wheel_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.00028" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.00028"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.05" length="0.03"/></geometry>
      <material name="wheel_black"/>
    </visual>
    <visual>
      <origin xyz="0.035 0 0" rpy="1.5708 0 0"/>
      <geometry><box size="0.01 0.01 0.032"/></geometry>
      <material name="body_grey"/>
    </visual>
    <collision>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>

  <!-- rear module: servo (steering about z) and brushless motor (wheel about the steered y axis) -->
  <joint name="rear_steer_joint" type="revolute">
    <parent link="base_link"/>
    <child link="rear_steer_link"/>
    <origin xyz="-0.18 0.0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="1.5708" effort="5.0" velocity="3.0"/>
  </joint>
  <link name="rear_steer_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.000292" ixy="0" ixz="0" iyy="0.000292" iyz="0" izz="0.00021"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.065" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.03"/></geometry>
      <material name="servo_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0.022 0.03" rpy="0 0 0"/>
      <geometry><box size="0.02 0.006 0.05"/></geometry>
      <material name="servo_blue"/>
    </visual>
    <visual>
      <origin xyz="0 -0.022 0.03" rpy="0 0 0"/>
      <geometry><box size="0.02 0.006 0.05"/></geometry>
      <material name="servo_blue"/>
    </visual>
  </link>
  <joint name="rear_wheel_joint" type="continuous">
    <parent link="rear_steer_link"/>
    <child link="rear_wheel_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="3.0" velocity="4.0"/>
  </joint>
  <link name="rear_wheel_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.00028" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.00028"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.05" length="0.03"/></geometry>
      <material name="wheel_black"/>
    </visual>
    <visual>
      <origin xyz="0.035 0 0" rpy="1.5708 0 0"/>
      <geometry><box size="0.01 0.01 0.032"/></geometry>
      <material name="body_grey"/>
    </visual>
    <collision>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>

  <!-- left module: servo (steering about z) and brushless motor (wheel about the steered y axis) -->
  <joint name="left_steer_joint" type="revolute">
    <parent link="base_link"/>
    <child link="left_steer_link"/>
    <origin xyz="0.0 0.18 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="1.5708" effort="5.0" velocity="3.0"/>
  </joint>
  <link name="left_steer_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.000292" ixy="0" ixz="0" iyy="0.000292" iyz="0" izz="0.00021"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.065" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.03"/></geometry>
      <material name="servo_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0.022 0.03" rpy="0 0 0"/>
      <geometry><box size="0.02 0.006 0.05"/></geometry>
      <material name="servo_blue"/>
    </visual>
    <visual>
      <origin xyz="0 -0.022 0.03" rpy="0 0 0"/>
      <geometry><box size="0.02 0.006 0.05"/></geometry>
      <material name="servo_blue"/>
    </visual>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="left_steer_link"/>
    <child link="left_wheel_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="3.0" velocity="4.0"/>
  </joint>
  <link name="left_wheel_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.00028" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.00028"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.05" length="0.03"/></geometry>
      <material name="wheel_black"/>
    </visual>
    <visual>
      <origin xyz="0.035 0 0" rpy="1.5708 0 0"/>
      <geometry><box size="0.01 0.01 0.032"/></geometry>
      <material name="body_grey"/>
    </visual>
    <collision>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>

  <!-- right module: servo (steering about z) and brushless motor (wheel about the steered y axis) -->
  <joint name="right_steer_joint" type="revolute">
    <parent link="base_link"/>
    <child link="right_steer_link"/>
    <origin xyz="0.0 -0.18 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="1.5708" effort="5.0" velocity="3.0"/>
  </joint>
  <link name="right_steer_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.000292" ixy="0" ixz="0" iyy="0.000292" iyz="0" izz="0.00021"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.065" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.03"/></geometry>
      <material name="servo_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0.022 0.03" rpy="0 0 0"/>
      <geometry><box size="0.02 0.006 0.05"/></geometry>
      <material name="servo_blue"/>
    </visual>
    <visual>
      <origin xyz="0 -0.022 0.03" rpy="0 0 0"/>
      <geometry><box size="0.02 0.006 0.05"/></geometry>
      <material name="servo_blue"/>
    </visual>
  </link>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="right_steer_link"/>
    <child link="right_wheel_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="3.0" velocity="4.0"/>
  </joint>
  <link name="right_wheel_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.00028" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.00028"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.05" length="0.03"/></geometry>
      <material name="wheel_black"/>
    </visual>
    <visual>
      <origin xyz="0.035 0 0" rpy="1.5708 0 0"/>
      <geometry><box size="0.01 0.01 0.032"/></geometry>
      <material name="body_grey"/>
    </visual>
    <collision>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>
</robot>
