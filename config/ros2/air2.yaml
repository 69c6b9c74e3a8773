# The ROS 2 params file of the scenario air2: the parameters launch/air2.launch gives each node
# (roslaunch's own reading, with the arguments' defaults, and config/air2.yaml, config/air2_control.yaml as it loads them).
#   --ros-args --params-file config/ros2/air2.yaml     (the ROS 2 launcher's nodes read it first)
# test/unit/test_launch_files.py keeps the two equal; each value's meaning: the node's :ROS Parameters:.
/**/air2_sim:
  ros__parameters:
    adhesion: true
    adhesion_characteristic_gap: 0.005
    adhesion_max_gap: 0.03
    adhesion_peak_force: 150.0
    clock_rate: 100.0
    command_timeout: 1.0
    friction: 0.5
    gravity: 9.81
    ground_clearance: 1.5
    gui: false
    half_span: 0.18
    hold_position_gain: 0.1
    imu_accel_noise: 0.1
    imu_gyro_noise: 0.02
    imu_rate: 100.0
    joint_state_rate: 50.0
    physics_rate: 200.0
    real_time_factor: 1.0
    realtime_priority: 0
    seed: 0
    solver_iterations: 150
    start_heading: 0.0
    start_latitude: 0.0
    tank_radius: 7.5
    use_sim_time: true
    wheel_hold: brake
    wheel_radius: 0.05
/**/air2_odometry:
  ros__parameters:
    adhesion: true
    adhesion_characteristic_gap: 0.005
    adhesion_max_gap: 0.03
    adhesion_peak_force: 150.0
    friction: 0.5
    gravity: 9.81
    ground_clearance: 1.5
    half_span: 0.18
    hold_position_gain: 0.1
    solver_iterations: 150
    start_heading: 0.0
    start_latitude: 0.0
    tank_radius: 7.5
    wheel_hold: brake
    wheel_radius: 0.05
/**/air2_server:
  ros__parameters:
    adhesion: true
    adhesion_characteristic_gap: 0.005
    adhesion_max_gap: 0.03
    adhesion_peak_force: 150.0
    angular_threshold: 0.005
    feedback_rate: 20.0
    friction: 0.5
    gains:
      linear:
        wheel: 0.03
        steering: 0.03
      orientation:
        wheel: 0.004
        steering: 0.03
      free:
        wheel: 0.03
        steering: 0.03
    goal_tolerance: 0.0
    gravity: 9.81
    ground_clearance: 1.5
    half_span: 0.18
    hold_position_gain: 0.1
    imu_time_constant: 0.5
    linear_threshold: 0.002
    max_angular_speed: 0.2
    max_linear_speed: 0.1
    max_wheel_speed: 4.0
    rate: 100.0
    realtime_priority: 0
    resteer_threshold: 0.05
    sensor_timeout: 0.5
    solver_iterations: 150
    start_heading: 0.0
    start_latitude: 0.0
    steer_tolerance: 0.03
    stop_speed: 0.05
    stop_timeout: 1.0
    tank_radius: 7.5
    use_sim_time: true
    wheel_hold: brake
    wheel_radius: 0.05
