"""AIR-2, the chapter's climbing robot with four steerable magnetic wheels, on a spherical LPG tank.

Pure modules: ``kinematics`` (cross-layout inverse and forward kinematics), ``adhesion`` (the magnetic
attraction law), ``plant`` (the PyBullet world), ``dead_reckoning`` (planar pose from body velocities),
``switcher`` (the MUX: goal -> motion mode), ``sequencer`` (stop-steer-drive), ``filters`` (the IMU's
low-pass), ``motion_control`` (the three motion controllers of eight fuzzy controllers each).
Also pure: ``simulation`` (the simulator's loop), ``odometry``, ``messages`` (its messages filled field by field),
``server_settings`` and ``goal_control`` (the server's params and goal control). Its nodes are in ``ros1.air2``
(rospy) and ``ros2.air2`` (rclpy).
The five-set-point experiment and the benches are in ``tutorial_controller.lab``.
"""
