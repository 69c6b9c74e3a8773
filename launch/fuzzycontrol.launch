<launch>
  <!-- The chapter's fuzzy experiment (tutorial2_controller's fuzzycontrol.launch): the servo simulator on
       position commands (the fuzzy law's output is a target angle), FuzzyServer (action fuzzy_control)
       and FuzzyClient (/cmd_pos -> goals). Afterwards:
         rostopic pub -1 /cmd_pos std_msgs/Float64 "data: 1.0"
         rqt_plot /control/error/x /control/error/y /control/error/z -->
  <arg name="use_sim_time" default="true" doc="run on the simulator's /clock"/>
  <arg name="gui" default="false" doc="open the PyBullet GUI"/>
  <arg name="real_time_factor" default="1.0" doc="simulated s per wall s; 0: as fast as possible"/>
  <arg name="clock_rate" default="1000.0" doc="/clock messages per simulated s; every node on sim time reads each one (the control runs at 100 Hz: 200 keeps every step and costs the other nodes less)"/>
  <arg name="record" default="false" doc="record a rosbag of the servo topics"/>
  <arg name="bag" default="$(env HOME)/.ros/tutorial_fuzzy.bag" doc="rosbag file when record is true"/>
  <arg name="definition" default="$(find tutorial_controller)/config/fuzzy/servo.yaml" doc="fuzzy definition: YAML, or an .fll file saved by QtFuzzyLite"/>
  <arg name="out_of_range" default="zero" doc="zero (fuzzylite, the original) or clamp (scikit-fuzzy)"/>
  <arg name="rate" default="100.0" doc="control rate of FuzzyServer, Hz"/>
  <arg name="goal_tolerance" default="0.0" doc="rad; > 0: goals succeed once settled (0: run until preempted)"/>
  <arg name="sensor_timeout" default="0.5" doc="s of encoder silence (sim time) that aborts a goal"/>
  <arg name="realtime_priority" default="0" doc="1-99: the server's threads on SCHED_RR at that priority (needs CAP_SYS_NICE or an rtprio limit); 0: normal scheduling"/>
  <arg name="transport_tuning" default="true" doc="rospy/actionlib transport tuning of the nodes (private internals, ros1/tuning/); false: public API only"/>
  <arg name="command_timeout" default="0.2" doc="s of sim time: the simulator replaces an older command by the safe one; 0: never"/>
  <arg name="server_respawn" default="false" doc="respawn FuzzyServer when it dies"/>
  <arg name="sim_realtime_priority" default="0" doc="1-99: the simulator's threads on SCHED_RR at that priority; 0: normal scheduling"/>
  <arg name="sim_respawn" default="false" doc="respawn the simulator when it dies (a restart: ROS time jumps back)"/>
  <arg name="client" default="true" doc="start FuzzyClient (/cmd_pos -> goals)"/>
  <arg name="output" default="screen" doc="roslaunch output of the nodes: screen or log"/>
  <arg name="rviz" default="false" doc="show the servo in RViz (Debian package rviz: make viz-setup)"/>
  <arg name="dashboard" default="false" doc="serve the browser dashboard (node dashboard) on http://localhost:port/"/>
  <arg name="port" default="8080" doc="dashboard: TCP port (0: any free one; the node sets ~url)"/>
  <arg name="bind" default="127.0.0.1" doc="dashboard: address to listen on (wider than loopback: the page needs a token)"/>
  <arg name="token" default="" doc="dashboard: the token its page needs (at least 8 characters); empty: none on loopback, a random one printed to the log when bound wider"/>
  <arg name="foxglove" default="false" doc="start the Foxglove WebSocket server (node foxglove_bridge) for Foxglove on ws://localhost:foxglove_port"/>
  <arg name="foxglove_port" default="8765" doc="foxglove: TCP port (0: any free one; the node logs it)"/>
  <arg name="foxglove_bind" default="127.0.0.1" doc="foxglove: address to listen on (wider than loopback needs allow_remote: the protocol has no authentication)"/>
  <arg name="allow_remote" default="false" doc="foxglove: listen on a foxglove_bind wider than loopback anyway"/>

  <include file="$(find tutorial_controller)/launch/servo_sim.launch">
    <arg name="transport_tuning" value="$(arg transport_tuning)"/>
    <arg name="command_mode" value="position"/>
    <arg name="use_sim_time" value="$(arg use_sim_time)"/>
    <arg name="gui" value="$(arg gui)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="clock_rate" value="$(arg clock_rate)"/>
    <arg name="command_timeout" value="$(arg command_timeout)"/>
    <arg name="respawn" value="$(arg sim_respawn)"/>
    <arg name="realtime_priority" value="$(arg sim_realtime_priority)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="rviz" value="$(arg rviz)"/>
  </include>

  <node pkg="tutorial_controller" type="FuzzyServer" name="FuzzyServer" output="$(arg output)"
        respawn="$(arg server_respawn)" respawn_delay="1">
    <param name="transport_tuning" value="$(arg transport_tuning)"/>
    <param name="command_mode" value="position"/>
    <!-- a relative definition:=my.fll is taken from where roslaunch runs (nodes run in ROS_HOME) -->
    <param name="definition" value="$(eval arg('definition') if arg('definition').startswith('/') or not arg('definition') else optenv('PWD', '.') + '/' + arg('definition'))"/>
    <param name="out_of_range" value="$(arg out_of_range)"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="goal_tolerance" value="$(arg goal_tolerance)"/>
    <param name="sensor_timeout" value="$(arg sensor_timeout)"/>
    <param name="realtime_priority" value="$(arg realtime_priority)"/>
  </node>
  <node if="$(arg client)" pkg="tutorial_controller" type="FuzzyClient" name="FuzzyClient" output="$(arg output)"/>

  <node if="$(arg record)" pkg="rosbag" type="record" name="record_fuzzy"
        args="-O $(arg bag) /cmd_pos /control/error /motor/servo /sensor/encoder/servo /fuzzy_control/goal /fuzzy_control/result /fuzzy_control/feedback /fuzzy_control/status"/>

  <node if="$(arg dashboard)" pkg="tutorial_controller" type="dashboard" name="dashboard" output="$(arg output)">
    <param name="transport_tuning" value="$(arg transport_tuning)"/>
    <param name="controller" value="fuzzy"/>
    <param name="port" value="$(arg port)"/>
    <param name="bind" value="$(arg bind)"/>
    <param name="token" type="str" value="$(arg token)"/>
  </node>

  <node if="$(arg foxglove)" pkg="tutorial_controller" type="foxglove_bridge" name="foxglove_bridge" output="$(arg output)">
    <param name="controller" value="fuzzy"/>
    <param name="port" value="$(arg foxglove_port)"/>
    <param name="bind" value="$(arg foxglove_bind)"/>
    <param name="allow_remote" value="$(arg allow_remote)"/>
  </node>
</launch>
