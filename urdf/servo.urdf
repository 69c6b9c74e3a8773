<?xml version="1.0"?>
<!--
  A hobby servo (standard size, e.g. MG996R class) standing in for the chapter's V-REP servo scene.

  servo_body: the case, fixed to the world (load with useFixedBase). servo_joint: the output shaft, vertical
  (about z) so gravity puts no torque on it. horn: the output horn; its inertia about the shaft also carries
  the gear train's reflected rotor inertia (J_rotor * N^2, about 1e-7 kg m^2 * 70^2), which a real servo's
  output feels and which a bare 5 g horn (about 1e-6 kg m^2) would lack: with it, the horn reaches the speed
  limit from rest in about 6 rad/s * 5e-4 kg m^2 / 0.2 N m = 15 ms, a plausible mechanical time constant.

  Limits: effort 0.2 N m (continuous-duty torque of a small servo; its stall torque is higher), velocity
  6 rad/s (0.17 s / 60 deg), travel +-3.5 rad: a little more than +-pi so that the demo's setpoints within
  +-pi and a PID's overshoot past them stay off the end stops.
-->
<robot name="servo">
  <material name="case">
    <color rgba="0.1 0.1 0.12 1"/>
  </material>
  <material name="horn">
    <color rgba="0.95 0.95 0.95 1"/>
  </material>

  <link name="servo_body">
    <visual>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry>
        <box size="0.040 0.020 0.040"/>
      </geometry>
      <material name="case"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry>
        <box size="0.040 0.020 0.040"/>
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.055"/>
      <inertia ixx="1.3e-5" ixy="0" ixz="0" iyy="1.5e-5" iyz="0" izz="9.2e-6"/>
    </inertial>
  </link>

  <link name="horn">
    <visual>
      <origin xyz="0.010 0 0.002" rpy="0 0 0"/>
      <geometry>
        <box size="0.040 0.006 0.004"/>
      </geometry>
      <material name="horn"/>
    </visual>
    <collision>
      <origin xyz="0.010 0 0.002" rpy="0 0 0"/>
      <geometry>
        <box size="0.040 0.006 0.004"/>
      </geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.002" rpy="0 0 0"/>
      <mass value="0.005"/>
      <!-- horn plus reflected gear-train inertia (see the header), as a flat disc: ixx = iyy = izz / 2 -->
      <inertia ixx="2.5e-4" ixy="0" ixz="0" iyy="2.5e-4" iyz="0" izz="5.0e-4"/>
    </inertial>
  </link>

  <joint name="servo_joint" type="revolute">
    <parent link="servo_body"/>
    <child link="horn"/>
    <origin xyz="0.010 0 0.042" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.5" upper="3.5" effort="0.2" velocity="6.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
</robot>
