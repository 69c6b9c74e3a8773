# The ROS 2 params file of the scenario fuzzycontrol: the parameters launch/fuzzycontrol.launch gives each node
# (roslaunch's own reading, with the arguments' defaults).
#   --ros-args --params-file config/ros2/fuzzycontrol.yaml     (the ROS 2 launcher's nodes read it first)
# test/unit/test_launch_files.py keeps the two equal; each value's meaning: the node's :ROS Parameters:.
/**/servo_sim:
  ros__parameters:
    clock_rate: 1000.0
    command_mode: position
    command_timeout: 0.2
    encoder_delay: 0.0
    encoder_noise: 0.0
    encoder_rate: 100.0
    gui: false
    initial_position: 0.0
    physics_rate: 1000.0
    real_time_factor: 1.0
    realtime_priority: 0
    seed: 0
    use_sim_time: true
/**/FuzzyServer:
  ros__parameters:
    command_mode: position
    definition: ''
    goal_tolerance: 0.0
    out_of_range: zero
    rate: 100.0
    realtime_priority: 0
    sensor_timeout: 0.5
    use_sim_time: true
