<launch>
  <!-- AIR-2 on its spherical LPG tank in PyBullet (docs/air2_sim.md): the simulator, the encoder
       odometry and robot_state_publisher, all in the robot's namespace. launch/air2.launch includes it and
       adds the controllers. Physical values: config/air2.yaml. -->
  <arg name="ns" default="air2" doc="the robot's namespace"/>
  <arg name="use_sim_time" default="true" doc="publish /clock and run on simulated time (else wall time, real time)"/>
  <arg name="gui" default="false" doc="open the PyBullet GUI"/>
  <arg name="real_time_factor" default="1.0" doc="simulated s per wall s with sim time; 0: as fast as possible"/>
  <arg name="physics_rate" default="200.0" doc="physics steps per simulated second"/>
  <arg name="clock_rate" default="100.0" doc="/clock messages per simulated second (the controllers tick at 100 Hz)"/>
  <arg name="joint_state_rate" default="50.0" doc="encoder readings per simulated second"/>
  <arg name="imu_rate" default="100.0" doc="IMU readings per simulated second"/>
  <arg name="imu_gyro_noise" default="0.02" doc="std dev of the gyro noise, rad/s"/>
  <arg name="imu_accel_noise" default="0.1" doc="std dev of the accelerometer noise, m/s^2"/>
  <arg name="seed" default="0" doc="seed of the IMU noise"/>
  <arg name="adhesion" default="true" doc="magnetic adhesion on (false only shows that it matters)"/>
  <arg name="start_latitude" default="0.0" doc="start latitude on the tank, degrees (0: vertical wall)"/>
  <arg name="start_heading" default="0.0" doc="start heading, degrees from up-the-tank"/>
  <arg name="command_timeout" default="1.0" doc="wheels stop and hold when their command is older, s"/>
  <arg name="odometry" default="true" doc="start the encoder odometry node"/>
  <arg name="state_publisher" default="true" doc="start robot_state_publisher (TF of the wheels)"/>
  <arg name="tf_rate" default="10.0" doc="robot_state_publisher's TF of the wheels per simulated second"/>
  <arg name="output" default="screen" doc="roslaunch output of the nodes: screen or log"/>
  <arg name="rviz" default="false" doc="show the robot on the tank in RViz (Debian package rviz: make viz-setup)"/>
  <arg name="respawn" default="false" doc="respawn the simulator when it dies (its /clock starts again from 0)"/>
  <arg name="realtime_priority" default="0" doc="1-99: the simulator's threads on SCHED_RR at that priority (needs CAP_SYS_NICE or an rtprio limit); 0: normal scheduling"/>
  <arg name="transport_tuning" default="true" doc="rospy/actionlib transport tuning of the nodes (private internals, ros1/tuning/); false: public API only"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <group ns="$(arg ns)">
    <param name="robot_description" textfile="$(find tutorial_controller)/urdf/air2.urdf"/>

    <node pkg="tutorial_controller" type="air2_sim" name="air2_sim" output="$(arg output)"
          respawn="$(arg respawn)" respawn_delay="1">
      <param name="transport_tuning" value="$(arg transport_tuning)"/>
      <rosparam command="load" file="$(find tutorial_controller)/config/air2.yaml"/>
      <param name="gui" value="$(arg gui)"/>
      <param name="real_time_factor" value="$(arg real_time_factor)"/>
      <param name="physics_rate" value="$(arg physics_rate)"/>
      <param name="clock_rate" value="$(arg clock_rate)"/>
      <param name="joint_state_rate" value="$(arg joint_state_rate)"/>
      <param name="imu_rate" value="$(arg imu_rate)"/>
      <param name="imu_gyro_noise" value="$(arg imu_gyro_noise)"/>
      <param name="imu_accel_noise" value="$(arg imu_accel_noise)"/>
      <param name="seed" value="$(arg seed)"/>
      <param name="adhesion" value="$(arg adhesion)"/>
      <param name="start_latitude" value="$(arg start_latitude)"/>
      <param name="start_heading" value="$(arg start_heading)"/>
      <param name="command_timeout" value="$(arg command_timeout)"/>
      <param name="realtime_priority" value="$(arg realtime_priority)"/>
    </node>

    <node if="$(arg odometry)" pkg="tutorial_controller" type="air2_odometry" name="air2_odometry"
          output="$(arg output)">
      <param name="transport_tuning" value="$(arg transport_tuning)"/>
      <rosparam command="load" file="$(find tutorial_controller)/config/air2.yaml"/>
    </node>

    <!-- robot_state_publisher 1.15 asks the master for tf_prefix (two XML-RPC calls) each time it publishes,
         which at a fast real-time factor keeps the master busy: it publishes at tf_rate (docs/benchmarks.md). -->
    <node if="$(arg state_publisher)" pkg="robot_state_publisher" type="robot_state_publisher"
          name="robot_state_publisher" output="$(arg output)">
      <param name="publish_frequency" value="$(arg tf_rate)"/>
    </node>

    <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
          args="-d $(find tutorial_controller)/config/rviz/air2.rviz"/>
  </group>
</launch>
