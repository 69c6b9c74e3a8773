"""AIR-2, the chapter's climbing robot with four steerable magnetic wheels, on a spherical LPG tank.

Pure modules: ``kinematics`` (cross-layout inverse and forward kinematics), ``adhesion`` (the magnetic
attraction law), ``plant`` (the PyBullet world), ``dead_reckoning`` (planar pose from body velocities),
``switcher`` (the MUX: goal -> motion mode), ``sequencer`` (stop-steer-drive), ``filters`` (the IMU's
low-pass), ``motion_control`` (the three motion controllers of eight fuzzy controllers each).
ROS glue: ``sim_node``, ``odometry_node``, ``server`` (action ``air2_control``), ``client`` (``cmd_vel``).
The five-set-point experiment and the benches are in ``tutorial_controller.lab``.
"""
