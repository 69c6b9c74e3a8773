<launch>
  <!-- The chapter's AIR-2 experiment (Figs. 22-25), headless: the whole AIR-2 launch and the experiment
       node, which runs the five set-points through air2_control, writes the PNGs and the table to
       output/air2/ of the checkout and ends the launch (required). docs/air2_control.md. -->
  <arg name="real_time_factor" default="4.0" doc="simulated s per wall s (paced, so the controller keeps up)"/>
  <arg name="gui" default="false" doc="open the PyBullet GUI"/>
  <arg name="hold" default="20.0" doc="simulated s each set-point is held"/>
  <arg name="output_dir" default="" doc="where the PNGs and the table go; empty: output/air2 of the checkout"/>
  <arg name="output" default="log" doc="roslaunch output of the AIR-2 nodes: screen or log"/>

  <include file="$(find tutorial_controller)/launch/air2.launch">
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="gui" value="$(arg gui)"/>
    <arg name="client" value="false"/>
    <!-- At 4x real time a node descheduled for 0.13 s on a busy machine misses 0.5 s of sim time: the
         default ~sensor_timeout would abort a set-point for a hiccup of the computer, not of a sensor. -->
    <arg name="sensor_timeout" value="2.0"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <group ns="air2">
    <node pkg="tutorial_controller" type="air2_experiment" name="air2_experiment" output="screen" required="true">
      <rosparam command="load" file="$(find tutorial_controller)/config/air2.yaml"/>
      <param name="hold" value="$(arg hold)"/>
      <param if="$(eval output_dir != '')" name="output_dir" value="$(arg output_dir)"/>
    </node>
  </group>
</launch>
