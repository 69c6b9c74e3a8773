# AIR-2's scheduled fuzzy controllers (air2_server's private params; launch/air2.launch loads this after
# config/air2.yaml, whose wheel_radius and half_span the kinematics share with the simulator).
# Each value's meaning: the :ROS Parameters: block of src/tutorial_controller/ros1/air2/server.py.
rate: 100.0                 # Hz: the chapter's servers run at 100 Hz
feedback_rate: 20.0         # Hz of action feedback (a change of mode or phase goes out at once)
sensor_timeout: 0.5         # s: odom and joint_states come at 50 Hz, the IMU at 100 Hz
# Switcher (MUX): a component counts as commanded above these (4 % / 2.5 % of the top speeds, well above
# the noise of a joystick at rest, well below the inspection speeds).
linear_threshold: 0.002     # m/s
angular_threshold: 0.005    # rad/s
# Goals beyond these are aborted: AIR's first generation was capped at 0.1 m/s and 0.1 rad/s; 0.2 rad/s
# leaves room for the orientation motion (its wheels then roll at 0.72 rad/s).
max_linear_speed: 0.1       # m/s
max_angular_speed: 0.2      # rad/s
max_wheel_speed: 4.0        # rad/s: the URDF's motor limit
# Stop-steer-drive: a wheel is stopped below 0.05 rad/s (2.5 mm/s at the rim); a servo is steered within
# 0.03 rad (1.7 degrees: the side-slip of 3 % of the speed), and a change up to 0.05 rad is made while
# rolling (the magnetic wheel scrubs that little without losing grip).
stop_speed: 0.05
stop_timeout: 1.0         # s: then a wheel still read turning (e.g. off the surface) counts as stopped
steer_tolerance: 0.03
resteer_threshold: 0.05
# The IMU's theta_dot is noisy (0.02 rad/s, a fifth of the set-point): a 0.5 s low-pass cuts the noise
# by 10 (sqrt(2 tau / dt_imu) at 100 Hz); the orientation loop is slower still (gain below).
imu_time_constant: 0.5
# Per-mode law gains (the definitions' law.gain otherwise). The orientation loop closes on the filtered
# IMU: with the linear loop's gain its 0.5 s lag rings and the filtered noise walks the correction
# (measured: theta_dot outside 5 % for 18 s of a 20 s hold with 0.01 and tau 0.3 s; settled in 3 s with
# 0.004 and tau 0.5 s), so it gets 0.004.
gains:
  linear: {wheel: 0.03, steering: 0.03}
  orientation: {wheel: 0.004, steering: 0.03}
  free: {wheel: 0.03, steering: 0.03}
