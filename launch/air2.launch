<launch>
  <!-- AIR-2's scheduled fuzzy controllers (docs/air2_control.md): the simulator with its encoder
       odometry (launch/air2_sim.launch), the action server air2_control and the cmd_vel client, all in
       the robot's namespace. Then drive it, e.g. sideways at 5 cm/s:
         rostopic pub -1 /air2/cmd_vel geometry_msgs/Twist '{linear: {x: 0.0, y: 0.05}}'
       and watch /air2/air2_control/feedback (mode, phase, xi_R, per-wheel set-points). -->
  <arg name="ns" default="air2" doc="the robot's namespace"/>
  <arg name="use_sim_time" default="true" doc="run on the simulator's /clock"/>
  <arg name="gui" default="false" doc="open the PyBullet GUI"/>
  <arg name="real_time_factor" default="1.0" doc="simulated s per wall s; 0: as fast as possible (the simulator alone: with the controllers in the loop use a paced factor, e.g. 5, or goals starve and abort)"/>
  <arg name="imu_gyro_noise" default="0.02" doc="std dev of the gyro noise, rad/s"/>
  <arg name="seed" default="0" doc="seed of the IMU noise"/>
  <arg name="client" default="true" doc="start the cmd_vel client"/>
  <arg name="goal_tolerance" default="0.0" doc="fraction of the set-point; > 0: goals succeed once settled"/>
  <arg name="sensor_timeout" default="0.5" doc="s of sensor silence that aborts a goal (sim time)"/>
  <arg name="realtime_priority" default="0" doc="1-99: the server's threads on SCHED_RR at that priority (needs CAP_SYS_NICE or an rtprio limit); 0: normal scheduling"/>
  <arg name="transport_tuning" default="true" doc="rospy/actionlib transport tuning of the nodes (private internals, ros1/tuning/); false: public API only"/>
  <arg name="imu_topic" default="imu" doc="the IMU topic the server listens to (tests put a relay between)"/>
  <arg name="output" default="screen" doc="roslaunch output of the nodes: screen or log"/>
  <arg name="sim_realtime_priority" default="0" doc="1-99: the simulator's threads on SCHED_RR at that priority; 0: normal scheduling"/>
  <arg name="sim_respawn" default="false" doc="respawn the simulator when it dies (a restart: ROS time jumps back)"/>
  <arg name="server_respawn" default="false" doc="respawn air2_server when it dies"/>
  <arg name="command_timeout" default="1.0" doc="s of sim time: the simulator stops and holds a wheel whose command is older; 0: never"/>
  <arg name="rviz" default="false" doc="show the robot on the tank in RViz (Debian package rviz: make viz-setup)"/>
  <arg name="dashboard" default="false" doc="serve the browser dashboard (node dashboard) on http://localhost:port/"/>
  <arg name="port" default="8080" doc="dashboard: TCP port (0: any free one; the node sets ~url)"/>
  <arg name="bind" default="127.0.0.1" doc="dashboard: address to listen on (wider than loopback: the page needs a token)"/>
  <arg name="token" default="" doc="dashboard: the token its page needs (at least 8 characters); empty: none on loopback, a random one printed to the log when bound wider"/>
  <arg name="foxglove" default="false" doc="start the Foxglove WebSocket server (node foxglove_bridge) for Foxglove on ws://localhost:foxglove_port"/>
  <arg name="foxglove_port" default="8765" doc="foxglove: TCP port (0: any free one; the node logs it)"/>
  <arg name="foxglove_bind" default="127.0.0.1" doc="foxglove: address to listen on (wider than loopback needs allow_remote: the protocol has no authentication)"/>
  <arg name="allow_remote" default="false" doc="foxglove: listen on a foxglove_bind wider than loopback anyway"/>

  <include file="$(find tutorial_controller)/launch/air2_sim.launch">
    <arg name="transport_tuning" value="$(arg transport_tuning)"/>
    <arg name="ns" value="$(arg ns)"/>
    <arg name="use_sim_time" value="$(arg use_sim_time)"/>
    <arg name="gui" value="$(arg gui)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="imu_gyro_noise" value="$(arg imu_gyro_noise)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="respawn" value="$(arg sim_respawn)"/>
    <arg name="realtime_priority" value="$(arg sim_realtime_priority)"/>
    <arg name="command_timeout" value="$(arg command_timeout)"/>
    <arg name="rviz" value="$(arg rviz)"/>
  </include>

  <group ns="$(arg ns)">
    <node pkg="tutorial_controller" type="air2_server" name="air2_server" output="$(arg output)"
          respawn="$(arg server_respawn)" respawn_delay="1">
      <param name="transport_tuning" value="$(arg transport_tuning)"/>
      <rosparam command="load" file="$(find tutorial_controller)/config/air2.yaml"/>
      <rosparam command="load" file="$(find tutorial_controller)/config/air2_control.yaml"/>
      <param name="goal_tolerance" value="$(arg goal_tolerance)"/>
      <param name="sensor_timeout" value="$(arg sensor_timeout)"/>
      <param name="realtime_priority" value="$(arg realtime_priority)"/>
      <remap from="imu" to="$(arg imu_topic)"/>
    </node>
    <node if="$(arg client)" pkg="tutorial_controller" type="air2_client" name="air2_client"
          output="$(arg output)"/>
    <node if="$(arg dashboard)" pkg="tutorial_controller" type="dashboard" name="dashboard" output="$(arg output)">
      <param name="transport_tuning" value="$(arg transport_tuning)"/>
      <param name="controller" value="air2"/>
      <param name="port" value="$(arg port)"/>
      <param name="bind" value="$(arg bind)"/>
      <param name="token" type="str" value="$(arg token)"/>
    </node>
    <node if="$(arg foxglove)" pkg="tutorial_controller" type="foxglove_bridge" name="foxglove_bridge" output="$(arg output)">
      <param name="controller" value="air2"/>
      <param name="port" value="$(arg foxglove_port)"/>
      <param name="bind" value="$(arg foxglove_bind)"/>
      <param name="allow_remote" value="$(arg allow_remote)"/>
    </node>
  </group>
</launch>
