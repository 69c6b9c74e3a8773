<launch>
  <!-- The PyBullet servo simulator (stand-in for the chapter's V-REP servo scene). See docs/servo_sim.md.
       Included by tutorial.launch (command_mode velocity) and fuzzycontrol.launch (command_mode position). -->
  <arg name="command_mode" default="velocity" doc="/motor/servo is a target speed (velocity) or a target angle (position)"/>
  <arg name="use_sim_time" default="true" doc="publish /clock and run on simulated time (else wall time, real time)"/>
  <arg name="gui" default="false" doc="open the PyBullet GUI"/>
  <arg name="real_time_factor" default="1.0" doc="simulated s per wall s with sim time; 0: as fast as possible"/>
  <arg name="encoder_rate" default="100.0" doc="encoder readings per simulated second"/>
  <arg name="encoder_delay" default="0.0" doc="age of the published reading, s"/>
  <arg name="encoder_noise" default="0.0" doc="std dev of the noise on the position, rad"/>
  <arg name="seed" default="0" doc="seed of the encoder noise"/>
  <arg name="clock_rate" default="1000.0" doc="/clock messages per simulated second"/>
  <arg name="physics_rate" default="1000.0" doc="physics steps per simulated second"/>
  <arg name="initial_position" default="0.0" doc="joint angle at start, rad"/>
  <arg name="command_timeout" default="0.2" doc="s of sim time: an older command is replaced by the safe one (velocity 0 / hold the angle); 0: never"/>
  <arg name="respawn" default="false" doc="respawn the simulator when it dies (its /clock starts again from 0)"/>
  <arg name="realtime_priority" default="0" doc="1-99: the simulator's threads on SCHED_RR at that priority (needs CAP_SYS_NICE or an rtprio limit); 0: normal scheduling"/>
  <arg name="transport_tuning" default="true" doc="rospy/actionlib transport tuning of the nodes (private internals, ros1/tuning/); false: public API only"/>
  <arg name="output" default="screen" doc="roslaunch output of the node: screen or log"/>
  <arg name="rviz" default="false" doc="show the servo in RViz (Debian package rviz: make viz-setup)"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <node pkg="tutorial_controller" type="servo_sim" name="servo_sim" output="$(arg output)" required="false"
        respawn="$(arg respawn)" respawn_delay="1">
    <param name="transport_tuning" value="$(arg transport_tuning)"/>
    <param name="command_mode" value="$(arg command_mode)"/>
    <param name="gui" value="$(arg gui)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="encoder_rate" value="$(arg encoder_rate)"/>
    <param name="encoder_delay" value="$(arg encoder_delay)"/>
    <param name="encoder_noise" value="$(arg encoder_noise)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="clock_rate" value="$(arg clock_rate)"/>
    <param name="physics_rate" value="$(arg physics_rate)"/>
    <param name="initial_position" value="$(arg initial_position)"/>
    <param name="command_timeout" value="$(arg command_timeout)"/>
    <param name="realtime_priority" value="$(arg realtime_priority)"/>
  </node>

  <group if="$(arg rviz)">
    <param name="robot_description" textfile="$(find tutorial_controller)/urdf/servo.urdf"/>
    <node pkg="robot_state_publisher" type="robot_state_publisher" name="servo_state_publisher">
      <remap from="joint_states" to="/sensor/encoder/servo"/>
      <param name="publish_frequency" value="30.0"/>
    </node>
    <node pkg="rviz" type="rviz" name="rviz" args="-d $(find tutorial_controller)/config/rviz/servo.rviz"/>
  </group>
</launch>
